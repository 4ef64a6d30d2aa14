//! The EN 14363 simplified running-stability criterion on the bogie frame (`docs/physics.md` §9).
//!
//! EN 14363 (and UIC 518) assess running stability from the lateral acceleration `ÿ+` of the
//! bogie frame: band-passed at `f0 ± 2 Hz` around the instability frequency `f0`, its RMS over a
//! sliding window of 100 m of track must stay below `ÿ+_lim = (12 − m_b / 5) / 2` m/s², `m_b` the
//! bogie mass in t (frame and wheelsets).
//!
//! As implemented: the band-pass is a second-order Butterworth high-pass at `f0 − 2 Hz` (at least
//! 0.5 Hz) followed by a second-order Butterworth low-pass at `f0 + 2 Hz` (bilinear transform with
//! pre-warping); the sliding RMS is evaluated at every sample over `round(100 m / V · fs)`
//! samples. When `f0` is not given it is estimated as the mean zero-crossing frequency of the
//! signal band-passed to 1.5–15 Hz (the band of bogie hunting), which is the hunting frequency for
//! the narrow-band signal of a hunting bogie.

use crate::ComfortError;
use crate::error::{check_fs, check_samples};
use crate::filter::{Biquad, BiquadState};

/// The sliding window of the criterion, m of track.
pub const WINDOW_M: f64 = 100.0;

/// The criterion's outcome for one record.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BogieStability {
    /// Every sliding RMS below the limit.
    pub stable: bool,
    /// Largest sliding RMS over the limit.
    pub worst_ratio: f64,
    /// Largest sliding RMS of the band-passed acceleration, m/s².
    pub worst_rms: f64,
    /// The limit `(12 − m_b/5)/2`, m/s².
    pub limit: f64,
    /// The band centre `f0` used, Hz.
    pub frequency_hz: f64,
}

/// The limit `(12 − m_b / 5) / 2` (m/s²) for a bogie of `bogie_mass_kg` kg.
pub fn bogie_limit(bogie_mass_kg: f64) -> f64 {
    (12.0 - bogie_mass_kg / 1000.0 / 5.0) / 2.0
}

/// Second-order Butterworth low-pass (`high = false`) or high-pass at `fc` Hz, sampled at `fs`.
fn butterworth(fc: f64, fs: f64, high: bool) -> Biquad {
    let k = (core::f64::consts::PI * fc / fs).tan();
    let q = core::f64::consts::FRAC_1_SQRT_2;
    let norm = 1.0 / (1.0 + k / q + k * k);
    let a = [2.0 * (k * k - 1.0) * norm, (1.0 - k / q + k * k) * norm];
    let b = if high {
        [norm, -2.0 * norm, norm]
    } else {
        [k * k * norm, 2.0 * k * k * norm, k * k * norm]
    };
    Biquad { b, a }
}

/// The band-pass between `low` and `high` Hz as a streaming filter.
fn band_pass(low: f64, high: f64, fs: f64) -> impl FnMut(f64) -> f64 {
    let (hp, lp) = (butterworth(low, fs, true), butterworth(high, fs, false));
    let (mut s1, mut s2) = (BiquadState::default(), BiquadState::default());
    move |x| lp.step(&mut s2, hp.step(&mut s1, x))
}

/// Mean zero-crossing frequency of `signal` band-passed to 1.5–15 Hz, Hz (0 if it never crosses).
fn zero_crossing_frequency(signal: &[f64], fs: f64) -> f64 {
    let mut filter = band_pass(1.5, 15.0, fs);
    let (mut crossings, mut previous) = (0usize, false);
    for &x in signal {
        let negative = filter(x) < 0.0;
        crossings += usize::from(negative != previous);
        previous = negative;
    }
    0.5 * crossings as f64 * fs / signal.len() as f64
}

/// The criterion for the bogie-frame lateral acceleration `signal` (m/s²) sampled at `fs` Hz
/// (≥ 100 Hz) at running speed `speed_m_s`, for a bogie of `bogie_mass_kg`, with the band centre
/// `f0_hz` or, if `None`, its estimate (module docs). Errors: empty or non-finite record, too
/// low a sample rate, a record shorter than 100 m, a non-positive speed.
pub fn bogie_stability(
    signal: &[f64],
    fs: f64,
    speed_m_s: f64,
    bogie_mass_kg: f64,
    f0_hz: Option<f64>,
) -> Result<BogieStability, ComfortError> {
    let window = check_record(signal, fs, speed_m_s)?;
    let f0 = f0_hz.unwrap_or_else(|| zero_crossing_frequency(signal, fs));
    let [outcome] = criteria(signal.iter().map(|&x| [x]), window, fs, f0, bogie_mass_kg);
    Ok(outcome)
}

/// The criterion at EN 14363's measuring points, the bogie frame above the leading and the
/// trailing wheelset, from the frame's centre lateral acceleration `lateral` (m/s²) and yaw
/// acceleration `yaw` (rad/s²): `ÿ_t ± b φ̈_t` with `b` = `half_wheelbase_m` (m; a frame point
/// at `x` ahead of the centre moves laterally by `y_t + x φ_t`, docs/physics.md §5.1, §9). The
/// band centre `f0_hz` or, if `None`, one estimate from `lateral` (both points of a hunting
/// frame move at the bogie's one hunting frequency); then one band-pass per point. Returns the
/// worse point's outcome. Errors as [`bogie_stability`], and `yaw` of another length than
/// `lateral`.
pub fn bogie_frame_stability(
    lateral: &[f64],
    yaw: &[f64],
    half_wheelbase_m: f64,
    fs: f64,
    speed_m_s: f64,
    bogie_mass_kg: f64,
    f0_hz: Option<f64>,
) -> Result<BogieStability, ComfortError> {
    let window = check_record(lateral, fs, speed_m_s)?;
    check_samples(yaw)?;
    if yaw.len() != lateral.len() {
        return Err(ComfortError::LengthMismatch {
            channel: "bogie-frame yaw acceleration",
            len: yaw.len(),
            expected: lateral.len(),
        });
    }
    let f0 = f0_hz.unwrap_or_else(|| zero_crossing_frequency(lateral, fs));
    let points = lateral
        .iter()
        .zip(yaw)
        .map(|(y, psi)| [y + half_wheelbase_m * psi, y - half_wheelbase_m * psi]);
    let [leading, trailing] = criteria(points, window, fs, f0, bogie_mass_kg);
    Ok(if leading.worst_ratio >= trailing.worst_ratio { leading } else { trailing })
}

/// Checks a record for the criterion and returns the 100 m window in samples.
fn check_record(signal: &[f64], fs: f64, speed_m_s: f64) -> Result<usize, ComfortError> {
    check_fs(fs, 100.0, "the EN 14363 bogie criterion")?;
    check_samples(signal)?;
    if !(speed_m_s.is_finite() && speed_m_s > 0.0) {
        return Err(ComfortError::InvalidSpeed { speed: speed_m_s });
    }
    let window = (WINDOW_M / speed_m_s * fs).round().max(1.0) as usize;
    if signal.len() < window {
        return Err(ComfortError::RecordTooShort {
            samples: signal.len(),
            needed: window,
            needed_by: "one 100 m window of the EN 14363 bogie criterion",
        });
    }
    Ok(window)
}

/// The criterion at `P` measuring points on checked `samples` (one value per point and sample,
/// at least `window` samples): band-pass at `f0 ± 2 Hz` (`f0` clamped to [2.5 Hz, fs/4]),
/// sliding RMS over `window` samples, against the limit. The points are filtered side by side,
/// so that their recursions overlap instead of running one after the other.
fn criteria<const P: usize>(
    samples: impl Iterator<Item = [f64; P]>,
    window: usize,
    fs: f64,
    f0: f64,
    bogie_mass_kg: f64,
) -> [BogieStability; P] {
    let f0 = f0.clamp(2.5, fs / 4.0);
    let mut filters: [_; P] =
        core::array::from_fn(|_| band_pass((f0 - 2.0).max(0.5), f0 + 2.0, fs));
    let squares: Vec<[f64; P]> =
        samples.map(|x| core::array::from_fn(|p| filters[p](x[p]).powi(2))).collect();
    let mut sum: [f64; P] = core::array::from_fn(|p| squares[..window].iter().map(|s| s[p]).sum());
    let mut worst = sum;
    for i in window..squares.len() {
        for p in 0..P {
            sum[p] += squares[i][p] - squares[i - window][p];
            worst[p] = worst[p].max(sum[p]);
        }
    }
    let limit = bogie_limit(bogie_mass_kg);
    worst.map(|worst| {
        let worst_rms = (worst.max(0.0) / window as f64).sqrt();
        BogieStability {
            stable: worst_rms < limit,
            worst_ratio: worst_rms / limit,
            worst_rms,
            limit,
            frequency_hz: f0,
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sinusoid is found at its own frequency f0 and passes with its RMS `A/√2` times the
    /// analog Butterworth gains at f0, `1/√(1 + ((f0−2)/f0)⁴) · 1/√(1 + (f0/(f0+2))⁴)`; one far
    /// outside the band is removed.
    #[test]
    fn a_hunting_sinusoid_is_measured_and_compared_with_the_limit() {
        let fs = 1000.0;
        let (f, amplitude) = (6.0, 10.0);
        let signal: Vec<f64> = (0..20_000)
            .map(|i| amplitude * (core::f64::consts::TAU * f * i as f64 / fs).sin())
            .collect();
        let result = bogie_stability(&signal, fs, 80.0, 6800.0, None).unwrap();
        println!("{result:?}");
        assert!((result.frequency_hz - f).abs() < 0.05, "{}", result.frequency_hz);
        let expected = amplitude / 2f64.sqrt() * centre_gain(f);
        assert!(
            (result.worst_rms / expected - 1.0).abs() < 0.02,
            "{} vs {expected}",
            result.worst_rms
        );
        assert!((result.limit - (12.0 - 6.8 / 5.0) / 2.0).abs() < 1e-12);
        assert!(!result.stable && result.worst_ratio > 1.0);
        let slow: Vec<f64> =
            (0..20_000).map(|i| (core::f64::consts::TAU * 0.3 * i as f64 / fs).sin()).collect();
        let result = bogie_stability(&slow, fs, 80.0, 6800.0, Some(6.0)).unwrap();
        assert!(result.stable && result.worst_rms < 0.01, "{result:?}");
    }

    /// The analog Butterworth gains of the band around `f0` at `f0` itself.
    fn centre_gain(f0: f64) -> f64 {
        (1.0 + ((f0 - 2.0) / f0).powi(4)).sqrt().recip()
            * (1.0 + (f0 / (f0 + 2.0)).powi(4)).sqrt().recip()
    }

    /// A frame moving laterally by `L sin ωt` and yawing by `Ψ sin ωt` (accelerations alike)
    /// moves by `(L ± bΨ) sin ωt` above its wheelsets: the criterion reads the worse point,
    /// amplitude `L + b|Ψ|`, whichever sign the yaw has; a frame that only yaws about its centre
    /// (`L` small) is still measured where the centre alone reads almost nothing.
    #[test]
    fn the_frame_is_measured_above_the_wheelsets() {
        let (fs, f, b) = (1000.0, 6.0, 1.25);
        let sine = |amplitude: f64| -> Vec<f64> {
            (0..20_000)
                .map(|i| amplitude * (core::f64::consts::TAU * f * i as f64 / fs).sin())
                .collect()
        };
        let expected = |amplitude: f64| amplitude / 2f64.sqrt() * centre_gain(f);
        for (lateral, yaw) in [(2.0, 1.6), (2.0, -1.6), (0.2, 4.0)] {
            let result =
                bogie_frame_stability(&sine(lateral), &sine(yaw), b, fs, 80.0, 6800.0, None)
                    .unwrap();
            let worse = lateral + b * yaw.abs();
            assert!(
                (result.worst_rms / expected(worse) - 1.0).abs() < 0.02,
                "L {lateral}, Ψ {yaw}: {} vs {}",
                result.worst_rms,
                expected(worse)
            );
            assert!((result.frequency_hz - f).abs() < 0.05, "{}", result.frequency_hz);
            let centre = bogie_stability(&sine(lateral), fs, 80.0, 6800.0, None).unwrap();
            assert!(result.worst_rms > centre.worst_rms * 1.5, "{result:?} vs {centre:?}");
        }
        let short = sine(1.0)[..19_000].to_vec();
        assert!(matches!(
            bogie_frame_stability(&sine(1.0), &short, b, fs, 80.0, 6800.0, None),
            Err(ComfortError::LengthMismatch { len: 19_000, expected: 20_000, .. })
        ));
    }

    #[test]
    fn short_records_and_bad_inputs_are_errors() {
        let short = vec![0.0; 100];
        assert!(matches!(
            bogie_stability(&short, 1000.0, 80.0, 6800.0, None),
            Err(ComfortError::RecordTooShort { .. })
        ));
        assert!(bogie_stability(&[], 1000.0, 80.0, 6800.0, None).is_err());
        assert!(bogie_stability(&[0.0; 5000], 50.0, 80.0, 6800.0, None).is_err());
    }
}
