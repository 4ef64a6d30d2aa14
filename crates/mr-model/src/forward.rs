//! The forward model: advance the internal variable `y` over one step and return the force
//! (docs/physics.md §1.1–§1.2).
//!
//! The force balance of the VEP element (thesis eq 4.11)
//!
//! ```text
//! k (x − y) = c ẏ + fc tanh(α ẏ)
//! ```
//!
//! is a stiff ODE in `y`: in the post-yield region its time constant is `c/k` ≈ 0.8 ms at 0 A,
//! shorter than the 1 ms plant step. It is integrated with the variable-step BDF2 formula
//! (backward Euler on the first step, when there is no history): A- and L-stable, so any
//! `dt > 0` and any current jump is stable without ringing, and second-order accurate, so
//! 1 ms steps track a 10 µs reference (see the convergence test). Writing the BDF2 update as
//! `y₊ = ŷ + β dt ẏ₊` with the history term `ŷ`, the step reduces to the scalar equation
//!
//! ```text
//! g(ẏ) = (c + k β dt) ẏ + fc tanh(α ẏ) − k (x₊ − ŷ) = 0,
//! ```
//!
//! strictly increasing for `c, fc, α > 0`, whose unique root lies between 0 and
//! `k (x₊ − ŷ) / (c + k β dt)`. It is solved by Newton's method safeguarded by that bracket
//! (bisection whenever a Newton step would leave it), started on the asymptote of its branch.
//! The returned force `k (x − y) + f0` equals `c ẏ + fc tanh(α ẏ) + f0` at the end of the step
//! (to the solver's rounding-level residual).

use crate::bdf2::Bdf2Weights;
use crate::{Coefficients, Real, VepParams, real};

/// Per-damper state of the forward model: the internal variable and its history (`Copy`, 40 B in f64).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct DamperState<T> {
    /// Internal (evolutionary) displacement `y`, m.
    pub internal_displacement: T,
    /// Internal velocity `ẏ` at the end of the last step, m/s.
    pub internal_velocity: T,
    /// `y` one step earlier, m (BDF2 history).
    pub previous_internal_displacement: T,
    /// Length of the last step, s; 0 until the first step (then backward Euler is used).
    pub previous_step: T,
}

impl<T: Real> DamperState<T> {
    /// A damper at rest with internal displacement `y` (m) and no history. `y = x` gives a relaxed
    /// spring (force `f0`); the default `y = 0` with `x = 0` is the same.
    ///
    /// ```
    /// use mr_model::{DamperState, VepParams};
    ///
    /// let p = VepParams::<f64>::default();
    /// let state = DamperState::at_rest(0.003);
    /// assert_eq!(state.force_at(&p, 0.003), p.force_offset); // relaxed: only f0 = −258.9 N
    /// // 1 mm more compresses the pre-yield spring: k · 1 mm = 1260 N on top of f0.
    /// assert!((state.force_at(&p, 0.004) - (1260.0 + p.force_offset)).abs() < 1e-9);
    /// ```
    pub fn at_rest(internal_displacement: T) -> Self {
        Self {
            internal_displacement,
            internal_velocity: T::zero(),
            previous_internal_displacement: internal_displacement,
            previous_step: T::zero(),
        }
    }

    /// Force the damper exerts at displacement `x` (m) in this state: `k (x − y) + f0`, N.
    #[inline]
    pub fn force_at(&self, params: &VepParams<T>, displacement: T) -> T {
        params.stiffness * (displacement - self.internal_displacement) + params.force_offset
    }
}

/// Inputs of one forward step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DamperInput<T> {
    /// Displacement across the damper at the end of the step, m.
    pub displacement: T,
    /// Coil current held over the step, A (clamped to `[0, i_max]`).
    pub current: T,
    /// Velocity amplitude `vm`, m/s (see [`crate::velocity_amplitude`]); negative is taken as 0.
    pub velocity_amplitude: T,
}

/// Result of one forward step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DamperOutput<T> {
    /// Damper force at the end of the step, N (positive resisting positive relative velocity).
    pub force: T,
    /// Internal velocity `ẏ` at the end of the step, m/s.
    pub internal_velocity: T,
    /// The current actually applied, A (after clamping to `[0, i_max]`).
    pub current: T,
    /// Whether the requested current was outside `[0, i_max]` (or NaN) and had to be clamped.
    pub current_clamped: bool,
}

/// Why a step was refused (the state is left unchanged).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StepError {
    /// An input is NaN or infinite; names the input.
    NonFinite(&'static str),
    /// The step `dt` is not strictly positive and finite (or gives too many substeps).
    InvalidStep,
    /// The state passed to [`crate::DamperModel::step`] belongs to another model.
    StateMismatch,
}

impl core::fmt::Display for StepError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::NonFinite(field) => write!(f, "damper input `{field}` is not finite"),
            Self::InvalidStep => write!(f, "damper step dt must be finite and > 0"),
            Self::StateMismatch => write!(f, "damper state belongs to another model"),
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for StepError {}

/// Advances `state` over `dt` seconds and returns the damper force at the end of the step.
///
/// `params` must have passed [`VepParams::validate`]. Non-finite inputs or `dt ≤ 0` are refused
/// with a [`StepError`] and leave the state untouched; a current outside `[0, i_max]` is clamped
/// and flagged in [`DamperOutput::current_clamped`].
///
/// Driven at a constant velocity `v`, the internal velocity settles at `ẏ = v` (the spring stops
/// stretching) and the force at the post-yield value `c v + fc tanh(α v) + f0` of eqs 4.11–4.14,
/// after a few time constants `c/k`:
///
/// ```
/// use mr_model::{DamperInput, DamperState, VepParams, step};
///
/// let p = VepParams::<f64>::default();
/// let (v, current, vm, dt) = (0.1, 1.0, 0.1, 1e-3); // m/s, A, m/s, s
/// let mut state = DamperState::default();
/// let mut force = 0.0;
/// for n in 1..=200 {
///     let displacement = v * n as f64 * dt;
///     let input = DamperInput { displacement, current, velocity_amplitude: vm };
///     let out = step(&p, &mut state, input, dt)?;
///     force = out.force;
/// }
/// // Eqs 4.12–4.14 written out: c = (ci2 i² + ci1 i) cv0/(1 + cv1 vm) + c0, fc = d1 i + d0,
/// // α = α0/(1 + α1 vm).
/// let c = (7285.0 + 1279.0) * 0.977 / (1.0 + 0.4 * vm) + 1023.0;
/// let fc = 751.1 + 221.0;
/// let alpha = 940.0 / (1.0 + 5.296 * vm);
/// let expected = c * v + fc * (alpha * v).tanh() - 258.9; // ≈ 1620 N
/// assert!((force - expected).abs() < 1e-6 * expected, "{force} vs {expected}");
/// assert!((state.internal_velocity - v).abs() < 1e-9);
///
/// // Bad input is refused and leaves the state alone.
/// let before = state;
/// let bad = DamperInput { displacement: f64::NAN, current, velocity_amplitude: vm };
/// assert_eq!(step(&p, &mut state, bad, dt), Err(mr_model::StepError::NonFinite("displacement")));
/// assert_eq!(state, before);
/// # Ok::<(), mr_model::StepError>(())
/// ```
// Inlined into its callers (the controller's prediction, the plant's dampers): the call's
// register saves and the input checks the caller has already made cost 60 of each step's ~340
// instructions (scripts/callgrind-controller.sh: 4-damper NSV tick 3818 -> 3574).
#[inline(always)]
pub fn step<T: Real>(
    params: &VepParams<T>,
    state: &mut DamperState<T>,
    input: DamperInput<T>,
    dt: T,
) -> Result<DamperOutput<T>, StepError> {
    if !input.displacement.is_finite() {
        return Err(StepError::NonFinite("displacement"));
    }
    if !input.velocity_amplitude.is_finite() {
        return Err(StepError::NonFinite("velocity_amplitude"));
    }
    if !(dt.is_finite() && dt > T::zero()) {
        return Err(StepError::InvalidStep);
    }
    let (current, current_clamped) = params.clamp_current(input.current);
    let coefficients = Coefficients::at(params, current, input.velocity_amplitude.max(T::zero()));

    // Variable-step BDF2: y₊ = history + beta·dt·ẏ₊ (backward Euler without history).
    let weights = Bdf2Weights::new(state.previous_step, dt);
    let (history, beta) = (
        weights.history(state.internal_displacement, state.previous_internal_displacement),
        weights.beta,
    );

    let spring_force = params.stiffness * (input.displacement - history);
    let internal_velocity = solve_internal_velocity(
        coefficients.damping + params.stiffness * beta * dt,
        coefficients.yield_force,
        coefficients.slope,
        spring_force,
    );

    state.previous_internal_displacement = state.internal_displacement;
    state.internal_displacement = history + beta * dt * internal_velocity;
    state.internal_velocity = internal_velocity;
    state.previous_step = dt;

    Ok(DamperOutput {
        // k (x − y₊) + f0; equals c ẏ + fc tanh(α ẏ) + f0 to the solver's rounding-level residual.
        force: spring_force - params.stiffness * beta * dt * internal_velocity
            + params.force_offset,
        internal_velocity,
        current,
        current_clamped,
    })
}

/// Root of `g(v) = a v + F tanh(s v) − r` for `a, F, s > 0` (strictly increasing `g`), found by
/// Newton's method inside the bracket `[min(0, r/a), max(0, r/a)]`.
///
/// The start is the asymptote of the branch the root lies on: `(r ∓ F)/a` when `|r| > F`
/// (post-yield, `tanh ≈ ±1`, where `g` is nearly linear), else the linearisation at 0,
/// `r / (a + F s)` (pre-yield). Newton converges quadratically, so the iteration stops once a
/// step is below `√ε` relative (the next error would be ~ε) or the residual is at rounding level;
/// any step that would leave the bracket is replaced by bisection, which guarantees convergence.
///
/// Each iteration costs one `exp` and one division: with `e = exp(−2 s |v|) ∈ (0, 1]`,
/// `tanh(s v) = sign(v) (1 − e)/(1 + e)` and `sech²(s v) = 4e/(1 + e)²`, so the Newton step
/// `g/g'` is `N (1 + e) / (a (1 + e)² + 4 F s e)` with `N = (a v − r)(1 + e) + sign(v) F (1 − e)`
/// `= (1 + e) g` — no overflow for any `v`, and no separate `tanh`.
#[inline]
pub(crate) fn solve_internal_velocity<T: Real>(a: T, yield_force: T, slope: T, r: T) -> T {
    let zero = T::zero();
    if r == zero {
        return zero;
    }
    let one = T::one();
    let inverse_a = one / a;
    let linear_root = r * inverse_a;
    let (mut low, mut high) = if r > zero { (zero, linear_root) } else { (linear_root, zero) };
    let half: T = real(0.5);
    let start = if r.abs() > yield_force {
        (r - yield_force.copysign(r)) * inverse_a
    } else {
        r / (a + yield_force * slope)
    };
    let mut v = start.max(low).min(high);
    let epsilon = T::epsilon();
    let step_tolerance = epsilon.sqrt();
    let residual_tolerance = real::<T>(4.0) * epsilon * (r.abs() + yield_force);
    let four_fs = real::<T>(4.0) * yield_force * slope;
    for _ in 0..80 {
        let e = (-(slope * v.abs() + slope * v.abs())).exp();
        let one_plus_e = one + e;
        // (1 + e) · g(v); g itself has the sign of this.
        let scaled_residual = (a * v - r) * one_plus_e + (yield_force * (one - e)).copysign(v);
        if scaled_residual.abs() <= residual_tolerance * one_plus_e {
            return v;
        }
        if scaled_residual > zero {
            high = v;
        } else {
            low = v;
        }
        let mut next =
            v - scaled_residual * one_plus_e / (a * one_plus_e * one_plus_e + four_fs * e);
        if !(next > low && next < high) {
            next = half * (low + high);
        }
        if (next - v).abs() <= step_tolerance * v.abs() {
            return next;
        }
        v = next;
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params() -> VepParams<f64> {
        VepParams::default()
    }

    #[test]
    fn step_satisfies_the_force_balance() {
        // At the end of every step c ẏ + fc tanh(α ẏ) = k (x − y): the two sides of eq 4.11 agree.
        let p = params();
        let mut s = DamperState::default();
        for n in 1..2000 {
            let t = n as f64 * 1e-3;
            let x = 0.004 * (2.0 * core::f64::consts::PI * 3.0 * t).sin();
            let input = DamperInput { displacement: x, current: 1.3, velocity_amplitude: 0.075 };
            let out = step(&p, &mut s, input, 1e-3).unwrap();
            let spring = s.force_at(&p, x);
            assert!((out.force - spring).abs() < 1e-6 * (1.0 + spring.abs()), "n={n}");
        }
    }

    #[test]
    fn refuses_non_finite_inputs_without_touching_state() {
        let p = params();
        let mut s = DamperState::at_rest(0.001);
        let before = s;
        let bad = DamperInput { displacement: f64::NAN, current: 1.0, velocity_amplitude: 0.1 };
        assert_eq!(step(&p, &mut s, bad, 1e-3), Err(StepError::NonFinite("displacement")));
        let bad = DamperInput { displacement: 0.0, current: 1.0, velocity_amplitude: f64::NAN };
        assert_eq!(step(&p, &mut s, bad, 1e-3), Err(StepError::NonFinite("velocity_amplitude")));
        let ok = DamperInput { displacement: 0.0, current: 1.0, velocity_amplitude: 0.1 };
        assert_eq!(step(&p, &mut s, ok, 0.0), Err(StepError::InvalidStep));
        assert_eq!(step(&p, &mut s, ok, f64::NAN), Err(StepError::InvalidStep));
        assert_eq!(s, before);
    }

    #[test]
    fn nan_current_is_passive_off_and_flagged() {
        let p = params();
        let mut s = DamperState::default();
        let input = DamperInput { displacement: 0.001, current: f64::NAN, velocity_amplitude: 0.1 };
        let out = step(&p, &mut s, input, 1e-3).unwrap();
        assert_eq!(out.current, 0.0);
        assert!(out.current_clamped);
        assert!(out.force.is_finite());
    }

    #[test]
    fn root_solver_handles_the_bracket_edges() {
        // r = 0 → 0; huge r → close to the linear root; tiny a → the yield plateau.
        assert_eq!(solve_internal_velocity(1.0, 100.0, 1000.0, 0.0), 0.0);
        let v: f64 = solve_internal_velocity(1.0e3, 200.0, 500.0, 1.0e6);
        assert!((1.0e3 * v + 200.0 * (500.0 * v).tanh() - 1.0e6).abs() < 1e-6);
        let v: f64 = solve_internal_velocity(1.0e-3, 200.0, 500.0, -100.0);
        assert!((1.0e-3 * v + 200.0 * (500.0 * v).tanh() + 100.0).abs() < 1e-9);
    }
}
