//! The current- and velocity-amplitude dependent coefficients (thesis eqs 4.12–4.14).

use crate::{Real, VepParams};

/// Model coefficients at one operating point `(i, vm)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Coefficients<T> {
    /// Amplitude factor `cv = cv0 / (1 + cv1 vm)`, dimensionless.
    pub amplitude_factor: T,
    /// Post-yield viscous damping `c = (ci2 i² + ci1 i) cv + c0`, N·s/m (eq 4.12).
    pub damping: T,
    /// Yield force `fc = d1 i + d0`, N (eq 4.13).
    pub yield_force: T,
    /// Pre-yield slope `α = α0 / (1 + α1 vm)`, s/m (eq 4.14).
    pub slope: T,
}

impl<T: Real> Coefficients<T> {
    /// Evaluates eqs 4.12–4.14 at coil current `current` (A, assumed within `[0, i_max]`) and
    /// velocity amplitude `velocity_amplitude` (m/s, ≥ 0).
    #[inline]
    pub fn at(params: &VepParams<T>, current: T, velocity_amplitude: T) -> Self {
        let one = T::one();
        let amplitude_factor = params.damping_amplitude_gain
            / (one + params.damping_amplitude_decay * velocity_amplitude);
        let current_damping =
            (params.damping_current_quadratic * current + params.damping_current_linear) * current;
        Self {
            amplitude_factor,
            damping: current_damping * amplitude_factor + params.damping_passive,
            yield_force: params.yield_force_per_current * current + params.yield_force_passive,
            slope: params.slope / (one + params.slope_decay * velocity_amplitude),
        }
    }

    /// Damper force for internal velocity `ẏ` (m/s): `c ẏ + fc tanh(α ẏ) + f0`, N (eq 4.11, right).
    #[inline]
    pub fn force(&self, params: &VepParams<T>, internal_velocity: T) -> T {
        self.damping * internal_velocity
            + self.yield_force * (self.slope * internal_velocity).tanh()
            + params.force_offset
    }
}
