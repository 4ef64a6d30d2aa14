//! The CLI as a user meets it: the main job, example configs, and one clear line for bad input.

use std::process::Output;

mod common;

use common::{mrtrain, scratch};

fn example(name: &str) -> String {
    format!("{}/examples/{name}", env!("CARGO_MANIFEST_DIR"))
}

/// A failed run prints exactly one `error: …` line naming the problem, exits with 2, and
/// never shows a panic.
fn assert_clean_error(output: &Output, mentions: &str) {
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "stderr: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    let errors: Vec<&str> = stderr.lines().filter(|l| l.starts_with("error:")).collect();
    assert_eq!(errors.len(), 1, "{stderr}");
    assert!(errors[0].contains(mentions), "expected `{mentions}` in: {}", errors[0]);
}

#[test]
fn compare_writes_the_table_and_every_file() {
    let out = scratch("compare");
    let output = mrtrain(&["compare", "--duration", "6", "--out", out.to_str().unwrap()]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let written: Vec<_> =
        std::fs::read_dir(&out).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(written.len(), 2, "by default only summary.csv and summary.json: {written:?}");
    let output =
        mrtrain(&["compare", "--duration", "6", "--series", "--out", out.to_str().unwrap()]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let table = String::from_utf8_lossy(&output.stdout);
    for row in ["passive ", "passive-off", "clipped-nsv", "nsf"] {
        assert!(table.contains(row), "{table}");
    }
    assert!(table.contains("Table 5.5") && table.contains("Table 5.6"));
    for file in [
        "summary.csv",
        "summary.json",
        "passive.csv",
        "nsf.mcap",
        "clipped-nsv.mcap",
        "nsf_spectrum.csv",
    ] {
        assert!(out.join(file).is_file(), "{file} missing");
    }
    let summary = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    assert_eq!(summary.lines().count(), 5, "header + four suspensions");
    std::fs::remove_dir_all(out).ok();
}

#[test]
fn compare_over_a_seed_range_and_a_repeated_suspension() {
    let out = scratch("compare-seeds");
    let output = mrtrain(&[
        "compare",
        "--duration",
        "6",
        "--seeds",
        "1..3",
        "--suspensions",
        "passive,nsf",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let seeds = std::fs::read_to_string(out.join("seeds.csv")).unwrap();
    assert_eq!(seeds.lines().count(), 1 + 2 * 3, "{seeds}");
    assert_clean_error(&mrtrain(&["compare", "--suspensions", "passive,passive"]), "named twice");
    assert_clean_error(&mrtrain(&["compare", "--seeds", "5..2"]), "range");
    std::fs::remove_dir_all(out).ok();
}

#[test]
fn every_example_config_runs() {
    let vehicle_examples = [
        "crh3-clipped-nsv.toml",
        "crh3-nsf-chinese-track.toml",
        "crh3-passive.toml",
        "crh3-creep.toml",
    ];
    // Every TOML in examples/ is one of these, so a new or renamed example is run too.
    let mut on_disk: Vec<String> = std::fs::read_dir(example(""))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|name| name.ends_with(".toml"))
        .collect();
    on_disk.sort();
    let mut listed: Vec<String> = vehicle_examples
        .iter()
        .chain(&["quarter-car.toml", "sweep.toml"])
        .map(|s| s.to_string())
        .collect();
    listed.sort();
    assert_eq!(on_disk, listed);
    for name in vehicle_examples {
        let output =
            mrtrain(&["simulate", "--config", &example(name), "--duration", "1", "--json"]);
        assert!(output.status.success(), "{name}: {}", String::from_utf8_lossy(&output.stderr));
        let json: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
        assert!(json["summary"]["body_lateral_rms"].as_f64().unwrap() > 0.0, "{name}");
    }
    let output = mrtrain(&[
        "quarter-car",
        "--config",
        &example("quarter-car.toml"),
        "--law",
        "active-skyhook",
        "--json",
    ]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let json: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    // docs/physics.md §4: ideal skyhook 50 kN·s/m reduces the steady-state peak acceleration by ~26 %.
    let reduction = json["acceleration_reduction_percent"].as_f64().unwrap();
    assert!((reduction - 26.0).abs() < 5.0, "{reduction}");
    // The sweep example: 2 speeds × (2 presets + 1 current + 2 gains) × 2 seeds = 20 runs.
    let output = mrtrain(&["sweep", "--config", &example("sweep.toml"), "--quiet"]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    assert_eq!(String::from_utf8_lossy(&output.stdout).lines().count(), 1 + 20);
}

#[test]
fn bad_configurations_give_one_clear_error_line() {
    let dir = scratch("bad");
    let write = |name: &str, text: &str| {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        path.to_str().unwrap().to_string()
    };
    let cases = [
        (dir.join("missing.toml").to_str().unwrap().to_string(), "cannot read config"),
        (write("type.toml", "speed_m_s = \"fast\"\n"), "speed_m_s"),
        (write("mass.toml", "[vehicle]\nbody_mass = -26100.0\n"), "body_mass"),
        (write("unknown.toml", "speed_kmh = 300\n"), "speed_kmh"),
        (write("speed.toml", "speed_m_s = 0.0\n"), "speed_m_s"),
        (
            write(
                "law.toml",
                "[suspension]\nkind = \"mr\"\n[suspension.controller.law.nsv]\nstiffness = 5e3\n",
            ),
            "law.stiffness",
        ),
    ];
    for (path, mentions) in &cases {
        assert_clean_error(&mrtrain(&["simulate", "--config", path]), mentions);
    }
    assert_clean_error(&mrtrain(&["simulate", "--speed", "0"]), "--speed");
    assert_clean_error(&mrtrain(&["simulate", "--suspension", "magic"]), "unknown suspension");
    assert_clean_error(&mrtrain(&["compare", "--spectrum", "french"]), "--spectrum");
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn damper_loop_prints_the_sanity_figures() {
    let output = mrtrain(&[
        "damper",
        "loop",
        "--freq",
        "3",
        "--amp",
        "0.004",
        "--current",
        "2.0",
        "--summary",
    ]);
    assert!(output.status.success());
    let text = String::from_utf8_lossy(&output.stdout);
    let values: Vec<f64> =
        text.lines().nth(1).unwrap().split(',').map(|v| v.parse().unwrap()).collect();
    // docs/physics.md §1: 3291 / −3808 N at 2 A (±3 %); a damper dissipates energy.
    assert!((values[0] - 3291.0).abs() < 0.03 * 3808.0, "{text}");
    assert!((values[1] + 3808.0).abs() < 0.03 * 3808.0, "{text}");
    assert!(values[2] > 0.0);
    let csv = mrtrain(&[
        "damper",
        "loop",
        "--freq",
        "3",
        "--amp",
        "0.004",
        "--current",
        "0.5",
        "--dt",
        "1e-3",
    ]);
    let rows = String::from_utf8_lossy(&csv.stdout).lines().count();
    assert_eq!(rows, 1 + 334, "header + one 3 Hz cycle at 1 ms including its start");
    assert_clean_error(
        &mrtrain(&["damper", "loop", "--freq", "-3", "--amp", "0.004", "--current", "1"]),
        "--freq",
    );
    // A frequency too low for a loop blames the frequency (it used to blame --dt).
    assert_clean_error(
        &mrtrain(&["damper", "loop", "--freq", "1e-9", "--amp", "0.004", "--current", "1"]),
        "--freq 0.000000001: one cycle",
    );
    let output = mrtrain(&["damper", "loop", "--freq", "3"]);
    assert_eq!(output.status.code(), Some(2), "missing flags are a usage error");
}

/// A TOML error names the offending key's line, not the table header the parser reports.
#[test]
fn a_config_error_names_the_line_of_the_bad_key() {
    let path = scratch("bad-key").join("bad.toml");
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    std::fs::write(
        &path,
        "speed_m_s = 80.0\n\n[suspension]\nkind = \"mr\"\n[suspension.controller.law.nsv]\nstifness = 3.0\n",
    )
    .unwrap();
    assert_clean_error(
        &mrtrain(&["simulate", "--config", path.to_str().unwrap()]),
        "line 6 (`stifness = 3.0`): unknown field `stifness`",
    );
    std::fs::remove_dir_all(path.parent().unwrap()).ok();
}

/// `mrtrain stability` finds the thesis vehicle's linear critical speed; bad speeds are input
/// errors (exit code 2) naming the flag.
#[test]
fn stability_reports_a_critical_speed_and_rejects_bad_speeds() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_mrtrain"))
        .args(["stability", "--speeds", "100:200:50", "--modes", "1"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("linear critical speed: 143.9 km/h")
            || text.contains("linear critical speed: 144.0 km/h"),
        "{text}"
    );
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_mrtrain"))
        .args(["stability", "--speeds", "200:100:10"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--speeds"));
}

/// `tune` writes its history and report, never ends worse than its start, reproduces itself bit
/// for bit, and names a bad law.
#[test]
fn tune_writes_a_reproducible_history_and_report() {
    let out = scratch("tune");
    let args = [
        "tune",
        "--law",
        "skyhook",
        "--seeds",
        "1",
        "--duration",
        "10",
        "--max-iterations",
        "3",
        "--json",
        "--out",
        out.to_str().unwrap(),
    ];
    let output = mrtrain(&args);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let report: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    let value =
        |a: &serde_json::Value| a["comfort"].as_f64().unwrap() + a["penalty"].as_f64().unwrap();
    assert!(value(&report["best"]) <= value(&report["start"]));
    let history = std::fs::read_to_string(out.join("tune-skyhook-mr-nmv-history.csv")).unwrap();
    assert!(history.starts_with("evaluation,value,best,damping\n"), "{history}");
    assert_eq!(history.lines().count(), report["history"].as_array().unwrap().len() + 1);
    for (file, header) in [
        ("bogie", "comfort,truck_lateral_ratio,damping"),
        ("force", "comfort,peak_force_n,damping"),
    ] {
        let front =
            std::fs::read_to_string(out.join(format!("tune-skyhook-mr-nmv-pareto-{file}.csv")))
                .unwrap();
        assert!(front.starts_with(header) && front.lines().count() >= 2, "{front}");
    }
    assert_eq!(mrtrain(&args).stdout, output.stdout, "same inputs, same report");
    assert_clean_error(&mrtrain(&["tune", "--law", "lqr"]), "--law: unknown tuned law `lqr`");
}

/// A negative flag value is a value: it reaches the check that names what is wrong with it,
/// instead of clap's "unexpected argument '-1'" (every flag of every command, one rule).
#[test]
fn negative_flag_values_are_checked_not_taken_for_flags() {
    let cases: [(&[&str], &str); 7] = [
        (&["rig", "--speeds", "100", "--currents", "0", "--duration", "-1"], "duration"),
        (&["rig", "--speeds", "100", "--currents", "0", "--force-scale", "-1"], "scale"),
        (
            &["stability", "--speeds", "100", "--suspension", "passive-on", "--current", "-1"],
            "current",
        ),
        (
            &[
                "stability",
                "--speeds",
                "100",
                "--suspension",
                "passive-on",
                "--velocity-amplitude",
                "-0.5",
            ],
            "amplitude",
        ),
        (&["stability", "--speeds", "100", "--modes", "-1"], "--modes"),
        (&["tune", "--law", "skyhook", "--duration", "-1"], "duration"),
        (&["simulate", "--seed", "-3"], "--seed"),
    ];
    for (args, mentions) in cases {
        let output = mrtrain(args);
        assert!(
            !String::from_utf8_lossy(&output.stderr).contains("unexpected argument"),
            "{args:?}"
        );
        assert_clean_error(&output, mentions);
    }
}
