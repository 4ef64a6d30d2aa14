//! UIC 513 / EN 12299 simplified comfort `N_MV`, its lateral part, and the continuous comfort
//! `C_c(t)`.
//!
//! # Conventions
//!
//! * **Pre-processing**: each channel's mean is subtracted, then it is weighted from rest by the
//!   digital filter of [`crate::filter`] (Wd for x and y, Wb for z). The weightings have zero
//!   gain at DC, so removing the mean changes only the start-up transient a static offset would
//!   cause (gravity on a z accelerometer); nothing is discarded.
//! * **Windows**: consecutive, non-overlapping windows of `round(5 s · fs)` samples from the
//!   first sample; a trailing part shorter than one window is not used. A record shorter than
//!   one window is an error ([`ComfortError::RecordTooShort`]), not a partial window. The
//!   standard asks for 5 min (60 windows); shorter records are evaluated over the windows they
//!   have and the result says how many ([`ComfortIndex::windows`]).
//! * **RMS** of a window: `√(Σ a_w² / N)` over its `N` samples, m/s².
//! * **95th percentile**: linear interpolation between order statistics (Hyndman & Fan type 7,
//!   the NumPy default): for sorted values `x_0 ≤ … ≤ x_{n−1}`, `h = 0.95 (n − 1)`,
//!   `P95 = x_⌊h⌋ + (h − ⌊h⌋)(x_⌊h⌋+1 − x_⌊h⌋)`; with one window it is that window's RMS.
//! * `N_MV = 6 √(a_XP95² + a_YP95² + a_ZP95²)`; the lateral part (thesis eq 3.2) is `6 a_YP95`.
//! * **Continuous comfort** `C_c(t_k)`: the RMS of the weighted samples `k − N + 1 … k` (a causal
//!   5 s window, `N = round(5 s · fs)`), for every `k ≥ N − 1`, in m/s², at `t_k = k/fs` with
//!   `t_0 = 0` the first sample.

use crate::error::{ComfortError, check_samples};
use crate::filter::WeightingFilter;
use crate::weighting::Weighting;
use std::fmt;

/// Window length of N_MV and of the continuous comfort, s.
pub const WINDOW_S: f64 = 5.0;

/// UIC 513 / EN 12299 comfort scale of `N_MV`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ComfortRating {
    /// `N < 1`.
    VeryGood,
    /// `1 ≤ N < 2`.
    Good,
    /// `2 ≤ N < 4`.
    Medium,
    /// `4 ≤ N < 5`.
    Poor,
    /// `N ≥ 5`.
    VeryPoor,
}

impl ComfortRating {
    /// The rating of a comfort index `n` (dimensionless); each class includes its lower bound.
    pub fn from_index(n: f64) -> Self {
        match n {
            n if n < 1.0 => Self::VeryGood,
            n if n < 2.0 => Self::Good,
            n if n < 4.0 => Self::Medium,
            n if n < 5.0 => Self::Poor,
            _ => Self::VeryPoor,
        }
    }

    /// The rating word: "very good", "good", "medium", "poor" or "very poor".
    pub fn as_str(self) -> &'static str {
        match self {
            Self::VeryGood => "very good",
            Self::Good => "good",
            Self::Medium => "medium",
            Self::Poor => "poor",
            Self::VeryPoor => "very poor",
        }
    }
}

impl fmt::Display for ComfortRating {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The simplified comfort index of a 3-axis record.
#[derive(Clone, Debug, PartialEq)]
pub struct ComfortIndex {
    /// `N_MV = 6 √(a_XP95² + a_YP95² + a_ZP95²)`, dimensionless.
    pub n_mv: f64,
    /// 95th percentile of the 5 s Wd-weighted RMS of x, m/s².
    pub a_xp95: f64,
    /// 95th percentile of the 5 s Wd-weighted RMS of y, m/s².
    pub a_yp95: f64,
    /// 95th percentile of the 5 s Wb-weighted RMS of z, m/s².
    pub a_zp95: f64,
    /// Number of 5 s windows used (60 for the standard's 5 min).
    pub windows: usize,
    /// Rating of `n_mv` on the UIC scale.
    pub rating: ComfortRating,
}

/// The lateral comfort `N_MV,y = 6 a_YP95` (thesis eq 3.2).
#[derive(Clone, Debug, PartialEq)]
pub struct LateralComfort {
    /// `6 a_YP95`, dimensionless.
    pub n_y: f64,
    /// 95th percentile of the 5 s Wd-weighted RMS of y, m/s².
    pub a_yp95: f64,
    /// Number of 5 s windows used.
    pub windows: usize,
    /// Rating of `n_y` on the UIC scale.
    pub rating: ComfortRating,
}

/// Window length in samples at `fs` Hz: `round(5 s · fs)`.
fn window_len(fs: f64) -> usize {
    (WINDOW_S * fs).round() as usize
}

/// The mean-removed, weighted copy of `a` (m/s²) at `fs` Hz, checking it holds at least one
/// window.
fn weighted(a: &[f64], fs: f64, weighting: Weighting) -> Result<Vec<f64>, ComfortError> {
    let filter = WeightingFilter::new(weighting, fs)?;
    check_samples(a)?;
    let needed = window_len(fs);
    if a.len() < needed {
        return Err(ComfortError::RecordTooShort {
            samples: a.len(),
            needed,
            needed_by: "one 5 s window",
        });
    }
    let mean = a.iter().sum::<f64>() / a.len() as f64;
    let mut out: Vec<f64> = a.iter().map(|v| v - mean).collect();
    filter.filter_in_place(&mut Default::default(), &mut out);
    Ok(out)
}

/// RMS of each consecutive 5 s window of the weighted `a` (m/s² at `fs` Hz): one value per
/// whole window, m/s².
pub fn window_rms(a: &[f64], fs: f64, weighting: Weighting) -> Result<Vec<f64>, ComfortError> {
    let w = weighted(a, fs, weighting)?;
    let n = window_len(fs);
    Ok(w.chunks_exact(n)
        .map(|c| (c.iter().map(|v| v * v).sum::<f64>() / n as f64).sqrt())
        .collect())
}

/// The `p`-quantile (`0 ≤ p ≤ 1`) of `values` by linear interpolation between order statistics
/// (type 7, see the module docs); `None` for an empty slice.
pub fn percentile(values: &[f64], p: f64) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    let h = p.clamp(0.0, 1.0) * (sorted.len() - 1) as f64;
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(sorted.len() - 1);
    Some(sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo]))
}

/// 95th percentile of the 5 s weighted RMS of `a` (m/s² at `fs` Hz) and the number of windows.
fn p95(a: &[f64], fs: f64, weighting: Weighting) -> Result<(f64, usize), ComfortError> {
    let rms = window_rms(a, fs, weighting)?;
    // `weighted` guarantees at least one window.
    Ok((percentile(&rms, 0.95).unwrap_or(0.0), rms.len()))
}

/// `N_MV` of the car-body floor accelerations `ax`, `ay`, `az` (m/s², equal lengths) sampled at
/// `fs` Hz (≥ 200 Hz): Wd on x and y, Wb on z (see the module docs for the conventions).
pub fn n_mv(ax: &[f64], ay: &[f64], az: &[f64], fs: f64) -> Result<ComfortIndex, ComfortError> {
    for (channel, a) in [("ay", ay), ("az", az)] {
        if a.len() != ax.len() {
            return Err(ComfortError::LengthMismatch { channel, len: a.len(), expected: ax.len() });
        }
    }
    let (a_xp95, windows) = p95(ax, fs, Weighting::Wd)?;
    let (a_yp95, _) = p95(ay, fs, Weighting::Wd)?;
    let (a_zp95, _) = p95(az, fs, Weighting::Wb)?;
    let n_mv = 6.0 * (a_xp95 * a_xp95 + a_yp95 * a_yp95 + a_zp95 * a_zp95).sqrt();
    Ok(ComfortIndex {
        n_mv,
        a_xp95,
        a_yp95,
        a_zp95,
        windows,
        rating: ComfortRating::from_index(n_mv),
    })
}

/// Lateral comfort `6 a_YP95` of the lateral car-body acceleration `ay` (m/s²) sampled at `fs`
/// Hz (≥ 200 Hz), Wd-weighted.
pub fn lateral_comfort(ay: &[f64], fs: f64) -> Result<LateralComfort, ComfortError> {
    let (a_yp95, windows) = p95(ay, fs, Weighting::Wd)?;
    let n_y = 6.0 * a_yp95;
    Ok(LateralComfort { n_y, a_yp95, windows, rating: ComfortRating::from_index(n_y) })
}

/// Continuous comfort: the causal 5 s moving weighted RMS and its statistics.
#[derive(Clone, Debug, PartialEq)]
pub struct ContinuousComfort {
    /// `C_c(t_k)`, m/s², for `k = window − 1, window, …` (one value per sample once the first
    /// window is full).
    pub values: Vec<f64>,
    /// Time of the first value, `(N − 1)/fs`, s (first sample at 0 s).
    pub start_time: f64,
    /// Sample rate, Hz: value `i` is at `start_time + i/fs`.
    pub fs: f64,
    /// Largest `C_c`, m/s².
    pub max: f64,
    /// Mean of `C_c`, m/s².
    pub mean: f64,
    /// 95th percentile of `C_c` (type 7), m/s².
    pub p95: f64,
}

/// Continuous comfort `C_c(t)` of `a` (m/s², sampled at `fs` Hz ≥ 200 Hz) with `weighting`:
/// the RMS of the last 5 s of weighted acceleration at every sample (see the module docs).
pub fn continuous_comfort(
    a: &[f64],
    fs: f64,
    weighting: Weighting,
) -> Result<ContinuousComfort, ComfortError> {
    let w = weighted(a, fs, weighting)?;
    let n = window_len(fs);
    // Prefix sums of squares: C_c² over [k−n+1, k] is S[k+1] − S[k+1−n].
    let mut prefix = Vec::with_capacity(w.len() + 1);
    let mut acc = 0.0;
    prefix.push(0.0);
    for v in &w {
        acc += v * v;
        prefix.push(acc);
    }
    let values: Vec<f64> =
        prefix.windows(n + 1).map(|s| ((s[n] - s[0]).max(0.0) / n as f64).sqrt()).collect();
    let max = values.iter().copied().fold(0.0, f64::max);
    let mean = values.iter().sum::<f64>() / values.len() as f64;
    let p95 = percentile(&values, 0.95).unwrap_or(0.0);
    Ok(ContinuousComfort { start_time: (n - 1) as f64 / fs, fs, max, mean, p95, values })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    use crate::test_signals::sine;

    #[test]
    fn percentile_by_linear_interpolation() {
        // Hand-computed type-7 quantiles.
        assert_eq!(percentile(&[3.0], 0.95), Some(3.0));
        assert_eq!(percentile(&[], 0.95), None);
        // n = 5: h = 3.8 → 4 + 0.8 (5 − 4).
        assert!((percentile(&[5.0, 1.0, 4.0, 2.0, 3.0], 0.95).unwrap() - 4.8).abs() < 1e-12);
        // n = 21 of 0..20: h = 19 exactly.
        let v: Vec<f64> = (0..21).map(f64::from).collect();
        assert!((percentile(&v, 0.95).unwrap() - 19.0).abs() < 1e-12);
        assert_eq!(percentile(&v, 0.5), Some(10.0));
    }

    #[test]
    fn rating_boundaries() {
        let words: Vec<&str> = [0.5, 1.0, 1.99, 2.0, 3.9, 4.0, 4.99, 5.0, 7.0]
            .iter()
            .map(|&n| ComfortRating::from_index(n).as_str())
            .collect();
        assert_eq!(
            words,
            [
                "very good",
                "good",
                "good",
                "medium",
                "medium",
                "poor",
                "poor",
                "very poor",
                "very poor"
            ]
        );
    }

    #[test]
    fn n_mv_of_constant_sines() {
        // Sines at 1 Hz (x), 3 Hz (y), 6 Hz (z): every window RMS is A|W(f)|/√2, so
        // N_MV = 6 √Σ (A_i |W_i(f_i)|)²/2. The first window holds the filter transient; the
        // 95th percentile of 12 windows interpolates between the top two (h = 10.45), both
        // steady.
        let fs = 500.0;
        let (ax, ay, az) =
            (sine(0.3, 1.0, fs, 60.0), sine(0.2, 3.0, fs, 60.0), sine(0.4, 6.0, fs, 60.0));
        let r = n_mv(&ax, &ay, &az, fs).unwrap();
        let ex = 0.3 * Weighting::Wd.analog_magnitude(1.0) / 2f64.sqrt();
        let ey = 0.2 * Weighting::Wd.analog_magnitude(3.0) / 2f64.sqrt();
        let ez = 0.4 * Weighting::Wb.analog_magnitude(6.0) / 2f64.sqrt();
        assert_eq!(r.windows, 12);
        for (got, want) in [(r.a_xp95, ex), (r.a_yp95, ey), (r.a_zp95, ez)] {
            assert!((got / want - 1.0).abs() < 0.01, "{got} vs {want}");
        }
        let expected = 6.0 * (ex * ex + ey * ey + ez * ez).sqrt();
        assert!((r.n_mv / expected - 1.0).abs() < 0.01, "{} vs {expected}", r.n_mv);
        assert_eq!(r.rating, ComfortRating::from_index(expected));
        let lat = lateral_comfort(&ay, fs).unwrap();
        assert!((lat.n_y / (6.0 * ey) - 1.0).abs() < 0.01);
        assert_eq!(lat.windows, 12);
    }

    #[test]
    fn percentile_over_windows_of_different_levels() {
        // 20 windows of a 4 Hz lateral sine whose amplitude steps window by window through
        // A_k = 0.1 k (k = 1…20), in shuffled order. Window RMS = A_k |Wd(4)|/√2 (up to the
        // short transient at each step); P95 of the 20 levels: h = 18.05 → A = 1.9 + 0.05·0.1.
        let fs = 400.0;
        let per = (WINDOW_S * fs) as usize;
        let order = [7, 19, 2, 13, 20, 5, 11, 1, 16, 9, 3, 18, 14, 6, 10, 17, 4, 12, 8, 15];
        let ay: Vec<f64> = (0..order.len() * per)
            .map(|i| 0.1 * order[i / per] as f64 * (TAU * 4.0 * i as f64 / fs).sin())
            .collect();
        let lat = lateral_comfort(&ay, fs).unwrap();
        assert_eq!(lat.windows, 20);
        let expected = (1.9 + 0.05 * 0.1) * Weighting::Wd.analog_magnitude(4.0) / 2f64.sqrt();
        assert!((lat.a_yp95 / expected - 1.0).abs() < 0.01, "{} vs {expected}", lat.a_yp95);
        // Compared with the plain maximum (level 2.0) the percentile is 2.5 % lower.
        let max = window_rms(&ay, fs, Weighting::Wd).unwrap().into_iter().fold(0.0, f64::max);
        assert!(lat.a_yp95 < 0.985 * max);
    }

    #[test]
    fn short_records_report_windows_and_partial_tail_is_dropped() {
        let fs = 200.0;
        let a = sine(0.5, 2.0, fs, 12.3);
        let r = n_mv(&a, &a, &a, fs).unwrap();
        assert_eq!(r.windows, 2);
        let err = n_mv(&a[..999], &a[..999], &a[..999], fs).unwrap_err();
        assert_eq!(
            err,
            ComfortError::RecordTooShort {
                samples: 999,
                needed: 1000,
                needed_by: "one 5 s window"
            }
        );
    }

    #[test]
    fn bad_input_is_named() {
        let fs = 200.0;
        let a = sine(0.5, 2.0, fs, 10.0);
        let mut b = a.clone();
        b[123] = f64::NAN;
        assert!(matches!(
            n_mv(&a, &b, &a, fs),
            Err(ComfortError::NonFinite { index: 123, value }) if value.is_nan()
        ));
        assert_eq!(n_mv(&[], &[], &[], fs), Err(ComfortError::EmptyRecord));
        assert_eq!(
            n_mv(&a, &a[..10], &a, fs),
            Err(ComfortError::LengthMismatch { channel: "ay", len: 10, expected: a.len() })
        );
        assert!(matches!(
            lateral_comfort(&a, 150.0),
            Err(ComfortError::SampleRateTooLow { fs: 150.0, .. })
        ));
    }

    #[test]
    fn static_offset_does_not_change_the_index() {
        // Gravity on z: the mean is removed before weighting, so a 9.81 m/s² offset is inert.
        let fs = 250.0;
        let az = sine(0.3, 5.0, fs, 30.0);
        let az_g: Vec<f64> = az.iter().map(|v| v + 9.81).collect();
        let zero = vec![0.0; az.len()];
        let (a, b) = (n_mv(&zero, &zero, &az, fs).unwrap(), n_mv(&zero, &zero, &az_g, fs).unwrap());
        assert!((a.n_mv - b.n_mv).abs() < 1e-9 * a.n_mv);
    }

    #[test]
    fn continuous_comfort_of_a_level_step() {
        // 10 s at amplitude 0.1 then 10 s at 0.3 (8 Hz): C_c rises from 0.1|W|/√2 to 0.3|W|/√2
        // over 5 s after the step (causal window), and its maximum is the second level.
        let fs = 200.0;
        let a: Vec<f64> = (0..4000)
            .map(|i| {
                let amp = if i < 2000 { 0.1 } else { 0.3 };
                amp * (TAU * 8.0 * i as f64 / fs).sin()
            })
            .collect();
        let cc = continuous_comfort(&a, fs, Weighting::Wd).unwrap();
        let unit = Weighting::Wd.analog_magnitude(8.0) / 2f64.sqrt();
        assert_eq!(cc.values.len(), 4000 - 1000 + 1);
        assert!((cc.start_time - 999.0 / 200.0).abs() < 1e-12);
        let at = |t: f64| cc.values[((t - cc.start_time) * fs).round() as usize];
        assert!((at(9.9) / (0.1 * unit) - 1.0).abs() < 0.01, "{}", at(9.9));
        assert!((at(19.99) / (0.3 * unit) - 1.0).abs() < 0.01);
        // Half-way through the rise the window holds 2.5 s of each level.
        let mid = (0.5 * (0.1f64.powi(2) + 0.3f64.powi(2))).sqrt() * unit;
        assert!((at(12.5) / mid - 1.0).abs() < 0.01);
        assert!((cc.max / (0.3 * unit) - 1.0).abs() < 0.01);
        assert!(cc.mean > 0.1 * unit && cc.mean < 0.3 * unit);
        assert!((cc.p95 / (0.3 * unit) - 1.0).abs() < 0.01);
    }
}
