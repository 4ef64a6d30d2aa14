//! Configuration of a 15-DOF closed-loop run, validated with errors naming the field.

use controller::{
    ConfigError, ControllerConfig, LawConfig, NsfGains, NsvGains, PassiveOnGains, SkyhookGains,
};
use mr_model::{DamperModel, FieldError, VepParams, field};
use serde::{Deserialize, Serialize};

use crate::contact::{ContactModel, CreepConfig, WheelsetContact};
use crate::lateral::LateralParams;
use crate::track::{TrackConfig, TrackError};
use crate::validate::ParamError;

use super::SensorBias;

/// The lateral secondary dampers of a run.
///
/// In TOML: `[suspension] kind = "hydraulic"`, or `kind = "mr"` with a `[suspension.controller]`
/// table (the controller crate's config: `law`, `sensing`, `fail_safe`, `current_dynamics`,
/// `damper` — the controller's damper model), or `kind = "active"` / `kind = "semi_active"` with
/// `law`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
#[allow(clippy::large_enum_variant)] // a configuration, built once per run: no boxing needed
pub enum Suspension {
    /// The CRH3 passive hydraulic dampers `c_sy` (thesis System A).
    Hydraulic {},
    /// Four MR dampers (`c_sy = 0`) commanded by the semi-active controller.
    Mr {
        /// Control law, gains, sensing, fail-safe and current dynamics.
        #[serde(default)]
        controller: ControllerConfig<f64>,
        /// The dampers' model in the plant when it is not the VEP of the run's `damper`: a
        /// Bouc–Wen or Spencer damper (e.g. fitted by `mrtrain damper fit`) that the controller,
        /// which keeps the VEP inverse of `controller.damper`, does not know: in TOML
        /// `[suspension.plant_model.bouc_wen]` or `[suspension.plant_model.spencer]`
        /// (`docs/physics.md` §10).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        plant_model: Option<DamperModel<f64>>,
    },
    /// Four ideal force actuators (`c_sy = 0`) realising a force law's unclipped force at every
    /// RK4 stage: the fully active reference.
    Active {
        /// A force law (skyhook, NSV, NSF, viscous, groundhook).
        law: LawConfig<f64>,
    },
    /// Four ideal semi-active dampers (`c_sy = 0`): a force law's force at every RK4 stage where
    /// it is dissipative (`f · v > 0`), else 0 N, with no damper dynamics — the semi-active bound
    /// beside the MR result (`docs/physics.md` §12.1).
    SemiActive {
        /// A force law (skyhook, NSV, NSF, viscous, groundhook, hybrid).
        law: LawConfig<f64>,
    },
}

impl Default for Suspension {
    fn default() -> Self {
        Suspension::Hydraulic {}
    }
}

impl Suspension {
    /// The MR dampers' model in the plant: the MR suspension's `plant_model`, or the VEP `damper`.
    pub fn plant_model(&self, damper: &VepParams<f64>) -> DamperModel<f64> {
        match self {
            Suspension::Mr { plant_model: Some(model), .. } => *model,
            _ => DamperModel::Vep(*damper),
        }
    }

    /// The named suspensions of the CLI and the Python API: `passive` (hydraulic),
    /// `passive-off`, `passive-on` (2 A), `clipped-nsv` (−15 kN/m, 10 kN·s/m), `nsf` (−15 kN/m,
    /// 500 N) — the thesis's vehicle settings — and `skyhook`, `on-off-skyhook`, `groundhook`,
    /// `add`, `viscous`, `hybrid` (skyhook–groundhook), `modal-skyhook` (body accelerometers)
    /// with the controller crate's default gains; `active-nsv`, `active-nsf`
    /// and `active-skyhook` are the unclipped references and `semi-active-nsv`,
    /// `semi-active-nsf`, `semi-active-skyhook`, `semi-active-hybrid`,
    /// `semi-active-modal-skyhook` the ideal semi-active bounds (same gains; the ideal modal
    /// skyhook sees the true body velocities, not the integrated accelerometers); `mr-lqg` is
    /// the clipped-optimal LQG designed for the default vehicle at the 1 ms tick with the default
    /// [`crate::lqg::LqgWeights`], `active-lqg` and `semi-active-lqg` its LQR on the true state
    /// (ideal actuator, unclipped and clipped).
    pub fn preset(name: &str) -> Option<Suspension> {
        let mr = |law| Suspension::Mr {
            controller: ControllerConfig { law, ..Default::default() },
            plant_model: None,
        };
        Some(match name {
            "passive" | "hydraulic" => Suspension::Hydraulic {},
            "passive-off" => mr(LawConfig::PassiveOff),
            "passive-on" => mr(LawConfig::PassiveOn(PassiveOnGains::default())),
            "clipped-nsv" | "nsv" => mr(LawConfig::Nsv(NsvGains::default())),
            "nsf" => mr(LawConfig::Nsf(NsfGains::default())),
            "skyhook" => mr(LawConfig::Skyhook(Default::default())),
            "on-off-skyhook" => mr(LawConfig::OnOffSkyhook(Default::default())),
            "groundhook" => mr(LawConfig::Groundhook(Default::default())),
            "hybrid" => mr(LawConfig::Hybrid(Default::default())),
            "modal-skyhook" => mr(LawConfig::ModalSkyhook(Default::default())),
            "add" => mr(LawConfig::Add(Default::default())),
            "viscous" => mr(LawConfig::Viscous(Default::default())),
            "active-nsv" => Suspension::Active { law: LawConfig::Nsv(NsvGains::default()) },
            "active-nsf" => Suspension::Active { law: LawConfig::Nsf(NsfGains::default()) },
            "active-skyhook" => Suspension::Active { law: LawConfig::Skyhook(Default::default()) },
            "semi-active-nsv" => {
                Suspension::SemiActive { law: LawConfig::Nsv(NsvGains::default()) }
            }
            "semi-active-nsf" => {
                Suspension::SemiActive { law: LawConfig::Nsf(NsfGains::default()) }
            }
            "semi-active-skyhook" => {
                Suspension::SemiActive { law: LawConfig::Skyhook(Default::default()) }
            }
            "semi-active-hybrid" => {
                Suspension::SemiActive { law: LawConfig::Hybrid(Default::default()) }
            }
            "semi-active-modal-skyhook" => {
                Suspension::SemiActive { law: LawConfig::ModalSkyhook(Default::default()) }
            }
            "mr-lqg" => mr(default_lqg()?),
            "active-lqg" => Suspension::Active { law: default_lqg()? },
            "semi-active-lqg" => Suspension::SemiActive { law: default_lqg()? },
            _ => return None,
        })
    }

    /// The preset names accepted by [`Suspension::preset`].
    pub const PRESETS: [&'static str; 23] = [
        "passive",
        "passive-off",
        "passive-on",
        "clipped-nsv",
        "nsf",
        "skyhook",
        "on-off-skyhook",
        "groundhook",
        "add",
        "viscous",
        "active-nsv",
        "active-nsf",
        "active-skyhook",
        "semi-active-nsv",
        "semi-active-nsf",
        "semi-active-skyhook",
        "hybrid",
        "semi-active-hybrid",
        "modal-skyhook",
        "semi-active-modal-skyhook",
        "mr-lqg",
        "active-lqg",
        "semi-active-lqg",
    ];

    /// The quarter-car presets of thesis §5.2 (docs/physics.md §4): the laws with the quarter car's gains —
    /// `clipped-nsv`/`nsv` (MR, NSV −140 kN/m & 18 kN·s/m), `nsf` (MR, NSF −140 kN/m & 1.8 kN),
    /// `skyhook` (MR, 50 kN·s/m) and the ideal (unclipped) actuators `active-nsv`,
    /// `active-nsv-300` (NSV −300 kN/m & 18 kN·s/m), `active-nsf`, `active-skyhook` and the ideal
    /// semi-active (clipped, no damper dynamics) `semi-active-nsv`, `semi-active-nsf`,
    /// `semi-active-skyhook`. Any other
    /// name falls back to [`Suspension::preset`] (the vehicle gains, e.g. `passive`,
    /// `passive-off`).
    pub fn quarter_car_preset(name: &str) -> Option<Suspension> {
        let nsv = |stiffness| LawConfig::Nsv(NsvGains { stiffness, damping: 18e3 });
        let nsf = LawConfig::Nsf(NsfGains { stiffness: -140e3, friction: 1.8e3 });
        let skyhook = LawConfig::Skyhook(SkyhookGains { damping: 50e3 });
        let mr = |law| Suspension::Mr {
            controller: ControllerConfig { law, ..Default::default() },
            plant_model: None,
        };
        Some(match name {
            "clipped-nsv" | "nsv" => mr(nsv(-140e3)),
            "nsf" => mr(nsf),
            "skyhook" => mr(skyhook),
            "active-nsv" => Suspension::Active { law: nsv(-140e3) },
            "active-nsv-300" => Suspension::Active { law: nsv(-300e3) },
            "active-nsf" => Suspension::Active { law: nsf },
            "active-skyhook" => Suspension::Active { law: skyhook },
            "semi-active-nsv" => Suspension::SemiActive { law: nsv(-140e3) },
            "semi-active-nsf" => Suspension::SemiActive { law: nsf },
            "semi-active-skyhook" => Suspension::SemiActive { law: skyhook },
            other => return Suspension::preset(other),
        })
    }

    /// The names [`Suspension::quarter_car_preset`] gives the quarter-car gains (every name of
    /// [`Suspension::PRESETS`] is accepted too).
    pub const QUARTER_CAR_PRESETS: [&'static str; 11] = [
        "clipped-nsv",
        "nsv",
        "nsf",
        "skyhook",
        "active-nsv",
        "active-nsv-300",
        "active-nsf",
        "active-skyhook",
        "semi-active-nsv",
        "semi-active-nsf",
        "semi-active-skyhook",
    ];
}

/// The LQG law of the presets: the default vehicle, a 1 ms tick, the default weights.
fn default_lqg() -> Option<LawConfig<f64>> {
    let design = crate::lqg::design(&LateralParams::default(), 1e-3, &Default::default()).ok()?;
    Some(LawConfig::Lqg(design.gains))
}

/// Seeded Gaussian noise added to the sampled sensor signals (standard deviations; 0 = off).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SensorNoise {
    /// Seed of the noise generator (independent of the track's).
    pub seed: u64,
    /// LVDT displacement noise, m.
    pub displacement_m: f64,
    /// Strain-gauge force noise, N.
    pub force_n: f64,
    /// Body/bogie velocity noise, m/s.
    pub velocity_m_s: f64,
    /// Body acceleration noise, m/s².
    pub acceleration_m_s2: f64,
    /// Bogie (truck-frame) acceleration noise, m/s² (its own deviation: a bogie accelerometer
    /// has a wider range than the body's, hence more noise).
    pub bogie_acceleration_m_s2: f64,
}

/// Refuses a control period the controller would reject at every tick (its fail-safe accepts
/// tick lengths in `[fail_safe.dt_min_s, fail_safe.dt_max_s]` and holds the safe current otherwise):
/// such a run would silently leave every damper on the safe current; so would an LQG design for
/// a tick more than 10 % off (its controller flags a step fault).
pub(crate) fn check_tick(
    controller: &ControllerConfig<f64>,
    control_period_s: f64,
) -> Result<(), SimulationError> {
    let fail_safe = &controller.fail_safe;
    if control_period_s < fail_safe.dt_min_s || control_period_s > fail_safe.dt_max_s {
        return Err(SimulationError::invalid(
            "control_period_s",
            control_period_s,
            "within the controller's accepted tick [suspension.controller.fail_safe.dt_min_s, \
             dt_max_s] (default 1e-5 … 0.1 s)",
        ));
    }
    if let LawConfig::Lqg(g) = &controller.law
        && (control_period_s - g.dt).abs() > 0.1 * g.dt
    {
        return Err(SimulationError::invalid(
            "control_period_s",
            control_period_s,
            "within 10 % of the LQG design's tick (suspension.controller.law.lqg.dt)",
        ));
    }
    Ok(())
}

impl SensorNoise {
    /// Checks that every deviation is finite and ≥ 0 (errors name `sensor_noise.<field>`).
    pub fn validate(&self) -> Result<(), SimulationError> {
        for (name, value) in [
            ("sensor_noise.displacement_m", self.displacement_m),
            ("sensor_noise.force_n", self.force_n),
            ("sensor_noise.velocity_m_s", self.velocity_m_s),
            ("sensor_noise.acceleration_m_s2", self.acceleration_m_s2),
            ("sensor_noise.bogie_acceleration_m_s2", self.bogie_acceleration_m_s2),
        ] {
            field::non_negative(name, value)?;
        }
        Ok(())
    }
}

/// A 15-DOF closed-loop run: vehicle, dampers, track, speed, time grid, sensors.
///
/// `Default` is the thesis's run: CRH3, passive hydraulic dampers, 300 km/h, 30 s, 1 ms RK4,
/// controller at 1 kHz, German low-interference track with seed 1.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimulationConfig {
    /// Vehicle parameters (Table 5.4 + docs/physics.md §5 choices).
    pub vehicle: LateralParams,
    /// The MR dampers' model in the plant (Table 4.2); the controller has its own copy
    /// (`suspension.controller.damper`), so model mismatch can be studied.
    pub damper: VepParams<f64>,
    /// Which lateral dampers are fitted and how they are driven.
    pub suspension: Suspension,
    /// Track input.
    pub track: TrackConfig,
    /// Running speed, m/s.
    pub speed_m_s: f64,
    /// Simulated time, s.
    pub duration_s: f64,
    /// Plant (RK4) step, s.
    pub dt_s: f64,
    /// Controller period, s: an integer multiple of `dt_s`.
    pub control_period_s: f64,
    /// Sensor noise (off by default).
    pub sensor_noise: SensorNoise,
    /// Constant sensor bias, per signal and optionally per damper (ll, lr, tl, tr; none by
    /// default, and then not written out, so that a run's config reads as before the field).
    #[serde(skip_serializing_if = "SensorBias::is_zero")]
    pub sensor_bias: SensorBias,
    /// Wheel–rail contact model: `"thesis-spring"` (default) or `"creep"`.
    pub contact: ContactModel,
    /// Creep-contact parameters (used with `contact = "creep"`).
    pub creep: CreepConfig,
}

impl Default for SimulationConfig {
    fn default() -> Self {
        Self {
            vehicle: LateralParams::default(),
            damper: VepParams::default(),
            suspension: Suspension::default(),
            track: TrackConfig::default(),
            speed_m_s: 300.0 / 3.6,
            duration_s: 30.0,
            dt_s: 1e-3,
            control_period_s: 1e-3,
            sensor_noise: SensorNoise::default(),
            sensor_bias: SensorBias::default(),
            contact: ContactModel::default(),
            creep: CreepConfig::default(),
        }
    }
}

/// Why a run could not be set up or carried out. Every variant names what was wrong.
#[derive(Debug)]
pub enum SimulationError {
    /// A run field (`speed_m_s`, `duration_s`, …) is out of range.
    Invalid(FieldError),
    /// The vehicle or quarter-car parameters.
    Plant(ParamError),
    /// The plant's damper model parameters (`damper.*`).
    Damper(FieldError),
    /// The controller configuration (`suspension.controller.*`).
    Controller(ConfigError),
    /// The active suspension's law is not a force law.
    NotAForceLaw,
    /// The track could not be configured, generated or read.
    Track(TrackError),
    /// The plant state became non-finite (an unstable configuration, e.g. a negative stiffness
    /// larger than the suspension's); the time it happened, s.
    Diverged {
        /// Simulated time of the first non-finite state, s.
        time_s: f64,
    },
    /// The track does not cover the distance the run travels (a measured track too short).
    TrackTooShort {
        /// The distances the track covers, m.
        covers_m: [f64; 2],
        /// The distances the run needs, m: the leading wheelset at the start and at the end.
        needs_m: [f64; 2],
    },
    /// The external controller (hardware in the loop) failed.
    External(String),
    /// The run was stopped from outside (a user's interrupt) at this simulated time, s.
    Interrupted {
        /// Simulated time when it stopped, s.
        time_s: f64,
    },
}

impl core::fmt::Display for SimulationError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::Invalid(e) => write!(f, "simulation: {e}"),
            Self::Plant(e) => write!(f, "{e}"),
            Self::Damper(e) => write!(f, "damper: {e}"),
            Self::Controller(e) => write!(f, "suspension.controller: {e}"),
            Self::NotAForceLaw => write!(
                f,
                "suspension.law: an active suspension needs a force law (viscous, skyhook, \
                 groundhook, nsv, nsf), not a current law"
            ),
            // Every track error names the track already.
            Self::Track(e) => write!(f, "{e}"),
            Self::Diverged { time_s } => write!(
                f,
                "the vehicle state became non-finite at t = {time_s} s: the configuration is \
                 unstable (check negative stiffnesses and gains)"
            ),
            Self::TrackTooShort { covers_m, needs_m } => write!(
                f,
                "track: it covers {:.1} … {:.1} m but the leading wheelset runs from {:.1} to \
                 {:.1} m (speed × duration plus the vehicle); shorten duration_s or give a longer \
                 track",
                covers_m[0], covers_m[1], needs_m[0], needs_m[1]
            ),
            Self::External(e) => write!(f, "external controller: {e}"),
            Self::Interrupted { time_s } => write!(f, "interrupted at t = {time_s} s"),
        }
    }
}

impl std::error::Error for SimulationError {}

impl From<FieldError> for SimulationError {
    fn from(error: FieldError) -> Self {
        Self::Invalid(error)
    }
}

impl SimulationError {
    pub(crate) fn invalid(field: &'static str, value: f64, requirement: &'static str) -> Self {
        Self::Invalid(FieldError::new(field, value, requirement))
    }
}

/// Most plant steps one run may take: its record (53 columns of 8 bytes on the 15-DOF) stays
/// within about 2 GB.
const MAX_STEPS: f64 = 5.0e6;

/// The fixed time grid of a run: `steps` plant steps of `dt` (s), a control tick every
/// `steps_per_tick` steps. [`TimeGrid::new`] checks the grid of a configured run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimeGrid {
    /// Number of plant steps.
    pub steps: usize,
    /// Plant steps per control tick (≥ 1).
    pub steps_per_tick: usize,
    /// Plant (RK4) step, s.
    pub dt: f64,
}

impl TimeGrid {
    /// The grid of a run of `duration_s` (s) at plant step `dt_s` (s, ≤ 10 ms) with a controller
    /// every `control_period_s` (s, an integer multiple of `dt_s`); errors name the field.
    pub fn new(duration_s: f64, dt_s: f64, control_period_s: f64) -> Result<Self, SimulationError> {
        if !(dt_s.is_finite() && (1e-6..=0.01).contains(&dt_s)) {
            return Err(SimulationError::invalid("dt_s", dt_s, "finite, >= 1e-6 s and <= 0.01 s"));
        }
        if !(duration_s.is_finite() && duration_s >= dt_s && duration_s <= 1.0e5) {
            return Err(SimulationError::invalid(
                "duration_s",
                duration_s,
                "finite, >= dt_s, <= 1e5 s",
            ));
        }
        let ratio = control_period_s / dt_s;
        if !(control_period_s.is_finite()
            && ratio >= 1.0 - 1e-9
            && (ratio - ratio.round()).abs() < 1e-6)
        {
            return Err(SimulationError::invalid(
                "control_period_s",
                control_period_s,
                "an integer multiple (>= 1) of dt_s",
            ));
        }
        if duration_s / dt_s > MAX_STEPS {
            return Err(SimulationError::invalid(
                "duration_s",
                duration_s,
                "at most 5e6 plant steps (duration_s / dt_s): a longer record would not fit in \
                 memory (each 15-DOF step records 424 bytes)",
            ));
        }
        Ok(Self {
            steps: (duration_s / dt_s).round() as usize,
            steps_per_tick: ratio.round() as usize,
            dt: dt_s,
        })
    }
}

impl SimulationConfig {
    /// The MR dampers' model in the plant: `suspension.plant_model`, or the VEP of `damper`.
    pub fn plant_damper(&self) -> DamperModel<f64> {
        self.suspension.plant_model(&self.damper)
    }

    /// The creep contact of this run at `speed_m_s`, or `None` with the thesis spring.
    pub fn creep_contact(&self) -> Result<Option<WheelsetContact>, SimulationError> {
        match self.contact {
            ContactModel::ThesisSpring => Ok(None),
            ContactModel::Creep => self
                .creep
                .contact(&self.vehicle, self.speed_m_s)
                .map(Some)
                .map_err(SimulationError::Plant),
        }
    }

    /// Validates every section; returns the run's time grid.
    pub fn validate(&self) -> Result<TimeGrid, SimulationError> {
        field::positive("speed_m_s", self.speed_m_s)?;
        let grid = TimeGrid::new(self.duration_s, self.dt_s, self.control_period_s)?;
        self.vehicle.validate().map_err(SimulationError::Plant)?;
        self.damper.validate().map_err(SimulationError::Damper)?;
        self.track.validate().map_err(SimulationError::Track)?;
        self.creep_contact()?;
        match &self.suspension {
            Suspension::Hydraulic {} => {}
            Suspension::Mr { controller, plant_model } => {
                controller.validate().map_err(SimulationError::Controller)?;
                check_tick(controller, self.control_period_s)?;
                if let Some(model) = plant_model {
                    model.validate().map_err(SimulationError::Damper)?;
                }
            }
            Suspension::Active { law } | Suspension::SemiActive { law } => {
                if law.ideal_force(&Default::default()).is_none() {
                    return Err(SimulationError::NotAForceLaw);
                }
            }
        }
        self.sensor_noise.validate()?;
        self.sensor_bias.validate(super::record::DAMPER_NAMES.len())?;
        Ok(grid)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn law_of(suspension: Option<Suspension>) -> (bool, LawConfig<f64>) {
        match suspension {
            Some(Suspension::Mr { controller, .. }) => (true, controller.law),
            Some(Suspension::Active { law }) | Some(Suspension::SemiActive { law }) => (false, law),
            other => panic!("not a law: {other:?}"),
        }
    }

    /// docs/physics.md §4 gains: skyhook 50 kN·s/m, NSV −140 (−300) kN/m & 18 kN·s/m, NSF −140 kN/m & 1.8 kN.
    #[test]
    fn quarter_car_presets_carry_the_spec_gains() {
        let q = Suspension::quarter_car_preset;
        let nsv = |stiffness| LawConfig::Nsv(NsvGains { stiffness, damping: 18e3 });
        let nsf = LawConfig::Nsf(NsfGains { stiffness: -140e3, friction: 1.8e3 });
        let skyhook = LawConfig::Skyhook(SkyhookGains { damping: 50e3 });
        assert_eq!(law_of(q("clipped-nsv")), (true, nsv(-140e3)));
        assert_eq!(law_of(q("nsv")), (true, nsv(-140e3)));
        assert_eq!(law_of(q("nsf")), (true, nsf));
        assert_eq!(law_of(q("skyhook")), (true, skyhook));
        assert_eq!(law_of(q("active-nsv")), (false, nsv(-140e3)));
        assert_eq!(law_of(q("active-nsv-300")), (false, nsv(-300e3)));
        assert_eq!(law_of(q("active-nsf")), (false, nsf));
        assert_eq!(law_of(q("active-skyhook")), (false, skyhook));
        assert_eq!(q("semi-active-nsv"), Some(Suspension::SemiActive { law: nsv(-140e3) }));
        assert_eq!(q("semi-active-nsf"), Some(Suspension::SemiActive { law: nsf }));
        assert_eq!(q("semi-active-skyhook"), Some(Suspension::SemiActive { law: skyhook }));
        // the NSV/NSF names differ from the vehicle presets (−15 kN/m); skyhook's default gain
        // is already the quarter car's 50 kN·s/m; every other name falls back
        for name in ["clipped-nsv", "nsv", "nsf", "active-nsv", "active-nsv-300", "active-nsf"] {
            assert_ne!(q(name), Suspension::preset(name), "{name}");
        }
        assert_eq!(q("active-skyhook"), Suspension::preset("active-skyhook"));
        for name in ["passive", "passive-off", "passive-on", "groundhook", "active-nsv"] {
            if !Suspension::QUARTER_CAR_PRESETS.contains(&name) {
                assert_eq!(q(name), Suspension::preset(name), "{name}");
            }
        }
        assert_eq!(q("bogus"), None);
    }
}
