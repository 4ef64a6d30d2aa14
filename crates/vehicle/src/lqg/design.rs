//! The offline LQG design (`docs/physics.md` §13): the reduced-order design model from the
//! 15-DOF plant (optionally truncated further to a subset of its DOFs, §13.6), its
//! zero-order-hold discretisation, the LQR and Kalman Riccati solutions, and the controller
//! crate's [`LqgGains`].

use controller::{LQG_INPUTS, LQG_MEASUREMENTS, LQG_STATES, LqgGains};
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use super::riccati::{RiccatiError, dare, kalman};
use crate::lateral::{
    DOFS, LateralParams, LateralState, LateralVehicle, STATE_LEN, SecondaryLateralDampers, dof,
};
use crate::validate::ParamError;

/// Degrees of freedom of the design model: the car body and the two trucks, in [`dof`] order
/// (`y_c, φ_c, θ_c, y_t1, φ_t1, y_t2, φ_t2` are the first seven DOFs of the 15-DOF model).
pub const DESIGN_DOFS: usize = LQG_STATES / 2;

/// A subset of the design model's [`DESIGN_DOFS`] degrees of freedom (plain DOF truncation,
/// `docs/physics.md` §13.6): a dropped DOF is held at zero, as the wheelsets are, so its rows
/// and columns leave `A`, `B`, `G` and the outputs. The design on such a subset is embedded in
/// the controller's [`LQG_STATES`]-state arrays with the dropped states decoupled (zero rows of
/// `Φ − I`, `Γ`, `L`, zero columns of `C`, `K`): started at 0 they stay exactly 0, and the tick
/// costs what the full-order one does (a firmware of the reduced order would shrink
/// `LQG_STATES` instead).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DesignDofs {
    kept: [bool; DESIGN_DOFS],
}

impl DesignDofs {
    /// All seven DOFs: the default design (order [`LQG_STATES`]).
    pub const ALL: Self = Self { kept: [true; DESIGN_DOFS] };

    /// The DOFs named by their [`dof`] indices (each once, each < [`DESIGN_DOFS`]). The body
    /// lateral and both truck laterals are required: the track reaches the design model only
    /// through the truck laterals (`G`), and the LQR cost reads the body; without them the
    /// filter would see no process noise and stop correcting. Errors name `lqg.design_dofs`.
    pub fn new(dofs: &[usize]) -> Result<Self, LqgError> {
        let invalid = |value: usize, requirement| LqgError::Invalid {
            field: "lqg.design_dofs",
            value: value as f64,
            requirement,
        };
        let mut kept = [false; DESIGN_DOFS];
        for &i in dofs {
            if i >= DESIGN_DOFS {
                return Err(invalid(i, "a body or truck DOF index (0 … 6)"));
            }
            if kept[i] {
                return Err(invalid(i, "named once"));
            }
            kept[i] = true;
        }
        for required in [dof::BODY_LATERAL, dof::TRUCK_LATERAL[0], dof::TRUCK_LATERAL[1]] {
            if !kept[required] {
                return Err(invalid(
                    required,
                    "among the DOFs (the body lateral and both truck laterals are required)",
                ));
            }
        }
        Ok(Self { kept })
    }

    /// The kept DOFs' [`dof`] indices, ascending.
    pub fn dofs(&self) -> Vec<usize> {
        (0..DESIGN_DOFS).filter(|&i| self.kept[i]).collect()
    }

    /// The design's order (states): twice the number of kept DOFs.
    pub fn order(&self) -> usize {
        2 * self.kept.iter().filter(|&&kept| kept).count()
    }

    /// The indices of the kept states among the [`LQG_STATES`] full-order ones (positions, then
    /// velocities): the reduced design's state `j` is the full-order state `states()[j]`.
    pub fn states(&self) -> Vec<usize> {
        let dofs = self.dofs();
        dofs.iter().copied().chain(dofs.iter().map(|i| DESIGN_DOFS + i)).collect()
    }
}

impl Default for DesignDofs {
    fn default() -> Self {
        Self::ALL
    }
}

/// The design-model state of a 15-DOF state: the body and truck positions, then their
/// velocities (the wheelsets are left out: `docs/physics.md` §13.1).
pub fn design_state(state: &LateralState) -> [f64; LQG_STATES] {
    core::array::from_fn(|i| {
        if i < DESIGN_DOFS { state.position(i) } else { state.velocity(i - DESIGN_DOFS) }
    })
}

/// The weights of the LQR cost and the noise model of the Kalman filter, each as the size of
/// the quantity it normalises (Bryson's rule: a weight `1/s²` for an acceptable size `s`).
///
/// Cost per tick: `Σ_floor (a/a₀)² + Σ_truck (Δ/Δ₀)² + Σ_truck (u/u₀)²` with the floor lateral
/// accelerations over the trucks `a = ÿ_c ± l φ̈_c`, the damper strokes `Δ` and the truck forces
/// `u` (the pair's sum). Noise: each wheelset's lateral displacement white with deviation `σ_w`
/// per tick (the rails it follows, through the primary suspension), the mean of each truck's two
/// LVDTs with `σ_Δ / √2`, of its two body accelerometers with `σ_a / √2` and of its two bogie
/// accelerometers with `σ_b / √2` (`docs/physics.md` §13.2).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LqgWeights {
    /// Acceptable floor lateral acceleration `a₀`, m/s² (default 0.1 m/s²).
    pub acceleration_m_s2: f64,
    /// Acceptable damper stroke `Δ₀`, m (default 0.02 m).
    pub stroke_m: f64,
    /// Acceptable truck force `u₀` (both dampers of a truck), N (default 4 kN): the
    /// control-effort weight.
    pub truck_force_n: f64,
    /// Wheelset lateral displacement noise `σ_w` per tick, m (default 1 mm).
    pub wheelset_displacement_m: f64,
    /// LVDT noise `σ_Δ`, m (default 0.1 mm).
    pub displacement_noise_m: f64,
    /// Body accelerometer noise `σ_a`, m/s² (default 0.05 m/s²).
    pub acceleration_noise_m_s2: f64,
    /// Bogie (truck-frame) accelerometer noise `σ_b`, m/s² (default 0.1 m/s²: a wider-range
    /// sensor than the body's, `docs/physics.md` §13.2).
    pub bogie_acceleration_noise_m_s2: f64,
}

impl Default for LqgWeights {
    fn default() -> Self {
        Self {
            acceleration_m_s2: 0.1,
            stroke_m: 0.02,
            truck_force_n: 4e3,
            wheelset_displacement_m: 1e-3,
            displacement_noise_m: 1e-4,
            acceleration_noise_m_s2: 0.05,
            bogie_acceleration_noise_m_s2: 0.1,
        }
    }
}

impl LqgWeights {
    /// Checks that every size is finite and > 0 (errors name `lqg.<field>`).
    pub fn validate(&self) -> Result<(), LqgError> {
        for (field, value) in [
            ("lqg.acceleration_m_s2", self.acceleration_m_s2),
            ("lqg.stroke_m", self.stroke_m),
            ("lqg.truck_force_n", self.truck_force_n),
            ("lqg.wheelset_displacement_m", self.wheelset_displacement_m),
            ("lqg.displacement_noise_m", self.displacement_noise_m),
            ("lqg.acceleration_noise_m_s2", self.acceleration_noise_m_s2),
            ("lqg.bogie_acceleration_noise_m_s2", self.bogie_acceleration_noise_m_s2),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(LqgError::Invalid { field, value, requirement: "finite and > 0" });
            }
        }
        Ok(())
    }
}

/// Why a design failed.
#[derive(Clone, Debug, PartialEq)]
pub enum LqgError {
    /// A weight or the tick is out of range.
    Invalid {
        /// The field.
        field: &'static str,
        /// Its value.
        value: f64,
        /// What it must be.
        requirement: &'static str,
    },
    /// The vehicle parameters.
    Plant(ParamError),
    /// A Riccati equation.
    Riccati(RiccatiError),
}

impl core::fmt::Display for LqgError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::Invalid { field, value, requirement } => {
                write!(f, "LQG design `{field}` = {value} must be {requirement}")
            }
            Self::Plant(e) => write!(f, "{e}"),
            Self::Riccati(e) => write!(f, "LQG design: {e}"),
        }
    }
}

impl std::error::Error for LqgError {}

impl From<RiccatiError> for LqgError {
    fn from(e: RiccatiError) -> Self {
        Self::Riccati(e)
    }
}

/// The continuous design model `ẋ = A x + B u + G w` with the outputs the design reads, all
/// linear maps of `(x, u)` taken from the 15-DOF plant's own equations (wheelset states 0). `n`
/// states: [`LQG_STATES`], or twice the kept DOFs of a [`DesignModel::truncated`] one.
#[derive(Clone, Debug, PartialEq)]
pub struct DesignModel {
    /// `A`, n × n, 1/s.
    pub a: DMatrix<f64>,
    /// `B`, n × 2: per truck force (both dampers), state rate per N.
    pub b: DMatrix<f64>,
    /// `G`, n × 4: per wheelset lateral displacement `y_wj`, state rate per m.
    pub disturbance: DMatrix<f64>,
    /// Damper strokes `[Δ_l, Δ_t] = C_Δ x`, 2 × n.
    pub stroke: DMatrix<f64>,
    /// Body accelerations at the secondary suspension `[a_l, a_t] = C_a x + D_a u`.
    pub body_acceleration: (DMatrix<f64>, DMatrix<f64>),
    /// Truck (frame) lateral accelerations `[ÿ_t1, ÿ_t2] = C_b x + D_b u + G_b y_w`: the rows of
    /// `A`, `B` and `G` of the truck lateral velocities (the wheelsets reach the trucks directly,
    /// through the primary suspension).
    pub truck_acceleration: (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>),
    /// Floor lateral accelerations over the trucks `ÿ_c ± l φ̈_c = C_f x + D_f u`.
    pub floor_acceleration: (DMatrix<f64>, DMatrix<f64>),
}

/// The matrix of a linear map `f: ℝⁿ → ℝᵐ` (with `f(0) = 0`) from its unit-vector images.
fn linear_map(n: usize, m: usize, f: impl Fn(&[f64]) -> Vec<f64>) -> DMatrix<f64> {
    let mut matrix = DMatrix::zeros(m, n);
    let mut e = vec![0.0; n];
    for j in 0..n {
        e[j] = 1.0;
        let column = f(&e);
        e[j] = 0.0;
        for i in 0..m {
            matrix[(i, j)] = column[i];
        }
    }
    matrix
}

impl DesignModel {
    /// The body and trucks of `params`' 15-DOF vehicle without the hydraulic lateral dampers
    /// (the MR dampers replace them) and with the wheelsets held on the track centre line.
    pub fn new(params: &LateralParams) -> Result<Self, LqgError> {
        let vehicle = LateralVehicle::new(*params, SecondaryLateralDampers::External)
            .map_err(LqgError::Plant)?;
        let full = |x: &[f64]| {
            let mut state = LateralState::default();
            for i in 0..DESIGN_DOFS {
                state.set_position(i, x[i]);
                state.set_velocity(i, x[DESIGN_DOFS + i]);
            }
            state
        };
        let reduced = |dx: &[f64; STATE_LEN]| -> Vec<f64> {
            (0..LQG_STATES)
                .map(|i| if i < DESIGN_DOFS { dx[i] } else { dx[DOFS + i - DESIGN_DOFS] })
                .collect()
        };
        let rails = [[0.0; 2]; 4];
        let truck_forces = |u: &[f64]| [u[0] / 2.0, u[0] / 2.0, u[1] / 2.0, u[1] / 2.0];
        // ẋ of (x, u) and the accelerations' body-point combinations.
        let derivative =
            |x: &[f64], u: &[f64]| vehicle.state_derivative(&full(x), &rails, &truck_forces(u));
        let a = linear_map(LQG_STATES, LQG_STATES, |x| reduced(&derivative(x, &[0.0; 2])));
        let b = linear_map(LQG_INPUTS, LQG_STATES, |u| reduced(&derivative(&[0.0; LQG_STATES], u)));
        let disturbance = linear_map(4, LQG_STATES, |y| {
            let mut state = LateralState::default();
            for (&index, &y) in dof::WHEELSET_LATERAL.iter().zip(y) {
                state.set_position(index, y);
            }
            reduced(&vehicle.state_derivative(&state, &rails, &[0.0; 4]))
        });
        let stroke = linear_map(LQG_STATES, 2, |x| {
            vehicle.secondary_kinematics(&full(x)).displacement.to_vec()
        });
        // The body point's acceleration: the kinematics' body velocity of a state whose
        // velocities are the accelerations (the floor point: with the roll term left out).
        let body_point = |x: &[f64], u: &[f64], roll: bool| {
            let dx = derivative(x, u);
            let mut rates = LateralState::default();
            for i in 0..DOFS {
                rates.set_velocity(i, dx[DOFS + i]);
            }
            if !roll {
                rates.set_velocity(dof::BODY_ROLL, 0.0);
            }
            vehicle.secondary_kinematics(&rates).body_velocity.to_vec()
        };
        let zero_x = [0.0; LQG_STATES];
        let zero_u = [0.0; LQG_INPUTS];
        let body_acceleration = (
            linear_map(LQG_STATES, 2, |x| body_point(x, &zero_u, true)),
            linear_map(LQG_INPUTS, 2, |u| body_point(&zero_x, u, true)),
        );
        let floor_acceleration = (
            linear_map(LQG_STATES, 2, |x| body_point(x, &zero_u, false)),
            linear_map(LQG_INPUTS, 2, |u| body_point(&zero_x, u, false)),
        );
        let truck_rows =
            |m: &DMatrix<f64>| m.select_rows(dof::TRUCK_LATERAL.map(|i| DESIGN_DOFS + i).iter());
        let truck_acceleration = (truck_rows(&a), truck_rows(&b), truck_rows(&disturbance));
        Ok(Self {
            a,
            b,
            disturbance,
            stroke,
            body_acceleration,
            truck_acceleration,
            floor_acceleration,
        })
    }

    /// The model with only the DOFs `dofs` (plain truncation, `docs/physics.md` §13.6): the
    /// kept states' rows and columns of `A`, their rows of `B` and `G`, their columns of the
    /// output maps (the dropped DOFs held at zero; the outputs' input and wheelset terms are
    /// unchanged). [`DesignDofs::ALL`] gives the model itself.
    pub fn truncated(&self, dofs: &DesignDofs) -> Self {
        let states = dofs.states();
        let rows = |m: &DMatrix<f64>| m.select_rows(states.iter());
        let columns = |m: &DMatrix<f64>| m.select_columns(states.iter());
        let (ca, da) = &self.body_acceleration;
        let (cb, db, gb) = &self.truck_acceleration;
        let (cf, df) = &self.floor_acceleration;
        Self {
            a: columns(&rows(&self.a)),
            b: rows(&self.b),
            disturbance: rows(&self.disturbance),
            stroke: columns(&self.stroke),
            body_acceleration: (columns(ca), da.clone()),
            truck_acceleration: (columns(cb), db.clone(), gb.clone()),
            floor_acceleration: (columns(cf), df.clone()),
        }
    }

    /// The zero-order-hold discretisation over `dt` (s): `Φ = e^{A Δt}`, `Γ = ∫₀^Δt e^{A s} ds B`
    /// and the same for `G` (the exponential of the block matrix `[[A, B, G], [0, 0, 0]] Δt`).
    pub fn discretise(&self, dt: f64) -> Discrete {
        let (n, p, w) = (self.a.nrows(), LQG_INPUTS, self.disturbance.ncols());
        let mut block = DMatrix::zeros(n + p + w, n + p + w);
        block.view_mut((0, 0), (n, n)).copy_from(&self.a);
        block.view_mut((0, n), (n, p)).copy_from(&self.b);
        block.view_mut((0, n + p), (n, w)).copy_from(&self.disturbance);
        let e = (block * dt).exp();
        Discrete {
            dt,
            transition: e.view((0, 0), (n, n)).into_owned(),
            input: e.view((0, n), (n, p)).into_owned(),
            disturbance: e.view((0, n + p), (n, w)).into_owned(),
        }
    }
}

/// The design model over one tick: `x_{k+1} = Φ x_k + Γ u_k + Γ_w w_k`.
#[derive(Clone, Debug, PartialEq)]
pub struct Discrete {
    /// The tick, s.
    pub dt: f64,
    /// `Φ`.
    pub transition: DMatrix<f64>,
    /// `Γ`.
    pub input: DMatrix<f64>,
    /// `Γ_w`.
    pub disturbance: DMatrix<f64>,
}

/// A finished design: the controller's gains and what they came from (the model, its
/// discretisation and the Riccati solutions in the design's own `n` states, [`DesignDofs`]).
#[derive(Clone, Debug, PartialEq)]
pub struct LqgDesign {
    /// The gains for the controller's [`controller::LawConfig::Lqg`] ([`LQG_STATES`] states; a
    /// reduced design's dropped states decoupled, [`DesignDofs`]).
    pub gains: LqgGains<f64>,
    /// The kept DOFs.
    pub dofs: DesignDofs,
    /// The continuous design model.
    pub model: DesignModel,
    /// Its discretisation.
    pub discrete: Discrete,
    /// The LQR Riccati solution `X` (cost-to-go `xᵀ X x`).
    pub control_riccati: DMatrix<f64>,
    /// The Kalman filter's a-priori error covariance `P`.
    pub filter_riccati: DMatrix<f64>,
    /// The process-noise covariance per tick `Γ_w σ_w² Γ_wᵀ`.
    pub process_noise: DMatrix<f64>,
    /// The measurement-noise covariance `V` (the sensors' and the last tick's wheelset
    /// displacements' share of the accelerometer rows, `docs/physics.md` §13.2).
    pub measurement_noise: DMatrix<f64>,
    /// The correlation `M = E w_{k−1} v_kᵀ` of the process noise that moved `x_k` and the
    /// measurement noise of tick `k`.
    pub noise_correlation: DMatrix<f64>,
}

/// The controller's array of `m`, its design-state rows (`state_rows`) and columns
/// (`state_columns`) placed at the full-order states `states` and the others zero.
fn embed<const R: usize, const C: usize>(
    m: &DMatrix<f64>,
    states: &[usize],
    state_rows: bool,
    state_columns: bool,
) -> [[f64; C]; R] {
    let mut out = [[0.0; C]; R];
    for i in 0..m.nrows() {
        for j in 0..m.ncols() {
            let row = if state_rows { states[i] } else { i };
            let column = if state_columns { states[j] } else { j };
            out[row][column] = m[(i, j)];
        }
    }
    out
}

/// The LQG design for the vehicle `params`, the controller tick `dt` (s) and `weights`
/// (`docs/physics.md` §13.2), on all seven design DOFs.
pub fn design(
    params: &LateralParams,
    dt: f64,
    weights: &LqgWeights,
) -> Result<LqgDesign, LqgError> {
    design_on(params, dt, weights, &DesignDofs::ALL)
}

/// [`design`] on the design model truncated to `dofs` (`docs/physics.md` §13.6), embedded in
/// the controller's arrays with the dropped states decoupled.
pub fn design_on(
    params: &LateralParams,
    dt: f64,
    weights: &LqgWeights,
    dofs: &DesignDofs,
) -> Result<LqgDesign, LqgError> {
    weights.validate()?;
    if !(dt.is_finite() && dt > 0.0) {
        return Err(LqgError::Invalid { field: "dt", value: dt, requirement: "finite and > 0 s" });
    }
    let model = DesignModel::new(params)?.truncated(dofs);
    let order = model.a.nrows();
    let discrete = model.discretise(dt);
    let (phi, gamma) = (&discrete.transition, &discrete.input);

    // LQR: z = [floor accelerations; strokes] = C_z x + D_z u, cost zᵀ W_z z + uᵀ W_u u.
    let (cf, df) = &model.floor_acceleration;
    let mut cz = DMatrix::zeros(4, order);
    cz.view_mut((0, 0), (2, order)).copy_from(cf);
    cz.view_mut((2, 0), (2, order)).copy_from(&model.stroke);
    let mut dz = DMatrix::zeros(4, LQG_INPUTS);
    dz.view_mut((0, 0), (2, LQG_INPUTS)).copy_from(df);
    let wz = DMatrix::from_diagonal(&DVector::from_vec(vec![
        weights.acceleration_m_s2.powi(-2),
        weights.acceleration_m_s2.powi(-2),
        weights.stroke_m.powi(-2),
        weights.stroke_m.powi(-2),
    ]));
    let wu = DMatrix::<f64>::identity(LQG_INPUTS, LQG_INPUTS) * weights.truck_force_n.powi(-2);
    let q = cz.transpose() * &wz * &cz;
    let n = cz.transpose() * &wz * &dz;
    let r = dz.transpose() * &wz * &dz + wu;
    let (control_riccati, k) = dare(phi, gamma, &q, &r, &n)?;

    // Kalman filter. The accelerometers (body, then truck) read the previous tick,
    // C x_{k−1} + D u_{k−1} + G w_{k−1} with x_{k−1} = Φ⁻¹ (x_k − Γ u_{k−1} − Γ_w w_{k−1}):
    // C Φ⁻¹ x_k + (D − C Φ⁻¹ Γ) u_{k−1} + (G − C Φ⁻¹ Γ_w) w_{k−1}, the last term a measurement
    // noise correlated with the process noise Γ_w w_{k−1} that moved x_k.
    let phi_inverse = phi.clone().try_inverse().ok_or(RiccatiError::Singular("Φ"))?;
    let gw = &discrete.disturbance;
    let (ca, da) = &model.body_acceleration;
    let (cb, db, gb) = &model.truck_acceleration;
    let mut c = DMatrix::zeros(LQG_MEASUREMENTS, order);
    let mut d = DMatrix::zeros(LQG_MEASUREMENTS, LQG_INPUTS);
    let mut e = DMatrix::zeros(LQG_MEASUREMENTS, gw.ncols());
    c.view_mut((0, 0), (2, order)).copy_from(&model.stroke);
    for (row, (cs, ds, gs)) in [(2, (ca, da, None)), (4, (cb, db, Some(gb)))] {
        let delayed = cs * &phi_inverse;
        c.view_mut((row, 0), (2, order)).copy_from(&delayed);
        d.view_mut((row, 0), (2, LQG_INPUTS)).copy_from(&(ds - &delayed * gamma));
        let direct = gs.cloned().unwrap_or_else(|| DMatrix::zeros(2, gw.ncols()));
        e.view_mut((row, 0), (2, gw.ncols())).copy_from(&(direct - &delayed * gw));
    }
    let pair = |sigma: f64| sigma * sigma / 2.0;
    let sensors = DMatrix::from_diagonal(&DVector::from_vec(vec![
        pair(weights.displacement_noise_m),
        pair(weights.displacement_noise_m),
        pair(weights.acceleration_noise_m_s2),
        pair(weights.acceleration_noise_m_s2),
        pair(weights.bogie_acceleration_noise_m_s2),
        pair(weights.bogie_acceleration_noise_m_s2),
    ]));
    let wheelsets = weights.wheelset_displacement_m.powi(2);
    let process_noise = gw * gw.transpose() * wheelsets;
    let measurement_noise = sensors + &e * e.transpose() * wheelsets;
    let noise_correlation = gw * e.transpose() * wheelsets;
    let (filter_riccati, l) =
        kalman(phi, &c, &process_noise, &measurement_noise, &noise_correlation)?;

    let increment = phi - DMatrix::<f64>::identity(order, order);
    let states = dofs.states();
    let gains = LqgGains {
        dt,
        transition_increment: embed(&increment, &states, true, true),
        input: embed(gamma, &states, true, false),
        measurement: embed(&c, &states, false, true),
        feedthrough: embed(&d, &states, false, false),
        kalman_gain: embed(&l, &states, true, false),
        feedback: embed(&k, &states, false, true),
    };
    Ok(LqgDesign {
        gains,
        dofs: *dofs,
        model,
        discrete,
        control_riccati,
        filter_riccati,
        process_noise,
        measurement_noise,
        noise_correlation,
    })
}
