//! Creep-force saturation by friction (`docs/physics.md` §8): Shen, Hedrick & Elkins (1983).
//!
//! The linear (Kalker) tangential force of a wheel `F_lin = (F_x, F_y)` is limited by the
//! friction coefficient `μ` times the normal load `N`: with `u = |F_lin| / (μ N)`,
//!
//! ```text
//! |F| = μ N (u − u²/3 + u³/27)   for u < 3,     |F| = μ N   for u ≥ 3,
//! ```
//!
//! the direction kept: every component (and the spin moment) is multiplied by
//! `s(u) = |F| / |F_lin|` ∈ (0, 1]. The curve leaves the linear law with slope 1, reaches `μN`
//! with zero slope at `u = 3`, and `s` is continuous, so the force is a continuous function of
//! the creepages.

/// The factor `s(u) = (1 − u/3 + u²/27)` for `u < 3`, `1/u` beyond (`u = |F_lin|/(μN)` ≥ 0).
///
/// Both branches are evaluated and one is selected (no jump), so that the plant's four wheelsets
/// are saturated side by side in vector registers.
#[inline(always)]
pub fn shen_hedrick_elkins_factor(u: f64) -> f64 {
    let below = 1.0 - u / 3.0 + u * u / 27.0;
    let beyond = 1.0 / u;
    if u < 3.0 { below } else { beyond }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn saturated_force_is_continuous_monotone_and_bounded() {
        let mut previous = 0.0;
        for i in 0..=600 {
            let u = i as f64 * 0.01;
            let force = u * shen_hedrick_elkins_factor(u); // |F| / (μN)
            assert!(force >= previous - 1e-15, "not monotone at u = {u}");
            assert!(force <= 1.0 + 1e-15, "exceeds μN at u = {u}");
            previous = force;
        }
        assert_eq!(shen_hedrick_elkins_factor(0.0), 1.0);
        // slope 1 at the origin, exactly μN at u = 3 from both sides
        assert!((0.001 * shen_hedrick_elkins_factor(0.001) / 0.001 - 1.0).abs() < 4e-4);
        assert!((3.0 * shen_hedrick_elkins_factor(3.0) - 1.0).abs() < 1e-15);
    }
}
