//! Sperling ride index `Wz` from the acceleration PSD (docs/physics.md §7):
//!
//! ```text
//! Wz = (∫_{0.5 Hz}^{30 Hz} B(f)² G(f) df)^(1/6.67)
//! B_v(f) = 0.588 √[(1.911 f² + (0.25 f²)²) / ((1 − 0.2777 f²)² + (1.563 f − 0.0368 f³)²)]
//! B_h(f) = 1.25 B_v(f)
//! ```
//!
//! with `G` the one-sided acceleration PSD in (cm/s²)²/Hz and `f` in Hz. (The `B_v` formula is
//! the one quoted in the literature, e.g. Garg & Dukkipati; docs/physics.md §7 writes it so.)
//!
//! # PSD estimate (Welch)
//!
//! The record (m/s², converted to cm/s²) is cut into segments of `L = min(round(8 s · fs), n)`
//! samples (resolution `fs/L`, 0.125 Hz for long records) with 50 % overlap, each segment's mean
//! is removed, a periodic Hann window `w` applied, and
//! `G(f_k) = 2 |X_k|² / (fs Σ w²)` (not doubled at DC and Nyquist), averaged over segments.
//! This scaling conserves power: `Σ_k G(f_k) Δf` is the mean square. The integral is the sum of
//! `B(f_k)² G(f_k) Δf` over the bins with `0.5 ≤ f_k ≤ 30 Hz`.

use crate::error::{ComfortError, check_fs, check_samples};
use rustfft::num_complex::Complex64;
use rustfft::{Fft, FftPlanner};
use std::cell::RefCell;
use std::f64::consts::TAU;
use std::sync::Arc;

thread_local! {
    /// One FFT planner per thread. rustfft keeps every length's plan (algorithm and twiddle
    /// factors) in its planner, so the PSDs after a thread's first reuse the plan instead of
    /// recomputing it. The plan for a length is the same either way, and so are the results.
    static PLANNER: RefCell<FftPlanner<f64>> = RefCell::new(FftPlanner::new());
}

/// The forward FFT of `len` points, from this thread's planner.
fn forward_fft(len: usize) -> Arc<dyn Fft<f64>> {
    PLANNER.with(|planner| planner.borrow_mut().plan_fft_forward(len))
}

/// Lower edge of the Sperling band, Hz.
pub const SPERLING_F_MIN: f64 = 0.5;
/// Upper edge of the Sperling band, Hz.
pub const SPERLING_F_MAX: f64 = 30.0;
/// Welch segment length, s.
pub const WELCH_SEGMENT_S: f64 = 8.0;
/// Smallest sample rate Sperling accepts, Hz: Nyquist must lie above 30 Hz.
pub const MIN_SPERLING_FS: f64 = 2.0 * SPERLING_F_MAX;

/// Direction of a Sperling evaluation; it selects the weighting `B_h` or `B_v`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Direction {
    /// Lateral (y): `B_h = 1.25 B_v`.
    Lateral,
    /// Vertical (z): `B_v`.
    Vertical,
}

impl Direction {
    /// Sperling frequency weighting `B(f)` at `f` Hz (dimensionless).
    pub fn weighting(self, f: f64) -> f64 {
        let f2 = f * f;
        let num = 1.911 * f2 + (0.25 * f2).powi(2);
        let den = (1.0 - 0.2777 * f2).powi(2) + (1.563 * f - 0.0368 * f2 * f).powi(2);
        let bv = 0.588 * (num / den).sqrt();
        match self {
            Self::Lateral => 1.25 * bv,
            Self::Vertical => bv,
        }
    }
}

/// One-sided power spectral density.
#[derive(Clone, Debug, PartialEq)]
pub struct Psd {
    /// Bin spacing `fs/L`, Hz; bin `k` is at `k · df`.
    pub df: f64,
    /// `G(k · df)`, (input unit)²/Hz, for `k = 0 … L/2`.
    pub values: Vec<f64>,
    /// Segments averaged.
    pub segments: usize,
}

/// Welch one-sided PSD of `a` sampled at `fs` Hz with segments of `segment_len` samples (clamped
/// to the record length), 50 % overlap, periodic Hann window, per-segment mean removed (see the
/// module docs). Units: (unit of `a`)²/Hz.
pub fn welch_psd(a: &[f64], fs: f64, segment_len: usize) -> Result<Psd, ComfortError> {
    check_fs(fs, f64::MIN_POSITIVE, "the PSD")?;
    check_samples(a)?;
    let len = segment_len.clamp(1, a.len());
    let hop = (len / 2).max(1);
    let window: Vec<f64> =
        (0..len).map(|i| 0.5 - 0.5 * (TAU * i as f64 / len as f64).cos()).collect();
    let w2: f64 = window.iter().map(|w| w * w).sum();
    let fft = forward_fft(len);
    let mut buf = vec![Complex64::default(); len];
    let mut scratch = vec![Complex64::default(); fft.get_inplace_scratch_len()];
    let bins = len / 2 + 1;
    let mut values = vec![0.0; bins];
    let mut segments = 0;
    let mut start = 0;
    while start + len <= a.len() {
        let seg = &a[start..start + len];
        let mean = seg.iter().sum::<f64>() / len as f64;
        for ((b, x), w) in buf.iter_mut().zip(seg).zip(&window) {
            *b = Complex64::new((x - mean) * w, 0.0);
        }
        fft.process_with_scratch(&mut buf, &mut scratch);
        for (k, (v, x)) in values.iter_mut().zip(&buf).enumerate() {
            let one_sided = if k == 0 || 2 * k == len { 1.0 } else { 2.0 };
            *v += one_sided * x.norm_sqr() / (fs * w2);
        }
        segments += 1;
        start += hop;
    }
    for v in &mut values {
        *v /= segments as f64;
    }
    Ok(Psd { df: fs / len as f64, values, segments })
}

/// A Sperling ride index.
#[derive(Clone, Debug, PartialEq)]
pub struct Sperling {
    /// `Wz`, dimensionless.
    pub wz: f64,
    /// The direction (weighting) used.
    pub direction: Direction,
    /// `∫ B² G df` over 0.5–30 Hz, (cm/s²)².
    pub weighted_mean_square: f64,
    /// Welch segments averaged.
    pub segments: usize,
    /// PSD resolution, Hz.
    pub df: f64,
}

/// Sperling `Wz` of the acceleration `a` (m/s², sampled at `fs` Hz ≥ 60 Hz) in `direction`.
/// Needs at least 2 s of record (PSD resolution ≤ 0.5 Hz, the band's lower edge).
pub fn sperling(a: &[f64], fs: f64, direction: Direction) -> Result<Sperling, ComfortError> {
    check_fs(fs, MIN_SPERLING_FS, "Sperling's 0.5–30 Hz band")?;
    check_samples(a)?;
    let needed = (fs / SPERLING_F_MIN).ceil() as usize;
    if a.len() < needed {
        return Err(ComfortError::RecordTooShort {
            samples: a.len(),
            needed,
            needed_by: "a 0.5 Hz PSD resolution (2 s)",
        });
    }
    let cm: Vec<f64> = a.iter().map(|v| 100.0 * v).collect();
    let psd = welch_psd(&cm, fs, (WELCH_SEGMENT_S * fs).round() as usize)?;
    let weighted_mean_square: f64 = psd
        .values
        .iter()
        .enumerate()
        .map(|(k, g)| (k as f64 * psd.df, g))
        .filter(|(f, _)| (SPERLING_F_MIN..=SPERLING_F_MAX).contains(f))
        .map(|(f, g)| direction.weighting(f).powi(2) * g * psd.df)
        .sum();
    Ok(Sperling {
        wz: weighted_mean_square.powf(1.0 / 6.67),
        direction,
        weighted_mean_square,
        segments: psd.segments,
        df: psd.df,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::test_signals::sine;

    #[test]
    fn weighting_values() {
        // Hand-evaluated at f = 1 Hz: num = 1.911 + 0.0625 = 1.9735,
        // den = 0.7223² + 1.5262² = 0.52172 + 2.32929 = 2.85101, B_v = 0.588 √0.692211.
        let bv1 = 0.588 * (1.9735f64 / (0.7223f64.powi(2) + 1.5262f64.powi(2))).sqrt();
        assert!((Direction::Vertical.weighting(1.0) - bv1).abs() < 1e-12);
        assert!((bv1 - 0.48921).abs() < 1e-4);
        // B → 0.588 · 0.25 f² / (0.0368 f³) = 3.994/f at high f.
        let f = 1000.0;
        assert!(
            (Direction::Vertical.weighting(f) * f / (0.588 * 0.25 / 0.0368) - 1.0).abs() < 1e-3
        );
        assert!(
            (Direction::Lateral.weighting(7.0) / Direction::Vertical.weighting(7.0) - 1.25).abs()
                < 1e-12
        );
    }

    #[test]
    fn psd_conserves_power() {
        // Σ G df = mean square for a sine of amplitude 2 (A²/2 = 2) plus a second tone.
        let fs = 256.0;
        let a: Vec<f64> = sine(2.0, 5.0, fs, 64.0)
            .iter()
            .zip(sine(1.0, 17.3, fs, 64.0))
            .map(|(x, y)| x + y)
            .collect();
        let psd = welch_psd(&a, fs, 2048).unwrap();
        let power: f64 = psd.values.iter().sum::<f64>() * psd.df;
        assert!((power / 2.5 - 1.0).abs() < 0.01, "{power}");
        assert_eq!(psd.segments, 15);
        assert!((psd.df - 0.125).abs() < 1e-12);
    }

    #[test]
    fn sine_has_analytic_wz() {
        // A sine of amplitude A (m/s²) has ∫ G df = (100 A)²/2 concentrated at f, so
        // Wz = (B(f)² (100 A)²/2)^(1/6.67).
        for (direction, amp, f, fs) in [
            (Direction::Lateral, 0.5, 1.5, 200.0),
            (Direction::Vertical, 0.8, 6.0, 1000.0),
            (Direction::Lateral, 0.2, 23.7, 500.0),
        ] {
            let s = sperling(&sine(amp, f, fs, 120.0), fs, direction).unwrap();
            let ms = direction.weighting(f).powi(2) * (100.0 * amp).powi(2) / 2.0;
            assert!((s.weighted_mean_square / ms - 1.0).abs() < 0.01, "{s:?} vs {ms}");
            let wz = ms.powf(1.0 / 6.67);
            assert!((s.wz / wz - 1.0).abs() < 0.002, "{} vs {wz}", s.wz);
        }
    }

    #[test]
    fn out_of_band_sine_is_ignored() {
        let s = sperling(&sine(1.0, 45.0, 200.0, 60.0), 200.0, Direction::Vertical).unwrap();
        let in_band = sperling(&sine(1.0, 25.0, 200.0, 60.0), 200.0, Direction::Vertical).unwrap();
        assert!(s.weighted_mean_square < 1e-4 * in_band.weighted_mean_square);
    }

    #[test]
    fn bad_input() {
        assert!(matches!(
            sperling(&[0.0; 100], 50.0, Direction::Lateral),
            Err(ComfortError::SampleRateTooLow { fs: 50.0, min: 60.0, .. })
        ));
        assert_eq!(
            sperling(&[0.0; 100], 100.0, Direction::Lateral),
            Err(ComfortError::RecordTooShort {
                samples: 100,
                needed: 200,
                needed_by: "a 0.5 Hz PSD resolution (2 s)"
            })
        );
        assert_eq!(sperling(&[], 100.0, Direction::Lateral), Err(ComfortError::EmptyRecord));
        let mut a = vec![0.0; 400];
        a[7] = f64::INFINITY;
        assert!(matches!(
            sperling(&a, 100.0, Direction::Vertical),
            Err(ComfortError::NonFinite { index: 7, .. })
        ));
    }
}
