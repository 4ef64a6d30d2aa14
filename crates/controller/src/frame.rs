//! The measurement frame of one control tick.
//!
//! Every signal is an `Option`: `None` means "no sample this tick" (sensor not fitted, dropped
//! frame or dropped signal); a configuration that needs the signal treats that as a fault. The
//! absolute signals are per damper: in the vehicle the skyhook velocity of each damper is the car
//! body's lateral velocity *at that damper's location* (`ẏ_c ± φ̇_c l − θ̇_c h_cs`), which the caller
//! computes, so the controller needs no vehicle geometry.

use mr_model::Real;

/// Index of the leading-truck left damper (`ll`) in a four-damper vehicle frame.
pub const LEADING_LEFT: usize = 0;
/// Index of the leading-truck right damper (`lr`).
pub const LEADING_RIGHT: usize = 1;
/// Index of the trailing-truck left damper (`tl`).
pub const TRAILING_LEFT: usize = 2;
/// Index of the trailing-truck right damper (`tr`).
pub const TRAILING_RIGHT: usize = 3;

/// The signals of one damper in one tick.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DamperSignals<T> {
    /// LVDT displacement across the damper `x` (= `x_rel`), m, positive when body minus bogie
    /// increases.
    pub displacement: Option<T>,
    /// Strain-gauge damper force `f`, N, positive resisting positive relative velocity.
    pub force: Option<T>,
    /// Absolute body velocity `ẋ_s` at the damper, m/s (skyhook, on–off skyhook).
    pub body_velocity: Option<T>,
    /// Absolute body acceleration `ẍ_s` at the damper, m/s² (ADD).
    pub body_acceleration: Option<T>,
    /// Absolute bogie/unsprung velocity `ẋ_u` at the damper, m/s (groundhook).
    pub bogie_velocity: Option<T>,
    /// Absolute bogie (truck-frame) lateral acceleration `ẍ_u` at the damper, m/s² (LQG:
    /// `docs/physics.md` §13).
    pub bogie_acceleration: Option<T>,
}

/// The measurements of one control tick for `N` dampers (4 in the vehicle, 1 in the quarter car).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame<T, const N: usize> {
    /// Time since the previous tick, s.
    pub dt: T,
    /// Per-damper signals.
    pub dampers: [DamperSignals<T>; N],
}

impl<T: Real, const N: usize> Frame<T, N> {
    /// A frame with tick length `dt` (s) and no samples yet.
    pub fn new(dt: T) -> Self {
        Self { dt, dampers: [DamperSignals::default(); N] }
    }
}
