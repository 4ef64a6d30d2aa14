//! The 15-DOF closed loop: reproducibility, step convergence, actuator plumbing, logs.

mod common;

use controller::{LawConfig, ViscousGains};
use vehicle::lateral::dof;
use vehicle::signal::rms;
use vehicle::simulation::{
    QuarterCarResult, QuarterCarSimulation, RigRecord, RigSignals, SensorNoise, SimulationConfig,
    SimulationError, SimulationResult, Suspension, run_damper_rig, simulate, simulate_quarter_car,
    velocity_amplitude_of_record, write_csv, write_mcap,
};
use vehicle::track::{RandomTrack, Sinusoid, TrackConfig};

fn short(suspension: &str, seconds: f64) -> SimulationConfig {
    SimulationConfig {
        suspension: Suspension::preset(suspension).unwrap(),
        duration_s: seconds,
        ..SimulationConfig::default()
    }
}

#[test]
fn identical_seed_gives_a_bit_identical_run() {
    let config = short("clipped-nsv", 3.0);
    let (a, b) = (simulate(&config).unwrap(), simulate(&config).unwrap());
    assert_eq!(a.record, b.record, "same seed, same run, bit for bit");
    let other = SimulationConfig {
        track: TrackConfig::Random(RandomTrack { seed: 2, ..RandomTrack::default() }),
        ..config
    };
    let c = simulate(&other).unwrap();
    assert_ne!(a.record.acceleration(dof::BODY_LATERAL), c.record.acceleration(dof::BODY_LATERAL));
}

/// RMS car-body acceleration at the 1 ms plant step within 1 % of a 0.1 ms step, for the passive
/// vehicle and with four MR dampers in closed loop (controller at 1 kHz in both).
#[test]
fn one_millisecond_step_converges_to_a_tenth() {
    for suspension in ["passive", "clipped-nsv", "nsf"] {
        let coarse = short(suspension, 6.0);
        let fine = SimulationConfig { dt_s: 1e-4, ..coarse.clone() };
        let (c, f) = (simulate(&coarse).unwrap(), simulate(&fine).unwrap());
        for (i, name) in [(dof::BODY_LATERAL, "lateral"), (dof::BODY_YAW, "yaw")] {
            let (rc, rf) = (rms(c.record.acceleration(i)), rms(f.record.acceleration(i)));
            let error = (rc - rf).abs() / rf;
            eprintln!(
                "{suspension} {name}: rms {rc:.5} (1 ms) vs {rf:.5} (0.1 ms), {:.3} %",
                100.0 * error
            );
            assert!(error < 0.01, "{suspension} {name}: {:.3} % apart", 100.0 * error);
        }
    }
}

/// Ideal actuators realising `f = c_sy Δ̇` are the hydraulic dampers: the actuator path, its
/// sign and the `c_sy = 0` switch agree with the plant's built-in damping.
#[test]
fn ideal_viscous_actuators_reproduce_the_hydraulic_dampers() {
    let hydraulic = short("passive", 4.0);
    let c_sy = hydraulic.vehicle.secondary_lateral_damping;
    let active = SimulationConfig {
        suspension: Suspension::Active { law: LawConfig::Viscous(ViscousGains { damping: c_sy }) },
        ..hydraulic.clone()
    };
    let (h, a) = (simulate(&hydraulic).unwrap(), simulate(&active).unwrap());
    let lateral = |r: &SimulationResult| rms(r.record.acceleration(dof::BODY_LATERAL));
    assert!((lateral(&h) - lateral(&a)).abs() < 1e-9 * lateral(&h));
    let force = |r: &SimulationResult| rms(r.record.damper(0, 2));
    assert!((force(&h) - force(&a)).abs() < 1e-6 * force(&h));
}

/// The MR vehicle starts at the static equilibrium of the dampers' offset force `f0`: on a
/// perfect track nothing moves.
#[test]
fn mr_vehicle_on_ideal_track_stays_at_rest() {
    let config = SimulationConfig { track: TrackConfig::Ideal {}, ..short("passive-off", 2.0) };
    let result = simulate(&config).unwrap();
    let body = result.record.acceleration(dof::BODY_LATERAL);
    let max = body.iter().fold(0.0f64, |m, a| m.max(a.abs()));
    assert!(max < 1e-9, "car body accelerates by {max} m/s² on a perfect track");
}

/// Every sample of every signal group reaches the MCAP file and reads back.
#[test]
fn mcap_log_reads_back_with_every_channel_and_sample() {
    let result = simulate(&short("nsf", 1.0)).unwrap();
    let path = std::env::temp_dir().join(format!("mrtrain-test-{}.mcap", std::process::id()));
    let written = write_mcap(&result.record, "nsf", &path).unwrap();
    let log = telemetry::read_log(&path).unwrap();
    let counts = log.message_counts();
    let samples = result.record.len();
    for group in ["carbody", "trucks", "wheelsets", "floor", "dampers", "rails"] {
        assert_eq!(counts.get(&format!("/nsf/{group}")), Some(&samples), "{group}: {counts:?}");
    }
    assert_eq!(written as usize, 6 * samples);
    let first = &log.topic("/nsf/dampers")[0];
    assert_eq!(first.value["ll_force"].as_f64().unwrap(), result.record.damper(0, 2)[0]);
    std::fs::remove_file(path).ok();
}

/// The quarter car's record goes through the same MCAP writer: every sample of both channels
/// reads back bit for bit, at its simulated time, with the unit of each field in the schema.
#[test]
fn quarter_car_mcap_log_reads_back_every_sample_bit_for_bit() {
    let config = QuarterCarSimulation {
        suspension: Suspension::quarter_car_preset("clipped-nsv").unwrap(),
        duration_s: 0.5,
        steady_window_s: 0.1,
        ..QuarterCarSimulation::default()
    };
    let result = simulate_quarter_car(&config).unwrap();
    let path = std::env::temp_dir().join(format!("mrtrain-test-qc-{}.mcap", std::process::id()));
    let written = result.write_mcap("clipped-nsv", &path).unwrap();
    let samples = result.time.len();
    assert_eq!(samples, 500);
    assert_eq!(written as usize, 2 * samples);
    let columns = QuarterCarResult::columns();
    let r = &result;
    common::assert_log_holds_rows(&path, "clipped-nsv", &columns, samples, |n| {
        vec![
            r.time[n],
            r.sprung_displacement[n],
            r.sprung_acceleration[n],
            r.relative_displacement[n],
            r.relative_velocity[n],
            r.force[n],
            r.desired_force[n],
            r.current[n],
        ]
    });
    std::fs::remove_file(&path).ok();
    // The MR law really commands a current (the log is not of a passive run).
    assert!(result.current.iter().any(|&i| i > 0.1));
}

/// The damper rig's record goes through the same MCAP writer: channels `/<prefix>/rig` and
/// `/damper`, every sample bit for bit, under an MR law that commands a varying current.
#[test]
fn damper_rig_mcap_log_reads_back_every_sample_bit_for_bit() {
    let dt = 1e-3;
    let x: Vec<f64> = (0..800).map(|k| 0.01 * (12.566 * k as f64 * dt).sin()).collect();
    let vm = velocity_amplitude_of_record(&x, dt);
    let signals = RigSignals::stroke(&x, &vm);
    let Some(Suspension::Mr { controller, .. }) = Suspension::preset("clipped-nsv") else {
        panic!("clipped-nsv is an MR preset")
    };
    let law = controller::Controller::<f64, 1>::new(controller).unwrap();
    let noise = SensorNoise::default();
    let record = run_damper_rig(signals, dt, controller.damper, noise, law).unwrap();
    let path = std::env::temp_dir().join(format!("mrtrain-test-rig-{}.mcap", std::process::id()));
    let written = record.write_mcap("clipped-nsv", &path).unwrap();
    assert_eq!((record.len(), written as usize), (800, 2 * 800));
    let columns = RigRecord::columns();
    common::assert_log_holds_rows(&path, "clipped-nsv", &columns, 800, |k| record.row(k).to_vec());
    std::fs::remove_file(&path).ok();
    let (low, high) =
        record.current.iter().fold((f64::MAX, 0.0f64), |(l, h), &i| (l.min(i), h.max(i)));
    assert!(high - low > 0.1, "the law varies its current: {low}..{high} A");
}

#[test]
fn bad_configurations_name_the_field() {
    let cases: Vec<(SimulationConfig, &str)> = vec![
        (SimulationConfig { speed_m_s: 0.0, ..Default::default() }, "speed_m_s"),
        (SimulationConfig { dt_s: -1e-3, ..Default::default() }, "dt_s"),
        (SimulationConfig { control_period_s: 1.5e-3, ..Default::default() }, "control_period_s"),
        (
            SimulationConfig {
                vehicle: vehicle::lateral::LateralParams { body_mass: -1.0, ..Default::default() },
                ..Default::default()
            },
            "body_mass",
        ),
        (
            SimulationConfig {
                track: TrackConfig::Sinusoid(Sinusoid {
                    amplitude_m: 1e-3,
                    wavelength_m: -5.0,
                    start_m: 0.0,
                }),
                ..Default::default()
            },
            "wavelength_m",
        ),
    ];
    for (config, field) in cases {
        let error = simulate(&config).unwrap_err();
        assert!(error.to_string().contains(field), "{field}: {error}");
        assert!(!matches!(error, SimulationError::External(_)));
    }
}

/// An unstable configuration (negative stiffness far beyond the air springs') is reported as
/// divergence with its time, not returned as NaN results.
#[test]
fn unstable_configuration_reports_divergence() {
    let law = LawConfig::Nsv(controller::NsvGains { stiffness: -5.0e6, damping: 0.0 });
    let config =
        SimulationConfig { suspension: Suspension::Active { law }, ..short("passive", 20.0) };
    match simulate(&config) {
        Err(SimulationError::Diverged { time_s }) => assert!(time_s > 0.0 && time_s < 20.0),
        other => panic!("expected divergence, got {:?}", other.map(|r| r.summary)),
    }
}

/// FNV-1a 64 of a byte string.
/// The thesis-spring contact reproduces the model as it was before the creep contact existed:
/// the CSVs of `mrtrain simulate --suspension S --seed 1 --duration 5`, written by the build
/// before the contact was made switchable (commit a311160), hashed (FNV-1a 64 over
/// 3 990 777 / 3 980 611 / 3 990 259 bytes; sha256 1d623451…, 90309b77…, 45a3fea2…).
#[test]
fn thesis_spring_reproduces_the_pre_creep_csvs_byte_for_byte() {
    let dir = std::env::temp_dir().join(format!("mrtrain-thesis-spring-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (name, expected) in [
        ("clipped-nsv", 0x14b5_3ed9_6ae9_4e26_u64),
        ("passive", 0x9098_5bbd_8a9e_d2d0),
        ("nsf", 0x36cd_0267_05f7_852a),
    ] {
        let config = SimulationConfig {
            suspension: Suspension::preset(name).unwrap(),
            duration_s: 5.0,
            contact: vehicle::contact::ContactModel::ThesisSpring,
            ..Default::default()
        };
        let result = simulate(&config).unwrap();
        let path = dir.join(format!("{name}.csv"));
        write_csv(&result.record, &path).unwrap();
        // Without the rail columns, which joined the record later (pinned.rs).
        let bytes = common::without_rail_columns(&std::fs::read(&path).unwrap());
        assert_eq!(common::fnv1a(&bytes), expected, "{name}: {} bytes", bytes.len());
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The plant's dampers may be another model than the controller's VEP: the VEP given as a plant
/// model is the default run bit for bit, and a Bouc–Wen plant runs the VEP-based controller to a
/// different, finite result (the robustness study of `docs/physics.md` §10).
#[test]
fn a_bouc_wen_plant_runs_under_the_vep_controller() {
    use mr_model::{BoucWenParams, DamperModel, VepParams};
    let with_plant = |plant_model: Option<DamperModel<f64>>| {
        let Some(Suspension::Mr { controller, .. }) = Suspension::preset("clipped-nsv") else {
            panic!("clipped NSV is an MR preset")
        };
        SimulationConfig {
            suspension: Suspension::Mr { controller, plant_model },
            duration_s: 6.0,
            ..SimulationConfig::default()
        }
    };
    let matched = simulate(&with_plant(None)).unwrap().summary;
    let vep = with_plant(Some(DamperModel::Vep(VepParams::default())));
    assert_eq!(simulate(&vep).unwrap().summary, matched);
    let bouc_wen = with_plant(Some(DamperModel::BoucWen(BoucWenParams::default())));
    let mismatched = simulate(&bouc_wen).unwrap().summary;
    assert!(mismatched.body_lateral_rms.is_finite() && mismatched.body_lateral_rms > 0.0);
    assert_ne!(mismatched.damper_force_rms, matched.damper_force_rms);
    let bad = with_plant(Some(DamperModel::BoucWen(BoucWenParams {
        amplitude: -1.0,
        ..Default::default()
    })));
    assert!(simulate(&bad).unwrap_err().to_string().contains("amplitude"));
    // In TOML the plant model sits in the suspension table.
    let text = "[suspension]\nkind = \"mr\"\n[suspension.plant_model.bouc_wen]\nstiffness = 0.0\n";
    let parsed: SimulationConfig = toml::from_str(text).unwrap();
    assert!(matches!(parsed.plant_damper(), DamperModel::BoucWen(_)));
}

/// A run's EN 14363 criterion is taken where the standard measures, on the truck frame above
/// each wheelset (`ÿ_t ± b φ̈_t`, docs/physics.md §9): the worst of the record's four points, each
/// band-passed around its truck's hunting frequency. On a hunting run (creep contact, 300 km/h)
/// the frame's yaw, nearly in quadrature with its lateral motion, makes the points read a little
/// more than the truck centres (2.3905 against 2.3806 of the limit: `√(Y² + (bΨ)²)`).
#[test]
fn the_bogie_criterion_is_the_worst_frame_point_above_the_wheelsets() {
    use ride_comfort::bogie_stability;
    use vehicle::contact::ContactModel;
    let config = SimulationConfig { contact: ContactModel::Creep, ..short("passive", 3.0) };
    let result = simulate(&config).unwrap();
    let criterion = result.summary.bogie_stability.clone().unwrap();
    let (fs, speed) = (1.0 / config.dt_s, config.speed_m_s);
    let (b, mass) = (
        config.vehicle.half_wheelbase,
        config.vehicle.truck_mass + 2.0 * config.vehicle.wheelset_mass,
    );
    let (mut points, mut centres) = (0.0f64, 0.0f64);
    for t in 0..2 {
        let lateral = result.record.acceleration(dof::TRUCK_LATERAL[t]);
        let yaw = result.record.acceleration(dof::TRUCK_YAW[t]);
        let centre = bogie_stability(lateral, fs, speed, mass, None).unwrap();
        centres = centres.max(centre.worst_ratio);
        for side in [1.0, -1.0] {
            let point: Vec<f64> =
                lateral.iter().zip(yaw).map(|(y, psi)| y + side * b * psi).collect();
            let at = bogie_stability(&point, fs, speed, mass, Some(centre.frequency_hz)).unwrap();
            points = points.max(at.worst_ratio);
        }
    }
    println!("frame points {points:.4}, truck centres {centres:.4}, summary {criterion:?}");
    assert!((criterion.worst_ratio / points - 1.0).abs() < 1e-12);
    assert!(!criterion.stable && criterion.worst_ratio > 1.002 * centres);
}
