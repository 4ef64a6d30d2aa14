//! `mrtrain damper fit/check/loop/rig` end to end: a fit of synthetic rig files, its TOML read back
//! by `check` and `loop`, bad files refused with one error line and exit code 2, and the closed-loop
//! rig's CSV and MCAP log of the same run.

use identification::synthetic::SinusoidRecord;
use mr_model::{DamperModel, VepParams};
use std::path::{Path, PathBuf};
use std::process::Command;

mod common;

use common::mrtrain;

fn dir(name: &str) -> PathBuf {
    common::scratch(&format!("damper-{name}"))
}

/// Writes synthetic VEP tests (Table 4.2, 2 % noise) as one CSV with a `test` column, in mm/kN.
fn write_tests(path: &Path) {
    let model = DamperModel::Vep(VepParams::default());
    let mut text = String::from("\u{feff}test,t_s,x_mm,f_kn,current_a\n");
    for (k, current) in [0.0, 1.0, 2.0].into_iter().enumerate() {
        for (j, (frequency, amplitude)) in [(1.0, 0.006), (3.0, 0.004)].into_iter().enumerate() {
            let test = SinusoidRecord {
                frequency,
                amplitude,
                current,
                duration: 2.0,
                rate: 1000.0,
                noise: 0.02,
                seed: (k * 2 + j) as u64,
            };
            let r = test.generate(&model, 1e-3).unwrap();
            for n in 0..r.len() {
                text.push_str(&format!(
                    "{k}{j},{},{},{},{}\n",
                    r.time[n],
                    r.displacement[n] * 1e3,
                    r.force[n] * 1e-3,
                    r.current[n]
                ));
            }
        }
    }
    std::fs::write(path, text).unwrap();
}

#[test]
fn fit_then_check_and_loop_read_the_toml() {
    let d = dir("fit");
    let csv = d.join("rig.csv");
    write_tests(&csv);
    let toml = d.join("damper.toml");
    let out = mrtrain(&[
        "damper",
        "fit",
        "--csv",
        csv.to_str().unwrap(),
        "--out",
        toml.to_str().unwrap(),
        "--json",
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let nrmse = report["nrmse"].as_f64().unwrap();
    assert!((nrmse - 0.02).abs() < 0.003, "{nrmse}");
    let text = std::fs::read_to_string(&toml).unwrap();
    assert!(text.contains("[damper]\nstiffness = "), "{text}");
    let out = mrtrain(&[
        "damper",
        "check",
        "--params",
        toml.to_str().unwrap(),
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(String::from_utf8_lossy(&out.stdout).lines().count(), 7);
    let out = mrtrain(&[
        "damper",
        "loop",
        "--params",
        toml.to_str().unwrap(),
        "--freq",
        "3",
        "--amp",
        "0.004",
        "--current",
        "1",
        "--summary",
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    // Drop-in: the fitted file appended to a quarter-car config is its plant damper.
    let example_path = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/quarter-car.toml");
    let example = std::fs::read_to_string(example_path).unwrap();
    let config = d.join("quarter-car.toml");
    std::fs::write(&config, format!("{example}\n{text}")).unwrap();
    let out =
        mrtrain(&["quarter-car", "--config", config.to_str().unwrap(), "--law", "clipped-nsv"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    // ... and its fields pasted under [controller.damper] are the ECU controller's model.
    let fields = text.split_once("[damper]\n").unwrap().1;
    let ecu = ecu::config::EcuConfig::from_toml(&format!("[controller.damper]\n{fields}"), &config)
        .unwrap();
    let fitted = identification::from_toml(&text).unwrap();
    assert_eq!(mr_model::DamperModel::Vep(ecu.controller.damper), fitted);
}

#[test]
fn bouc_wen_fit_writes_its_own_table() {
    let d = dir("bouc-wen");
    let csv = d.join("rig.csv");
    write_tests(&csv);
    let toml = d.join("bw.toml");
    let (csv, toml_path) = (csv.to_str().unwrap(), toml.to_str().unwrap());
    let args =
        ["damper", "fit", "--csv", csv, "--model", "bouc-wen", "--current-law", "saturating"];
    let out = mrtrain(
        &[&args[..], &["--fix", "alpha.saturation_current=0.8", "--out", toml_path]].concat(),
    );
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.starts_with("model bouc_wen (saturating current law)"), "{stdout}");
    assert!(stdout.contains("alpha.saturation_current,8.000000e-1,,true"), "{stdout}");
    let text = std::fs::read_to_string(&toml).unwrap();
    assert!(text.contains("[bouc_wen.alpha.saturating]"), "{text}");
    let out = mrtrain(&[
        "damper",
        "loop",
        "--params",
        toml_path,
        "--freq",
        "2",
        "--amp",
        "0.005",
        "--current",
        "1",
        "--summary",
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
}

#[test]
fn bad_files_give_one_error_line_and_exit_2() {
    let d = dir("bad");
    let cases = [
        (
            "t_s,x_m,f_n,current_a\n0,0,0,0\n0.001,abc,0,0\n",
            "bad.csv:3: column `x_m`: not a number",
        ),
        (
            "t_s,x_m,f_n,current_a\n0,0,0,0\n0.001,0,0,0\n0.001,0,0,0\n0.002,0,0,0\n",
            "bad.csv:4: column `t_s`: time",
        ),
        ("t_s,x_m,f_n,current_a\n0,0,nan,0\n", "bad.csv:2: column `f_n`: not finite"),
        ("t_s,x_m,current_a\n0,0,0\n", "missing force column"),
    ];
    for (text, expected) in cases {
        let path = d.join("bad.csv");
        std::fs::write(&path, text).unwrap();
        let out = mrtrain(&["damper", "fit", "--csv", path.to_str().unwrap()]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{stderr}");
        assert_eq!(stderr.lines().count(), 1, "{stderr}");
        assert!(stderr.contains(expected), "{stderr} lacks {expected}");
    }
    let params = d.join("bad.toml");
    std::fs::write(&params, "[damper]\nstifness = 1.0\n").unwrap();
    let out =
        mrtrain(&["damper", "check", "--params", params.to_str().unwrap(), "--csv", "none.csv"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("stifness"));
    let out = mrtrain(&["damper", "fit", "--csv", "missing-file.csv"]);
    assert_eq!(out.status.code(), Some(2));
}

/// A fitted parameter file drops into every command: `simulate`, `compare`, `quarter-car` and
/// `rig` take `--damper FILE` (plant and, for a VEP file, controller), `mrtrain-ecu` too (its
/// controller); a Bouc–Wen file is the plant only, and the rig and the ECU refuse it.
#[test]
fn a_fitted_file_drops_into_every_command() {
    let d = dir("dropin");
    let fitted =
        VepParams { stiffness: 1.5e6, yield_force_per_current: 800.0, ..Default::default() };
    let vep = d.join("vep.toml");
    std::fs::write(&vep, identification::to_toml(&DamperModel::Vep(fitted), "fitted")).unwrap();
    let bouc_wen = d.join("bw.toml");
    std::fs::write(
        &bouc_wen,
        identification::to_toml(&DamperModel::BoucWen(Default::default()), "fitted"),
    )
    .unwrap();
    let vep_arg = vep.to_str().unwrap();

    let out = mrtrain(&[
        "simulate",
        "--suspension",
        "clipped-nsv",
        "--duration",
        "2",
        "--damper",
        vep_arg,
        "--json",
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(json["config"]["damper"]["stiffness"], 1.5e6);
    assert_eq!(json["config"]["suspension"]["controller"]["damper"]["stiffness"], 1.5e6);

    let out = mrtrain(&["quarter-car", "--law", "clipped-nsv", "--damper", vep_arg, "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let out = mrtrain(&[
        "compare",
        "--duration",
        "6",
        "--suspensions",
        "passive,nsf",
        "--damper",
        vep_arg,
        "--out",
        d.join("out").to_str().unwrap(),
        "--json",
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let out = mrtrain(&[
        "rig",
        "--speeds",
        "80",
        "--currents",
        "0.5",
        "--duration",
        "6",
        "--damper",
        vep_arg,
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));

    let ecu = PathBuf::from(env!("CARGO_BIN_EXE_mrtrain"))
        .with_file_name(format!("mrtrain-ecu{}", std::env::consts::EXE_SUFFIX));
    let out = Command::new(&ecu).args(["--damper", vep_arg, "--print-config"]).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let config: toml::Table = toml::from_str(&String::from_utf8_lossy(&out.stdout)).unwrap();
    assert_eq!(config["controller"]["damper"]["stiffness"].as_float(), Some(1.5e6));

    let bw_arg = bouc_wen.to_str().unwrap();
    let out = mrtrain(&[
        "simulate",
        "--suspension",
        "clipped-nsv",
        "--duration",
        "2",
        "--damper",
        bw_arg,
    ]);
    assert!(
        out.status.success(),
        "a Bouc–Wen plant runs: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let out = mrtrain(&["rig", "--speeds", "80", "--currents", "0.5", "--damper", bw_arg]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("VEP"));
    let out = Command::new(&ecu).args(["--damper", bw_arg, "--print-config"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    std::fs::remove_dir_all(d).ok();
}

/// `damper rig --mcap` logs the run it prints: the log's channels hold exactly the CSV's columns
/// with their units, one message per CSV row, at the CSV's times and with its values (to the
/// CSV's ten significant digits).
#[test]
fn rig_log_holds_the_rows_of_its_csv() {
    let path = dir("rig").join("rig.mcap");
    let log = ["--cycles", "2", "--mcap", path.to_str().unwrap()];
    let csv = String::from_utf8(stdout_of(&CLIPPED_NSV_RIG, &log)).unwrap();
    let mut lines = csv.lines();
    let header: Vec<(String, String)> = lines
        .next()
        .unwrap()
        .split(',')
        .map(|h| {
            let (name, unit) = h.split_once(" [").unwrap();
            (name.to_string(), unit.trim_end_matches(']').to_string())
        })
        .collect();
    let rows: Vec<Vec<f64>> =
        lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    assert_eq!(rows.len(), 1001, "2 cycles at 2 Hz sampled every ms, and the last sample");
    let log = telemetry::read_log(&path).unwrap();
    std::fs::remove_dir_all(path.parent().unwrap()).ok();
    let mut logged = vec![("t".to_string(), "s".to_string())];
    for (topic, channel) in &log.channels {
        assert!(topic.starts_with("/clipped-nsv/"), "{topic}");
        assert_eq!(log.topic(topic).len(), rows.len(), "{topic}: a message per CSV row");
        let schema: serde_json::Value = serde_json::from_str(&channel.schema).unwrap();
        for (name, field) in schema["properties"].as_object().unwrap() {
            logged.push((name.clone(), field["description"].as_str().unwrap().to_string()));
        }
    }
    let (mut sorted_header, mut sorted_logged) = (header.clone(), logged);
    sorted_header.sort();
    sorted_logged.sort();
    assert_eq!(sorted_logged, sorted_header, "the log's fields are the CSV's columns");
    for (topic, messages) in &log.messages {
        for (row, message) in rows.iter().zip(messages) {
            assert_eq!(message.log_time, (row[0] * 1e9).round() as u64, "{topic}");
            for (name, value) in message.value.as_object().unwrap() {
                let column = header.iter().position(|(n, _)| n == name).unwrap();
                let (logged, printed) = (value.as_f64().unwrap(), row[column]);
                assert!(
                    (logged - printed).abs() <= 1e-9 * logged.abs(),
                    "{name}: {logged} vs {printed}"
                );
            }
        }
    }
    let current = header.iter().position(|(n, _)| n == "current").unwrap();
    assert!(rows.iter().any(|r| r[current] > 0.1), "the law commands a current");
    for (law, freq, flag) in [("nsf", "0", "--freq"), ("active-nsv", "2", "--law")] {
        assert_refused_naming(
            &["damper", "rig", "--law", law, "--freq", freq, "--amp", "0.01"],
            flag,
        );
    }
}

/// `mrtrain args` is refused as bad input (exit code 2) with one line of stderr containing
/// `naming` (the flag, and the value where given).
fn assert_refused_naming(args: &[&str], naming: &str) {
    let output = mrtrain(args);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{args:?}: {stderr}");
    assert!(stderr.contains(naming) && stderr.lines().count() == 1, "{args:?}: {stderr}");
}

/// The stdout of `mrtrain args extra`, which must succeed.
fn stdout_of(args: &[&str], extra: &[&str]) -> Vec<u8> {
    let output = mrtrain(&[args, extra].concat());
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    output.stdout
}

/// Column `k` of a CSV on stdout (the header skipped), as printed.
fn csv_column(csv: &[u8], k: usize) -> Vec<String> {
    let text = std::str::from_utf8(csv).unwrap();
    text.lines().skip(1).map(|l| l.split(',').nth(k).unwrap().to_string()).collect()
}

/// A clipped-NSV rig run whose output was fingerprinted before the rig had sensor-error options.
const CLIPPED_NSV_RIG: [&str; 8] =
    ["damper", "rig", "--law", "clipped-nsv", "--freq", "2", "--amp", "0.01"];

/// The fingerprint of [`CLIPPED_NSV_RIG`] as it printed before it had sensor-noise or bias
/// options (commit 9c749a5).
const RIG_BEFORE_SENSOR_ERRORS: u64 = 0xc0b4_9ef6_1830_d9e1;

/// FNV-1a (64 bit) of `bytes`: a fingerprint of a whole output.
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes
        .iter()
        .fold(0xcbf2_9ce4_8422_2325, |h, &b| (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3))
}

/// `damper rig` without sensor noise prints, byte for byte, what it printed before it had noise
/// options (the fingerprint of commit 9c749a5's output), also with seed 0 and zero deviations
/// given; force or stroke noise changes the currents it commands (not the stroke it prints), a
/// seed gives the same output twice, and a negative deviation is refused naming its flag.
#[test]
fn rig_sensor_noise_changes_the_run_and_no_noise_is_the_run_before_noise() {
    let args = CLIPPED_NSV_RIG;
    let run = |extra: &[&str]| stdout_of(&args, extra);
    let quiet = run(&[]);
    assert_eq!(fnv1a(&quiet), RIG_BEFORE_SENSOR_ERRORS, "the output before noise options");
    let zero = ["--noise-seed", "0", "--noise-displacement", "0", "--noise-force", "0"];
    assert_eq!(run(&zero), quiet);
    for noise in [["--noise-force", "200"], ["--noise-displacement", "1e-4"]] {
        let noisy = run(&[&noise[..], &["--noise-seed", "7"]].concat());
        assert_eq!(csv_column(&noisy, 1), csv_column(&quiet, 1), "{noise:?}: the true stroke");
        let (currents, before) = (csv_column(&noisy, 2), csv_column(&quiet, 2));
        let changed = currents.iter().zip(&before).filter(|(a, b)| a != b).count();
        assert!(changed > before.len() / 2, "{noise:?}: {changed} currents changed");
        assert_eq!(run(&[&noise[..], &["--noise-seed", "7"]].concat()), noisy, "{noise:?}");
    }
    for flag in ["--noise-force", "--noise-displacement"] {
        let negative = format!("{flag}=-1");
        assert_refused_naming(&[&args[..], &[negative.as_str()]].concat(), &format!("{flag} -1"));
    }
}

/// `damper rig --bias-displacement M --bias-force F`: zero biases print, byte for byte, what
/// the rig printed before it had sensor-error options (the fingerprint of clipped NSV above); an
/// LVDT bias `b` moves every desired force of NSF (`f = k x + f_c sign v`, k = −15 kN/m) by
/// `k b` on the same true stroke, and a force bias changes the currents (the force sensor feeds
/// the observer); a negative bias is a bias, a non-finite one is refused naming its flag.
#[test]
fn rig_sensor_bias_shifts_the_demand_and_zero_bias_is_the_run_before_bias() {
    let zero = ["--bias-displacement", "0", "--bias-force", "0"];
    assert_eq!(fnv1a(&stdout_of(&CLIPPED_NSV_RIG, &zero)), RIG_BEFORE_SENSOR_ERRORS);
    let args = ["damper", "rig", "--law", "nsf", "--freq", "2", "--amp", "0.01"];
    let run = |extra: &[&str]| stdout_of(&args, extra);
    let numbers = |csv: &[u8], k: usize| -> Vec<f64> {
        csv_column(csv, k).iter().map(|v| v.parse().unwrap()).collect()
    };
    let quiet = run(&[]);
    assert_eq!(run(&zero), quiet);
    let biased = run(&["--bias-displacement", "-0.002"]);
    assert_eq!(csv_column(&biased, 1), csv_column(&quiet, 1), "the true stroke");
    let shift: Vec<f64> =
        numbers(&biased, 3).iter().zip(numbers(&quiet, 3)).map(|(b, q)| b - q).collect();
    assert!(shift.iter().all(|s| (s - 30.0).abs() < 1e-6), "k b = 30 N: {:?}", &shift[..4]);
    let forced = run(&["--bias-force", "300"]);
    let (currents, unforced) = (csv_column(&forced, 2), csv_column(&quiet, 2));
    let changed = currents.iter().zip(&unforced).filter(|(a, b)| a != b).count();
    assert!(changed > 100, "{changed} currents changed");
    for (flag, value) in [("--bias-force", "nan"), ("--bias-displacement", "inf")] {
        assert_refused_naming(&[&args[..], &[flag, value]].concat(), flag);
    }
}
