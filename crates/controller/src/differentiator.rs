//! The sensor differentiator: a second-order state-variable filter (SVF) that turns a sampled
//! signal (the LVDT displacement `x`, or the internal displacement `y` from the force sensor) into
//! a smoothed value, its rate and its second derivative.
//!
//! Continuous filter (a low-pass `H(s) = ω² / (s² + 2ζω s + ω²)` whose states are `x̂` and `sx̂`):
//!
//! ```text
//! dx̂/dt = v̂,   dv̂/dt = â = ω² (x − x̂) − 2ζω v̂
//! ```
//!
//! discretised by backward Euler, which is unconditionally stable for every `dt` and cutoff:
//!
//! ```text
//! v̂₊ = (v̂ + dt ω² (x₊ − x̂)) / (1 + 2ζω dt + ω² dt²),   x̂₊ = x̂ + dt v̂₊,   â₊ = (v̂₊ − v̂) / dt
//! ```
//!
//! so `v̂` is exactly the backward difference of `x̂` and `â` that of `v̂`: the three outputs are
//! consistent (a sinusoid gives `v̂² − â x̂ ≈ (Aω)²`, what the velocity-amplitude estimate needs).
//!
//! Design figures at the defaults (`f_c = 80 Hz`, `ζ = 1/√2`, `dt = 1 ms`), checked by the tests:
//! the low-frequency delay is `2ζ/ω` ≈ 2.8 ms for `x̂`, plus `dt/2` per derivative (≈ 3.3 ms for
//! `v̂`, 3.8 ms for `â`): 3.6° phase lag of `v̂` at 3 Hz, with gain within 0.5 %. White
//! measurement noise of standard deviation `σ` reaches `v̂` with standard deviation ≈ 153 `σ` s⁻¹
//! (a raw backward difference: `√2/dt` ≈ 1414 s⁻¹) and `â` with ≈ 1.6·10⁵ `σ` s⁻² (a raw second
//! difference: `√6/dt²` ≈ 2.4·10⁶ s⁻²): e.g. 10 µm of LVDT noise gives 1.5 mm/s on `v̂`.

use mr_model::{Real, real};

/// Cutoff and damping of the differentiator.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(bound(deserialize = "T: Real + serde::Deserialize<'de>")))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct DifferentiatorConfig<T> {
    /// Cutoff (natural) frequency `f_c = ω / 2π`, Hz (default 80 Hz: well above the 0.5–10 Hz
    /// ride band, well below the 500 Hz Nyquist frequency of a 1 kHz controller).
    pub cutoff_hz: T,
    /// Damping ratio `ζ`, dimensionless (default `1/√2`, Butterworth).
    pub damping_ratio: T,
}

impl<T: Real> Default for DifferentiatorConfig<T> {
    fn default() -> Self {
        Self { cutoff_hz: real(80.0), damping_ratio: real(core::f64::consts::FRAC_1_SQRT_2) }
    }
}

/// The step-dependent coefficients of the discretised filter, computed once per `dt` and shared
/// by every signal filtered with the same configuration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DifferentiatorCoefficients<T> {
    dt: T,
    inverse_dt: T,
    dt_omega_squared: T,
    gain: T,
}

impl<T: Real> DifferentiatorCoefficients<T> {
    /// Coefficients for step `dt` (s, finite and > 0).
    pub fn new(config: &DifferentiatorConfig<T>, dt: T) -> Self {
        let omega = real::<T>(core::f64::consts::TAU) * config.cutoff_hz;
        let omega_dt = omega * dt;
        let two = real::<T>(2.0);
        Self {
            dt,
            inverse_dt: dt.recip(),
            dt_omega_squared: dt * omega * omega,
            gain: (T::one() + two * config.damping_ratio * omega_dt + omega_dt * omega_dt).recip(),
        }
    }

    /// The step these coefficients were computed for, s.
    pub fn dt(&self) -> T {
        self.dt
    }
}

/// Smoothed value and derivatives of one signal.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Derivatives<T> {
    /// Low-passed value `x̂` (signal units).
    pub value: T,
    /// Rate `v̂` (signal units per s).
    pub rate: T,
    /// Second derivative `â` (signal units per s²).
    pub second: T,
}

/// Per-signal state of the differentiator (`Copy`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Differentiator<T> {
    state: Derivatives<T>,
    initialised: bool,
}

impl<T: Real> Differentiator<T> {
    /// Feeds one sample and returns the new estimate. The first sample after construction or
    /// [`Self::reset`] initialises the filter at rest at that value (zero derivatives).
    #[inline]
    pub fn update(
        &mut self,
        coefficients: &DifferentiatorCoefficients<T>,
        sample: T,
    ) -> Derivatives<T> {
        if !self.initialised {
            self.state = Derivatives { value: sample, rate: T::zero(), second: T::zero() };
            self.initialised = true;
            return self.state;
        }
        let c = coefficients;
        let previous = self.state;
        let rate = (previous.rate + c.dt_omega_squared * (sample - previous.value)) * c.gain;
        self.state = Derivatives {
            value: previous.value + c.dt * rate,
            rate,
            second: (rate - previous.rate) * c.inverse_dt,
        };
        self.state
    }

    /// Forgets the history: the next sample re-initialises the filter (after a sensor fault).
    pub fn reset(&mut self) {
        self.initialised = false;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::TAU;

    fn run_sine(frequency: f64, amplitude: f64) -> (f64, f64, f64) {
        // Returns (velocity gain, velocity delay in s, vm relative error) in steady state.
        let dt = 1e-3;
        let coefficients = DifferentiatorCoefficients::new(&DifferentiatorConfig::default(), dt);
        let mut d = Differentiator::default();
        let omega = TAU * frequency;
        let (mut num_sin, mut num_cos, mut vm_error) = (0.0_f64, 0.0_f64, 0.0_f64);
        let n = 4000;
        for k in 0..2 * n {
            let t = k as f64 * dt;
            let out = d.update(&coefficients, amplitude * (omega * t).sin());
            if k >= n {
                // Project v̂ on cos/sin: v̂ ≈ Aω g cos(ω(t − τ)).
                num_cos += out.rate * (omega * t).cos();
                num_sin += out.rate * (omega * t).sin();
                let vm = mr_model::velocity_amplitude(out.value, out.rate, out.second);
                vm_error = vm_error.max((vm / (amplitude * omega) - 1.0).abs());
            }
        }
        let scale = 2.0 / n as f64 / (amplitude * omega);
        let (c, s) = (num_cos * scale, num_sin * scale);
        ((c * c + s * s).sqrt(), s.atan2(c) / omega, vm_error)
    }

    #[test]
    fn low_frequency_gain_and_delay_match_the_design_figures() {
        // Analytic low-frequency delay of v̂: 2ζ/ω + dt/2.
        let expected_delay = 2.0 * core::f64::consts::FRAC_1_SQRT_2 / (TAU * 80.0) + 0.5e-3;
        for frequency in [1.0, 3.0, 8.0] {
            let (gain, delay, vm_error) = run_sine(frequency, 0.004);
            assert!((gain - 1.0).abs() < 0.005, "f={frequency} gain={gain}");
            assert!((delay - expected_delay).abs() < 0.1e-3, "f={frequency} delay={delay}");
            assert!(vm_error < 0.01, "f={frequency} vm error={vm_error}");
        }
    }

    #[test]
    fn white_noise_is_attenuated_not_amplified() {
        // Deterministic white noise (xorshift, uniform with σ = 1/√3): v̂ std / σ ≈ 153 s⁻¹ (the
        // filter's noise bandwidth), against √2/dt ≈ 1414 s⁻¹ for the raw backward difference.
        let coefficients = DifferentiatorCoefficients::new(&DifferentiatorConfig::default(), 1e-3);
        let mut d = Differentiator::default();
        let mut seed = 0x9E37_79B9_7F4A_7C15_u64;
        let mut sum_squares = 0.0;
        let n = 200_000;
        for k in 0..n {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            let noise = (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0;
            let out = d.update(&coefficients, noise);
            if k > 1000 {
                sum_squares += out.rate * out.rate;
            }
        }
        let ratio = (sum_squares / (n - 1001) as f64).sqrt() / (1.0 / 3.0_f64).sqrt();
        assert!((ratio - 153.0).abs() < 8.0, "noise gain {ratio}");
    }

    #[test]
    fn ramp_rate_is_exact_and_reset_restarts_at_rest() {
        // A ramp x = 0.1 t is differentiated exactly in steady state (type-2 loop, no lag error in v).
        let coefficients = DifferentiatorCoefficients::new(&DifferentiatorConfig::default(), 1e-3);
        let mut d = Differentiator::default();
        let mut out = Derivatives::default();
        for k in 0..500 {
            out = d.update(&coefficients, 0.1 * k as f64 * 1e-3);
        }
        assert!((out.rate - 0.1).abs() < 1e-9);
        assert!(out.second.abs() < 1e-6);
        d.reset();
        let out = d.update(&coefficients, 3.0);
        assert_eq!(out, Derivatives { value: 3.0, rate: 0.0, second: 0.0 });
    }

    #[test]
    fn stable_for_any_step() {
        // Backward Euler: even ω dt = 500 stays bounded.
        let coefficients = DifferentiatorCoefficients::new(&DifferentiatorConfig::default(), 1.0);
        let mut d = Differentiator::default();
        for k in 0..100 {
            let out = d.update(&coefficients, if k % 2 == 0 { 1.0_f64 } else { -1.0 });
            assert!(out.value.abs() <= 1.0 + 1e-12 && out.rate.abs() < 2.0);
        }
    }
}
