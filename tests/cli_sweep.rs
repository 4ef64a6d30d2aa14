//! `mrtrain sweep` as a user meets it: a TOML sweep in, one row per run out (CSV or JSON), the
//! same table on every run, and one clear line for a bad description.

mod common;

use common::{mrtrain, scratch};

/// The table without its last column (`wall_time_s`, the only one that differs between runs).
fn without_wall_time(csv: &str) -> Vec<String> {
    csv.lines().map(|l| l.rsplit_once(',').unwrap().0.to_string()).collect()
}

#[test]
fn sweep_writes_one_row_per_run_and_reproduces_itself() {
    let dir = scratch("sweep");
    let config = dir.join("sweep.toml");
    std::fs::write(
        &config,
        "[base]\nduration_s = 6.0\n\n[grid]\nsuspensions = [\"passive\", \"nsf\"]\nseeds = [1, 2]\n",
    )
    .unwrap();
    let csv = dir.join("out.csv");
    let args = ["sweep", "--config", config.to_str().unwrap(), "--csv", csv.to_str().unwrap()];
    let output = mrtrain(&[&args[..], &["--quiet"]].concat());
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    assert!(output.stdout.is_empty() && output.stderr.is_empty(), "--csv and --quiet: silent");
    let table = std::fs::read_to_string(&csv).unwrap();
    let lines: Vec<&str> = table.lines().collect();
    assert!(lines[0].starts_with("run,suspension,speed_kmh,speed_m_s,seed,contact,current_a,"));
    assert!(lines[0].ends_with(",stable,wall_time_s"), "{}", lines[0]);
    assert_eq!(lines.len(), 1 + 4);
    assert!(lines[1].starts_with("0,passive,300,83.33333333333333,1,thesis-spring,,"));
    assert!(lines[4].starts_with("3,nsf,") && lines[4].contains(",2,thesis-spring,"));
    // Progress goes to stderr (lines when it is not a terminal); the table is the same.
    let again = mrtrain(&["sweep", "--config", config.to_str().unwrap()]);
    assert!(again.status.success());
    let stderr = String::from_utf8_lossy(&again.stderr);
    assert!(stderr.contains("4 runs") && stderr.matches("done").count() == 4, "{stderr}");
    let printed = String::from_utf8(again.stdout).unwrap();
    assert_eq!(without_wall_time(&printed), without_wall_time(&table));
    let json = mrtrain(&["sweep", "--config", config.to_str().unwrap(), "--json", "--quiet"]);
    let rows: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    assert_eq!(rows.as_array().unwrap().len(), 4);
    assert_eq!(rows[3]["suspension"], "nsf");
    assert_eq!(rows[0]["current_a"], serde_json::Value::Null);
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn a_bad_sweep_is_one_error_line_naming_the_field() {
    let dir = scratch("sweep-bad");
    let cases = [
        ("[grid]\nspeed = [300]\n", "unknown field `speed`"),
        ("[grid]\nsuspensions = [\"skyhok\"]\n", "unknown suspension `skyhok`"),
        ("[grid]\nspeeds_kmh = [0]\n", "speed_m_s"),
    ];
    for (k, (text, mentions)) in cases.iter().enumerate() {
        let config = dir.join(format!("bad{k}.toml"));
        std::fs::write(&config, text).unwrap();
        let output = mrtrain(&["sweep", "--config", config.to_str().unwrap()]);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{stderr}");
        assert!(!stderr.contains("panicked"), "{stderr}");
        let errors: Vec<&str> = stderr.lines().filter(|l| l.starts_with("error:")).collect();
        assert_eq!(errors.len(), 1, "{stderr}");
        assert!(errors[0].contains(mentions), "expected `{mentions}` in: {}", errors[0]);
    }
    std::fs::remove_dir_all(dir).ok();
}
