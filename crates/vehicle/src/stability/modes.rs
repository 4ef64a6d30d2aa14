//! Eigenvalues and eigenvectors of a system matrix as named modes.

use nalgebra::{Complex, DMatrix, DVector};
use serde::Serialize;

/// One mode `x ∝ v e^{λt}` of `ẋ = A x` (one of each complex-conjugate pair).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Mode {
    /// Real part of the eigenvalue, 1/s (> 0: growing).
    pub real: f64,
    /// Imaginary part, rad/s (≥ 0).
    pub imaginary: f64,
    /// Frequency `Im λ / 2π`, Hz.
    pub frequency_hz: f64,
    /// Damping ratio `ζ = −Re λ / |λ|` (1 / −1 for a real decaying / growing mode).
    pub damping_ratio: f64,
    /// The DOFs that dominate the eigenvector (position components of at least 30 % of the
    /// largest), largest first.
    pub dominant: Vec<&'static str>,
}

/// The modes of `a` with `names[i]` the name of position component `i` (`names.len()` ≤ the
/// state length; the remaining components, velocities and internal states, are not named),
/// sorted by damping ratio, least damped first.
pub fn modes(a: &DMatrix<f64>, names: &[&'static str]) -> Vec<Mode> {
    let eigenvalues = eigenvalues_least_damped_first(a);
    named_modes(a, &eigenvalues, names)
}

/// The eigenvalues of `a` with `Im λ ≥ 0` (one of each complex-conjugate pair, and the real
/// ones), sorted by damping ratio `−Re λ / |λ|`, least damped first (the order of [`modes`]).
pub(super) fn eigenvalues_least_damped_first(a: &DMatrix<f64>) -> Vec<Complex<f64>> {
    let mut eigenvalues: Vec<Complex<f64>> =
        a.complex_eigenvalues().iter().copied().filter(|l| l.im >= 0.0).collect();
    eigenvalues.sort_by(|x, y| damping_ratio(*x).total_cmp(&damping_ratio(*y)));
    eigenvalues
}

/// The modes of `a` for some of its `eigenvalues` (in their order), named by `names` as in
/// [`modes`]: one eigenvector (inverse iteration, a complex LU of `a`) per eigenvalue, so a
/// caller that reports only the least-damped few pays for those few.
pub(super) fn named_modes(
    a: &DMatrix<f64>,
    eigenvalues: &[Complex<f64>],
    names: &[&'static str],
) -> Vec<Mode> {
    let n = a.nrows();
    let complex_a = a.map(|x| Complex::new(x, 0.0));
    eigenvalues
        .iter()
        .map(|&lambda| {
            let vector = eigenvector(&complex_a, lambda, n);
            let magnitudes: Vec<f64> =
                names.iter().enumerate().map(|(i, _)| vector[i].norm()).collect();
            let largest = magnitudes.iter().cloned().fold(0.0, f64::max);
            let mut order: Vec<usize> = (0..names.len()).collect();
            order.sort_by(|&i, &j| magnitudes[j].total_cmp(&magnitudes[i]));
            let dominant = order
                .into_iter()
                .filter(|&i| largest > 0.0 && magnitudes[i] >= 0.3 * largest)
                .map(|i| names[i])
                .collect();
            Mode {
                real: lambda.re,
                imaginary: lambda.im,
                frequency_hz: lambda.im / core::f64::consts::TAU,
                damping_ratio: damping_ratio(lambda),
                dominant,
            }
        })
        .collect()
}

/// `ζ = −Re λ / |λ|` (0 for λ = 0).
fn damping_ratio(lambda: Complex<f64>) -> f64 {
    let modulus = lambda.norm();
    if modulus > 0.0 { -lambda.re / modulus } else { 0.0 }
}

/// The largest real part of the eigenvalues of `a`, 1/s.
pub fn spectral_abscissa(a: &DMatrix<f64>) -> f64 {
    largest_real_part(a.complex_eigenvalues().as_slice())
}

/// The largest real part of `eigenvalues`, 1/s (−∞ for none).
pub(super) fn largest_real_part(eigenvalues: &[Complex<f64>]) -> f64 {
    eigenvalues.iter().map(|l| l.re).fold(f64::NEG_INFINITY, f64::max)
}

/// The eigenvector of `a` for `lambda` by two steps of inverse iteration with a slightly shifted
/// `lambda`, normalised to unit length.
fn eigenvector(a: &DMatrix<Complex<f64>>, lambda: Complex<f64>, n: usize) -> DVector<Complex<f64>> {
    let shift = lambda + Complex::new(1e-9 * (1.0 + lambda.norm()), 1e-9 * (1.0 + lambda.norm()));
    let shifted = a - DMatrix::from_diagonal_element(n, n, shift);
    let lu = shifted.lu();
    let mut v = DVector::from_element(n, Complex::new(1.0, 0.0));
    for _ in 0..2 {
        match lu.solve(&v) {
            Some(next) => {
                let norm = next.norm();
                if !(norm.is_finite() && norm > 0.0) {
                    break;
                }
                v = next / Complex::new(norm, 0.0);
            }
            None => break,
        }
    }
    v
}
