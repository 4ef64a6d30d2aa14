//! Regression pins: the closed loop's outputs, byte for byte, for every preset.
//!
//! These hashes were taken before the closed loop was rewritten as one generic loop (the
//! `Plant`/`ClosedLoop` refactor): a change of the loop's arithmetic or order of operations shows
//! here, however small. A deliberate physics change updates them, and says so in its commit.
//! (The summary hashes changed twice, when the EN 14363 bogie criterion joined the summary and
//! when it moved from the truck centres to the frame points above the wheelsets; the CSV hashes
//! are the originals.)
//! (The rail columns `rail_*` joined the record after these pins were taken: the CSV hashes are
//! of the file without them, so they still pin every other column byte for byte, and
//! `the_rail_columns_are_the_track_under_each_wheelset` checks the new ones.)
//! (Floating-point results do not depend on the optimisation level: Rust never contracts or
//! reassociates float operations, so the debug test build gives the release binary's bytes.)

mod common;

use common::{fnv1a, without_rail_columns};
use vehicle::simulation::{
    PerDamper, QuarterCarSimulation, SensorBias, SensorNoise, SimulationConfig, Suspension,
    simulate, simulate_quarter_car, write_csv,
};

fn csv_hash(config: &SimulationConfig, tag: &str) -> (u64, u64) {
    let result = simulate(config).expect("run");
    let path = std::env::temp_dir().join(format!("mrtrain-pin-{}-{tag}.csv", std::process::id()));
    write_csv(&result.record, &path).expect("write csv");
    let bytes = without_rail_columns(&std::fs::read(&path).expect("read csv"));
    std::fs::remove_file(&path).ok();
    let summary = serde_json::to_string(&result.summary).expect("summary json");
    (fnv1a(&bytes), fnv1a(summary.as_bytes()))
}

fn five_seconds(suspension: Suspension) -> SimulationConfig {
    SimulationConfig { suspension, duration_s: 5.0, ..SimulationConfig::default() }
}

/// (preset, CSV hash, summary hash) of a 5 s run on the default track.
const VEHICLE: [(&str, u64, u64); 13] = [
    ("passive", 0x90985bbd8a9ed2d0, 0x3acf4200e77c1ab6),
    ("passive-off", 0x2e3aa3e04d99cb3f, 0x9eaa9ad8c0afaa15),
    ("passive-on", 0xd9d9fd87768572ed, 0x012adad3ae2d2ec1),
    ("clipped-nsv", 0x14b53ed96ae94e26, 0xd26e7074469e4306),
    ("nsf", 0x36cd026705f7852a, 0xd562de4facfb1af1),
    ("skyhook", 0x6f1bcd8f83f6d4cc, 0x830c526317177523),
    ("on-off-skyhook", 0xe81efeb6f13f228c, 0xa395169b2a303e35),
    ("groundhook", 0x1e77a883c1740bb5, 0x6704686f9b421643),
    ("add", 0x5a013f4a7b58e109, 0x1a1655b85f74ffa8),
    ("viscous", 0x382b6e649210f570, 0xb6c0db33433138f6),
    ("active-nsv", 0xd3dd15f0bccabaef, 0x023543417c0b40e6),
    ("active-nsf", 0x4312130a0a68d99b, 0x450d8340a6152648),
    ("active-skyhook", 0x7f0b08f0ad0bcf25, 0xa6accd74945f3a1e),
];

#[test]
fn every_vehicle_preset_gives_its_pinned_csv_and_summary() {
    let mut got = Vec::new();
    for (name, _, _) in VEHICLE {
        let (csv, summary) = csv_hash(&five_seconds(Suspension::preset(name).unwrap()), name);
        got.push(format!("    (\"{name}\", {csv:#018x}, {summary:#018x}),"));
    }
    let expected: Vec<String> =
        VEHICLE.iter().map(|(n, c, s)| format!("    (\"{n}\", {c:#018x}, {s:#018x}),")).collect();
    assert_eq!(got, expected, "\n{}\n", got.join("\n"));
}

/// A clipped-NSV run with sensor noise on every signal: the noise draws are pinned too. A zero
/// bias given on every signal (per damper and for all, +0.0 and −0.0) leaves the run as pinned:
/// the loop adds no bias that is 0 (not even `+0.0`, which would turn a −0.0 sample into +0.0).
#[test]
fn noisy_sensors_give_the_pinned_csv() {
    let zero_bias = SensorBias {
        displacement_m: PerDamper::Each(vec![0.0; 4]),
        force_n: PerDamper::Every(0.0),
        velocity_m_s: PerDamper::Each(vec![0.0, -0.0, 0.0, 0.0]),
        acceleration_m_s2: PerDamper::Every(-0.0),
        bogie_acceleration_m_s2: PerDamper::Each(vec![0.0; 4]),
    };
    for sensor_bias in [SensorBias::default(), zero_bias] {
        let config = SimulationConfig {
            sensor_bias,
            sensor_noise: SensorNoise {
                seed: 7,
                displacement_m: 1e-5,
                force_n: 5.0,
                velocity_m_s: 1e-3,
                acceleration_m_s2: 1e-2,
                // Drawn last for each damper: a deviation would shift every later draw (0 draws none).
                bogie_acceleration_m_s2: 0.0,
            },
            ..five_seconds(Suspension::preset("clipped-nsv").unwrap())
        };
        let (csv, summary) = csv_hash(&config, "noisy");
        assert_eq!(
            (csv, summary),
            (0xad73ee26bfcee81b, 0xaa866fcd5e31989f),
            "got ({csv:#018x}, {summary:#018x})"
        );
    }
}

/// (law, result hash) of a 10 s quarter-car run (the default run before it became 40 s).
const QUARTER_CAR: [(&str, u64); 9] = [
    ("passive", 0xfb1a9b3ae1099922),
    ("passive-off", 0x06f73fc3f117a3d4),
    ("clipped-nsv", 0xaca50208c2464c18),
    ("nsf", 0x649c650e96800277),
    ("skyhook", 0xb754a36f550ed581),
    ("active-nsv", 0x9194d07b4ffbceb4),
    ("active-nsv-300", 0x25e858bfa5991698),
    ("active-nsf", 0xf39b974243790aeb),
    ("active-skyhook", 0x9e2b6de55d477c50),
];

#[test]
fn every_quarter_car_law_gives_its_pinned_result() {
    let mut got = Vec::new();
    for (name, _) in QUARTER_CAR {
        let config = QuarterCarSimulation {
            suspension: Suspension::quarter_car_preset(name).unwrap(),
            duration_s: 10.0,
            ..QuarterCarSimulation::default()
        };
        let result = simulate_quarter_car(&config).expect("run");
        let hash = fnv1a(serde_json::to_string(&result).unwrap().as_bytes());
        got.push(format!("    (\"{name}\", {hash:#018x}),"));
    }
    let expected: Vec<String> =
        QUARTER_CAR.iter().map(|(n, h)| format!("    (\"{n}\", {h:#018x}),")).collect();
    assert_eq!(got, expected, "\n{}\n", got.join("\n"));
}

/// Streaming the rows to the CSV and MCAP files and summarising online gives the in-memory run's
/// bytes.
#[test]
fn a_streamed_run_writes_the_same_csv_mcap_and_summary() {
    let config = five_seconds(Suspension::preset("nsf").unwrap());
    let expected = csv_hash(&config, "in-memory");
    let run = config.validated().unwrap();
    let track = run.track().unwrap();
    let dir = std::env::temp_dir();
    let (csv_path, mcap_path, whole_mcap) = (
        dir.join(format!("mrtrain-pin-{}-stream.csv", std::process::id())),
        dir.join(format!("mrtrain-pin-{}-stream.mcap", std::process::id())),
        dir.join(format!("mrtrain-pin-{}-whole.mcap", std::process::id())),
    );
    let sinks = (
        vehicle::simulation::CsvRows::create(&csv_path).unwrap(),
        vehicle::simulation::McapRows::create(&mcap_path, "nsf").unwrap(),
    );
    let (summary, (csv, mcap)) = run.simulate_streaming(run.build(&track).unwrap(), sinks).unwrap();
    csv.finish().unwrap();
    mcap.finish().unwrap();
    let bytes = without_rail_columns(&std::fs::read(&csv_path).unwrap());
    let streamed = (fnv1a(&bytes), fnv1a(serde_json::to_string(&summary).unwrap().as_bytes()));
    assert_eq!(streamed, expected);
    let record = simulate(&config).unwrap().record;
    vehicle::simulation::write_mcap(&record, "nsf", &whole_mcap).unwrap();
    assert_eq!(std::fs::read(&mcap_path).unwrap(), std::fs::read(&whole_mcap).unwrap());
    for path in [csv_path, mcap_path, whole_mcap] {
        std::fs::remove_file(path).ok();
    }
}

/// The rail columns hold the track under each wheelset: wheelset j meets the rails wheelset 1 met
/// `τ_j = offset_j / V` earlier (at 250 km/h the delays of the default spacing, 2.5, 17.5 and
/// 20 m, are whole numbers of 1 ms steps), and the two rails differ by the track's gauge
/// irregularity (non-zero on the default random track).
#[test]
fn the_rail_columns_are_the_track_under_each_wheelset() {
    let config = SimulationConfig {
        speed_m_s: 250.0 / 3.6,
        ..five_seconds(Suspension::preset("passive").unwrap())
    };
    let record = simulate(&config).unwrap().record;
    let dt = record.time()[1] - record.time()[0];
    let spacing = vehicle::track::WheelsetSpacing {
        half_truck_spacing_m: config.vehicle.half_truck_spacing,
        half_wheelbase_m: config.vehicle.half_wheelbase,
    };
    let delays = spacing.delays_s(config.speed_m_s).unwrap();
    for (j, delay) in delays.iter().enumerate().skip(1) {
        let lag = (delay / dt).round() as usize;
        assert!((lag as f64 * dt - delay).abs() < 1e-9, "delay {delay} s not a whole step");
        for side in 0..2 {
            let (lead, trailing) = (record.rail(0, side), record.rail(j, side));
            for n in lag..record.len() {
                assert!(
                    (trailing[n] - lead[n - lag]).abs() < 1e-12,
                    "wheelset {} side {side} at sample {n}: {} vs {}",
                    j + 1,
                    trailing[n],
                    lead[n - lag]
                );
            }
        }
    }
    let gauge: f64 =
        (0..record.len()).map(|n| (record.rail(0, 0)[n] - record.rail(0, 1)[n]).abs()).sum();
    assert!(gauge > 0.0, "left and right rails differ");
    let alignment: f64 = record.rail(0, 0).iter().map(|y| y.abs()).sum();
    assert!(alignment / record.len() as f64 > 1e-4, "the random track is in the columns");
}
