//! The discrete algebraic Riccati and Lyapunov equations of the LQG design
//! (`docs/physics.md` §13.2), on nalgebra matrices.
//!
//! No maintained Rust crate solves the DARE on nalgebra (nalgebra has Schur and eigen
//! decompositions, no Riccati solver; the crates that have one bring their own matrix types), so
//! this is the structure-preserving doubling algorithm (SDA) of Chu, Fan, Lin & Wang,
//! *Structure-preserving algorithms for periodic discrete-time algebraic Riccati equations*,
//! Int. J. Control 77 (2004) 767–788: for `X = Q + Aᵀ X (I + G X)⁻¹ A`, `G = B R⁻¹ Bᵀ`,
//!
//! ```text
//! A₀ = A, G₀ = G, H₀ = Q;   W = I + G_k H_k
//! A_{k+1} = A_k W⁻¹ A_k
//! G_{k+1} = G_k + A_k W⁻¹ G_k A_kᵀ
//! H_{k+1} = H_k + A_kᵀ H_k W⁻¹ A_k        → X, quadratically
//! ```
//!
//! (`H_k` is the Riccati recursion started at 0 after `2ᵏ` steps). The solution is put back into
//! the equation: a residual above the tolerance is an error, not a plausible-looking matrix.

use nalgebra::DMatrix;

/// Why an equation could not be solved.
#[derive(Clone, Debug, PartialEq)]
pub enum RiccatiError {
    /// A matrix to invert was singular (e.g. `R` not positive definite).
    Singular(&'static str),
    /// The iteration did not converge, or its residual is too large (the pair is not
    /// stabilisable/detectable, or a Lyapunov matrix not stable).
    NotConverged {
        /// Which equation.
        equation: &'static str,
        /// The relative residual `‖res‖ / ‖X‖` reached.
        residual: f64,
    },
}

impl core::fmt::Display for RiccatiError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::Singular(what) => write!(f, "{what} is singular"),
            Self::NotConverged { equation, residual } => write!(
                f,
                "the {equation} did not converge (relative residual {residual:e}): check that the \
                 design model is stabilisable and detectable with these weights"
            ),
        }
    }
}

impl std::error::Error for RiccatiError {}

/// Doubling steps allowed: each doubles the horizon, so 60 cover `2⁶⁰` ticks.
const MAX_DOUBLINGS: usize = 60;
/// Relative residual accepted.
const TOLERANCE: f64 = 1e-9;

fn symmetric(m: DMatrix<f64>) -> DMatrix<f64> {
    (&m + m.transpose()) * 0.5
}

fn relative(change: f64, size: f64) -> f64 {
    change / size.max(f64::MIN_POSITIVE)
}

/// The stabilising solution `X` of the DARE with cross term
/// `X = Aᵀ X A − (Aᵀ X B + N)(R + Bᵀ X B)⁻¹(Bᵀ X A + Nᵀ) + Q` (the LQR of
/// `Σ xᵀQx + 2xᵀNu + uᵀRu` on `x⁺ = A x + B u`), and its gain `K = (R + BᵀXB)⁻¹(BᵀXA + Nᵀ)`
/// (`u = −K x`). The cross term is removed first (`Ã = A − B R⁻¹ Nᵀ`, `Q̃ = Q − N R⁻¹ Nᵀ`).
pub fn dare(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    n: &DMatrix<f64>,
) -> Result<(DMatrix<f64>, DMatrix<f64>), RiccatiError> {
    let r_inv = r.clone().try_inverse().ok_or(RiccatiError::Singular("R"))?;
    let a_tilde = a - b * &r_inv * n.transpose();
    let q_tilde = symmetric(q - n * &r_inv * n.transpose());
    let g = symmetric(b * &r_inv * b.transpose());
    let x = doubling(a_tilde, g, q_tilde)?;
    let gram = r + b.transpose() * &x * b;
    let k = gram
        .clone()
        .lu()
        .solve(&(b.transpose() * &x * a + n.transpose()))
        .ok_or(RiccatiError::Singular("R + BᵀXB"))?;
    let residual = a.transpose() * &x * a - (a.transpose() * &x * b + n) * &k + q - &x;
    let relative_residual = relative(residual.norm(), x.norm());
    if relative_residual.is_nan() || relative_residual > TOLERANCE {
        return Err(RiccatiError::NotConverged {
            equation: "Riccati equation",
            residual: relative_residual,
        });
    }
    Ok((x, k))
}

/// SDA for `X = H + Aᵀ X (I + G X)⁻¹ A` (module docs).
fn doubling(
    mut a: DMatrix<f64>,
    mut g: DMatrix<f64>,
    mut h: DMatrix<f64>,
) -> Result<DMatrix<f64>, RiccatiError> {
    let identity = DMatrix::<f64>::identity(a.nrows(), a.ncols());
    let mut change = f64::INFINITY;
    for _ in 0..MAX_DOUBLINGS {
        let w = (&identity + &g * &h).lu();
        let w_a = w.solve(&a).ok_or(RiccatiError::Singular("I + G H"))?;
        let w_g = w.solve(&g).ok_or(RiccatiError::Singular("I + G H"))?;
        let h_next = symmetric(&h + a.transpose() * &h * &w_a);
        g = symmetric(&g + &a * w_g * a.transpose());
        a = &a * w_a;
        change = relative((&h_next - &h).norm(), h_next.norm());
        h = h_next;
        if change <= 1e-14 {
            return Ok(h);
        }
    }
    Err(RiccatiError::NotConverged { equation: "doubling iteration", residual: change })
}

/// The steady-state Kalman filter of `x_k = A x_{k−1} + w_{k−1}`, `y_k = C x_k + v_k`
/// (`E wwᵀ = W`, `E vvᵀ = V`, white) with a measurement noise correlated with the process noise
/// of the step before it, `E w_{k−1} v_kᵀ = M` (a sampled accelerometer that reads the disturbance
/// which moved `x_k`; `M = 0` is the usual filter): the a-priori covariance `P` and the
/// measurement-update gain `L = (P Cᵀ + M)(C P Cᵀ + V + C M + Mᵀ Cᵀ)⁻¹`
/// (`x̂ = x̂⁻ + L (y − C x̂⁻)`; D. Simon, *Optimal State Estimation*, Wiley 2006, §7.1).
///
/// Solved as the one-step predictor of the posterior: `x_k` is measured by `y_{k+1} = C A x_k +
/// (C w_k + v_{k+1})`, whose noise is correlated with `w_k` at the same step (`S = W Cᵀ + M`,
/// variance `C W Cᵀ + V + C M + Mᵀ Cᵀ`), so the a-posteriori covariance `P⁺` is the stabilising
/// solution of the dual DARE with that cross term, and `P = A P⁺ Aᵀ + W`.
pub fn kalman(
    a: &DMatrix<f64>,
    c: &DMatrix<f64>,
    w: &DMatrix<f64>,
    v: &DMatrix<f64>,
    m: &DMatrix<f64>,
) -> Result<(DMatrix<f64>, DMatrix<f64>), RiccatiError> {
    let h = c * a;
    let cm = c * m;
    let predictor_noise = symmetric(c * w * c.transpose() + v + &cm + cm.transpose());
    let cross = w * c.transpose() + m;
    let (posterior, _) = dare(&a.transpose(), &h.transpose(), w, &predictor_noise, &cross)?;
    let p = symmetric(a * posterior * a.transpose() + w);
    let innovation = c * &p * c.transpose() + v + &cm + cm.transpose();
    let gain = innovation
        .lu()
        .solve(&(c * &p + m.transpose()))
        .ok_or(RiccatiError::Singular("C P Cᵀ + V + C M + Mᵀ Cᵀ"))?
        .transpose();
    Ok((p, gain))
}

/// The solution of the discrete Lyapunov equation `P = A P Aᵀ + W` (the stationary covariance
/// of `x⁺ = A x + w`, `E wwᵀ = W`) for a stable `A` (spectral radius < 1), by Smith's doubling
/// `P ← P + A_k P A_kᵀ`, `A_k ← A_k²` (`P = Σ Aʲ W Aʲᵀ`, `2ᵏ` terms after `k` steps).
pub fn lyapunov(a: &DMatrix<f64>, w: &DMatrix<f64>) -> Result<DMatrix<f64>, RiccatiError> {
    let mut p = w.clone();
    let mut power = a.clone();
    for _ in 0..MAX_DOUBLINGS {
        let next = symmetric(&p + &power * &p * power.transpose());
        let change = relative((&next - &p).norm(), next.norm());
        p = next;
        power = &power * &power;
        if change <= 1e-15 {
            let residual = relative((a * &p * a.transpose() + w - &p).norm(), p.norm());
            if residual <= TOLERANCE {
                return Ok(p);
            }
            return Err(RiccatiError::NotConverged { equation: "Lyapunov equation", residual });
        }
        if !p.iter().all(|v| v.is_finite()) {
            break;
        }
    }
    Err(RiccatiError::NotConverged { equation: "Lyapunov equation", residual: f64::INFINITY })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scalar(v: f64) -> DMatrix<f64> {
        DMatrix::from_element(1, 1, v)
    }

    /// The scalar DARE `x = a²x − a²b²x²/(r + b²x) + q` is the quadratic
    /// `b² x² + (r − a² r − q b²) x − q r = 0`, whose positive root is the stabilising solution;
    /// an unstable `a` (2) and a stable one (0.5).
    #[test]
    fn scalar_riccati_is_the_positive_root_of_its_quadratic() {
        for (a, b, q, r) in [(2.0, 1.0, 1.0, 1.0), (0.5, 0.3, 2.0, 0.1), (1.0, 2.0, 0.5, 3.0)] {
            let (x, k) = dare(&scalar(a), &scalar(b), &scalar(q), &scalar(r), &scalar(0.0))
                .expect("solvable");
            let (qa, qb, qc) = (b * b, r - a * a * r - q * b * b, -q * r);
            let root = (-qb + (qb * qb - 4.0 * qa * qc).sqrt()) / (2.0 * qa);
            assert!((x[(0, 0)] - root).abs() <= 1e-12 * root, "{} vs {root}", x[(0, 0)]);
            let gain = a * b * root / (r + b * b * root);
            assert!((k[(0, 0)] - gain).abs() <= 1e-12 * gain.abs());
            assert!((a - b * k[(0, 0)]).abs() < 1.0, "closed loop stable");
        }
    }

    /// With a cross term the scalar cost `q x² + 2 n x u + r u²` is `(q − n²/r) x² + r (u +
    /// n x / r)²`: the same DARE on `a − b n / r`, `q − n²/r`, and a gain shifted by `n / r`.
    #[test]
    fn a_cross_term_is_the_shifted_problem() {
        let (a, b, q, r, n) = (1.5, 0.7, 2.0, 0.5, 0.4);
        let (x, k) = dare(&scalar(a), &scalar(b), &scalar(q), &scalar(r), &scalar(n)).unwrap();
        let (x0, k0) = dare(
            &scalar(a - b * n / r),
            &scalar(b),
            &scalar(q - n * n / r),
            &scalar(r),
            &scalar(0.0),
        )
        .unwrap();
        assert!((x[(0, 0)] - x0[(0, 0)]).abs() < 1e-12 * x0[(0, 0)]);
        assert!((k[(0, 0)] - (k0[(0, 0)] + n / r)).abs() < 1e-12);
    }

    /// A lightly damped oscillator sampled at 1 kHz (slow modes: `|λ| ≈ 1 − 10⁻³`): the
    /// Riccati solution satisfies its equation, the closed loop is stable, and the Kalman filter's
    /// error dynamics `(I − L C) A` are stable too.
    #[test]
    fn oscillator_design_has_small_residuals_and_stable_loops() {
        let (w0, zeta, dt) = (std::f64::consts::TAU, 0.02, 1e-3);
        let ac = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -w0 * w0, -2.0 * zeta * w0]);
        let a = (ac * dt).exp();
        let b = DMatrix::from_row_slice(2, 1, &[0.0, dt]);
        let q = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![1.0, 0.1]));
        let (_, k) = dare(&a, &b, &q, &scalar(1e-4), &DMatrix::zeros(2, 1)).unwrap();
        let closed = &a - &b * &k;
        assert!(closed.complex_eigenvalues().iter().all(|l| l.norm() < 1.0));
        let c = DMatrix::from_row_slice(1, 2, &[1.0, 0.0]);
        let (p, l) =
            kalman(&a, &c, &(&b * b.transpose()), &scalar(1e-6), &DMatrix::zeros(2, 1)).unwrap();
        let error = (DMatrix::identity(2, 2) - &l * &c) * &a;
        assert!(error.complex_eigenvalues().iter().all(|l| l.norm() < 1.0));
        let residual = &a * &p * a.transpose()
            - &a * &p
                * c.transpose()
                * (&c * &p * c.transpose() + scalar(1e-6)).try_inverse().unwrap()
                * &c
                * &p
                * a.transpose()
            + &b * b.transpose()
            - &p;
        assert!(residual.norm() <= 1e-9 * p.norm());
    }

    /// A measurement noise correlated with the previous step's process noise (`w = G ξ`,
    /// `v = E ξ + η`: `W = G Gᵀ`, `M = G Eᵀ`, `V = E Eᵀ + R`): the gain and covariance are the
    /// limit of the filter's own recursion run forward from `P = W` (the time-varying filter,
    /// `L_k = (P_k Cᵀ + M)(C P_k Cᵀ + V + C M + Mᵀ Cᵀ)⁻¹`,
    /// `P_{k+1} = A (P_k − L_k (C P_k + Mᵀ)) Aᵀ + W`), which the doubling never iterates; and
    /// the correlation changes the gain (so the test would see it ignored).
    #[test]
    fn correlated_noise_filter_is_the_limit_of_the_filter_recursion() {
        let (w0, zeta, dt) = (std::f64::consts::TAU, 0.05, 0.02);
        let ac = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -w0 * w0, -2.0 * zeta * w0]);
        let a = (ac * dt).exp();
        let g = DMatrix::from_row_slice(2, 2, &[0.0, 0.0, 0.3, 0.1]);
        let e = DMatrix::from_row_slice(2, 2, &[0.0, 0.0, 0.8, -0.2]);
        let r = DMatrix::from_row_slice(2, 2, &[1e-4, 0.0, 0.0, 4e-2]);
        let c = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, -w0 * w0, -2.0 * zeta * w0]);
        let (w, m, v) = (&g * g.transpose(), &g * e.transpose(), &e * e.transpose() + &r);
        let (p, l) = kalman(&a, &c, &w, &v, &m).unwrap();
        let mut pk = w.clone();
        let mut lk = DMatrix::zeros(2, 2);
        for _ in 0..20_000 {
            let innovation =
                &c * &pk * c.transpose() + &v + &c * &m + m.transpose() * c.transpose();
            lk = (&pk * c.transpose() + &m) * innovation.try_inverse().unwrap();
            pk = &a * (&pk - &lk * (&c * &pk + m.transpose())) * a.transpose() + &w;
        }
        assert!((&p - &pk).norm() <= 1e-9 * pk.norm(), "P {p} vs {pk}");
        assert!((&l - &lk).norm() <= 1e-9 * lk.norm(), "L {l} vs {lk}");
        let (_, uncorrelated) = kalman(&a, &c, &w, &v, &DMatrix::zeros(2, 2)).unwrap();
        assert!((&uncorrelated - &l).norm() > 0.05 * l.norm(), "the correlation matters");
    }

    /// The scalar Lyapunov equation `p = a² p + w` is `p = w / (1 − a²)`; an unstable `a` is an
    /// error.
    #[test]
    fn lyapunov_matches_the_scalar_closed_form_and_rejects_unstable() {
        let p = lyapunov(&scalar(0.999), &scalar(2.0)).unwrap();
        let exact = 2.0 / (1.0 - 0.999f64.powi(2));
        assert!((p[(0, 0)] - exact).abs() <= 1e-10 * exact);
        assert!(lyapunov(&scalar(1.01), &scalar(1.0)).is_err());
    }

    /// An unstabilisable pair (an unstable mode the input does not reach) has no stabilising
    /// solution: an error, not a matrix.
    #[test]
    fn unstabilisable_pair_is_an_error() {
        let a = DMatrix::from_row_slice(2, 2, &[1.2, 0.0, 0.0, 0.5]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        let q = DMatrix::identity(2, 2);
        assert!(dare(&a, &b, &q, &scalar(1.0), &DMatrix::zeros(2, 1)).is_err());
    }
}
