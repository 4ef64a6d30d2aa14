//! The clipped-optimal LQG (`docs/physics.md` §13): the offline design and the controller's
//! no_std estimator against independent truths — the design model integrated by RK4 (not by the
//! matrix exponential the design discretises with), the Lyapunov equation's stationary
//! covariance against a long seeded run, and the f32 tick against the f64 one.

use controller::{
    Controller, ControllerConfig, Frame, LQG_INPUTS, LQG_MEASUREMENTS, LQG_STATES, LawConfig,
    LqgEstimator,
};
use nalgebra::DMatrix;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use vehicle::lateral::{
    LateralParams, LateralState, LateralVehicle, SecondaryLateralDampers, StageRails, dof,
};
use vehicle::lqg::{
    DESIGN_DOFS, DesignDofs, DesignModel, LqgDesign, LqgError, LqgWeights, design, design_on,
    kalman, lyapunov,
};

mod common;

const DT: f64 = 1e-3;

/// FNV-1a of every gain's f64 bits (little-endian), in the field order of `LqgGains`.
fn gains_hash(g: &controller::LqgGains<f64>) -> u64 {
    let mut bytes = g.dt.to_le_bytes().to_vec();
    let mut push = |rows: &mut dyn Iterator<Item = &f64>| {
        for v in rows {
            bytes.extend_from_slice(&v.to_le_bytes());
        }
    };
    push(&mut g.transition_increment.iter().flatten());
    push(&mut g.input.iter().flatten());
    push(&mut g.measurement.iter().flatten());
    push(&mut g.feedthrough.iter().flatten());
    push(&mut g.kalman_gain.iter().flatten());
    push(&mut g.feedback.iter().flatten());
    common::fnv1a(&bytes)
}

/// The default design's gains bit for bit as `design` gave them before the reduced-order
/// designs (hash taken at commit 74b7bf8): the order-14 design through the truncation path
/// (`design`, and `design_on` with the seven DOFs named) is today's design.
#[test]
fn the_default_design_is_pinned_bit_for_bit() {
    const BEFORE: u64 = 0x43bf_5c80_1773_ed0c;
    assert_eq!(gains_hash(&default_design().gains), BEFORE);
    let seven = DesignDofs::new(&[6, 5, 4, 3, 2, 1, 0]).unwrap();
    assert_eq!(seven, DesignDofs::ALL);
    let named = design_on(&LateralParams::default(), DT, &LqgWeights::default(), &seven).unwrap();
    assert_eq!(gains_hash(&named.gains), BEFORE);
}

/// The design without the truck yaws (order 10): the full-order states it drops, by index.
const TRUCK_YAW_STATES: [usize; 4] = [4, 6, 11, 13];
/// … and the ones it keeps, in the reduced design's order (positions, then velocities).
const WITHOUT_TRUCK_YAWS: [usize; 10] = [0, 1, 2, 3, 5, 7, 8, 9, 10, 12];

fn without_truck_yaws() -> LqgDesign {
    let dofs = DesignDofs::new(&[0, 1, 2, 3, 5]).unwrap();
    assert_eq!(dofs.order(), 10);
    design_on(&LateralParams::default(), DT, &LqgWeights::default(), &dofs).unwrap()
}

/// A DOF set out of range, named twice or without a DOF the track or the cost needs is refused
/// with the field and the value.
#[test]
fn a_bad_dof_set_is_refused_naming_the_field() {
    for (dofs, value, requirement) in [
        (vec![0, 1, 3, 5, 7], 7.0, "0 … 6"),
        (vec![0, 3, 3, 5], 3.0, "once"),
        (vec![0, 1, 2], 3.0, "truck laterals"),
        (vec![1, 3, 5], 0.0, "body lateral"),
    ] {
        match DesignDofs::new(&dofs) {
            Err(e @ LqgError::Invalid { field: "lqg.design_dofs", .. }) => {
                let LqgError::Invalid { value: v, .. } = e else { unreachable!() };
                assert_eq!(v, value, "{dofs:?}");
                let message = e.to_string();
                assert!(message.contains("lqg.design_dofs"), "{message}");
                assert!(message.contains(requirement), "{message}");
            }
            other => panic!("{dofs:?}: {other:?}"),
        }
    }
}

/// The order-10 design in the controller's 14-state tick: fed measurements and forces that
/// excite every state, the estimate's truck-yaw states stay exactly 0 (their rows of `Φ − I`,
/// `Γ`, `L` are 0, and no other row reads them) while the kept states move, and the LQR
/// demand does not read them (zero columns of `K`).
#[test]
fn a_reduced_design_s_dropped_states_stay_exactly_zero_in_the_tick() {
    let gains = without_truck_yaws().gains;
    let mut estimator = LqgEstimator::<f64>::default();
    let mut moved = [0.0f64; LQG_STATES];
    for k in 0..5_000 {
        let t = k as f64 * DT;
        let y = [
            0.004 * (6.0 * t).sin(),
            0.003 * (5.0 * t + 1.0).sin(),
            0.3 * (6.0 * t).cos() + 0.1 * (50.0 * t).sin(),
            0.2 * (5.0 * t).cos(),
            2.0 * (7.0 * t).cos() + 1.5 * (70.0 * t).sin(),
            -1.5 * (9.0 * t).sin(),
        ];
        estimator.update(&gains, &y.map(Some));
        estimator.hold([800.0 * (6.0 * t).cos(), -600.0 * (5.0 * t).sin()]);
        for (m, x) in moved.iter_mut().zip(estimator.estimate()) {
            *m = m.max(x.abs());
        }
        for i in TRUCK_YAW_STATES {
            assert_eq!(estimator.estimate()[i], 0.0, "state {i} at tick {k}");
        }
    }
    for i in WITHOUT_TRUCK_YAWS {
        assert!(moved[i] > 0.0, "kept state {i} never moved");
    }
    let mut x = [1.0; LQG_STATES];
    let demand = gains.demand(&x);
    for i in TRUCK_YAW_STATES {
        x[i] = 1e3;
    }
    assert_eq!(gains.demand(&x), demand);
}

fn default_design() -> LqgDesign {
    design(&LateralParams::default(), DT, &LqgWeights::default()).expect("the default design")
}

type State = [f64; LQG_STATES];

fn mul(m: &DMatrix<f64>, x: &[f64]) -> Vec<f64> {
    (0..m.nrows()).map(|i| (0..m.ncols()).map(|j| m[(i, j)] * x[j]).sum()).collect()
}

/// The design model's `A`, `B`, `G` as plain arrays (the integration loop runs unoptimised in a
/// test build).
struct Plant {
    a: [[f64; LQG_STATES]; LQG_STATES],
    b: DMatrix<f64>,
    g: DMatrix<f64>,
}

impl Plant {
    fn new(model: &DesignModel) -> Self {
        let a = core::array::from_fn(|i| core::array::from_fn(|j| model.a[(i, j)]));
        Self { a, b: model.b.clone(), g: model.disturbance.clone() }
    }

    /// `ẋ = A x + B u + G w` over one tick with `u`, `w` held, by `substeps` RK4 steps.
    fn tick(&self, x: &mut State, u: &[f64], w: &[f64], substeps: usize) {
        let forcing: Vec<f64> =
            mul(&self.b, u).iter().zip(mul(&self.g, w)).map(|(a, b)| a + b).collect();
        let f = |x: &State| -> State {
            core::array::from_fn(|i| {
                let row = &self.a[i];
                let mut sum = forcing[i];
                for j in 0..LQG_STATES {
                    sum += row[j] * x[j];
                }
                sum
            })
        };
        let h = DT / substeps as f64;
        for _ in 0..substeps {
            let k1 = f(x);
            let k2 = f(&core::array::from_fn(|i| x[i] + 0.5 * h * k1[i]));
            let k3 = f(&core::array::from_fn(|i| x[i] + 0.5 * h * k2[i]));
            let k4 = f(&core::array::from_fn(|i| x[i] + h * k3[i]));
            for i in 0..LQG_STATES {
                x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
    }
}

/// The previous tick's state, truck forces and wheelset displacements.
type Previous = (State, [f64; 2], [f64; 4]);

/// What the sensors read at a tick: the strokes now and the body and truck accelerations of the
/// previous tick (the closed loop's one step of latency), per truck.
fn measure(model: &DesignModel, x: &State, previous: &Previous) -> [f64; LQG_MEASUREMENTS] {
    let stroke = mul(&model.stroke, x);
    let (ca, da) = &model.body_acceleration;
    let (cb, db, gb) = &model.truck_acceleration;
    let (xp, up, wp) = previous;
    let sum =
        |a: Vec<f64>, b: Vec<f64>| -> Vec<f64> { a.iter().zip(b).map(|(a, b)| a + b).collect() };
    let a = sum(mul(ca, xp), mul(da, up));
    let b = sum(sum(mul(cb, xp), mul(db, up)), mul(gb, wp));
    [stroke[0], stroke[1], a[0], a[1], b[0], b[1]]
}

/// A standard normal sample (Box–Muller).
fn gaussian(rng: &mut ChaCha8Rng) -> f64 {
    let (u1, u2): (f64, f64) = (1.0 - rng.random::<f64>(), rng.random());
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// Design-model states of comparable size: m and rad as they are, velocities × 1 s.
fn norm(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum::<f64>().sqrt()
}

/// On the noise-free linear plant (the design model by RK4, from a displaced state and with a
/// known force history) the controller's Kalman filter, started at rest, converges on the true
/// state: the filter's error dynamics `(I − L C) Φ` are stable and the error falls by more than
/// six orders of magnitude in 40 s (the slowest error mode of the default design decays with
/// 0.58 1/s, a 1.7 s time constant: the body modes, which the process noise does not reach
/// directly, are corrected slowly).
#[test]
fn kalman_estimate_converges_on_the_noise_free_linear_plant() {
    let d = default_design();
    let (worst_late, initial_error) = late_filter_error(&d.gains, &d.model);
    assert!(worst_late < 1e-6 * initial_error, "error {worst_late:e} of {initial_error:e}");

    let c = DMatrix::from_fn(LQG_MEASUREMENTS, LQG_STATES, |i, j| d.gains.measurement[i][j]);
    let l = DMatrix::from_fn(LQG_STATES, LQG_MEASUREMENTS, |i, j| d.gains.kalman_gain[i][j]);
    let error_dynamics =
        (DMatrix::identity(LQG_STATES, LQG_STATES) - l * c) * &d.discrete.transition;
    let radius = error_dynamics.complex_eigenvalues().iter().map(|l| l.norm()).fold(0.0, f64::max);
    assert!(radius < 1.0, "filter spectral radius {radius}");
}

/// The worst error of the controller's filter with `gains`, started at rest, over the last
/// second of 40 s on the noise-free linear plant `model` (RK4, from a displaced state, a known
/// force history, the accelerometers a tick late), and the initial error.
fn late_filter_error(gains: &controller::LqgGains<f64>, model: &DesignModel) -> (f64, f64) {
    let mut x: State = [0.0; LQG_STATES];
    x[0] = 0.01; // body lateral, m
    x[1] = 2e-3; // body yaw, rad
    x[2] = -3e-3; // body roll, rad
    x[3] = 4e-3; // leading truck lateral, m
    x[7] = 0.02; // body lateral velocity, m/s
    x[10] = -0.05; // leading truck lateral velocity, m/s
    let initial_error = norm(&x);
    let plant = Plant::new(model);
    let mut estimator = LqgEstimator::<f64>::default();
    let mut previous = (x, [0.0; 2], [0.0; 4]);
    let mut worst_late = 0.0f64;
    for k in 0..40_000 {
        let t = k as f64 * DT;
        let y = measure(model, &x, &previous);
        estimator.update(gains, &y.map(Some));
        let error: Vec<f64> = (0..LQG_STATES).map(|i| estimator.estimate()[i] - x[i]).collect();
        if t >= 39.0 {
            worst_late = worst_late.max(norm(&error));
        }
        let u = [1.5e3 * (7.0 * t).sin(), -1e3 * (3.0 * t).cos()];
        estimator.hold(u);
        previous = (x, u, [0.0; 4]);
        plant.tick(&mut x, &u, &[0.0; 4], 4);
    }
    (worst_late, initial_error)
}

/// The order-10 design's filter (in the 14-state tick) on its own noise-free reduced plant —
/// the design model with the truck yaws held at zero, i.e. the full model's rows and columns of
/// the kept states (taken here by index, placed in a 14-state plant whose truck-yaw states stay
/// 0) — converges as the full-order one does: error down by 10⁶ in 40 s. (On the 15-DOF it is
/// not exact: the truck yaws are unmodelled there, `docs/physics.md` §13.6.)
#[test]
fn the_reduced_filter_converges_on_its_noise_free_reduced_plant() {
    let full = DesignModel::new(&LateralParams::default()).unwrap();
    let reduced = without_truck_yaws();
    let keep = |m: &DMatrix<f64>, rows: bool, columns: bool| {
        DMatrix::from_fn(m.nrows(), m.ncols(), |i, j| {
            let dropped = |k| TRUCK_YAW_STATES.contains(&k);
            if (rows && dropped(i)) || (columns && dropped(j)) { 0.0 } else { m[(i, j)] }
        })
    };
    let plant = DesignModel {
        a: keep(&full.a, true, true),
        b: keep(&full.b, true, false),
        disturbance: keep(&full.disturbance, true, false),
        stroke: keep(&full.stroke, false, true),
        body_acceleration: (keep(&full.body_acceleration.0, false, true), full.body_acceleration.1),
        truck_acceleration: (
            keep(&full.truck_acceleration.0, false, true),
            full.truck_acceleration.1,
            full.truck_acceleration.2,
        ),
        floor_acceleration: (
            keep(&full.floor_acceleration.0, false, true),
            full.floor_acceleration.1,
        ),
    };
    assert_eq!(
        reduced.model.a,
        full.a.select_rows(WITHOUT_TRUCK_YAWS.iter()).select_columns(WITHOUT_TRUCK_YAWS.iter()),
        "the reduced design's model is the full one's kept block"
    );
    let (worst_late, initial_error) = late_filter_error(&reduced.gains, &plant);
    assert!(worst_late < 1e-6 * initial_error, "error {worst_late:e} of {initial_error:e}");
    // The order-14 filter is not exact on this plant (its model moves the truck yaws): what
    // converges here is a filter of the reduced model (measured: 5e-13 against 6.6e-3 m).
    let (full_error, _) = late_filter_error(&default_design().gains, &plant);
    println!("late error on the reduced plant: {worst_late:e} (order 10), {full_error:e} (14)");
    assert!(full_error > 1e-2 * initial_error, "{full_error:e} of {initial_error:e}");
}

/// The bogie accelerometer's rows of the design (`C_b x + D_b u + G_b y_w`) against what the
/// 15-DOF plant reports as the truck accelerations (`LateralOutputs::truck_acceleration`, which
/// `VehiclePlant::bogie_acceleration` hands the sensors) for a state with the body, trucks and
/// wheelsets displaced and moving and forces in the dampers: equal to rounding.
#[test]
fn the_bogie_rows_are_the_plant_s_truck_accelerations() {
    let params = LateralParams::default();
    let model = DesignModel::new(&params).unwrap();
    let vehicle = LateralVehicle::new(params, SecondaryLateralDampers::External).unwrap();
    let mut state = LateralState::default();
    let x: State =
        [4e-3, 1e-3, -2e-3, 3e-3, -5e-4, -2e-3, 7e-4, 0.03, -0.01, 0.02, -0.05, 4e-3, 0.04, -8e-3];
    for i in 0..DESIGN_DOFS {
        state.set_position(i, x[i]);
        state.set_velocity(i, x[DESIGN_DOFS + i]);
    }
    let wheelsets = [1.5e-3, -1e-3, 2e-3, 5e-4];
    for (&index, &y) in dof::WHEELSET_LATERAL.iter().zip(&wheelsets) {
        state.set_position(index, y);
    }
    let u = [1.2e3, -800.0];
    let forces = [u[0] / 2.0, u[0] / 2.0, u[1] / 2.0, u[1] / 2.0];
    let rails = StageRails::constant([[0.0; 2]; 4]);
    let outputs = vehicle.step_held(0.0, &mut state, DT, &rails, forces);
    let (cb, db, gb) = &model.truck_acceleration;
    let rows: Vec<f64> =
        (0..2).map(|i| mul(cb, &x)[i] + mul(db, &u)[i] + mul(gb, &wheelsets)[i]).collect();
    for (row, plant) in rows.iter().zip(outputs.truck_acceleration) {
        assert!((row - plant).abs() <= 1e-9 * plant.abs().max(1.0), "{row} vs {plant}");
    }
    assert!(rows.iter().all(|a| a.abs() > 0.5), "the test moves the trucks: {rows:?}");
}

/// The filter's a-posteriori error covariance `P⁺` for any gain `L`, the correlation included
/// (`e⁺ = (I − L C) e⁻ − L v`, `E e⁻ vᵀ = M`).
fn posterior(
    p: &DMatrix<f64>,
    c: &DMatrix<f64>,
    l: &DMatrix<f64>,
    v: &DMatrix<f64>,
    m: &DMatrix<f64>,
) -> DMatrix<f64> {
    let i_lc = DMatrix::identity(LQG_STATES, LQG_STATES) - l * c;
    &i_lc * p * i_lc.transpose() + l * v * l.transpose()
        - &i_lc * m * l.transpose()
        - l * m.transpose() * i_lc.transpose()
}

/// On the design model driven by white wheelset displacements (RK4, not the exponential) with
/// white sensor noise, the estimate's error in the LQR truck forces `K (x̂ − x)` has the RMS the
/// design's covariances predict, `√(K P⁺ Kᵀ)`, within 3 % (measured: 0.1 %: the design's `P`,
/// `V` and `M`, the wheelset term of the accelerometer rows included, describe the run). And the bogie
/// accelerometers help where they should: against the filter of the same design without them
/// (its first four rows, `vehicle::lqg::kalman` on the sub-blocks) no state's error grows
/// (`P⁺₄ − P⁺₆ ⪰ 0`, more measurements) and the trucks' lateral velocity errors fall more than
/// fivefold (measured: 3.24 → 0.49 mm/s), while the LQR-force error barely moves (121.3 →
/// 121.1 N: it is dominated by the truck yaw rates, 1.21 mrad/s either way, which no lateral
/// accelerometer sees).
#[test]
fn the_estimate_error_matches_its_covariance_and_the_bogie_rows_sharpen_the_trucks() {
    let d = default_design();
    let weights = LqgWeights::default();
    let c = DMatrix::from_fn(LQG_MEASUREMENTS, LQG_STATES, |i, j| d.gains.measurement[i][j]);
    let l = DMatrix::from_fn(LQG_STATES, LQG_MEASUREMENTS, |i, j| d.gains.kalman_gain[i][j]);
    let k = DMatrix::from_fn(LQG_INPUTS, LQG_STATES, |i, j| d.gains.feedback[i][j]);
    let (v, m) = (&d.measurement_noise, &d.noise_correlation);
    let with = posterior(&d.filter_riccati, &c, &l, v, m);
    let force = &k * &with * k.transpose();
    let predicted: Vec<f64> = (0..LQG_INPUTS).map(|i| force[(i, i)].sqrt()).collect();

    let rows = 4;
    let (c4, v4, m4) = (
        c.rows(0, rows).into_owned(),
        v.view((0, 0), (rows, rows)).into_owned(),
        m.columns(0, rows).into_owned(),
    );
    let (p4, l4) = kalman(&d.discrete.transition, &c4, &d.process_noise, &v4, &m4).unwrap();
    let without = posterior(&p4, &c4, &l4, &v4, &m4);
    let gain = (&without - &with).symmetric_eigenvalues();
    assert!(gain.min() >= -1e-9 * with.norm(), "P⁺₄ − P⁺₆ ⪰ 0: {}", gain.min());
    for truck_velocity in dof::TRUCK_LATERAL.map(|i| DESIGN_DOFS + i) {
        let (a, b) =
            (with[(truck_velocity, truck_velocity)], without[(truck_velocity, truck_velocity)]);
        println!(
            "truck lateral velocity error: {:.3e} m/s with, {:.3e} without",
            a.sqrt(),
            b.sqrt()
        );
        assert!(5.0 * a.sqrt() < b.sqrt(), "{a} vs {b}");
    }

    let sensor = [
        weights.displacement_noise_m,
        weights.displacement_noise_m,
        weights.acceleration_noise_m_s2,
        weights.acceleration_noise_m_s2,
        weights.bogie_acceleration_noise_m_s2,
        weights.bogie_acceleration_noise_m_s2,
    ]
    .map(|sigma| sigma / 2f64.sqrt());
    let plant = Plant::new(&d.model);
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let sigma = weights.wheelset_displacement_m;
    let mut x: State = [0.0; LQG_STATES];
    let mut estimator = LqgEstimator::<f64>::default();
    let mut previous = (x, [0.0; 2], [0.0; 4]);
    let (settle, ticks) = (10_000, 200_000);
    let mut sums = [0.0; LQG_INPUTS];
    for n in 0..settle + ticks {
        let mut y = measure(&d.model, &x, &previous);
        for (y, s) in y.iter_mut().zip(&sensor) {
            *y += s * gaussian(&mut rng);
        }
        estimator.update(&d.gains, &y.map(Some));
        if n >= settle {
            let error: Vec<f64> = (0..LQG_STATES).map(|i| estimator.estimate()[i] - x[i]).collect();
            for (sum, row) in sums.iter_mut().zip(&d.gains.feedback) {
                let force: f64 = row.iter().zip(&error).map(|(k, e)| k * e).sum();
                *sum += force * force;
            }
        }
        let w: [f64; 4] = core::array::from_fn(|_| sigma * gaussian(&mut rng));
        previous = (x, [0.0; 2], w);
        plant.tick(&mut x, &[0.0; 2], &w, 1);
    }
    for (i, (sum, predicted)) in sums.iter().zip(&predicted).enumerate() {
        let measured = (sum / ticks as f64).sqrt();
        let error = measured / predicted - 1.0;
        println!(
            "truck {i}: LQR-force error {measured:.1} N (run) vs {predicted:.1} N, {error:+.4}"
        );
        assert!(error.abs() < 0.03, "truck {i}: {measured} vs {predicted} ({error:+.3})");
    }
}

/// The LQR on an ideal actuator (`u = −K x` held over each tick) of the design model driven by
/// white wheelset displacements: the RMS floor accelerations and strokes of a long seeded RK4 run
/// agree with the stationary covariance of the discrete Lyapunov equation
/// `P = (Φ − ΓK) P (Φ − ΓK)ᵀ + Γ_w σ_w² Γ_wᵀ` to within 2 % (measured: 0.6 %).
#[test]
fn lqr_rms_response_matches_the_lyapunov_prediction() {
    let d = default_design();
    let sigma = LqgWeights::default().wheelset_displacement_m;
    let k = DMatrix::from_fn(LQG_INPUTS, LQG_STATES, |i, j| d.gains.feedback[i][j]);
    let closed = &d.discrete.transition - &d.discrete.input * &k;
    let p = lyapunov(&closed, &d.process_noise).expect("stable closed loop");
    // Outputs: floor accelerations C_f x + D_f u with u = −K x, and the strokes.
    let (cf, df) = &d.model.floor_acceleration;
    let floor = cf - df * &k;
    let rows = [floor.row(0), floor.row(1), d.model.stroke.row(0), d.model.stroke.row(1)];
    let predicted: Vec<f64> =
        rows.iter().map(|c| (c * &p * c.transpose())[(0, 0)].sqrt()).collect();
    let outputs: Vec<State> = rows.iter().map(|c| core::array::from_fn(|j| c[j])).collect();

    let plant = Plant::new(&d.model);
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut x: State = [0.0; LQG_STATES];
    let mut sums = [0.0; 4];
    let (settle, ticks) = (20_000, 300_000);
    for n in 0..settle + ticks {
        let u = d.gains.demand(&x);
        if n >= settle {
            for (sum, c) in sums.iter_mut().zip(&outputs) {
                let value: f64 = (0..LQG_STATES).map(|j| c[j] * x[j]).sum();
                *sum += value * value;
            }
        }
        let w: [f64; 4] = core::array::from_fn(|_| sigma * gaussian(&mut rng));
        plant.tick(&mut x, &u, &w, 2);
    }
    for (i, (sum, predicted)) in sums.iter().zip(&predicted).enumerate() {
        let measured = (sum / ticks as f64).sqrt();
        let error = measured / predicted - 1.0;
        println!("output {i}: {measured:e} (run) vs {predicted:e} (Lyapunov), {error:+.4}");
        assert!(error.abs() < 0.02, "output {i}: {measured:e} vs {predicted:e} ({error:+.3})");
    }
}

/// The same frames through the f32 and the f64 controller with the LQG law: the desired forces
/// agree to 0.5 % of their range (the f32 design is the f64 one rounded).
#[test]
fn f32_tick_matches_f64() {
    let gains = default_design().gains;
    let config = |law| ControllerConfig { law, ..Default::default() };
    let mut wide = Controller::<f64, 4>::new(config(LawConfig::Lqg(gains))).unwrap();
    let mut narrow = Controller::<f32, 4>::new(ControllerConfig {
        law: LawConfig::Lqg(gains.cast::<f32>()),
        ..Default::default()
    })
    .unwrap();
    let (mut worst, mut range) = (0.0f64, 0.0f64);
    for k in 0..5_000 {
        let t = k as f64 * DT;
        let mut frame = Frame::<f64, 4>::new(DT);
        for (d, s) in frame.dampers.iter_mut().enumerate() {
            let phase = if d < 2 { 0.0 } else { 0.9 };
            s.displacement = Some(0.004 * (6.0 * t + phase).sin() + 0.001 * (31.0 * t).sin());
            s.body_acceleration = Some(0.3 * (6.0 * t + phase).cos() + 0.1 * (50.0 * t).sin());
            s.force = Some(800.0 * (6.0 * t + phase + 0.3).cos());
            s.bogie_acceleration = Some(2.0 * (6.0 * t + phase).cos() + 1.5 * (70.0 * t).sin());
        }
        let narrow_frame = Frame::<f32, 4> {
            dt: DT as f32,
            dampers: frame.dampers.map(|s| controller::DamperSignals {
                displacement: s.displacement.map(|v| v as f32),
                force: s.force.map(|v| v as f32),
                body_velocity: None,
                body_acceleration: s.body_acceleration.map(|v| v as f32),
                bogie_velocity: None,
                bogie_acceleration: s.bogie_acceleration.map(|v| v as f32),
            }),
        };
        let a = wide.tick(&frame);
        let b = narrow.tick(&narrow_frame);
        for (a, b) in a.iter().zip(&b) {
            range = range.max(a.desired_force.abs());
            worst = worst.max((a.desired_force - f64::from(b.desired_force)).abs());
        }
    }
    assert!(range > 100.0, "the law asks for forces: {range} N");
    assert!(worst <= 5e-3 * range, "worst difference {worst} N of {range} N");
}
