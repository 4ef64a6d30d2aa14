//! Classical fixed-step fourth-order Runge–Kutta over a fixed-size state `[f64; N]`.
//!
//! For `ẋ = f(t, x)` and step `h`:
//!
//! ```text
//! k1 = f(t,         x)
//! k2 = f(t + h/2,   x + h/2 · k1)
//! k3 = f(t + h/2,   x + h/2 · k2)
//! k4 = f(t + h,     x + h · k3)
//! x(t + h) ≈ x + h/6 · (k1 + 2 k2 + 2 k3 + k4)
//! ```
//!
//! Local error `O(h⁵)`, global error `O(h⁴)`. No allocation: the stages live on the stack, so
//! the step is as cheap as the four evaluations of `f` (which the compiler inlines for closures).
//!
//! [`step_from`] takes a precomputed `k1`, so that a plant can evaluate its first stage itself
//! (collecting forces and outputs at the step start) without paying a fifth evaluation. It hands
//! `f` the [`Stage`] rather than a time, so that an input sampled once per distinct stage time
//! (a track under the wheels, say) is looked up three times per step, not four.

/// The three distinct times of an RK4 step of length `h` from `t`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// `t` (`k1`).
    Start,
    /// `t + h/2` (`k2` and `k3`).
    Middle,
    /// `t + h` (`k4`).
    End,
}

impl Stage {
    /// The stage's time in a step of `dt` (s) from `t` (s), s.
    #[inline]
    pub fn time(self, t: f64, dt: f64) -> f64 {
        match self {
            Self::Start => t,
            Self::Middle => t + 0.5 * dt,
            Self::End => t + dt,
        }
    }
}

/// Advances `x` by one RK4 step of length `dt` (s) from time `t` (s) for `ẋ = f(t, x)`.
///
/// Returns the new state `x(t + dt)`.
#[inline]
pub fn step<const N: usize>(
    t: f64,
    x: &[f64; N],
    dt: f64,
    mut f: impl FnMut(f64, &[f64; N]) -> [f64; N],
) -> [f64; N] {
    let k1 = f(t, x);
    step_from(x, dt, &k1, |stage, x| f(stage.time(t, dt), x))
}

/// As [`step`], with the first stage `k1 = f(Start, x)` already evaluated by the caller.
///
/// `f` is then called three times: at [`Stage::Middle`] (twice) and [`Stage::End`].
#[inline]
pub fn step_from<const N: usize>(
    x: &[f64; N],
    dt: f64,
    k1: &[f64; N],
    mut f: impl FnMut(Stage, &[f64; N]) -> [f64; N],
) -> [f64; N] {
    let half = 0.5 * dt;
    let k2 = f(Stage::Middle, &axpy(x, half, k1));
    let k3 = f(Stage::Middle, &axpy(x, half, &k2));
    let k4 = f(Stage::End, &axpy(x, dt, &k3));
    let sixth = dt / 6.0;
    let mut next = *x;
    for (i, value) in next.iter_mut().enumerate() {
        *value += sixth * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
    }
    next
}

/// `x + a · y`, element-wise.
#[inline(always)]
fn axpy<const N: usize>(x: &[f64; N], a: f64, y: &[f64; N]) -> [f64; N] {
    let mut sum = *x;
    for (value, y) in sum.iter_mut().zip(y) {
        *value += a * y;
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Global error at `t = 10 s` of `ẍ = −ω² x`, `x(0) = 1`, `ẋ(0) = 0`, against `cos ω t`.
    fn oscillator_error(dt: f64) -> f64 {
        let omega = 2.0 * core::f64::consts::PI * 1.3;
        let end = 10.0;
        let n = (end / dt).round() as usize;
        let mut x = [1.0, 0.0];
        for i in 0..n {
            x = step(i as f64 * dt, &x, dt, |_, s| [s[1], -omega * omega * s[0]]);
        }
        let t = n as f64 * dt;
        let exact = [(omega * t).cos(), -omega * (omega * t).sin()];
        ((x[0] - exact[0]).powi(2) + ((x[1] - exact[1]) / omega).powi(2)).sqrt()
    }

    #[test]
    fn global_error_is_fourth_order() {
        let coarse = oscillator_error(1e-2);
        let fine = oscillator_error(5e-3);
        let finer = oscillator_error(2.5e-3);
        let (r1, r2) = (coarse / fine, fine / finer);
        println!(
            "RK4 oscillator error: {coarse:.3e} {fine:.3e} {finer:.3e}, ratios {r1:.2} {r2:.2}"
        );
        for r in [r1, r2] {
            assert!((14.0..18.0).contains(&r), "halving dt divided the error by {r}, not ~16");
        }
    }

    #[test]
    fn time_argument_reaches_every_stage() {
        // ẋ = 3 t², x(0) = 0 has x = t³: a cubic, integrated exactly by RK4 (Simpson's rule).
        let x = step(1.0, &[1.0], 0.5, |t, _| [3.0 * t * t]);
        assert!((x[0] - 1.5f64.powi(3)).abs() < 1e-14, "{}", x[0]);
    }
}
