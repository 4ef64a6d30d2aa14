//! The 15-DOF closed loop: reproducibility, step convergence, actuator plumbing, logs.

mod common;

use controller::{LawConfig, ViscousGains};
use vehicle::lateral::dof;
use vehicle::signal::rms;
use vehicle::simulation::{
    DamperController, DamperCurrent, PerDamper, QuarterCarResult, QuarterCarSimulation, RigRecord,
    RigSignals, SensorBias, SensorNoise, SimulationConfig, SimulationError, SimulationResult,
    Suspension, run_damper_rig, simulate, simulate_quarter_car, simulate_with_controller,
    track_for, velocity_amplitude_of_record, write_csv, write_mcap,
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
    let record =
        run_damper_rig(signals, dt, controller.damper, noise, SensorBias::default(), law).unwrap();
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

/// An MR preset's controller config with its law replaced by `law`.
fn mr_with_law(preset: &str, law: LawConfig<f64>) -> Suspension {
    let Some(Suspension::Mr { mut controller, plant_model }) = Suspension::preset(preset) else {
        panic!("{preset} is an MR preset")
    };
    controller.law = law;
    Suspension::Mr { controller, plant_model }
}

/// The mean of `column` over the samples from `from` on.
fn mean_from(column: &[f64], from: usize) -> f64 {
    column[from..].iter().sum::<f64>() / (column.len() - from) as f64
}

/// Body-accelerometer biases `b_l` on the leading truck's dampers and `b_t` on the trailing
/// truck's, through the config and the loop, into the modal skyhook's high-passed integrators
/// `1/(s + ω_c)`: each velocity estimate settles at the offset `b / ω_c` (docs/physics.md
/// §12.3), so the lateral mode reads `(b_l + b_t) / (2 ω_c)` more and the yaw mode
/// `±(b_l − b_t) / (2 ω_c)`. The desired forces `f_d = c_lat ẏ_lat + c_yaw ẏ_yaw,d` (unclipped,
/// in the record) carry those offsets times their own damping: over 5–20 s their mean over the
/// four dampers is `c_lat (b_l + b_t) / (2 ω_c)` (the yaw parts cancel) and half the leading
/// minus trailing mean `c_yaw (b_l − b_t) / (2 ω_c)`, up to the high-passed true body velocity,
/// whose mean `Δv / (ω_c T)` over the window is a few mm/s (the unbiased run's is measured and
/// printed). The estimate's offset is no drift: the run stays bounded, its body displacement and
/// acceleration of the unbiased run's order.
#[test]
fn a_body_accelerometer_bias_offsets_the_modal_velocity_estimates_by_b_over_omega_c() {
    let (lateral_damping, yaw_damping, corner_hz) = (50e3, 20e3, 0.2);
    let law = LawConfig::ModalSkyhook(controller::ModalSkyhookGains {
        lateral_damping,
        yaw_damping,
        corner_hz,
    });
    let (b_lead, b_trail) = (0.4, -0.2);
    let unbiased = SimulationConfig {
        suspension: mr_with_law("modal-skyhook", law),
        ..short("modal-skyhook", 20.0)
    };
    let biased = SimulationConfig {
        sensor_bias: SensorBias {
            acceleration_m_s2: PerDamper::Each(vec![b_lead, b_lead, b_trail, b_trail]),
            ..SensorBias::default()
        },
        ..unbiased.clone()
    };
    let omega_c = std::f64::consts::TAU * corner_hz;
    let from = 5000; // 5 s: the offset is within e^(−ω_c · 5 s) = 0.2 % of its final value
    let modes = |result: &SimulationResult| {
        let desired: Vec<f64> =
            (0..4).map(|d| mean_from(result.record.damper(d, 4), from)).collect();
        assert!(desired.iter().all(|f| f.is_finite()), "no tick on the safe current: {desired:?}");
        let lateral = desired.iter().sum::<f64>() / 4.0;
        let yaw = (desired[0] + desired[1] - desired[2] - desired[3]) / 4.0;
        (lateral, yaw)
    };
    let (a, b) = (simulate(&unbiased).unwrap(), simulate(&biased).unwrap());
    let (lateral_0, yaw_0) = modes(&a);
    let (lateral, yaw) = modes(&b);
    let expected_lateral = lateral_damping * (b_lead + b_trail) / (2.0 * omega_c);
    let expected_yaw = yaw_damping * (b_lead - b_trail) / (2.0 * omega_c);
    println!(
        "lateral mode {lateral:.1} N (expected {expected_lateral:.1}, unbiased {lateral_0:.1}); \
         yaw mode {yaw:.1} N (expected {expected_yaw:.1}, unbiased {yaw_0:.1})"
    );
    assert!((lateral / expected_lateral - 1.0).abs() < 0.01, "{lateral} vs {expected_lateral}");
    assert!((yaw / expected_yaw - 1.0).abs() < 0.01, "{yaw} vs {expected_yaw}");
    // Bounded: the bias pushes the body aside (the dampers' mean force), not away.
    let max_abs = |x: &[f64]| x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let (y0, y) = (
        max_abs(a.record.position(dof::BODY_LATERAL)),
        max_abs(b.record.position(dof::BODY_LATERAL)),
    );
    let (rms0, rms1) = (a.summary.body_lateral_rms, b.summary.body_lateral_rms);
    println!(
        "max |y_c| {y0:.4} m unbiased, {y:.4} m biased; body lateral rms {rms0:.4} / {rms1:.4} m/s²"
    );
    assert!(y < 0.03 && rms1 < 2.0 * rms0, "{y} m, {rms1} m/s²");
}

/// A controller that records every frame it is given and hands it on to `inner`.
struct Recording<C> {
    inner: C,
    frames: Vec<controller::Frame<f64, 4>>,
}

impl<C: DamperController<4>> DamperController<4> for Recording<C> {
    fn tick(
        &mut self,
        frame: &controller::Frame<f64, 4>,
    ) -> Result<[DamperCurrent; 4], SimulationError> {
        self.frames.push(*frame);
        self.inner.tick(frame)
    }
}

/// What the 15-DOF plant hands each damper's controller at a tick (the loop's sampled-data
/// contract, docs/physics.md §5.6), against the record of the same run: the bogie accelerometer
/// of damper `d` reads its truck's lateral acceleration `ÿ_t` and the body accelerometer the car
/// body's at the secondary suspension over that truck, `ÿ_c ± l φ̈_c − h_cs θ̈_c` (the record's
/// floor point `ÿ_c ± l φ̈_c` less `h_cs` times the roll acceleration), both at the step before
/// the tick (one plant step of latency; 0 at the first tick); the LVDT and the force are those
/// of the tick's own step. The controller runs every second step (2 ms), so a sample of the
/// tick's step or of the previous tick's would not match.
#[test]
fn the_15_dof_hands_each_damper_its_truck_s_bogie_and_body_accelerations_a_step_late() {
    let config = SimulationConfig { control_period_s: 2e-3, ..short("clipped-nsv", 2.0) };
    let Suspension::Mr { controller, .. } = config.suspension else { panic!("an MR preset") };
    let track = track_for(&config).unwrap();
    let inner = controller::Controller::<f64, 4>::new(controller).unwrap();
    let mut recording = Recording { inner, frames: Vec::new() };
    let result = simulate_with_controller(&config, &track, &mut recording).unwrap();
    let r = &result.record;
    assert_eq!((recording.frames.len(), r.len()), (1000, 2000));
    let h = config.vehicle.secondary_height;
    let roll = r.acceleration(dof::BODY_ROLL);
    for (k, frame) in recording.frames.iter().enumerate() {
        let n = 2 * k;
        for (d, signals) in frame.dampers.iter().enumerate() {
            let truck = d / 2;
            let (bogie, body) = match n.checked_sub(1) {
                None => (0.0, 0.0),
                Some(m) => (
                    r.acceleration(dof::TRUCK_LATERAL[truck])[m],
                    r.floor_acceleration(truck)[m] - h * roll[m],
                ),
            };
            assert_eq!(signals.bogie_acceleration, Some(bogie), "tick {k}, damper {d}");
            assert_eq!(signals.body_acceleration, Some(body), "tick {k}, damper {d}");
            assert_eq!(signals.displacement, Some(r.damper(d, 0)[n]), "tick {k}, damper {d}");
            assert_eq!(signals.force, Some(r.damper(d, 2)[n]), "tick {k}, damper {d}");
        }
    }
    // Not a vacuous match: the trucks accelerate, differently, and unlike the body.
    let last = &recording.frames[999].dampers;
    let rms_of = |f: &dyn Fn(&controller::DamperSignals<f64>) -> f64, d: usize| {
        rms(&recording.frames.iter().map(|frame| f(&frame.dampers[d])).collect::<Vec<_>>())
    };
    let bogie = |s: &controller::DamperSignals<f64>| s.bogie_acceleration.unwrap();
    let body = |s: &controller::DamperSignals<f64>| s.body_acceleration.unwrap();
    assert!(rms_of(&bogie, 0) > 0.1 && rms_of(&bogie, 2) > 0.1, "{last:?}");
    assert!(rms_of(&bogie, 0) > 3.0 * rms_of(&body, 0));
    assert_ne!(last[0].bogie_acceleration, last[2].bogie_acceleration);
    assert_eq!(last[0].bogie_acceleration, last[1].bogie_acceleration);
}

/// The quarter car takes the bias through the same loop: skyhook `f = c_sh ẋ_s` on a body
/// velocity read `b` too high demands `c_sh b` on a track that barely moves the car (a 1 nm
/// sinusoid: true body velocities below 0.1 µm/s), at every tick to 10⁻⁵ of it; the unbiased run
/// demands nearly nothing. A list of four biases does not fit its one damper and is refused, naming the field.
#[test]
fn a_velocity_bias_reaches_the_quarter_car_s_skyhook() {
    let bias = 0.01;
    let quiet = QuarterCarSimulation {
        suspension: Suspension::quarter_car_preset("skyhook").unwrap(),
        track_amplitude_m: 1e-9,
        duration_s: 1.0,
        steady_window_s: 0.5,
        ..QuarterCarSimulation::default()
    };
    let biased = QuarterCarSimulation {
        sensor_bias: SensorBias { velocity_m_s: PerDamper::Every(bias), ..SensorBias::default() },
        ..quiet.clone()
    };
    let expected = 50e3 * bias;
    let worst = |r: &QuarterCarResult, target: f64| {
        r.desired_force.iter().fold(0.0f64, |m, f| m.max((f - target).abs()))
    };
    let (q, b) = (simulate_quarter_car(&quiet).unwrap(), simulate_quarter_car(&biased).unwrap());
    let (off_quiet, off_biased) = (worst(&q, 0.0), worst(&b, expected));
    println!("unbiased |f_d| ≤ {off_quiet:.2e} N; biased |f_d − c_sh b| ≤ {off_biased:.2e} N");
    assert!(
        off_quiet < 1e-5 * expected && off_biased < 1e-5 * expected,
        "{off_quiet}, {off_biased}"
    );
    let four = SensorBias { velocity_m_s: PerDamper::Each(vec![bias; 4]), ..SensorBias::default() };
    let error = simulate_quarter_car(&QuarterCarSimulation { sensor_bias: four, ..quiet })
        .unwrap_err()
        .to_string();
    assert!(error.contains("sensor_bias.velocity_m_s") && error.contains("= 4"), "{error}");
}

/// A bias that is not a finite number, in a run's TOML (`nan`, `inf`) or set in code, is
/// refused before the run with an error naming `sensor_bias.<field>` and the value; so is a
/// list that is not one bias per damper.
#[test]
fn a_non_finite_bias_is_refused_naming_the_field() {
    for (text, field, value) in [
        ("[sensor_bias]\ndisplacement_m = nan\n", "sensor_bias.displacement_m", "NaN"),
        ("[sensor_bias]\nforce_n = [0, 0, inf, 0]\n", "sensor_bias.force_n", "inf"),
        (
            "[sensor_bias]\nbogie_acceleration_m_s2 = -inf\n",
            "sensor_bias.bogie_acceleration_m_s2",
            "-inf",
        ),
        ("[sensor_bias]\nacceleration_m_s2 = [0.1, 0.1]\n", "sensor_bias.acceleration_m_s2", "2"),
    ] {
        let config: SimulationConfig = toml::from_str(text).unwrap();
        let error = simulate(&config).unwrap_err().to_string();
        assert!(error.contains(&format!("`{field}` = {value}")), "{text}: {error}");
    }
    let error = toml::from_str::<SimulationConfig>("[sensor_bias]\nforce = 1.0\n").unwrap_err();
    assert!(error.to_string().contains("force"), "{error}");
}
