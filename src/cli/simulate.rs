//! `mrtrain simulate`: one 15-DOF run from a TOML config and/or flags, in process or with the
//! currents from an ECU (`--hil`).

use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

use clap::Args;
use study::writers::partial_name;
use vehicle::simulation::{CsvRows, McapRows, SimulationError, Suspension};

use super::CliError;
use super::run_options::{RunOptions, describe_track};

/// `mrtrain simulate`.
#[derive(Args, Debug)]
pub struct SimulateArgs {
    #[command(flatten)]
    options: RunOptions,
    /// Suspension preset (overrides the config's `[suspension]`).
    #[arg(long)]
    suspension: Option<String>,
    /// Write the time series as CSV to this file.
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Write the time series as MCAP to this file.
    #[arg(long)]
    mcap: Option<PathBuf>,
    /// Hardware in the loop: take the MR dampers' currents from a running
    /// `mrtrain-ecu --lock-step` at udp://HOST:PORT (one exchange per control tick).
    #[arg(long)]
    hil: Option<String>,
}

/// A failed run: the ECU link's failures are run errors (exit 1), everything else comes from
/// the configuration (exit 2).
fn simulation_error(error: SimulationError) -> CliError {
    match error {
        SimulationError::External(_) => CliError::run(error.to_string()),
        _ => CliError::input(error.to_string()),
    }
}

pub fn simulate_command(args: SimulateArgs) -> Result<(), CliError> {
    let mut config = args.options.config()?;
    let name = args.suspension.clone().unwrap_or_else(|| "configured".into());
    if let Some(name) = &args.suspension
        && let Some(suspension) = args.options.suspensions(std::slice::from_ref(name))?.pop()
    {
        config.suspension = suspension;
    }
    eprintln!(
        "mrtrain simulate: {name} at {:.0} km/h for {} s, {}",
        config.speed_m_s * 3.6,
        config.duration_s,
        describe_track(&config)
    );
    let started = Instant::now();
    let run = config.validated().map_err(|e| CliError::input(e.to_string()))?;
    let track = run.track().map_err(|e| CliError::input(e.to_string()))?;
    let hil = match &args.hil {
        None => None,
        Some(url) => {
            if !matches!(config.suspension, Suspension::Mr { .. }) {
                return Err(CliError::input(
                    "--hil needs an MR suspension (the ECU commands MR dampers)",
                ));
            }
            Some(super::hil::HilController::connect(url, config.control_period_s)?)
        }
    };
    // Rows stream to the CSV and MCAP files as the run goes (under temporary names, renamed when
    // complete); the summary is computed online.
    let csv_partial = args.csv.as_deref().map(partial_name);
    let mcap_partial = args.mcap.as_deref().map(partial_name);
    let open = || -> Result<(Option<CsvRows>, Option<McapRows>), CliError> {
        let csv = csv_partial.as_deref().map(CsvRows::create).transpose();
        let csv = csv.map_err(|e| CliError::run(format!("--csv: {e}")))?;
        let mcap = mcap_partial.as_deref().map(|p| McapRows::create(p, &name)).transpose();
        Ok((csv, mcap.map_err(|e| CliError::run(format!("--mcap: {e}")))?))
    };
    let outcome = open().and_then(|sinks| {
        let (summary, (csv, mcap)) = match hil {
            None => run.build(&track).and_then(|l| run.simulate_streaming(l, sinks)),
            Some(ecu) => run.build_with(&track, ecu).and_then(|l| run.simulate_streaming(l, sinks)),
        }
        .map_err(simulation_error)?;
        csv.map_or(Ok(()), CsvRows::finish).map_err(|e| CliError::run(format!("--csv: {e}")))?;
        mcap.map_or(Ok(0), McapRows::finish).map_err(|e| CliError::run(format!("--mcap: {e}")))?;
        Ok(summary)
    });
    let pairs = [(csv_partial, &args.csv), (mcap_partial, &args.mcap)];
    let summary = match outcome {
        Ok(summary) => {
            for (partial, path) in &pairs {
                if let (Some(partial), Some(path)) = (partial, path) {
                    std::fs::rename(partial, path)
                        .map_err(|e| CliError::run(format!("{}: {e}", path.display())))?;
                }
            }
            summary
        }
        Err(error) => {
            for (partial, _) in &pairs {
                if let Some(partial) = partial {
                    std::fs::remove_file(partial).ok();
                }
            }
            return Err(error);
        }
    };
    eprintln!("done in {:.3} s", started.elapsed().as_secs_f64());
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    if args.options.json {
        let json = serde_json::json!({ "suspension": name, "config": config, "summary": summary });
        return writeln!(
            out,
            "{}",
            serde_json::to_string_pretty(&json).map_err(|e| CliError::run(e.to_string()))?
        )
        .map_err(CliError::output);
    }
    let s = &summary;
    writeln!(out, "car body RMS: lateral {:.4} m/s², yaw {:.4} rad/s², roll {:.2e} rad/s²; max lateral {:.4} m/s²",
        s.body_lateral_rms, s.body_yaw_rms, s.body_roll_rms, s.body_lateral_max).map_err(CliError::output)?;
    writeln!(
        out,
        "truck RMS: lateral {:.4} / {:.4} m/s², yaw {:.4} / {:.4} rad/s²",
        s.truck_lateral_rms[0], s.truck_lateral_rms[1], s.truck_yaw_rms[0], s.truck_yaw_rms[1]
    )
    .map_err(CliError::output)?;
    if let Some(b) = &s.bogie_stability {
        writeln!(
            out,
            "EN 14363 bogie criterion: {} (worst 100 m RMS {:.3} m/s² = {:.2} × limit {:.2} m/s², f0 {:.2} Hz)",
            if b.stable { "stable" } else { "UNSTABLE" },
            b.worst_rms,
            b.worst_ratio,
            b.limit,
            b.frequency_hz
        )
        .map_err(CliError::output)?;
    }
    if let Some(c) = &s.floor_comfort {
        writeln!(out, "floor comfort N_y (6·aYP95): leading {:.3}, trailing {:.3} over {} windows; Sperling Wz {:.3} / {:.3}",
            c[0].n_y, c[1].n_y, c[0].windows, c[0].sperling_wz, c[1].sperling_wz).map_err(CliError::output)?;
    }
    Ok(())
}
