//! Linear Kalker creep forces of a wheelset with friction saturation, gravitational stiffness and
//! flange contact (`docs/physics.md` §8).
//!
//! # Creepages and forces as implemented
//!
//! For wheelset lateral displacement `y_w`, yaw `ψ_w`, their rates, the rail alignment under it
//! `a = (y_l + y_r)/2` and the running speed `V`, the creepages of the two wheels (upper sign:
//! the wheel on the side `y` points to) are
//!
//! ```text
//! ξx = ∓(λ (y_w − a)/r0 + b0 ψ̇_w / V),   ξy = ẏ_w / V − ψ_w,   φ = ψ̇_w / V   (spin, optional)
//! ```
//!
//! (the spin's constant contact-angle part `∓δ0/r0` cancels between the wheels in the linear
//! theory and is left out). Each wheel carries Kalker's linear forces
//! `F_x = −f11 ξx`, `F_y = −f22 ξy − f23 φ`, `M_z = f23 ξy − f33 φ`, scaled by the
//! Shen–Hedrick–Elkins factor `s(|F_x, F_y| / (μ N))` ([`super::saturation`]) when saturation is
//! on. Summed over the wheelset (the two wheels have the same `|F|`, so the same `s`):
//!
//! ```text
//! F_y,creep = −2 s (f22 ξy + f23 φ)
//! M_z,creep = −2 s (f11 b0 (λ (y_w − a)/r0 + b0 ψ̇_w/V) − f23 ξy + f33 φ)
//! F_y,grav  = −(W λ / b0)(y_w − a)       (optional; W = 2N the axle load)
//! ```
//!
//! plus the flange forces ([`super::Flange`]). The form is the same in a frame with y to the
//! left and z up as in the plant's frame (y to the right, z down): turning one into the other
//! (180° about x) flips `y`, `ψ`, `F_y` and `M_z` together. Sign checks: a free wheelset in pure
//! rolling (`ξ = 0`) obeys `ÿ = −(V² λ / (r0 b0)) y` — Klingel's kinematic oscillation; the
//! dissipated power `−V Σ (F_x ξx + F_y ξy + M_z φ) = V s Σ (f11 ξx² + f22 ξy² + f33 φ²) ≥ 0`.
//!
//! The gravitational stiffness: displacing a wheelset with coned wheels (cone angle = λ) on
//! knife-edge rails by `y` rolls it by `λ y / b0`, which tilts the two contact normals the same
//! way; their lateral components `∓N (λ ± λ y/b0)` no longer cancel and sum to `−2 N λ y / b0`,
//! restoring (Wickens, *Fundamentals of Rail Vehicle Dynamics*, §2; Iwnicki, *Handbook of Railway
//! Vehicle Dynamics*, ch. 7). The gravitational yaw moment (∝ W δ0 b0 ψ, destabilising, a few
//! kN·m/rad against the primary yaw stiffness of MN·m/rad) is neglected.

use super::Flange;
use super::saturation::shen_hedrick_elkins_factor;

/// Kalker's creep coefficients of one wheel–rail contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CreepCoefficients {
    /// Longitudinal `f11 = G ab C11`, N.
    pub f11: f64,
    /// Lateral `f22 = G ab C22`, N.
    pub f22: f64,
    /// Lateral–spin `f23 = G (ab)^{3/2} C23`, N·m.
    pub f23: f64,
    /// Spin `f33 = G (ab)² C33`, N·m².
    pub f33: f64,
}

/// The creep contact of one wheelset at one speed: validated, with its per-step constants.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WheelsetContact {
    conicity_over_radius: f64,
    half_contact_distance: f64,
    coefficients: CreepCoefficients,
    /// `1/V`, s/m.
    inverse_speed: f64,
    /// `1 / (μ N)` per wheel (1/N), or `None` for unsaturated linear creep.
    inverse_friction_limit: Option<f64>,
    /// `W λ / b0` (N/m), 0 when the gravitational stiffness is off.
    gravitational_stiffness: f64,
    spin: bool,
    flange: Option<Flange>,
}

/// What one wheelset's contact does: creepages and forces of each wheel (upper-sign wheel first,
/// see the module docs), in Kalker's components.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WheelCreep {
    /// `[ξx, ξy, φ]` per wheel (φ in 1/m, 0 with spin off).
    pub creepages: [[f64; 3]; 2],
    /// `[F_x (N), F_y (N), M_z (N·m)]` per wheel, after saturation.
    pub forces: [[f64; 3]; 2],
}

impl WheelCreep {
    /// The power dissipated in the two contacts at speed `V` (m/s),
    /// `−V Σ (F_x ξx + F_y ξy + M_z φ)`, W.
    pub fn dissipated_power(&self, speed: f64) -> f64 {
        let mut power = 0.0;
        for (c, f) in self.creepages.iter().zip(&self.forces) {
            power -= speed * (f[0] * c[0] + f[1] * c[1] + f[2] * c[2]);
        }
        power
    }
}

/// The parts of [`WheelsetContact::new`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactTerms {
    /// Equivalent conicity `λ`.
    pub conicity: f64,
    /// Rolling radius `r0`, m.
    pub rolling_radius: f64,
    /// Half the lateral distance of the contact points `b0`, m.
    pub half_contact_distance: f64,
    /// Kalker coefficients per wheel.
    pub coefficients: CreepCoefficients,
    /// Static normal load per wheel `N`, N.
    pub wheel_load: f64,
    /// Friction coefficient `μ` for the saturation, or `None` (linear).
    pub friction: Option<f64>,
    /// Gravitational stiffness on.
    pub gravitational_stiffness: bool,
    /// Spin terms (`f23`, `f33`) on.
    pub spin: bool,
    /// Flange contact, or `None`.
    pub flange: Option<Flange>,
}

impl WheelsetContact {
    /// The contact at running speed `speed` (m/s, > 0; the caller validates).
    pub fn new(terms: &ContactTerms, speed: f64) -> Self {
        Self {
            conicity_over_radius: terms.conicity / terms.rolling_radius,
            half_contact_distance: terms.half_contact_distance,
            coefficients: terms.coefficients,
            inverse_speed: 1.0 / speed,
            inverse_friction_limit: terms.friction.map(|mu| 1.0 / (mu * terms.wheel_load)),
            gravitational_stiffness: if terms.gravitational_stiffness {
                2.0 * terms.wheel_load * terms.conicity / terms.half_contact_distance
            } else {
                0.0
            },
            spin: terms.spin,
            flange: terms.flange,
        }
    }

    /// The running speed `V`, m/s.
    pub fn speed(&self) -> f64 {
        1.0 / self.inverse_speed
    }

    /// `([ξx, ξy, φ], [F_x, F_y, M_z])` of the upper-sign wheel of `N` wheelsets, lane by lane
    /// (the lower-sign wheel has `−ξx`, `−F_x` and the rest equal): the one implementation of the
    /// creep law, written over lanes so that the plant's four wheelsets vectorise.
    #[inline(always)]
    fn upper_wheels<const N: usize>(
        &self,
        y: &[f64; N],
        yaw: &[f64; N],
        lateral_velocity: &[f64; N],
        yaw_rate: &[f64; N],
    ) -> ([[f64; N]; 3], [[f64; N]; 3]) {
        let c = &self.coefficients;
        let b0 = self.half_contact_distance;
        let (mut creep, mut force) = ([[0.0; N]; 3], [[0.0; N]; 3]);
        for i in 0..N {
            let xi_x = -(self.conicity_over_radius * y[i] + b0 * yaw_rate[i] * self.inverse_speed);
            let xi_y = lateral_velocity[i] * self.inverse_speed - yaw[i];
            let spin = if self.spin { yaw_rate[i] * self.inverse_speed } else { 0.0 };
            creep[0][i] = xi_x;
            creep[1][i] = xi_y;
            creep[2][i] = spin;
            force[0][i] = -c.f11 * xi_x;
            force[1][i] = -c.f22 * xi_y - c.f23 * spin;
            force[2][i] = c.f23 * xi_y - c.f33 * spin;
        }
        if let Some(inverse_limit) = self.inverse_friction_limit {
            let factor: [f64; N] = core::array::from_fn(|i| {
                let (fx, fy) = (force[0][i], force[1][i]);
                shen_hedrick_elkins_factor((fx * fx + fy * fy).sqrt() * inverse_limit)
            });
            for component in &mut force {
                for (value, s) in component.iter_mut().zip(factor) {
                    *value *= s;
                }
            }
        }
        (creep, force)
    }

    /// Creepages and forces of both wheels for lateral displacement `y` (m) relative to the
    /// alignment, yaw `yaw` (rad), absolute lateral velocity `lateral_velocity` (m/s) and yaw
    /// rate `yaw_rate` (rad/s). Flange and gravitational forces are not creep and not included.
    #[inline(always)]
    pub fn wheels(&self, y: f64, yaw: f64, lateral_velocity: f64, yaw_rate: f64) -> WheelCreep {
        let ([[xi_x], [xi_y], [spin]], [[fx], [fy], [mz]]) =
            self.upper_wheels(&[y], &[yaw], &[lateral_velocity], &[yaw_rate]);
        WheelCreep {
            creepages: [[xi_x, xi_y, spin], [-xi_x, xi_y, spin]],
            forces: [[fx, fy, mz], [-fx, fy, mz]],
        }
    }

    /// The wheel–rail forces on `N` wheelsets at `y_w` (m), `ψ_w` (rad) with rates `ẏ_w` (m/s),
    /// `ψ̇_w` (rad/s) between the rails `[y_l, y_r]` (m): the lateral forces on the `[left, right]`
    /// wheels (creep shared equally, gravitational stiffness shared equally, each flange on its
    /// own side), N, and the yaw moment about the wheelset centre, N·m (module docs).
    #[inline(always)]
    pub fn wheelsets_forces<const N: usize>(
        &self,
        lateral: &[f64; N],
        yaw: &[f64; N],
        lateral_velocity: &[f64; N],
        yaw_rate: &[f64; N],
        rails: &[[f64; 2]; N],
    ) -> ([[f64; 2]; N], [f64; N]) {
        let y: [f64; N] = core::array::from_fn(|i| lateral[i] - 0.5 * (rails[i][0] + rails[i][1]));
        let (_, [fx, fy, mz]) = self.upper_wheels(&y, yaw, lateral_velocity, yaw_rate);
        let mut sides = [[0.0; 2]; N];
        let mut moments = [0.0; N];
        for i in 0..N {
            let per_wheel = fy[i] - 0.5 * self.gravitational_stiffness * y[i];
            sides[i] = [per_wheel, per_wheel];
            // −b0 (F_x,+ − F_x,−) with F_x,− = −F_x,+, plus both spin moments.
            moments[i] = 2.0 * (mz[i] - self.half_contact_distance * fx[i]);
        }
        if let Some(flange) = &self.flange {
            for i in 0..N {
                let [left, right] = flange.forces(lateral[i], rails[i]);
                sides[i][0] += left;
                sides[i][1] += right;
            }
        }
        (sides, moments)
    }

    /// [`WheelsetContact::wheelsets_forces`] of one wheelset.
    #[inline(always)]
    pub fn wheelset_forces(
        &self,
        lateral: f64,
        yaw: f64,
        lateral_velocity: f64,
        yaw_rate: f64,
        rails: [f64; 2],
    ) -> ([f64; 2], f64) {
        let ([sides], [moment]) =
            self.wheelsets_forces(&[lateral], &[yaw], &[lateral_velocity], &[yaw_rate], &[rails]);
        (sides, moment)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn terms() -> ContactTerms {
        ContactTerms {
            conicity: 0.15,
            rolling_radius: 0.46,
            half_contact_distance: 0.7465,
            coefficients: CreepCoefficients { f11: 9.0e6, f22: 8.0e6, f23: 2.0e4, f33: 50.0 },
            wheel_load: 5.0e4,
            friction: Some(0.3),
            gravitational_stiffness: true,
            spin: true,
            flange: Some(Flange { clearance: 0.009, stiffness: 1.8e7 }),
        }
    }

    /// Small motions: the saturated forces equal the linear closed forms of the module docs.
    #[test]
    fn small_motions_give_the_linear_wheelset_forces() {
        let t = ContactTerms { friction: None, ..terms() };
        let v = 50.0;
        let contact = WheelsetContact::new(&t, v);
        let (y, yaw, dy, dyaw, a) = (1e-6, 2e-7, 3e-6, -4e-6, 2e-7);
        let (sides, moment) = contact.wheelset_forces(y + a, yaw, dy, dyaw, [a, a]);
        let c = t.coefficients;
        let (xi_y, phi) = (dy / v - yaw, dyaw / v);
        let lateral = -2.0 * (c.f22 * xi_y + c.f23 * phi)
            - 2.0 * t.wheel_load * t.conicity / t.half_contact_distance * y;
        let yaw_moment = -2.0
            * (c.f11
                * t.half_contact_distance
                * (t.conicity * y / t.rolling_radius + t.half_contact_distance * dyaw / v)
                - c.f23 * xi_y
                + c.f33 * phi);
        assert!(((sides[0] + sides[1]) / lateral - 1.0).abs() < 1e-6, "{sides:?} vs {lateral}");
        assert!((moment / yaw_moment - 1.0).abs() < 1e-6, "{moment} vs {yaw_moment}");
    }

    /// Large creepage: each wheel's tangential force tends to μN, never beyond.
    #[test]
    fn saturation_bounds_the_tangential_force_by_mu_n() {
        let t = terms();
        let contact = WheelsetContact::new(&t, 80.0);
        for scale in [1e-4, 1e-3, 1e-2, 1e-1] {
            let creep = contact.wheels(scale, 0.3 * scale, 5.0 * scale, scale);
            for f in creep.forces {
                let tangential = f[0].hypot(f[1]);
                assert!(tangential <= 0.3 * t.wheel_load * (1.0 + 1e-12), "{tangential}");
            }
        }
        let creep = contact.wheels(0.1, 0.05, 1.0, 1.0);
        let tangential = creep.forces[0][0].hypot(creep.forces[0][1]);
        assert!((tangential / (0.3 * t.wheel_load) - 1.0).abs() < 1e-12);
    }

    /// Switched-off terms contribute nothing.
    #[test]
    fn switches_remove_their_terms() {
        let off = ContactTerms {
            gravitational_stiffness: false,
            spin: false,
            flange: None,
            friction: None,
            ..terms()
        };
        let contact = WheelsetContact::new(&off, 40.0);
        // pure yaw rate: with spin off only f11 acts on it, no lateral force
        let (sides, moment) = contact.wheelset_forces(0.0, 0.0, 0.0, 0.01, [0.0, 0.0]);
        assert_eq!(sides, [0.0, 0.0]);
        let b0 = off.half_contact_distance;
        assert!((moment + 2.0 * off.coefficients.f11 * b0 * b0 * 0.01 / 40.0).abs() < 1e-6);
        // far beyond the clearance, no flange force without a flange; linear without μ
        let (sides, _) = contact.wheelset_forces(0.05, 0.0, 0.0, 0.0, [0.0, 0.0]);
        assert_eq!(sides, [0.0, 0.0]);
        let (sides, _) = contact.wheelset_forces(0.0, 0.1, 0.0, 0.0, [0.0, 0.0]);
        assert!((sides[0] - off.coefficients.f22 * 0.1).abs() < 1e-6);
    }

    /// A 5 s run of the thesis vehicle with the default creep contact (saturated, flange on) at
    /// 300 km/h on the default random track — it hunts into flange contact — never has a wheel
    /// whose contact produces power: `−V Σ F·ξ ≥ 0` at every step, every wheelset.
    #[test]
    fn contacts_never_produce_power_in_a_hunting_run() {
        use crate::lateral::SecondaryLateralDampers;
        use crate::lateral::{LateralParams, LateralState, LateralVehicle, StageRails, dof};
        use crate::simulation::{SimulationConfig, track_for};
        use crate::track::WheelsetSpacing;
        let config = SimulationConfig {
            contact: crate::contact::ContactModel::Creep,
            duration_s: 5.0,
            ..Default::default()
        };
        let speed = config.speed_m_s;
        let contact = config.creep.contact(&LateralParams::default(), speed).unwrap();
        let plant = LateralVehicle::new(config.vehicle, SecondaryLateralDampers::Hydraulic)
            .unwrap()
            .with_wheel_rail(contact);
        let track = track_for(&config).unwrap();
        let spacing = WheelsetSpacing::default();
        let rails_at = |t: f64| {
            track
                .lateral_at_wheelsets(spacing.vehicle_length_m() + speed * t, &spacing)
                .map(<[f64; 2]>::from)
        };
        let dt = 1e-3;
        let mut rails = StageRails::sample(0.0, dt, rails_at);
        let mut state = LateralState::default();
        let (mut largest, mut largest_lateral) = (0.0_f64, 0.0_f64);
        for n in 0..5000 {
            let t = n as f64 * dt;
            if n > 0 {
                rails.advance(t, dt, rails_at);
            }
            for (j, rail) in rails.start.iter().enumerate() {
                let (wy, wyaw) = (dof::WHEELSET_LATERAL[j], dof::WHEELSET_YAW[j]);
                let y = state.position(wy) - 0.5 * (rail[0] + rail[1]);
                let creep = contact.wheels(
                    y,
                    state.position(wyaw),
                    state.velocity(wy),
                    state.velocity(wyaw),
                );
                let power = creep.dissipated_power(speed);
                assert!(power >= 0.0, "t = {t}, wheelset {j}: {power} W");
                largest = largest.max(power);
                largest_lateral = largest_lateral.max(y.abs());
            }
            plant.step_held(t, &mut state, dt, &rails, [0.0; 4]);
        }
        println!("largest contact power {largest:.0} W, largest |y_w − a| {largest_lateral:.4} m");
        assert!(largest_lateral > 0.009, "the run should reach flange contact");
    }
}
