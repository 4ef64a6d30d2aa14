//! What the controller returns for each damper in each tick.

use mr_model::Saturation;

use crate::{DamperFaults, DamperMode};

/// The controller's estimates for one damper (telemetry; NaN when not available).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DamperEstimate<T> {
    /// Relative velocity `v` from the LVDT differentiator, m/s.
    pub relative_velocity: T,
    /// Velocity amplitude `vm` used by the model (after the optional hold), m/s.
    pub velocity_amplitude: T,
    /// Internal velocity `ẏ` used by the inverse, m/s.
    pub internal_velocity: T,
}

/// The command for one damper.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DamperCommand<T> {
    /// Coil current to apply, A, always finite and within `[0, i_max]` (after the current
    /// dynamics; the safe current in [`DamperMode::SafeCurrent`]).
    pub current: T,
    /// Current the force tracking asked for, before the current dynamics, A.
    pub requested_current: T,
    /// The law's desired force, N: unclipped for force laws, the model force at the commanded
    /// current for current laws; NaN in [`DamperMode::SafeCurrent`] (the law was not evaluated).
    pub desired_force: T,
    /// The model's estimate of the force at `current`, N (NaN when the state is unknown).
    pub achieved_force: T,
    /// Whether a non-dissipative request was clipped to passive-off (0 A).
    pub clipped: bool,
    /// How the inverse model saturated: [`Saturation::AtZeroCurrent`] when clipped,
    /// [`Saturation::None`] for current laws and in [`DamperMode::SafeCurrent`].
    pub saturation: Saturation,
    /// How the damper was controlled.
    pub mode: DamperMode,
    /// Sensor and step faults of this tick.
    pub faults: DamperFaults,
    /// The estimates the command was computed from.
    pub estimate: DamperEstimate<T>,
}
