//! Semi-active control laws (thesis ch. 5, docs/physics.md §3) and their unclipped ("ideal") demand.
//!
//! Sign convention: `f` is the damper force along its relative coordinate, positive when it resists
//! a positive relative velocity `v = ẋ_s − ẋ_u` (body minus bogie/unsprung); the damper pushes the
//! body with `−f` and the bogie with `+f`. A force is dissipative iff `f · v > 0`.
//!
//! | law | demand |
//! |---|---|
//! | passive-off | `0 A` |
//! | passive-on | constant current `i_on` |
//! | viscous | `f = c v` |
//! | skyhook (eq 5.10) | `f = c_sh ẋ_s` |
//! | on–off skyhook | `i_on` if `ẋ_s · v > 0`, else `0 A` |
//! | groundhook | `f = −c_gh ẋ_u` |
//! | hybrid skyhook–groundhook | `f = α c_sh ẋ_s − (1 − α) c_gh ẋ_u`, `0 ≤ α ≤ 1` |
//! | modal skyhook | `f = c_lat ẏ_lat + c_yaw ẏ_yaw` (the body's modal velocities at the damper) |
//! | NSV (eq 5.11) | `f = k_nsv x_rel + c_nsv v`, `k_nsv ≤ 0` |
//! | NSF (eq 5.26) | `f = k_nsf x_rel + f_c sign(v)`, `k_nsf ≤ 0` |
//! | ADD (Savaresi 2005) | `i_on` if `ẍ_s · v > 0`, else `0 A` |
//! | clipped-optimal LQG | `f_d = −½ K x̂` of the damper's truck (Kalman estimate `x̂`, [`crate::lqg`]) |
//!
//! Force laws return their **unclipped** desired force ([`Demand::Force`]): that is the ideal,
//! fully active force a simulator applies for the unclipped reference cases. The MR damper realises
//! it through the semi-active clipping and the inverse model (`tracking::track_force`). The
//! current laws (passive, on–off skyhook, ADD) command a current directly ([`Demand::Current`]);
//! their "off" branch is the two-state version of the same clipping.

use mr_model::Real;

use crate::LqgGains;

/// Gain of the passive-on law.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(bound(deserialize = "T: Real + serde::Deserialize<'de>")))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct PassiveOnGains<T> {
    /// Constant coil current, A (default 2 A, the largest current of the type-C damper).
    pub current: T,
}

/// Gain of a viscous law `f = c v`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(bound(deserialize = "T: Real + serde::Deserialize<'de>")))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct ViscousGains<T> {
    /// Damping `c`, N·s/m (default 10 kN·s/m, the CRH3 hydraulic damper, System A).
    pub damping: T,
}

/// Gain of the skyhook law `f = c_sh ẋ_s` (eq 5.10).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(bound(deserialize = "T: Real + serde::Deserialize<'de>")))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct SkyhookGains<T> {
    /// Skyhook damping `c_sh`, N·s/m (default 50 kN·s/m, the thesis's quarter car).
    pub damping: T,
}

/// Gain of the groundhook law `f = −c_gh ẋ_u`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(bound(deserialize = "T: Real + serde::Deserialize<'de>")))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct GroundhookGains<T> {
    /// Groundhook damping `c_gh`, N·s/m (default 50 kN·s/m, the skyhook value; the thesis has none).
    pub damping: T,
}

/// Gains of the hybrid skyhook–groundhook law `f = α c_sh ẋ_s − (1 − α) c_gh ẋ_u` (Ahmadian's
/// hybrid control, e.g. Goncalves & Ahmadian, *A hybrid control policy for semi-active vehicle
/// suspensions*, Shock and Vibration 10 (2003) 59–69: `F = G [α σ_sky + (1 − α) σ_gnd]` with
/// `σ_sky = ẋ_s`, `σ_gnd = −ẋ_u`; here each term keeps its own damping). `α = 1` is skyhook,
/// `α = 0` groundhook.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(bound(deserialize = "T: Real + serde::Deserialize<'de>")))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct HybridGains<T> {
    /// Skyhook damping `c_sh`, N·s/m (default 50 kN·s/m, the skyhook default).
    pub skyhook_damping: T,
    /// Groundhook damping `c_gh`, N·s/m (default 50 kN·s/m, the groundhook default).
    pub groundhook_damping: T,
    /// Weight `α` of the skyhook term, in `[0, 1]` (default 0.5).
    pub alpha: T,
}

/// Gains of the modal skyhook law `f_d = c_lat ẏ_lat + c_yaw ẏ_yaw,d` (`docs/physics.md`
/// §12.3): one skyhook damping per car-body mode, on the modal velocities at damper `d` — the
/// lateral-mode velocity `ẏ_lat` (the mean of the body velocities over the dampers) and the
/// yaw-mode velocity `ẏ_yaw,d = ẋ_s,d − ẏ_lat` (`±l ψ̇` at the two trucks). The controller estimates
/// the body velocities from the body accelerometers above the trucks through a high-passed
/// integrator `1/(s + ω_c)`, `ω_c = 2π · corner_hz`. `c_lat = c_yaw` is skyhook on the estimated
/// velocity.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(bound(deserialize = "T: Real + serde::Deserialize<'de>")))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct ModalSkyhookGains<T> {
    /// Lateral-mode skyhook damping per damper `c_lat`, N·s/m (default 50 kN·s/m).
    pub lateral_damping: T,
    /// Yaw-mode skyhook damping per damper `c_yaw`, N·s/m, on `l ψ̇` (default 50 kN·s/m).
    pub yaw_damping: T,
    /// Corner of the integrator's high-pass `f_c`, Hz (default 0.2 Hz: the estimate's phase
    /// error at the 1 Hz body modes is `atan(f_c / f)` = 11°, its gain error −2 %, and an
    /// accelerometer bias `b` gives a bounded offset `b / (2π f_c)` instead of a drift).
    pub corner_hz: T,
}

/// Current of a two-state (on–off) law.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(bound(deserialize = "T: Real + serde::Deserialize<'de>")))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct OnOffGains<T> {
    /// Current of the "on" state, A (default 2 A); the "off" state is 0 A (passive-off).
    pub on_current: T,
}

/// Gains of negative stiffness with viscous damping `f = k x_rel + c v` (eq 5.11).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(bound(deserialize = "T: Real + serde::Deserialize<'de>")))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct NsvGains<T> {
    /// Emulated stiffness `k_nsv`, N/m, ≤ 0 (default −15 kN/m, the thesis's 15-DOF vehicle).
    pub stiffness: T,
    /// Emulated viscous damping `c_nsv`, N·s/m (default 10 kN·s/m, the 15-DOF vehicle).
    pub damping: T,
}

/// Gains of negative stiffness with friction damping `f = k x_rel + f_c sign(v)` (eq 5.26).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(bound(deserialize = "T: Real + serde::Deserialize<'de>")))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct NsfGains<T> {
    /// Emulated stiffness `k_nsf`, N/m, ≤ 0 (default −15 kN/m, the 15-DOF vehicle).
    pub stiffness: T,
    /// Coulomb friction force `f_c`, N (default 500 N, the 15-DOF vehicle).
    pub friction: T,
}

macro_rules! gains_default {
    ($($name:ident { $($field:ident: $value:expr),+ })+) => {
        $(impl<T: Real> Default for $name<T> {
            fn default() -> Self {
                Self { $($field: mr_model::real($value)),+ }
            }
        })+
    };
}

gains_default! {
    PassiveOnGains { current: 2.0 }
    ViscousGains { damping: 10.0e3 }
    SkyhookGains { damping: 50.0e3 }
    GroundhookGains { damping: 50.0e3 }
    HybridGains { skyhook_damping: 50.0e3, groundhook_damping: 50.0e3, alpha: 0.5 }
    ModalSkyhookGains { lateral_damping: 50.0e3, yaw_damping: 50.0e3, corner_hz: 0.2 }
    OnOffGains { on_current: 2.0 }
    NsvGains { stiffness: -15.0e3, damping: 10.0e3 }
    NsfGains { stiffness: -15.0e3, friction: 500.0 }
}

/// A control law with its gains. `Default` is clipped NSV with the thesis's 15-DOF vehicle gains.
///
/// Serialised externally tagged in snake_case (works without an allocator): in TOML
/// `law = "passive_off"`, or a table `[law.nsv]` with `stiffness = -15e3`, `damping = 10e3`
/// (tables `passive_on`, `viscous`, `skyhook`, `on_off_skyhook`, `groundhook`, `hybrid`, `nsv`,
/// `nsf`, `add`, `modal_skyhook`; missing gains take their defaults, unknown ones are rejected;
/// `lqg` holds the offline design's matrices and takes no defaults).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(bound(deserialize = "T: Real + serde::Deserialize<'de>")))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum LawConfig<T> {
    /// Passive-off: 0 A.
    PassiveOff,
    /// Passive-on: a constant current.
    PassiveOn(PassiveOnGains<T>),
    /// Viscous damper emulation `f = c v`.
    Viscous(ViscousGains<T>),
    /// Continuous skyhook `f = c_sh ẋ_s`, clipped.
    Skyhook(SkyhookGains<T>),
    /// On–off skyhook: `i_on` when `ẋ_s · v > 0`, else 0 A.
    OnOffSkyhook(OnOffGains<T>),
    /// Continuous groundhook `f = −c_gh ẋ_u`, clipped.
    Groundhook(GroundhookGains<T>),
    /// Hybrid skyhook–groundhook `f = α c_sh ẋ_s − (1 − α) c_gh ẋ_u`, clipped.
    Hybrid(HybridGains<T>),
    /// Modal skyhook `f = c_lat ẏ_lat + c_yaw ẏ_yaw` on the body velocities integrated from the
    /// body accelerometers, clipped.
    ModalSkyhook(ModalSkyhookGains<T>),
    /// Negative stiffness + viscous `f = k x_rel + c v`, clipped (eq 5.12).
    Nsv(NsvGains<T>),
    /// Negative stiffness + friction `f = k x_rel + f_c sign(v)`, clipped (eq 5.27).
    Nsf(NsfGains<T>),
    /// Acceleration-driven damping (Savaresi et al. 2005): `i_on` when `ẍ_s · v > 0`, else 0 A.
    Add(OnOffGains<T>),
    /// Clipped-optimal LQG: the LQR force of a Kalman estimate of the car body and trucks from
    /// the damper displacements, body and bogie accelerometers and damper forces, clipped (four dampers
    /// only; `docs/physics.md` §13).
    Lqg(LqgGains<T>),
}

impl<T: Real> Default for LawConfig<T> {
    fn default() -> Self {
        Self::Nsv(NsvGains::default())
    }
}

/// The signals a law reads besides the damper's own displacement and relative velocity.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RequiredSignals {
    /// Absolute body velocity `ẋ_s` at the damper.
    pub body_velocity: bool,
    /// Absolute body acceleration `ẍ_s` at the damper.
    pub body_acceleration: bool,
    /// Absolute bogie/unsprung velocity `ẋ_u` at the damper.
    pub bogie_velocity: bool,
    /// Absolute bogie (truck-frame) lateral acceleration `ẍ_u` at the damper.
    pub bogie_acceleration: bool,
}

/// The modal velocities `[ẏ_lat, ẏ_yaw,d]` of each damper from the body velocities at the
/// dampers `v` (m/s): `ẏ_lat = Σ v_d / N`, `ẏ_yaw,d = v_d − ẏ_lat`. On the vehicle (dampers
/// ll, lr, tl, tr, `v = ẏ_c ± l ψ̇_c` at the two trucks) this is the lateral velocity `ẏ_c` and
/// `±l ψ̇_c`; on one damper the yaw part is 0.
pub fn modal_velocities<T: Real, const N: usize>(v: &[T; N]) -> [[T; 2]; N] {
    let mut sum = T::zero();
    for value in v {
        sum = sum + *value;
    }
    let lateral = sum / mr_model::real(N as f64);
    core::array::from_fn(|d| [lateral, v[d] - lateral])
}

/// What a law reads in one tick. Signals the law does not need ([`LawConfig::required_signals`])
/// are ignored and may be anything (e.g. 0 or NaN).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LawInputs<T> {
    /// Relative displacement across the damper `x_rel`, m.
    pub relative_displacement: T,
    /// Relative velocity `v = ẋ_s − ẋ_u`, m/s.
    pub relative_velocity: T,
    /// Absolute body velocity `ẋ_s` at the damper, m/s.
    pub body_velocity: T,
    /// Absolute body acceleration `ẍ_s` at the damper, m/s².
    pub body_acceleration: T,
    /// Absolute bogie/unsprung velocity `ẋ_u` at the damper, m/s.
    pub bogie_velocity: T,
    /// The car body's modal velocities at the damper `[ẏ_lat, ẏ_yaw]`, m/s (modal skyhook):
    /// the mean body velocity over the dampers and this damper's deviation from it.
    pub modal_velocity: [T; 2],
    /// The state-feedback force asked of this damper, N (LQG: half its truck's `−K x̂`).
    pub state_feedback_force: T,
}

/// What a law asks of the damper.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Demand<T> {
    /// An unclipped desired force, N (the ideal, fully active force).
    Force(T),
    /// A coil current, A; `off` marks the "off" state of a two-state law (its clipping).
    Current {
        /// The current, A.
        current: T,
        /// Whether the two-state law is in its "off" (non-dissipative) state.
        off: bool,
    },
}

impl<T: Real> LawConfig<T> {
    /// Which absolute signals the law needs.
    pub fn required_signals(&self) -> RequiredSignals {
        let none = RequiredSignals::default();
        match self {
            Self::Skyhook(_) | Self::OnOffSkyhook(_) => {
                RequiredSignals { body_velocity: true, ..none }
            }
            Self::Groundhook(_) => RequiredSignals { bogie_velocity: true, ..none },
            Self::Hybrid(_) => {
                RequiredSignals { body_velocity: true, bogie_velocity: true, ..none }
            }
            Self::Add(_) | Self::ModalSkyhook(_) => {
                RequiredSignals { body_acceleration: true, ..none }
            }
            Self::Lqg(_) => {
                RequiredSignals { body_acceleration: true, bogie_acceleration: true, ..none }
            }
            Self::PassiveOff
            | Self::PassiveOn(_)
            | Self::Viscous(_)
            | Self::Nsv(_)
            | Self::Nsf(_) => none,
        }
    }

    /// The law's demand for one set of inputs (see the table in the module docs). Pure; the
    /// simulator calls it with true states for the ideal (unclipped, fully active) cases.
    #[inline]
    pub fn demand(&self, inputs: &LawInputs<T>) -> Demand<T> {
        let v = inputs.relative_velocity;
        let two_state = |on: bool, on_current: T| {
            if on {
                Demand::Current { current: on_current, off: false }
            } else {
                Demand::Current { current: T::zero(), off: true }
            }
        };
        match self {
            Self::PassiveOff => Demand::Current { current: T::zero(), off: false },
            Self::PassiveOn(g) => Demand::Current { current: g.current, off: false },
            Self::Viscous(g) => Demand::Force(g.damping * v),
            Self::Skyhook(g) => Demand::Force(g.damping * inputs.body_velocity),
            Self::OnOffSkyhook(g) => two_state(inputs.body_velocity * v > T::zero(), g.on_current),
            Self::Groundhook(g) => Demand::Force(-g.damping * inputs.bogie_velocity),
            Self::Hybrid(g) => Demand::Force(
                g.alpha * g.skyhook_damping * inputs.body_velocity
                    - (T::one() - g.alpha) * g.groundhook_damping * inputs.bogie_velocity,
            ),
            Self::ModalSkyhook(g) => Demand::Force(
                g.lateral_damping * inputs.modal_velocity[0]
                    + g.yaw_damping * inputs.modal_velocity[1],
            ),
            Self::Nsv(g) => {
                Demand::Force(g.stiffness * inputs.relative_displacement + g.damping * v)
            }
            Self::Nsf(g) => {
                let sign = if v > T::zero() {
                    T::one()
                } else if v < T::zero() {
                    -T::one()
                } else {
                    T::zero()
                };
                Demand::Force(g.stiffness * inputs.relative_displacement + g.friction * sign)
            }
            Self::Add(g) => two_state(inputs.body_acceleration * v > T::zero(), g.on_current),
            Self::Lqg(_) => Demand::Force(inputs.state_feedback_force),
        }
    }

    /// The unclipped desired force of a force law, N; `None` for the current laws.
    #[inline]
    pub fn ideal_force(&self, inputs: &LawInputs<T>) -> Option<T> {
        match self.demand(inputs) {
            Demand::Force(force) => Some(force),
            Demand::Current { .. } => None,
        }
    }
}
