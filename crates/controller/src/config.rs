//! The controller configuration and its validation. Configuration is apart from state: one
//! [`ControllerConfig`] serves all `N` dampers; each damper's memory lives in the controller.

use mr_model::field::{self, FieldError, non_negative, positive};
use mr_model::{Real, VepParams};

use crate::{
    CurrentDynamicsConfig, DifferentiatorConfig, FailSafeConfig, InternalVelocity, LawConfig,
    SignalLimits, StateSource,
};

/// How the controller senses the damper state.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(bound(deserialize = "T: Real + serde::Deserialize<'de>")))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct SensingConfig<T> {
    /// Source of the internal state `ẏ` for the inverse (default: the force sensor).
    pub state_source: StateSource,
    /// With the force sensor as source: let the model-based observer take over when the force
    /// signal faults, instead of going to the safe current (default true).
    pub observer_fallback: bool,
    /// Present or predicted internal velocity for the inverse (default: predicted).
    pub internal_velocity: InternalVelocity,
    /// The differentiator for `v, ẍ` from the LVDT and `ẏ` from the force signal.
    pub differentiator: DifferentiatorConfig<T>,
    /// Hold of the velocity amplitude, s: `vm = max(vm_raw, vm_prev (1 − dt/τ))`, a peak hold
    /// decaying with time constant `τ` that bridges the instants where `ẋ² − ẍx < 0` on random
    /// motion; `None` (default) uses the raw estimate, as the thesis. A sinusoid's `vm = Aω` is
    /// unchanged either way.
    #[cfg_attr(feature = "serde", serde(alias = "amplitude_hold"))]
    pub amplitude_hold_s: Option<T>,
}

impl<T: Real> Default for SensingConfig<T> {
    fn default() -> Self {
        Self {
            state_source: StateSource::ForceSensor,
            observer_fallback: true,
            internal_velocity: InternalVelocity::Predicted,
            differentiator: DifferentiatorConfig::default(),
            amplitude_hold_s: None,
        }
    }
}

/// Everything the controller needs; `Default` is clipped NSV on the thesis's type-C damper with
/// force feedback, observer fallback, all checks on and no current dynamics.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(bound(deserialize = "T: Real + serde::Deserialize<'de>")))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct ControllerConfig<T> {
    /// The damper model (inverse, clipping, observer).
    pub damper: VepParams<T>,
    /// The control law and its gains.
    pub law: LawConfig<T>,
    /// Sensing and state estimation.
    pub sensing: SensingConfig<T>,
    /// Sensor checks and the safe state.
    pub fail_safe: FailSafeConfig<T>,
    /// Coil-current dynamics in the command path.
    pub current_dynamics: CurrentDynamicsConfig<T>,
}

impl<T: Real> Default for ControllerConfig<T> {
    fn default() -> Self {
        Self {
            damper: VepParams::default(),
            law: LawConfig::default(),
            sensing: SensingConfig::default(),
            fail_safe: FailSafeConfig::default(),
            current_dynamics: CurrentDynamicsConfig::default(),
        }
    }
}

/// An invalid configuration: the bad field, its value and what it must be.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ConfigError {
    /// A damper parameter (`damper.<field>`; the error names the field within `damper`).
    Damper(FieldError),
    /// Any other field, named by its path (e.g. `law.stiffness`).
    Invalid(FieldError),
}

impl ConfigError {
    /// The bad field and value, whichever table it is in.
    pub fn field_error(&self) -> &FieldError {
        match self {
            Self::Damper(e) | Self::Invalid(e) => e,
        }
    }
}

impl core::fmt::Display for ConfigError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::Damper(error) => write!(f, "damper: {error}"),
            Self::Invalid(error) => write!(f, "controller config: {error}"),
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for ConfigError {}

impl From<FieldError> for ConfigError {
    fn from(error: FieldError) -> Self {
        Self::Invalid(error)
    }
}

/// A current within `[0, i_max]`, A.
fn current<T: Real>(name: &'static str, value: T, i_max: T) -> Result<(), FieldError> {
    field::within(name, value, T::zero(), i_max, "within [0, damper.current_max]")
}

fn non_zero_count(name: &'static str, count: u16) -> Result<(), FieldError> {
    field::require(count > 0, name, count, ">= 1")
}

impl<T: Real> LawConfig<T> {
    /// Checks the gains: dampings and friction ≥ 0, stiffnesses ≤ 0 (negative stiffness),
    /// currents within `[0, i_max]` (A), the hybrid weight `α` within `[0, 1]`, an LQG design's
    /// tick > 0 s and its matrices finite.
    pub fn validate(&self, current_max: T) -> Result<(), FieldError> {
        match self {
            Self::PassiveOff => Ok(()),
            Self::PassiveOn(g) => current("law.current", g.current, current_max),
            Self::Viscous(g) => non_negative("law.damping", g.damping),
            Self::Skyhook(g) => non_negative("law.damping", g.damping),
            Self::Groundhook(g) => non_negative("law.damping", g.damping),
            Self::Hybrid(g) => {
                non_negative("law.skyhook_damping", g.skyhook_damping)?;
                non_negative("law.groundhook_damping", g.groundhook_damping)?;
                field::within("law.alpha", g.alpha, T::zero(), T::one(), "within [0, 1]")
            }
            Self::ModalSkyhook(g) => {
                non_negative("law.lateral_damping", g.lateral_damping)?;
                non_negative("law.yaw_damping", g.yaw_damping)?;
                positive("law.corner_hz", g.corner_hz)
            }
            Self::OnOffSkyhook(g) | Self::Add(g) => {
                current("law.on_current", g.on_current, current_max)
            }
            Self::Nsv(g) => {
                field::non_positive("law.stiffness", g.stiffness)?;
                non_negative("law.damping", g.damping)
            }
            Self::Nsf(g) => {
                field::non_positive("law.stiffness", g.stiffness)?;
                non_negative("law.friction", g.friction)
            }
            Self::Lqg(g) => {
                positive("law.dt", g.dt)?;
                if g.is_finite() {
                    Ok(())
                } else {
                    Err(FieldError::new("law", f64::NAN, "an LQG design with finite matrices"))
                }
            }
        }
    }
}

fn limits<T: Real>(
    [min_field, max_field, rate_field]: [&'static str; 3],
    limits: &SignalLimits<T>,
) -> Result<(), FieldError> {
    field::finite(min_field, limits.min)?;
    field::require(
        limits.max.is_finite() && limits.max >= limits.min,
        max_field,
        limits.max,
        "finite and >= min",
    )?;
    if let Some(rate) = limits.max_rate {
        // An infinite rate is a valid "no limit".
        field::require(rate > T::zero(), rate_field, rate, "> 0")?;
    }
    Ok(())
}

impl<T: Real> ControllerConfig<T> {
    /// Checks every field and names the first bad one.
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.damper.validate().map_err(ConfigError::Damper)?;
        let i_max = self.damper.current_max;
        self.law.validate(i_max)?;

        let sensing = &self.sensing;
        positive("sensing.differentiator.cutoff_hz", sensing.differentiator.cutoff_hz)?;
        positive("sensing.differentiator.damping_ratio", sensing.differentiator.damping_ratio)?;
        if let Some(hold) = sensing.amplitude_hold_s {
            positive("sensing.amplitude_hold_s", hold)?;
        }

        let fs = &self.fail_safe;
        current("fail_safe.safe_current", fs.safe_current, i_max)?;
        non_zero_count("fail_safe.fault_ticks", fs.fault_ticks)?;
        non_zero_count("fail_safe.recovery_ticks", fs.recovery_ticks)?;
        positive("fail_safe.dt_min_s", fs.dt_min_s)?;
        field::require(
            fs.dt_max_s.is_finite() && fs.dt_max_s >= fs.dt_min_s,
            "fail_safe.dt_max_s",
            fs.dt_max_s,
            "finite and >= dt_min_s",
        )?;
        let signals = [
            (
                [
                    "fail_safe.displacement.min",
                    "fail_safe.displacement.max",
                    "fail_safe.displacement.max_rate",
                ],
                &fs.displacement,
            ),
            (["fail_safe.force.min", "fail_safe.force.max", "fail_safe.force.max_rate"], &fs.force),
            (
                [
                    "fail_safe.body_velocity.min",
                    "fail_safe.body_velocity.max",
                    "fail_safe.body_velocity.max_rate",
                ],
                &fs.body_velocity,
            ),
            (
                [
                    "fail_safe.body_acceleration.min",
                    "fail_safe.body_acceleration.max",
                    "fail_safe.body_acceleration.max_rate",
                ],
                &fs.body_acceleration,
            ),
            (
                [
                    "fail_safe.bogie_velocity.min",
                    "fail_safe.bogie_velocity.max",
                    "fail_safe.bogie_velocity.max_rate",
                ],
                &fs.bogie_velocity,
            ),
            (
                [
                    "fail_safe.bogie_acceleration.min",
                    "fail_safe.bogie_acceleration.max",
                    "fail_safe.bogie_acceleration.max_rate",
                ],
                &fs.bogie_acceleration,
            ),
        ];
        for (fields, signal) in signals {
            limits(fields, signal)?;
        }

        let dynamics = &self.current_dynamics;
        if let Some(rate) = dynamics.slew_rate_a_per_s {
            positive("current_dynamics.slew_rate_a_per_s", rate)?;
        }
        if let Some(tau) = dynamics.time_constant_s {
            positive("current_dynamics.time_constant_s", tau)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{NsvGains, OnOffGains};

    fn field(error: ConfigError) -> &'static str {
        error.field_error().field
    }

    #[test]
    fn defaults_are_valid() {
        assert_eq!(ControllerConfig::<f64>::default().validate(), Ok(()));
        assert_eq!(ControllerConfig::<f32>::default().validate(), Ok(()));
    }

    #[test]
    fn errors_name_the_bad_field() {
        let c = ControllerConfig::<f64> {
            law: LawConfig::Nsv(NsvGains { stiffness: 15e3, damping: 10e3 }),
            ..Default::default()
        };
        assert_eq!(field(c.validate().unwrap_err()), "law.stiffness");
        let c = ControllerConfig::<f64> {
            law: LawConfig::Add(OnOffGains { on_current: 2.5 }),
            ..Default::default()
        };
        assert_eq!(field(c.validate().unwrap_err()), "law.on_current");
        let c = ControllerConfig::<f64> {
            law: LawConfig::Hybrid(crate::HybridGains { alpha: 1.5, ..Default::default() }),
            ..Default::default()
        };
        assert_eq!(field(c.validate().unwrap_err()), "law.alpha");
        let mut c = ControllerConfig::<f64>::default();
        c.damper.slope = -1.0;
        assert_eq!(field(c.validate().unwrap_err()), "slope");
        let mut c = ControllerConfig::<f64>::default();
        c.fail_safe.force.max = -40e3;
        assert_eq!(field(c.validate().unwrap_err()), "fail_safe.force.max");
        let mut c = ControllerConfig::<f64>::default();
        c.fail_safe.recovery_ticks = 0;
        assert_eq!(field(c.validate().unwrap_err()), "fail_safe.recovery_ticks");
        let mut c = ControllerConfig::<f64>::default();
        c.current_dynamics.time_constant_s = Some(f64::NAN);
        let error = c.validate().unwrap_err();
        assert_eq!(field(error), "current_dynamics.time_constant_s");
        assert!(format!("{error}").contains("current_dynamics.time_constant_s"));
        let mut c = ControllerConfig::<f64>::default();
        c.sensing.differentiator.cutoff_hz = 0.0;
        assert_eq!(field(c.validate().unwrap_err()), "sensing.differentiator.cutoff_hz");
    }
}
