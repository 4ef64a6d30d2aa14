//! The LQG law's wiring in the controller (`docs/physics.md` §13.3) on hand-made designs whose
//! answers are known: which signals feed which measurement, the per-truck mean, the half share
//! per damper, the coasting on a missing sample, the bogie accelerometers as required signals,
//! the tick check and the four-damper rule.

use controller::{
    ConfigError, Controller, ControllerConfig, DamperMode, FaultFlags, Frame, LQG_INPUTS,
    LQG_MEASUREMENTS, LQG_STATES, LawConfig, LqgGains,
};

const DT: f64 = 1e-3;

/// A static "design": `Φ = I`, `Γ = 0`; state 0 measures the leading stroke `Δ_l`, state 1
/// the trailing body acceleration `a_t`, states 2 and 3 the leading and trailing truck
/// accelerations `a_b1`, `a_b2`, each fully corrected (`L = 1`); the leading truck's demand is
/// `−K₀₀ x₀ − K₀₂ x₂ = k Δ_l + n a_b1`, the trailing one's `−K₁₁ x₁ − K₁₃ x₃ = m a_t + n a_b2`.
fn static_design(k: f64, m: f64, n: f64) -> LqgGains<f64> {
    let mut measurement = [[0.0; LQG_STATES]; LQG_MEASUREMENTS];
    measurement[0][0] = 1.0;
    measurement[3][1] = 1.0;
    measurement[4][2] = 1.0;
    measurement[5][3] = 1.0;
    let mut kalman_gain = [[0.0; LQG_MEASUREMENTS]; LQG_STATES];
    kalman_gain[0][0] = 1.0;
    kalman_gain[1][3] = 1.0;
    kalman_gain[2][4] = 1.0;
    kalman_gain[3][5] = 1.0;
    let mut feedback = [[0.0; LQG_STATES]; LQG_INPUTS];
    feedback[0][0] = -k;
    feedback[1][1] = -m;
    feedback[0][2] = -n;
    feedback[1][3] = -n;
    LqgGains {
        dt: DT,
        transition_increment: [[0.0; LQG_STATES]; LQG_STATES],
        input: [[0.0; LQG_INPUTS]; LQG_STATES],
        measurement,
        feedthrough: [[0.0; LQG_INPUTS]; LQG_MEASUREMENTS],
        kalman_gain,
        feedback,
    }
}

fn controller(gains: LqgGains<f64>) -> Controller<f64, 4> {
    Controller::new(ControllerConfig { law: LawConfig::Lqg(gains), ..Default::default() }).unwrap()
}

/// Strokes `x[d]` and body accelerations `a[d]`, a force on every damper and a bogie
/// acceleration of 0.7 m/s² at every damper.
fn frame(x: [f64; 4], a: [f64; 4]) -> Frame<f64, 4> {
    with_bogie(x, a, [0.7; 4])
}

/// [`frame`] with the bogie accelerations `b[d]`.
fn with_bogie(x: [f64; 4], a: [f64; 4], b: [f64; 4]) -> Frame<f64, 4> {
    let mut frame = Frame::new(DT);
    for d in 0..4 {
        frame.dampers[d].displacement = Some(x[d]);
        frame.dampers[d].body_acceleration = Some(a[d]);
        frame.dampers[d].bogie_acceleration = Some(b[d]);
        frame.dampers[d].force = Some(100.0);
    }
    frame
}

#[test]
fn each_damper_is_asked_half_its_truck_s_demand_of_the_pair_means() {
    let (k, m, n) = (20e3, 3e3, 500.0);
    let mut c = controller(static_design(k, m, n));
    let (x, a, b) = ([0.002, 0.004, -0.001, 0.0], [0.1, 0.3, 0.2, -0.6], [1.0, 2.0, -3.0, 0.5]);
    let commands = c.tick(&with_bogie(x, a, b));
    let lead = k * (x[0] + x[1]) / 2.0 + n * (b[0] + b[1]) / 2.0;
    let trail = m * (a[2] + a[3]) / 2.0 + n * (b[2] + b[3]) / 2.0;
    for (d, expected) in [lead / 2.0, lead / 2.0, trail / 2.0, trail / 2.0].iter().enumerate() {
        assert_eq!(commands[d].mode, DamperMode::ForceFeedback);
        assert!((commands[d].desired_force - expected).abs() < 1e-9, "{d}: {commands:?}");
    }
    let estimate = c.lqg_estimate().unwrap();
    assert!((estimate[0] - (x[0] + x[1]) / 2.0).abs() < 1e-15);
    assert!((estimate[1] - (a[2] + a[3]) / 2.0).abs() < 1e-15);
    assert!((estimate[2] - (b[0] + b[1]) / 2.0).abs() < 1e-15);
    assert!((estimate[3] - (b[2] + b[3]) / 2.0).abs() < 1e-15);
}

/// The law needs the bogie accelerometers like the body's: a damper without its sample goes to
/// the safe current with the signal flagged missing, while the estimator takes its truck's other
/// sample alone; out of range (beyond the default ±100 m/s²) is a fault too.
#[test]
fn the_bogie_accelerometers_are_required_signals() {
    assert!(LawConfig::Lqg(static_design(20e3, 3e3, 500.0)).required_signals().bogie_acceleration);
    assert!(!LawConfig::<f64>::default().required_signals().bogie_acceleration);
    let mut c = controller(static_design(20e3, 3e3, 500.0));
    let mut f = with_bogie([0.002; 4], [0.5; 4], [1.0, 3.0, 2.0, 2.0]);
    f.dampers[0].bogie_acceleration = None;
    let commands = c.tick(&f);
    assert_eq!(commands[0].mode, DamperMode::SafeCurrent);
    assert!(commands[0].faults.bogie_acceleration.contains(FaultFlags::MISSING));
    assert!(commands[1..].iter().all(|c| c.mode == DamperMode::ForceFeedback), "{commands:?}");
    assert!((c.lqg_estimate().unwrap()[2] - 3.0).abs() < 1e-15);

    let mut f = with_bogie([0.002; 4], [0.5; 4], [1.0, 3.0, 2.0, 2.0]);
    f.dampers[3].bogie_acceleration = Some(150.0);
    let commands = c.tick(&f);
    assert_eq!(commands[3].mode, DamperMode::SafeCurrent);
    assert!(commands[3].faults.bogie_acceleration.contains(FaultFlags::OUT_OF_RANGE));
    // A law that does not need it neither checks nor reports it.
    let mut nsv = Controller::<f64, 4>::new(ControllerConfig::default()).unwrap();
    let mut f = with_bogie([0.002; 4], [0.5; 4], [f64::NAN; 4]);
    f.dampers[0].bogie_acceleration = None;
    for command in nsv.tick(&f) {
        assert_eq!(command.mode, DamperMode::ForceFeedback);
        assert!(command.faults.bogie_acceleration.is_empty());
    }
}

#[test]
fn a_missing_sample_leaves_the_estimate_to_the_model() {
    let mut c = controller(static_design(20e3, 3e3, 500.0));
    c.tick(&frame([0.002; 4], [0.5; 4]));
    // One leading LVDT gone: the other one alone is the truck's measurement.
    let mut f = frame([0.003; 4], [0.5; 4]);
    f.dampers[0].displacement = None;
    c.tick(&f);
    assert!((c.lqg_estimate().unwrap()[0] - 0.003).abs() < 1e-15);
    // Both gone: no innovation, and with Φ = I the estimate stays.
    f.dampers[1].displacement = None;
    c.tick(&f);
    assert!((c.lqg_estimate().unwrap()[0] - 0.003).abs() < 1e-15);
    // The dampers without their LVDT go to the safe current, as for every law.
    let commands = c.tick(&f);
    assert_eq!(commands[0].mode, DamperMode::SafeCurrent);
    assert_eq!(commands[2].mode, DamperMode::ForceFeedback);
}

#[test]
fn a_tick_far_from_the_design_s_is_a_step_fault() {
    let mut c = controller(static_design(20e3, 3e3, 500.0));
    let mut f = frame([0.002; 4], [0.5; 4]);
    f.dt = 1.05e-3;
    assert!(c.tick(&f).iter().all(|c| c.mode == DamperMode::ForceFeedback));
    f.dt = 1.2e-3;
    for command in c.tick(&f) {
        assert_eq!(command.mode, DamperMode::SafeCurrent);
        assert!(command.faults.step);
    }
}

#[test]
fn the_law_needs_four_dampers_and_finite_matrices() {
    let config = ControllerConfig {
        law: LawConfig::Lqg(static_design(20e3, 3e3, 500.0)),
        ..Default::default()
    };
    match Controller::<f64, 1>::new(config) {
        Err(ConfigError::Invalid(e)) if e.field == "law" => assert_eq!(e.value, 1.0),
        other => panic!("{:?}", other.map(|_| ())),
    }
    let mut bad = static_design(20e3, 3e3, 500.0);
    bad.kalman_gain[3][2] = f64::NAN;
    let config = ControllerConfig { law: LawConfig::Lqg(bad), ..Default::default() };
    let error = config.validate().unwrap_err();
    assert!(error.to_string().contains("`law`"), "{error}");
    assert!(LawConfig::Lqg(bad).required_signals().body_acceleration);
}
