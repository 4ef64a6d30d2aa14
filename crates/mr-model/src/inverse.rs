//! The inverse model: coil current for a desired force (thesis eqs 4.16–4.20, fixed per
//! docs/physics.md §2).
//!
//! For a fixed internal velocity `ẏ` and velocity amplitude `vm` the force is quadratic in current:
//!
//! ```text
//! f  = u2 i² + u1 i + u0
//! cv = cv0 / (1 + cv1 vm)
//! u2 = ci2 · cv · ẏ
//! u1 = ci1 · cv · ẏ + d1 tanh(α ẏ)      (the thesis drops cv·ẏ on ci1)
//! u0 = c0 ẏ + d0 tanh(α ẏ) + f0
//! ```
//!
//! For `ẏ > 0` all of `u2, u1` are positive and `f` increases on `[0, i_max]`; for `ẏ < 0` it
//! decreases. So at most one root lies in range and the branch ("path dependence") is fixed by the
//! sign of `ẏ`. The internal state comes from the self-sensing damper:
//! `y = x − (f − f0)/k`, `ẏ = ẋ − ḟ/k` (the thesis omits `f0`).

use crate::coefficients::yield_shape;
use crate::{Coefficients, Real, VepParams, real};

/// The coefficients `u2, u1, u0` of `f = u2 i² + u1 i + u0` at one `(ẏ, vm)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QuadraticInCurrent<T> {
    /// `u2 = ci2 · cv · ẏ`, N/A².
    pub quadratic: T,
    /// `u1 = ci1 · cv · ẏ + d1 tanh(α ẏ)`, N/A.
    pub linear: T,
    /// `u0 = c0 ẏ + d0 tanh(α ẏ) + f0`, N: the passive-off (0 A) force.
    pub constant: T,
}

impl<T: Real> QuadraticInCurrent<T> {
    /// Coefficients at internal velocity `ẏ` (m/s) and velocity amplitude `vm` (m/s).
    ///
    /// The quadratic is the forward force law regrouped by powers of `i`:
    ///
    /// ```
    /// use mr_model::{Coefficients, QuadraticInCurrent, VepParams};
    ///
    /// let p = VepParams::<f64>::default();
    /// let (ydot, vm) = (0.04, 0.075); // m/s
    /// let u = QuadraticInCurrent::at(&p, ydot, vm);
    /// for i in [0.0, 0.7, 2.0] {
    ///     let forward = Coefficients::at(&p, i, vm).force(&p, ydot); // c ẏ + fc tanh(α ẏ) + f0
    ///     assert!((u.force(i) - forward).abs() < 1e-9 * forward.abs());
    /// }
    /// // u1 carries cv·ẏ on ci1 (the fix of eq 4.18): at ẏ → 0 it tends to d1 tanh(α ẏ) → 0.
    /// assert!(QuadraticInCurrent::at(&p, 1e-9, vm).linear.abs() < 1e-3);
    /// ```
    #[inline]
    pub fn at(params: &VepParams<T>, internal_velocity: T, velocity_amplitude: T) -> Self {
        // At i = 0 the coefficients give c = c0, fc = d0 and the amplitude-dependent factors.
        let passive = Coefficients::at(params, T::zero(), velocity_amplitude.max(T::zero()));
        let yield_shape = yield_shape(passive.slope, internal_velocity);
        let viscous = passive.amplitude_factor * internal_velocity;
        Self {
            quadratic: params.damping_current_quadratic * viscous,
            linear: params.damping_current_linear * viscous
                + params.yield_force_per_current * yield_shape,
            constant: params.damping_passive * internal_velocity
                + params.yield_force_passive * yield_shape
                + params.force_offset,
        }
    }

    /// Force at current `i` (A), N.
    #[inline]
    pub fn force(&self, current: T) -> T {
        (self.quadratic * current + self.linear) * current + self.constant
    }
}

/// The forces the damper can produce at the present state: `F(0)` and `F(i_max)`, N.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ForceRange<T> {
    /// Passive-off force `F(0)`, N.
    pub at_zero_current: T,
    /// Force at the largest current `F(i_max)`, N.
    pub at_max_current: T,
}

impl<T: Real> ForceRange<T> {
    /// Smallest achievable force, N.
    pub fn min(&self) -> T {
        self.at_zero_current.min(self.at_max_current)
    }
    /// Largest achievable force, N.
    pub fn max(&self) -> T {
        self.at_zero_current.max(self.at_max_current)
    }
    /// Whether `force` (N) lies in `[min, max]`.
    pub fn contains(&self, force: T) -> bool {
        force >= self.min() && force <= self.max()
    }
}

/// How the commanded current relates to the desired force.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Saturation {
    /// The desired force is achievable; the current realises it exactly (in the model).
    None,
    /// The desired force lies beyond the passive-off force: 0 A, the nearest achievable force.
    AtZeroCurrent,
    /// The desired force lies beyond `F(i_max)`: `i_max`, the nearest achievable force.
    AtMaxCurrent,
    /// `ẏ = 0`: the current has no influence on the force; 0 A.
    NoAuthority,
    /// A non-finite input (named); 0 A, the passive-off state.
    NonFinite(&'static str),
}

/// The current for a desired force, with the force the model predicts for it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CurrentCommand<T> {
    /// Commanded current, A, always within `[0, i_max]` and finite.
    pub current: T,
    /// Model force at that current, N (the desired force when not saturated).
    pub force: T,
    /// Whether and how the request was saturated.
    pub saturation: Saturation,
    /// The achievable range at this state.
    pub range: ForceRange<T>,
}

/// Current (A) that makes the damper produce `desired_force` (N) at internal velocity `ẏ` (m/s)
/// and velocity amplitude `vm` (m/s); outside the achievable range the nearest bound.
///
/// The root of `u2 i² + u1 i + (u0 − f_d) = 0` on the monotone branch is taken in the
/// cancellation-free form `i = 2 (f_d − u0) / (u1 + sign(u1) √(u1² + 4 u2 (f_d − u0)))`.
///
/// Inverse ∘ forward is the identity: the force a forward step produced at a current, asked of
/// the inverse at that step's `ẏ` and `vm`, gives that current back.
///
/// ```
/// use mr_model::{DamperInput, DamperState, Saturation, VepParams, current_for_force, step};
///
/// let p = VepParams::<f64>::default();
/// let vm = 0.075; // m/s: 3 Hz, 4 mm
/// for applied in [0.3, 1.0, 1.7] {
///     let mut state = DamperState::default();
///     let mut out = None;
///     for n in 1..=20 {
///         let displacement = 2e-4 * n as f64; // 0.2 m/s
///         let input = DamperInput { displacement, current: applied, velocity_amplitude: vm };
///         out = Some(step(&p, &mut state, input, 1e-3)?);
///     }
///     let out = out.unwrap();
///     let command = current_for_force(&p, out.internal_velocity, vm, out.force);
///     assert_eq!(command.saturation, Saturation::None);
///     assert!((command.current - applied).abs() < 1e-6, "{} A vs {applied} A", command.current);
/// }
///
/// // Beyond the achievable range the nearest bound: with ẏ > 0 the force grows with current.
/// let command = current_for_force(&p, 0.1, vm, 1e6);
/// assert_eq!((command.current, command.saturation), (2.0, Saturation::AtMaxCurrent));
/// let command = current_for_force(&p, 0.1, vm, -1e6);
/// assert_eq!((command.current, command.saturation), (0.0, Saturation::AtZeroCurrent));
/// assert!(command.range.contains(command.force));
/// # Ok::<(), mr_model::StepError>(())
/// ```
// Inlined into the controller's force tracking, where it is called once per computed damper
// and tick: left to LLVM, one closed loop inlined it and another did not (a call and its
// register saves for each of ~60 000 calls per 30 s run).
#[inline(always)]
pub fn current_for_force<T: Real>(
    params: &VepParams<T>,
    internal_velocity: T,
    velocity_amplitude: T,
    desired_force: T,
) -> CurrentCommand<T> {
    let zero = T::zero();
    let i_max = params.current_max;
    let non_finite = |field| {
        let nan = T::nan();
        CurrentCommand {
            current: zero,
            force: nan,
            saturation: Saturation::NonFinite(field),
            range: ForceRange { at_zero_current: nan, at_max_current: nan },
        }
    };
    if !internal_velocity.is_finite() {
        return non_finite("internal_velocity");
    }
    if !velocity_amplitude.is_finite() {
        return non_finite("velocity_amplitude");
    }
    if !desired_force.is_finite() {
        return non_finite("desired_force");
    }
    let u = QuadraticInCurrent::at(params, internal_velocity, velocity_amplitude);
    let range = ForceRange { at_zero_current: u.constant, at_max_current: u.force(i_max) };
    let command = |current, saturation| CurrentCommand {
        current,
        force: u.force(current),
        saturation,
        range,
    };
    if internal_velocity == zero {
        return command(zero, Saturation::NoAuthority);
    }
    // Signed distance into the range from the passive-off end, in the direction force grows with i.
    let increasing = internal_velocity > zero;
    let beyond_zero_end = if increasing {
        desired_force <= range.at_zero_current
    } else {
        desired_force >= range.at_zero_current
    };
    let beyond_max_end = if increasing {
        desired_force >= range.at_max_current
    } else {
        desired_force <= range.at_max_current
    };
    if beyond_zero_end {
        return command(zero, Saturation::AtZeroCurrent);
    }
    if beyond_max_end {
        return command(i_max, Saturation::AtMaxCurrent);
    }
    let excess = desired_force - u.constant;
    let discriminant = (u.linear * u.linear + real::<T>(4.0) * u.quadratic * excess).max(zero);
    let denominator = u.linear + u.linear.signum() * discriminant.sqrt();
    let current = if denominator == zero {
        zero
    } else {
        (real::<T>(2.0) * excess / denominator).max(zero).min(i_max)
    };
    CurrentCommand { current, force: desired_force, saturation: Saturation::None, range }
}

/// Internal state of the damper reconstructed from the self-sensing signals.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InternalState<T> {
    /// `y = x − (f − f0)/k`, m.
    pub internal_displacement: T,
    /// `ẏ = ẋ − ḟ/k`, m/s.
    pub internal_velocity: T,
}

/// `y` and `ẏ` from measured displacement `x` (m), its rate `ẋ` (m/s), measured force `f` (N)
/// and its rate `ḟ` (N/s): `y = x − (f − f0)/k`, `ẏ = ẋ − ḟ/k` (docs/physics.md §2.3, fixing
/// eq 4.20).
///
/// It recovers the forward model's own internal displacement from its force:
///
/// ```
/// use mr_model::{DamperInput, DamperState, VepParams, internal_state_from_force, step};
///
/// let p = VepParams::<f64>::default();
/// let mut state = DamperState::default();
/// let input = DamperInput { displacement: 0.002, current: 1.0, velocity_amplitude: 0.1 };
/// let force = step(&p, &mut state, input, 1e-3)?.force;
/// let estimate = internal_state_from_force(&p, 0.002, 0.0, force, 0.0);
/// assert!((estimate.internal_displacement - state.internal_displacement).abs() < 1e-12);
/// // Without f0 (the thesis's eq 4.20) the estimate would be off by f0/k ≈ 0.21 mm.
/// assert!((p.force_offset / p.stiffness).abs() > 2e-4);
/// # Ok::<(), mr_model::StepError>(())
/// ```
#[inline]
pub fn internal_state_from_force<T: Real>(
    params: &VepParams<T>,
    displacement: T,
    velocity: T,
    force: T,
    force_rate: T,
) -> InternalState<T> {
    InternalState {
        internal_displacement: displacement - (force - params.force_offset) / params.stiffness,
        internal_velocity: velocity - force_rate / params.stiffness,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quadratic_equals_the_forward_force_law() {
        // u2 i² + u1 i + u0 is the forward law c ẏ + fc tanh(α ẏ) + f0 regrouped by powers of i.
        let p = VepParams::<f64>::default();
        for &(ydot, vm, i) in &[(0.05, 0.08, 1.3), (-0.2, 0.3, 0.4), (1e-4, 0.0, 2.0)] {
            let direct = Coefficients::at(&p, i, vm).force(&p, ydot);
            let quadratic = QuadraticInCurrent::at(&p, ydot, vm).force(i);
            assert!((direct - quadratic).abs() < 1e-9 * direct.abs().max(1.0));
        }
    }

    #[test]
    fn zero_internal_velocity_has_no_authority() {
        let p = VepParams::<f64>::default();
        let c = current_for_force(&p, 0.0, 0.1, 500.0);
        assert_eq!(c.saturation, Saturation::NoAuthority);
        assert_eq!(c.current, 0.0);
    }

    #[test]
    fn non_finite_inputs_give_zero_current_and_name_the_input() {
        let p = VepParams::<f64>::default();
        let c = current_for_force(&p, 0.1, 0.1, f64::NAN);
        assert_eq!((c.current, c.saturation), (0.0, Saturation::NonFinite("desired_force")));
        let c = current_for_force(&p, f64::INFINITY, 0.1, 1.0);
        assert_eq!(c.saturation, Saturation::NonFinite("internal_velocity"));
    }

    #[test]
    fn internal_state_from_force_inverts_the_spring_law() {
        // f = k (x − y) + f0  ⇒  y = x − (f − f0)/k.
        let p = VepParams::<f64>::default();
        let (x, y) = (0.003, 0.0021);
        let f = p.stiffness * (x - y) + p.force_offset;
        let s = internal_state_from_force(&p, x, 0.0, f, 0.0);
        assert!((s.internal_displacement - y).abs() < 1e-15);
    }
}
