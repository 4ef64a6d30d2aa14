//! Time stamps of a measured record: validation and the sample rate they imply.

use crate::error::{ComfortError, check_samples};

/// Largest accepted deviation of one sampling interval from the median interval, relative.
pub const MAX_INTERVAL_DEVIATION: f64 = 0.1;

/// Sample rate `(n − 1)/(t_{n−1} − t_0)`, Hz, of the time stamps `t` (s). Errors if a stamp is
/// not finite, not greater than the one before it, if an interval differs from
/// the median interval by more than 10 % (a gap or a jump), or if there are fewer than two
/// stamps.
pub fn sample_rate_from_time(t: &[f64]) -> Result<f64, ComfortError> {
    check_samples(t)?;
    if t.len() < 2 {
        return Err(ComfortError::RecordTooShort {
            samples: t.len(),
            needed: 2,
            needed_by: "a sample rate from time stamps",
        });
    }
    if let Some(row) = (1..t.len()).find(|&i| t[i] <= t[i - 1]) {
        return Err(ComfortError::NonMonotonicTime { row, previous: t[row - 1], time: t[row] });
    }
    let intervals: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    let mut sorted = intervals.clone();
    sorted.sort_by(f64::total_cmp);
    let median_interval = sorted[sorted.len() / 2];
    if let Some(i) = intervals
        .iter()
        .position(|d| (d - median_interval).abs() > MAX_INTERVAL_DEVIATION * median_interval)
    {
        return Err(ComfortError::NonUniformTime {
            row: i + 1,
            interval: intervals[i],
            median_interval,
        });
    }
    Ok((t.len() - 1) as f64 / (t[t.len() - 1] - t[0]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rate_of_uniform_stamps() {
        let t: Vec<f64> = (0..1001).map(|i| 10.0 + i as f64 * 0.002).collect();
        assert!((sample_rate_from_time(&t).unwrap() - 500.0).abs() < 1e-9);
    }

    #[test]
    fn rejects_bad_stamps() {
        assert_eq!(
            sample_rate_from_time(&[0.0, 0.1, 0.2, 0.2, 0.4]),
            Err(ComfortError::NonMonotonicTime { row: 3, previous: 0.2, time: 0.2 })
        );
        assert!(matches!(
            sample_rate_from_time(&[0.0, 0.1, 0.2, 0.5, 0.6]),
            Err(ComfortError::NonUniformTime { row: 3, .. })
        ));
        assert!(matches!(sample_rate_from_time(&[1.0]), Err(ComfortError::RecordTooShort { .. })));
        assert_eq!(sample_rate_from_time(&[]), Err(ComfortError::EmptyRecord));
    }
}
