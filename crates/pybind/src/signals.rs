//! Signal helpers behind the array API: the velocity-amplitude estimate from a displacement record.

/// Velocity amplitude `vm[n]` (m/s) of a displacement record `x` (m) sampled every `dt` (s).
///
/// `ẋ` and `ẍ` come from second-order finite differences and feed `mr_model::velocity_amplitude`
/// (thesis eq 4.15, `vm = sqrt(max(ẋ² − ẍ x, 0))`):
///
/// ```text
/// interior:  ẋ[n] = (x[n+1] − x[n−1]) / 2dt,   ẍ[n] = (x[n+1] − 2x[n] + x[n−1]) / dt²
/// ends:      ẋ[0] = (−3x[0] + 4x[1] − x[2]) / 2dt (mirrored at the last sample),
///            ẍ[0] = ẍ[1], ẍ[N−1] = ẍ[N−2]
/// ```
///
/// The central differences look one sample ahead, so the estimate is for offline records (a
/// controller estimates `vm` causally). For `x = A sin ωt` the interior estimate is `Aω` to a
/// relative `O((ω dt)²)`. Needs `x.len() ≥ 3` (returns an empty vector otherwise).
pub fn velocity_amplitude_of_record(x: &[f64], dt: f64) -> Vec<f64> {
    let n = x.len();
    if n < 3 {
        return Vec::new();
    }
    let velocity = |k: usize| -> f64 {
        if k == 0 {
            (-3.0 * x[0] + 4.0 * x[1] - x[2]) / (2.0 * dt)
        } else if k == n - 1 {
            (3.0 * x[n - 1] - 4.0 * x[n - 2] + x[n - 3]) / (2.0 * dt)
        } else {
            (x[k + 1] - x[k - 1]) / (2.0 * dt)
        }
    };
    let acceleration = |k: usize| -> f64 {
        let centre = k.clamp(1, n - 2);
        (x[centre + 1] - 2.0 * x[centre] + x[centre - 1]) / (dt * dt)
    };
    (0..n).map(|k| mr_model::velocity_amplitude(x[k], velocity(k), acceleration(k))).collect()
}
