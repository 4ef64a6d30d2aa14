//! `mrtrain rig`: the roller-rig grid of thesis chapter 3 — passive-on MR dampers at constant
//! currents × speeds with the creep contact: lateral N_y, car-body Wd RMS, bogie 95th-percentile
//! 1 s RMS, EN 14363 stability, best current per speed; as a table or JSON, and as CSV and an
//! SVG heat map on request.

use std::io::Write;
use std::path::PathBuf;

use clap::Args;
use study::rig::rig_grid;
use study::writers::{write_rig_csv, write_rig_heatmap};
use vehicle::simulation::SimulationConfig;
use vehicle::track::TrackConfig;

use super::CliError;
use super::run_options::{read_toml, spectrum};
use super::stability::parse_speeds;

/// `mrtrain rig`.
#[derive(Args, Debug)]
pub struct RigArgs {
    /// Speeds, km/h (`start:stop:step` or a comma list).
    #[arg(long, default_value = "80,120,160,200,250,280,320,350")]
    speeds: String,
    /// Currents, A (comma list).
    #[arg(long, default_value = "0,0.4,0.8,1.2,1.6,2.0")]
    currents: String,
    /// Track spectrum: german-low, german-high or chinese.
    #[arg(long)]
    spectrum: Option<String>,
    /// Simulated time per cell, s.
    #[arg(long, default_value_t = 30.0)]
    duration: f64,
    /// Vehicle: `thesis` (Table 5.4) or `creep-default`.
    #[arg(long, default_value = "thesis")]
    vehicle: String,
    /// Damper force scale (1 = the type-C damper of docs/physics.md §1; about 5 stands in for the thesis's
    /// ≈ 20 kN type-A damper): k, c0, ci1, ci2, d0, d1, f0 × scale.
    #[arg(long, default_value_t = 1.0)]
    force_scale: f64,
    /// TOML run configuration (vehicle, damper, track, `[creep]`).
    #[arg(long)]
    config: Option<PathBuf>,
    /// The MR dampers' parameter file (from `mrtrain damper fit`, a VEP model: the grid runs the
    /// passive-on law through the controller's inverse of it).
    #[arg(long)]
    damper: Option<PathBuf>,
    /// Print JSON instead of the table.
    #[arg(long)]
    json: bool,
    /// Also write the grid as CSV (one row per cell) to this file.
    #[arg(long, value_name = "PATH")]
    csv: Option<PathBuf>,
    /// Also write an SVG heat map of N_y over currents × speeds to this file.
    #[arg(long, value_name = "PATH.svg")]
    heatmap: Option<PathBuf>,
}

pub fn rig(args: RigArgs) -> Result<(), CliError> {
    let mut config = match &args.config {
        Some(path) => read_toml(path)?,
        None => SimulationConfig::default(),
    };
    config.duration_s = args.duration;
    if let Some(path) = &args.damper {
        match study::damper_file::read(path).map_err(CliError::input)? {
            mr_model::DamperModel::Vep(params) => config.damper = params,
            other => {
                return Err(CliError::input(format!(
                    "--damper {}: the rig grid needs a VEP damper (the controller's inverse), not \
                     a {} model",
                    path.display(),
                    other.name()
                )));
            }
        }
    }
    if args.config.is_none() || args.vehicle != "thesis" {
        config.vehicle = study::stability::vehicle(&args.vehicle)
            .map_err(|e| CliError::input(format!("--vehicle: {e}")))?;
    }
    if let Some(name) = &args.spectrum {
        let TrackConfig::Random(random) = &mut config.track else {
            return Err(CliError::input("--spectrum applies to a random track"));
        };
        random.spectrum = spectrum(name)?;
    }
    let speeds = parse_speeds(&args.speeds)?;
    let currents: Vec<f64> = args
        .currents
        .split(',')
        .map(|c| c.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| CliError::input(format!("--currents {}: expected a,b,c A", args.currents)))?;
    if currents.is_empty() || currents.iter().any(|c| !(c.is_finite() && (0.0..=2.0).contains(c))) {
        return Err(CliError::input(format!("--currents {}: each in [0, 2] A", args.currents)));
    }
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let grid = rig_grid(&config, &speeds, &currents, args.force_scale, threads, &|| false, |_| {})
        .map_err(|e| CliError::input(e.to_string()))?;
    if let Some(path) = &args.csv {
        write_rig_csv(&grid, path).map_err(|e| CliError::run(e.to_string()))?;
    }
    if let Some(path) = &args.heatmap {
        let title = format!(
            "Roller-rig grid: N_y = 6·a_YP95 (worse floor point), damper force × {}, {} s per cell",
            args.force_scale, args.duration
        );
        write_rig_heatmap(&grid, &title, path).map_err(|e| CliError::run(e.to_string()))?;
    }
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    if args.json {
        let text = serde_json::to_string_pretty(&grid).map_err(|e| CliError::run(e.to_string()))?;
        return writeln!(out, "{text}").map_err(CliError::output);
    }
    writeln!(out, "N_y (6·aYP95, worse floor point); * best current, ! EN 14363 unstable")
        .map_err(CliError::output)?;
    let header: Vec<String> = currents.iter().map(|c| format!("{c:>8.1} A")).collect();
    writeln!(out, "{:>10} {}", "km/h", header.join(" ")).map_err(CliError::output)?;
    for (s, speed) in speeds.iter().enumerate() {
        let row: Vec<String> = (0..currents.len())
            .map(|c| {
                let cell = &grid.cells[s * currents.len() + c];
                let mark = if grid.best_current[s] == Some(c) { '*' } else { ' ' };
                let flag = if cell.stable == Some(false) { '!' } else { ' ' };
                match cell.n_y {
                    Some(n) => format!("{n:>8.3}{mark}{flag}"),
                    None => format!("{:>8}{mark}{flag}", "-"),
                }
            })
            .collect();
        writeln!(out, "{speed:>10.0} {}", row.join(" ")).map_err(CliError::output)?;
    }
    Ok(())
}
