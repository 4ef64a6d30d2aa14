//! Digital Wd and Wb weighting filters: a cascade of biquads, one per analog factor, for any
//! sample rate `fs ≥ 200 Hz`.
//!
//! # Discretisation (magnitude-matched biquads)
//!
//! The bilinear transform warps frequency: with any pre-warp it maps the whole analog axis onto
//! `[0, fs/2]`, so a factor that keeps falling above its corner (the a–v transition falls as
//! 1/f from 2 Hz or 16 Hz on) is 20–30 % low at fs/4, at every sample rate. It also cannot place
//! the 100 Hz low-pass at fs = 200 Hz, where 100 Hz is the Nyquist frequency. Each analog factor
//! is therefore discretised as follows (after M. Vicanek, "Matched second order digital
//! filters", 2016, generalised to any second-order ratio):
//!
//! * **Poles** by the matched z-transform, `z = e^{pT}` (`T = 1/fs`): exact pole positions,
//!   always stable, and valid for a pole at or beyond Nyquist (the 100 Hz low-pass at 200 Hz).
//! * **Numerator** `b0 + b1 z⁻¹ + b2 z⁻²` from its squared magnitude. With `φ1 = sin²(ω/2)`,
//!   `φ0 = 1 − φ1`, `φ2 = 4 φ0 φ1`, a real biquad numerator has
//!   `|B(e^{jω})|² = B0 φ0 + B1 φ1 + B2 φ2` with `B0 = (b0+b1+b2)²`, `B1 = (b0−b1+b2)²`,
//!   `B2 = −4 b0 b2`, linear in `(B0, B1, B2)`. These are fixed by requiring
//!   `|B|² = |H_analog|² · |A|²` (`A` the digital denominator) at DC, at the factor's corner
//!   frequency (capped at fs/8) and at fs/4, the top of the band the filter is specified for;
//!   then `b1 = (√B0 − √B1)/2`, `W = (√B0 + √B1)/2`, `b0 = (W + √(W² + B2))/2`,
//!   `b2 = −B2/(4 b0)`. (`B1 ≥ 0` and `W² + B2 ≥ 0` are needed for real coefficients. They
//!   hold for both weightings at every tested rate; for the step factor `W² + B2 = (b0 − b2)²`
//!   is small, its zeros lying near the unit circle, `b2/b0 ≈ e^{−ω5 T/Q5}`, and the code
//!   clamps both at 0 against rounding.)
//! * **High-pass** factor (numerator `s²`): numerator `g (1 − z⁻¹)²`, which keeps the exact double
//!   zero at DC, with `g` matching the analog magnitude at fs/4.
//!
//! The digital magnitude of the cascade tracks the analog one within 0.5 % from 0.1 Hz to fs/4
//! for fs from 200 Hz to 48 kHz (tests: 0.42 % worst). Above fs/4 the digital response is not
//! specified; at fs = 200 Hz it falls to the matched-z low-pass's value at Nyquist. Phase is
//! not matched (the numerators are minimum phase); the comfort indices use RMS values only.
//!
//! # Configuration and state
//!
//! [`WeightingFilter`] holds the coefficients (designed once, shareable); [`WeightingState`] is
//! the small `Copy` memory of one channel. [`WeightingFilter::filter`] is one sample, no
//! allocation; the sections are transposed direct form II.

use crate::error::{ComfortError, check_fs};
use crate::weighting::{AnalogSection, SectionKind, Weighting};
use rustfft::num_complex::Complex64;
use std::f64::consts::{PI, TAU};

/// Smallest sample rate the weighting filters accept, Hz.
pub const MIN_FILTER_FS: f64 = 200.0;

/// Most sections a weighting has (Wb: high-pass, low-pass, transition, step).
const MAX_SECTIONS: usize = 4;

/// Second-order section `H(z) = (b0 + b1 z⁻¹ + b2 z⁻²) / (1 + a1 z⁻¹ + a2 z⁻²)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Biquad {
    /// Numerator `[b0, b1, b2]`.
    pub b: [f64; 3],
    /// Denominator `[a1, a2]` (`a0 = 1`).
    pub a: [f64; 2],
}

/// Memory of one [`Biquad`] (transposed direct form II).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BiquadState {
    s1: f64,
    s2: f64,
}

impl Biquad {
    /// The identity section.
    const IDENTITY: Self = Self { b: [1.0, 0.0, 0.0], a: [0.0, 0.0] };

    /// One sample: `y = b0 x + s1; s1 = b1 x − a1 y + s2; s2 = b2 x − a2 y`.
    #[inline]
    pub fn step(&self, state: &mut BiquadState, x: f64) -> f64 {
        let y = self.b[0] * x + state.s1;
        state.s1 = self.b[1] * x - self.a[0] * y + state.s2;
        state.s2 = self.b[2] * x - self.a[1] * y;
        y
    }

    /// Complex response at frequency `f`, Hz, for sample rate `fs`, Hz.
    pub fn response(&self, f: f64, fs: f64) -> Complex64 {
        let zi = Complex64::from_polar(1.0, -TAU * f / fs);
        let num = self.b[0] + zi * (self.b[1] + zi * self.b[2]);
        let den = 1.0 + zi * (self.a[0] + zi * self.a[1]);
        num / den
    }

    /// Designs the section for `analog` at sample rate `fs`, Hz (see the module docs).
    fn design(analog: &AnalogSection, fs: f64) -> Self {
        let den = MatchedDenominator::new(&analog.den, 1.0 / fs);
        let target = |f: f64| analog.response(f).norm_sqr() * den.magnitude_sqr(f / fs);
        let b = match analog.kind {
            SectionKind::HighPass => {
                // |1 − e^{-jω}|² = 4 φ1 = 2 at fs/4.
                let g = (target(fs / 4.0) / 4.0).sqrt();
                [g, -2.0 * g, g]
            }
            SectionKind::General => {
                let b0_sq = target(0.0);
                let (fa, fb) = (analog.corner.min(fs / 8.0), fs / 4.0);
                // Solve B1 φ1 + B2 φ2 = target − B0 φ0 at fa and fb.
                let row = |f: f64| {
                    let (p0, p1, p2) = phis(f / fs);
                    (p1, p2, target(f) - b0_sq * p0)
                };
                let (r1, r2) = (row(fa), row(fb));
                let det = r1.0 * r2.1 - r1.1 * r2.0;
                let b1_sq = ((r1.2 * r2.1 - r1.1 * r2.2) / det).max(0.0);
                let b2_sq = (r1.0 * r2.2 - r1.2 * r2.0) / det;
                let (s, d) = (b0_sq.sqrt(), b1_sq.sqrt());
                let w = 0.5 * (s + d);
                let b0 = 0.5 * (w + (w * w + b2_sq).max(0.0).sqrt());
                [b0, 0.5 * (s - d), -b2_sq / (4.0 * b0)]
            }
        };
        Self { b, a: [den.a1, den.a2] }
    }
}

/// `(φ0, φ1, φ2)` at normalised frequency `nu = f/fs`: `φ1 = sin²(πν)`, `φ0 = 1 − φ1`,
/// `φ2 = 4 φ0 φ1`.
fn phis(nu: f64) -> (f64, f64, f64) {
    let p1 = (PI * nu).sin().powi(2);
    let p0 = 1.0 - p1;
    (p0, p1, 4.0 * p0 * p1)
}

/// Digital denominator `1 + a1 z⁻¹ + a2 z⁻²` with the poles `e^{pT}` of an analog denominator,
/// and its squared magnitude in the `φ` form, with `A(1)` computed without cancellation.
struct MatchedDenominator {
    a1: f64,
    a2: f64,
    /// `A(1)² = ((1 − z1)(1 − z2))²`.
    dc_sqr: f64,
}

impl MatchedDenominator {
    fn new(den: &[f64; 3], t: f64) -> Self {
        let (c2, c1, c0) = (den[0], den[1], den[2]);
        let disc = c1 * c1 - 4.0 * c2 * c0;
        let sigma = -c1 / (2.0 * c2);
        if disc < 0.0 {
            // Complex pair p = σ ± jωd: z = r e^{±jθ}, r = e^{σT}, θ = ωd T.
            let theta = (-disc).sqrt() / (2.0 * c2) * t;
            let r = (sigma * t).exp();
            let one_minus_r = -(sigma * t).exp_m1();
            let dc = one_minus_r * one_minus_r + 4.0 * r * (0.5 * theta).sin().powi(2);
            Self { a1: -2.0 * r * theta.cos(), a2: r * r, dc_sqr: dc * dc }
        } else {
            let half = disc.sqrt() / (2.0 * c2);
            let (p1, p2) = (sigma + half, sigma - half);
            let dc = (p1 * t).exp_m1() * (p2 * t).exp_m1();
            Self {
                a1: -((p1 * t).exp() + (p2 * t).exp()),
                a2: ((p1 + p2) * t).exp(),
                dc_sqr: dc * dc,
            }
        }
    }

    /// `|A(e^{j 2π ν})|²` at normalised frequency `nu = f/fs`.
    fn magnitude_sqr(&self, nu: f64) -> f64 {
        let (p0, p1, p2) = phis(nu);
        let nyq = 1.0 - self.a1 + self.a2;
        self.dc_sqr * p0 + nyq * nyq * p1 - 4.0 * self.a2 * p2
    }
}

/// Coefficients of a digital Wd or Wb weighting at one sample rate (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct WeightingFilter {
    weighting: Weighting,
    fs: f64,
    sections: [Biquad; MAX_SECTIONS],
    len: usize,
}

/// Memory of one channel through a [`WeightingFilter`]; `Default` is at rest.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WeightingState {
    sections: [BiquadState; MAX_SECTIONS],
}

impl WeightingFilter {
    /// Designs `weighting` for sample rate `fs`, Hz. Errors if `fs` is not finite or is below
    /// [`MIN_FILTER_FS`] = 200 Hz.
    pub fn new(weighting: Weighting, fs: f64) -> Result<Self, ComfortError> {
        check_fs(fs, MIN_FILTER_FS, "the Wd/Wb weighting filters")?;
        let mut sections = [Biquad::IDENTITY; MAX_SECTIONS];
        let analog = weighting.sections();
        for (digital, section) in sections.iter_mut().zip(&analog) {
            *digital = Biquad::design(section, fs);
        }
        Ok(Self { weighting, fs, sections, len: analog.len() })
    }

    /// The weighting this filter implements.
    pub fn weighting(&self) -> Weighting {
        self.weighting
    }

    /// The sample rate it was designed for, Hz.
    pub fn fs(&self) -> f64 {
        self.fs
    }

    /// The cascade's sections, input first (`H_h, H_l, H_t[, H_s]`).
    pub fn sections(&self) -> &[Biquad] {
        &self.sections[..self.len]
    }

    /// One sample through the cascade: input acceleration `x` → weighted acceleration (same
    /// unit, e.g. m/s²). Does not allocate.
    #[inline]
    pub fn filter(&self, state: &mut WeightingState, x: f64) -> f64 {
        self.sections().iter().zip(&mut state.sections).fold(x, |v, (s, st)| s.step(st, v))
    }

    /// Filters `data` in place, continuing from `state`.
    pub fn filter_in_place(&self, state: &mut WeightingState, data: &mut [f64]) {
        for v in data {
            *v = self.filter(state, *v);
        }
    }

    /// The weighted copy of `input`, filtered from rest.
    pub fn apply(&self, input: &[f64]) -> Vec<f64> {
        let mut out = input.to_vec();
        self.filter_in_place(&mut WeightingState::default(), &mut out);
        out
    }

    /// Digital complex response at frequency `f`, Hz (dimensionless).
    pub fn response(&self, f: f64) -> Complex64 {
        self.sections().iter().map(|s| s.response(f, self.fs)).product()
    }

    /// Digital magnitude `|H(e^{j 2π f/fs})|` at frequency `f`, Hz (dimensionless).
    pub fn magnitude(&self, f: f64) -> f64 {
        self.response(f).norm()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Worst relative error |H_digital|/|H_analog| − 1 on a log grid from 0.1 Hz to fs/4.
    fn worst_error(weighting: Weighting, fs: f64) -> (f64, f64) {
        let filter = WeightingFilter::new(weighting, fs).unwrap();
        let n = 500;
        (0..=n)
            .map(|k| {
                let f = 0.1 * (fs / 4.0 / 0.1).powf(k as f64 / n as f64);
                (filter.magnitude(f) / weighting.analog_magnitude(f) - 1.0, f)
            })
            .fold((0.0, 0.0), |w, e| if e.0.abs() > w.0.abs() { e } else { w })
    }

    #[test]
    fn digital_tracks_analog_within_2_percent_to_quarter_fs() {
        for weighting in [Weighting::Wd, Weighting::Wb] {
            for fs in [200.0, 1000.0] {
                let (err, f) = worst_error(weighting, fs);
                assert!(err.abs() < 0.02, "{weighting:?} at {fs} Hz: {err:e} at {f} Hz");
                // The design does better than the 2 % asked for.
                assert!(err.abs() < 0.005, "{weighting:?} at {fs} Hz: {err:e} at {f} Hz");
            }
        }
    }

    #[test]
    fn design_holds_over_sample_rates() {
        for weighting in [Weighting::Wd, Weighting::Wb] {
            for fs in [201.0, 256.0, 333.3, 500.0, 2048.0, 5000.0, 20_000.0, 48_000.0] {
                let (err, f) = worst_error(weighting, fs);
                assert!(err.abs() < 0.005, "{weighting:?} at {fs} Hz: {err:e} at {f} Hz");
                let filter = WeightingFilter::new(weighting, fs).unwrap();
                for s in filter.sections() {
                    // Stable: both poles inside the unit circle (|a2| < 1, |a1| < 1 + a2).
                    assert!(s.a[1].abs() < 1.0 && s.a[0].abs() < 1.0 + s.a[1], "{s:?}");
                    assert!(s.b.iter().all(|b| b.is_finite()));
                }
            }
        }
    }

    #[test]
    fn low_pass_at_nyquist_is_bounded() {
        // At fs = 200 Hz the 100 Hz low-pass sits at Nyquist; the response stays bounded and
        // below the analog passband level above fs/4.
        let filter = WeightingFilter::new(Weighting::Wb, 200.0).unwrap();
        for k in 0..=50 {
            let f = 50.0 + k as f64;
            assert!(filter.magnitude(f) <= filter.magnitude(50.0) * 1.0001, "{f} Hz");
        }
    }

    #[test]
    fn sine_gives_magnitude_over_root_two() {
        // Unit sine through the time-domain filter: after the transient the RMS is |W(f)|/√2.
        for (weighting, fs, f) in [
            (Weighting::Wd, 200.0, 1.0),
            (Weighting::Wd, 1000.0, 7.3),
            (Weighting::Wd, 200.0, 40.0),
            (Weighting::Wb, 200.0, 0.5),
            (Weighting::Wb, 1000.0, 6.0),
            (Weighting::Wb, 1000.0, 120.0),
        ] {
            let filter = WeightingFilter::new(weighting, fs).unwrap();
            let mut state = WeightingState::default();
            let period = (fs / f).round() as usize; // whole periods only when fs/f is integer
            let settle = (20.0 * fs) as usize;
            let cycles = (10.0 * f).ceil() as usize;
            let n = settle + cycles * period;
            let mut sum = 0.0;
            let mut count = 0usize;
            for i in 0..n {
                let y = filter.filter(&mut state, (TAU * f * i as f64 / fs).sin());
                if i >= settle {
                    sum += y * y;
                    count += 1;
                }
            }
            let rms = (sum / count as f64).sqrt();
            let expected = weighting.analog_magnitude(f) / 2f64.sqrt();
            assert!(
                (rms / expected - 1.0).abs() < 0.01,
                "{weighting:?} fs {fs} f {f}: rms {rms}, expected {expected}"
            );
        }
    }

    #[test]
    fn rejects_low_and_invalid_sample_rates() {
        assert_eq!(
            WeightingFilter::new(Weighting::Wd, 100.0),
            Err(ComfortError::SampleRateTooLow {
                fs: 100.0,
                min: 200.0,
                needed_by: "the Wd/Wb weighting filters"
            })
        );
        for fs in [f64::NAN, 0.0, -5.0, f64::INFINITY] {
            assert!(matches!(
                WeightingFilter::new(Weighting::Wb, fs),
                Err(ComfortError::InvalidSampleRate { .. })
            ));
        }
    }

    #[test]
    fn streaming_equals_block() {
        let filter = WeightingFilter::new(Weighting::Wb, 500.0).unwrap();
        let x: Vec<f64> = (0..2000).map(|i| ((i * 7919) % 101) as f64 / 50.0 - 1.0).collect();
        let whole = filter.apply(&x);
        let mut state = WeightingState::default();
        let (mut a, mut b) = (x[..777].to_vec(), x[777..].to_vec());
        filter.filter_in_place(&mut state, &mut a);
        filter.filter_in_place(&mut state, &mut b);
        a.extend(b);
        assert_eq!(whole, a);
    }
}
