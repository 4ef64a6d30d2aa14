//! Signal statistics and spectra of simulated (or measured) time series.

use rustfft::{FftPlanner, num_complex::Complex};

/// Root mean square `sqrt(Σ x² / n)`; 0 for an empty signal.
pub fn rms(x: &[f64]) -> f64 {
    if x.is_empty() {
        return 0.0;
    }
    (sum_of(x, |v| v * v) / x.len() as f64).sqrt()
}

/// Arithmetic mean `Σ x / n`; 0 for an empty signal.
pub fn mean(x: &[f64]) -> f64 {
    if x.is_empty() {
        return 0.0;
    }
    sum_of(x, |v| v) / x.len() as f64
}

/// `Σ term(x_i)` in four interleaved partial sums: four independent additions per step instead
/// of one chain (the sum of a 30 s record is latency-bound otherwise), and a smaller rounding
/// error than one running sum.
fn sum_of(x: &[f64], term: impl Fn(f64) -> f64) -> f64 {
    let mut partial = [0.0; 4];
    let chunks = x.chunks_exact(4);
    let tail: f64 = chunks.remainder().iter().map(|&v| term(v)).sum();
    for chunk in chunks {
        for (p, &v) in partial.iter_mut().zip(chunk) {
            *p += term(v);
        }
    }
    (partial[0] + partial[1]) + (partial[2] + partial[3]) + tail
}

/// Largest absolute value; 0 for an empty signal.
pub fn max_abs(x: &[f64]) -> f64 {
    x.iter().fold(0.0, |m, v| m.max(v.abs()))
}

/// One-sided amplitude spectrum of `x` sampled at `fs` (Hz): frequencies `k fs / n` (Hz) and
/// amplitudes `|X_k| · 2 / n` (`/ n` at 0 Hz and Nyquist), in the unit of `x` — a sine of
/// amplitude `A` at a bin frequency shows as `A` (rectangular window, mean removed).
pub fn amplitude_spectrum(x: &[f64], fs: f64) -> (Vec<f64>, Vec<f64>) {
    let n = x.len();
    if n == 0 {
        return (Vec::new(), Vec::new());
    }
    let mean = mean(x);
    let mut buffer: Vec<Complex<f64>> = x.iter().map(|&v| Complex::new(v - mean, 0.0)).collect();
    FftPlanner::new().plan_fft_forward(n).process(&mut buffer);
    let bins = n / 2 + 1;
    let frequencies = (0..bins).map(|k| k as f64 * fs / n as f64).collect();
    let amplitudes = (0..bins)
        .map(|k| {
            let scale = if k == 0 || (n.is_multiple_of(2) && k == n / 2) { 1.0 } else { 2.0 };
            buffer[k].norm() * scale / n as f64
        })
        .collect();
    (frequencies, amplitudes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rms_of_a_sine_is_amplitude_over_root_two() {
        let x: Vec<f64> = (0..1000)
            .map(|n| 3.0 * (core::f64::consts::TAU * 5.0 * n as f64 / 1000.0).sin())
            .collect();
        assert!((rms(&x) - 3.0 / 2f64.sqrt()).abs() < 1e-12);
        assert!(mean(&x).abs() < 1e-12);
        assert_eq!(max_abs(&[-4.0, 2.0]), 4.0);
        assert_eq!(rms(&[]), 0.0);
        // every length modulo the four partial sums
        for n in 1..9 {
            let ones = vec![-2.0; n];
            assert_eq!((rms(&ones), mean(&ones)), (2.0, -2.0), "n = {n}");
        }
    }

    #[test]
    fn spectrum_shows_a_bin_centred_sine_at_its_amplitude() {
        let fs = 200.0;
        let x: Vec<f64> = (0..2000)
            .map(|n| 1.0 + 0.7 * (core::f64::consts::TAU * 12.5 * n as f64 / fs).cos())
            .collect();
        let (f, a) = amplitude_spectrum(&x, fs);
        let k = f.iter().position(|&v| (v - 12.5).abs() < 1e-9).unwrap();
        assert!((a[k] - 0.7).abs() < 1e-9);
        assert!(a[0].abs() < 1e-9, "mean removed");
        let others: f64 = a.iter().enumerate().filter(|&(i, _)| i != k).map(|(_, v)| v).sum();
        assert!(others < 1e-9);
    }
}
