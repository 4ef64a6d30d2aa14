//! `mrtrain compare`, the main job: suspensions side by side on the same track, in parallel
//! threads, in the layout of thesis Tables 5.5/5.6; CSV, spectra, MCAP and summaries on disk.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::Args;
use serde::Serialize;
use vehicle::signal::amplitude_spectrum;
use vehicle::simulation::{
    SimulationConfig, SimulationResult, Summary, run_batch, simulate, write_csv, write_mcap,
};
use vehicle::track::TrackConfig;

use super::CliError;
use super::run_options::{RunOptions, describe_track, preset};

/// Thesis Table 5.5 (RMS car-body accelerations) for passive / clipped NSV / NSF: lateral m/s²,
/// yaw rad/s². Its measured track is unpublished, so only ratios to passive are comparable.
const THESIS_TABLE_5_5: [(&str, f64, f64); 3] =
    [("passive", 0.1450, 0.0344), ("clipped-nsv", 0.0740, 0.0177), ("nsf", 0.0751, 0.0180)];

/// `mrtrain compare`.
#[derive(Args, Debug)]
pub struct CompareArgs {
    #[command(flatten)]
    options: RunOptions,
    /// Suspensions to compare (comma-separated presets; the first is the reference).
    #[arg(long, value_delimiter = ',', default_value = "passive,passive-off,clipped-nsv,nsf")]
    suspensions: Vec<String>,
    /// Output directory for CSV time series, MCAP logs and the summary.
    #[arg(long, default_value = "mrtrain-out")]
    out: PathBuf,
    /// Do not write time series (CSV/MCAP), only the summary.
    #[arg(long)]
    summary_only: bool,
    /// Repeat the comparison on several random-track seeds (comma-separated) and report each
    /// seed's ratios to the reference with their mean and standard deviation (summary only).
    #[arg(long, value_delimiter = ',', conflicts_with = "seed")]
    seeds: Vec<u64>,
}

/// One row of the comparison table and summary files.
#[derive(Serialize)]
struct ComparisonRow<'a> {
    suspension: &'a str,
    summary: &'a Summary,
    body_lateral_ratio: f64,
    body_yaw_ratio: f64,
    body_roll_ratio: f64,
    truck_lateral_ratio: [f64; 2],
    truck_yaw_ratio: [f64; 2],
    wall_time_s: f64,
}

pub fn compare(args: CompareArgs) -> Result<(), CliError> {
    let base = args.options.config()?;
    if args.suspensions.is_empty() {
        return Err(CliError::input("--suspensions: name at least one suspension"));
    }
    if !args.seeds.is_empty() {
        return compare_seeds(&args, &base);
    }
    let configs: Vec<(String, SimulationConfig)> = args
        .suspensions
        .iter()
        .map(|name| {
            Ok((name.clone(), SimulationConfig { suspension: preset(name)?, ..base.clone() }))
        })
        .collect::<Result<_, CliError>>()?;
    eprintln!(
        "mrtrain compare: CRH3 15-DOF at {:.0} km/h for {} s (RK4 {} ms, control {} ms), {}",
        base.speed_m_s * 3.6,
        base.duration_s,
        base.dt_s * 1e3,
        base.control_period_s * 1e3,
        describe_track(&base)
    );
    let started = Instant::now();
    let results = run_parallel(&configs)?;
    eprintln!("{} runs in {:.2} s wall time", results.len(), started.elapsed().as_secs_f64());

    let reference = &results[0].1.summary;
    let ratio = |a: f64, b: f64| if b > 0.0 { a / b } else { f64::NAN };
    let rows: Vec<ComparisonRow> = results
        .iter()
        .map(|(name, result, wall)| {
            let s = &result.summary;
            ComparisonRow {
                suspension: name,
                summary: s,
                body_lateral_ratio: ratio(s.body_lateral_rms, reference.body_lateral_rms),
                body_yaw_ratio: ratio(s.body_yaw_rms, reference.body_yaw_rms),
                body_roll_ratio: ratio(s.body_roll_rms, reference.body_roll_rms),
                truck_lateral_ratio: [0, 1]
                    .map(|i| ratio(s.truck_lateral_rms[i], reference.truck_lateral_rms[i])),
                truck_yaw_ratio: [0, 1]
                    .map(|i| ratio(s.truck_yaw_rms[i], reference.truck_yaw_rms[i])),
                wall_time_s: *wall,
            }
        })
        .collect();

    std::fs::create_dir_all(&args.out)
        .map_err(|e| CliError::run(format!("cannot create {}: {e}", args.out.display())))?;
    write_summary_files(&args.out, &base, &rows)?;
    if !args.summary_only {
        for (name, result, _) in &results {
            write_series(
                result,
                name,
                &args.out.join(format!("{name}.csv")),
                &args.out.join(format!("{name}.mcap")),
            )?;
        }
    }

    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    if args.options.json {
        let json = serde_json::json!({ "config": base, "runs": rows });
        writeln!(
            out,
            "{}",
            serde_json::to_string_pretty(&json).map_err(|e| CliError::run(e.to_string()))?
        )
        .map_err(CliError::output)?;
        return Ok(());
    }
    print_table(&mut out, &rows).map_err(CliError::output)?;
    writeln!(
        out,
        "\nwritten: {}/summary.csv, summary.json{}",
        args.out.display(),
        if args.summary_only {
            String::new()
        } else {
            ", <suspension>.csv, <suspension>_spectrum.csv and <suspension>.mcap".to_string()
        }
    )
    .map_err(CliError::output)
}

/// Ratios to the reference suspension on each seed, with mean and standard deviation.
fn compare_seeds(args: &CompareArgs, base: &SimulationConfig) -> Result<(), CliError> {
    let TrackConfig::Random(random) = &base.track else {
        return Err(CliError::input(
            "--seeds applies to a random track; the config's track is not random",
        ));
    };
    let mut configs = Vec::new();
    for &seed in &args.seeds {
        for name in &args.suspensions {
            let track = TrackConfig::Random(vehicle::track::RandomTrack { seed, ..*random });
            configs.push((
                format!("{name}@{seed}"),
                SimulationConfig { suspension: preset(name)?, track, ..base.clone() },
            ));
        }
    }
    eprintln!(
        "mrtrain compare: {} suspensions × {} seeds, {}",
        args.suspensions.len(),
        args.seeds.len(),
        describe_track(base)
    );
    let results = run_parallel(&configs)?;
    let per_seed = args.suspensions.len();
    // ratios[suspension][seed] = (lateral, yaw)
    let mut ratios = vec![Vec::new(); per_seed];
    for chunk in results.chunks(per_seed) {
        let reference = &chunk[0].1.summary;
        for (k, (_, result, _)) in chunk.iter().enumerate() {
            let s = &result.summary;
            ratios[k].push((
                s.body_lateral_rms / reference.body_lateral_rms,
                s.body_yaw_rms / reference.body_yaw_rms,
                s.body_lateral_rms,
                s.body_yaw_rms,
            ));
        }
    }
    let stats = |v: &[f64]| {
        let n = v.len() as f64;
        let mean = v.iter().sum::<f64>() / n;
        let sd = if v.len() > 1 {
            (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
        } else {
            0.0
        };
        (mean, sd)
    };
    let mut csv = String::from(
        "suspension,seed,body_lateral_rms_m_s2,body_yaw_rms_rad_s2,body_lateral_ratio,body_yaw_ratio\n",
    );
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    let mut json_rows = Vec::new();
    writeln!(
        out,
        "\nCar-body RMS acceleration ratios to {} over seeds {:?}",
        args.suspensions[0], args.seeds
    )
    .map_err(CliError::output)?;
    writeln!(
        out,
        "{:<16} {:>22} {:>22}   per-seed lateral ratios",
        "suspension", "lateral ratio (±sd)", "yaw ratio (±sd)"
    )
    .map_err(CliError::output)?;
    for (k, name) in args.suspensions.iter().enumerate() {
        let lateral: Vec<f64> = ratios[k].iter().map(|r| r.0).collect();
        let yaw: Vec<f64> = ratios[k].iter().map(|r| r.1).collect();
        let ((lm, ls), (ym, ys)) = (stats(&lateral), stats(&yaw));
        let each: Vec<String> = lateral.iter().map(|r| format!("{r:.3}")).collect();
        writeln!(
            out,
            "{name:<16} {lm:>14.3} ± {ls:<5.3} {ym:>14.3} ± {ys:<5.3}   {}",
            each.join(" ")
        )
        .map_err(CliError::output)?;
        for (seed, r) in args.seeds.iter().zip(&ratios[k]) {
            csv.push_str(&format!("{name},{seed},{:.6e},{:.6e},{:.4},{:.4}\n", r.2, r.3, r.0, r.1));
        }
        json_rows.push(serde_json::json!({"suspension": name, "lateral_ratio_mean": lm, "lateral_ratio_sd": ls, "yaw_ratio_mean": ym, "yaw_ratio_sd": ys, "lateral_ratios": lateral, "yaw_ratios": yaw}));
    }
    writeln!(out, "thesis Table 5.5: clipped-nsv 0.510 / 0.515, nsf 0.518 / 0.523 (lateral / yaw)")
        .map_err(CliError::output)?;
    std::fs::create_dir_all(&args.out)
        .map_err(|e| CliError::run(format!("cannot create {}: {e}", args.out.display())))?;
    std::fs::write(args.out.join("seeds.csv"), csv)
        .map_err(|e| CliError::run(format!("writing seeds.csv: {e}")))?;
    if args.options.json {
        writeln!(out, "{}", serde_json::json!({ "seeds": args.seeds, "runs": json_rows }))
            .map_err(CliError::output)?;
    }
    Ok(())
}

fn run_parallel(
    configs: &[(String, SimulationConfig)],
) -> Result<Vec<(String, SimulationResult, f64)>, CliError> {
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let outcomes = run_batch(configs.len(), threads, |i| {
        let (name, config) = &configs[i];
        let started = Instant::now();
        let outcome = simulate(config).map(|r| (r, started.elapsed().as_secs_f64()));
        if let Ok((_, wall)) = &outcome {
            eprintln!("  {name:<16} done in {wall:.3} s");
        }
        outcome
    });
    configs
        .iter()
        .zip(outcomes)
        .map(|((name, _), outcome)| match outcome {
            Some(Ok((result, wall))) => Ok((name.clone(), result, wall)),
            Some(Err(e)) => Err(CliError::input(format!("{name}: {e}"))),
            None => Err(CliError::run(format!("{name}: the run did not finish"))),
        })
        .collect()
}

fn print_table(out: &mut impl Write, rows: &[ComparisonRow]) -> std::io::Result<()> {
    writeln!(
        out,
        "\nCar body, RMS acceleration (thesis Table 5.5 layout); ratio to {}",
        rows[0].suspension
    )?;
    writeln!(
        out,
        "{:<16} {:>12} {:>7} {:>12} {:>7} {:>12} {:>7}",
        "suspension", "lat m/s²", "ratio", "yaw rad/s²", "ratio", "roll rad/s²", "ratio"
    )?;
    for r in rows {
        let s = r.summary;
        writeln!(
            out,
            "{:<16} {:>12.4} {:>7.3} {:>12.4} {:>7.3} {:>12.2e} {:>7.3}",
            r.suspension,
            s.body_lateral_rms,
            r.body_lateral_ratio,
            s.body_yaw_rms,
            r.body_yaw_ratio,
            s.body_roll_rms,
            r.body_roll_ratio
        )?;
    }
    writeln!(
        out,
        "\nTrucks, RMS acceleration (thesis Table 5.6 layout); ratio to {}",
        rows[0].suspension
    )?;
    writeln!(
        out,
        "{:<16} {:>11} {:>7} {:>11} {:>7} {:>11} {:>7} {:>11} {:>7}",
        "suspension",
        "lat1 m/s²",
        "ratio",
        "yaw1 r/s²",
        "ratio",
        "lat2 m/s²",
        "ratio",
        "yaw2 r/s²",
        "ratio"
    )?;
    for r in rows {
        let s = r.summary;
        writeln!(
            out,
            "{:<16} {:>11.4} {:>7.3} {:>11.4} {:>7.3} {:>11.4} {:>7.3} {:>11.4} {:>7.3}",
            r.suspension,
            s.truck_lateral_rms[0],
            r.truck_lateral_ratio[0],
            s.truck_yaw_rms[0],
            r.truck_yaw_ratio[0],
            s.truck_lateral_rms[1],
            r.truck_lateral_ratio[1],
            s.truck_yaw_rms[1],
            r.truck_yaw_ratio[1]
        )?;
    }
    writeln!(
        out,
        "\nRide comfort at the floor over the leading / trailing truck (UIC 513 lateral 6·aYP95, Sperling Wz)"
    )?;
    writeln!(
        out,
        "{:<16} {:>9} {:>9} {:>8} {:>8} {:>8} {:>10} {:>8}",
        "suspension",
        "N_y lead",
        "N_y trail",
        "Wz lead",
        "Wz trail",
        "windows",
        "force rms",
        "clipped"
    )?;
    for r in rows {
        let s = r.summary;
        match &s.floor_comfort {
            Some(c) => writeln!(
                out,
                "{:<16} {:>9.3} {:>9.3} {:>8.3} {:>8.3} {:>8} {:>8.0} N {:>7.1}%",
                r.suspension,
                c[0].n_y,
                c[1].n_y,
                c[0].sperling_wz,
                c[1].sperling_wz,
                c[0].windows,
                s.damper_force_rms[0],
                100.0 * s.clipped_fraction
            )?,
            None => writeln!(
                out,
                "{:<16} {}",
                r.suspension,
                s.comfort_note.as_deref().unwrap_or("n/a")
            )?,
        }
    }
    writeln!(
        out,
        "\nThesis Table 5.5 ratios to passive (its measured track is unpublished: compare ratios only):"
    )?;
    let (_, lat0, yaw0) = THESIS_TABLE_5_5[0];
    for (name, lat, yaw) in THESIS_TABLE_5_5 {
        writeln!(out, "  {name:<14} lateral {:.3}  yaw {:.3}", lat / lat0, yaw / yaw0)?;
    }
    Ok(())
}

fn write_summary_files(
    dir: &Path,
    base: &SimulationConfig,
    rows: &[ComparisonRow],
) -> Result<(), CliError> {
    let io = |e: std::io::Error| CliError::run(format!("writing {}: {e}", dir.display()));
    let mut csv = String::from(
        "suspension,body_lateral_rms_m_s2,body_lateral_ratio,body_yaw_rms_rad_s2,body_yaw_ratio,body_roll_rms_rad_s2,\
         truck1_lateral_rms_m_s2,truck1_yaw_rms_rad_s2,truck2_lateral_rms_m_s2,truck2_yaw_rms_rad_s2,\
         floor_leading_n_y,floor_trailing_n_y,floor_leading_wz,floor_trailing_wz,damper_ll_force_rms_n,clipped_fraction\n",
    );
    for r in rows {
        let s = r.summary;
        let (ny, wz) = match &s.floor_comfort {
            Some(c) => ([c[0].n_y, c[1].n_y], [c[0].sperling_wz, c[1].sperling_wz]),
            None => ([f64::NAN; 2], [f64::NAN; 2]),
        };
        csv.push_str(&format!(
            "{},{:.6e},{:.4},{:.6e},{:.4},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.4},{:.4},{:.4},{:.4},{:.2},{:.4}\n",
            r.suspension, s.body_lateral_rms, r.body_lateral_ratio, s.body_yaw_rms, r.body_yaw_ratio,
            s.body_roll_rms, s.truck_lateral_rms[0], s.truck_yaw_rms[0], s.truck_lateral_rms[1],
            s.truck_yaw_rms[1], ny[0], ny[1], wz[0], wz[1], s.damper_force_rms[0], s.clipped_fraction
        ));
    }
    std::fs::write(dir.join("summary.csv"), csv).map_err(io)?;
    let json = serde_json::json!({ "config": base, "runs": rows });
    let text = serde_json::to_string_pretty(&json).map_err(|e| CliError::run(e.to_string()))?;
    std::fs::write(dir.join("summary.json"), text).map_err(io)
}

/// Signals whose amplitude spectra `compare` writes (thesis Figs 5.19 and 5.23).
const SPECTRUM_SIGNALS: [&str; 6] =
    ["a_y_c", "a_phi_c", "a_theta_c", "a_y_t1", "a_phi_t1", "floor_leading_ay"];

/// Writes the one-sided amplitude spectra of [`SPECTRUM_SIGNALS`] up to 50 Hz as CSV.
fn write_spectra(result: &SimulationResult, path: &Path) -> std::io::Result<()> {
    let fs = 1.0 / result.config.dt_s;
    let spectra: Vec<(Vec<f64>, Vec<f64>)> = SPECTRUM_SIGNALS
        .iter()
        .map(|name| amplitude_spectrum(result.record.column(name).unwrap_or(&[]), fs))
        .collect();
    let mut text = String::from("frequency_hz");
    for name in SPECTRUM_SIGNALS {
        text.push_str(&format!(",{name}"));
    }
    text.push('\n');
    for (k, f) in spectra[0].0.iter().enumerate().take_while(|(_, f)| **f <= 50.0) {
        text.push_str(&format!("{f:.5}"));
        for (_, amplitude) in &spectra {
            text.push_str(&format!(",{:.6e}", amplitude[k]));
        }
        text.push('\n');
    }
    std::fs::write(path, text)
}

pub(super) fn write_series(
    result: &SimulationResult,
    name: &str,
    csv: &Path,
    mcap: &Path,
) -> Result<(), CliError> {
    write_csv(&result.record, csv)
        .map_err(|e| CliError::run(format!("writing {}: {e}", csv.display())))?;
    let spectrum = csv.with_file_name(format!("{name}_spectrum.csv"));
    write_spectra(result, &spectrum)
        .map_err(|e| CliError::run(format!("writing {}: {e}", spectrum.display())))?;
    write_mcap(&result.record, name, mcap)
        .map_err(|e| CliError::run(format!("writing {}: {e}", mcap.display())))?;
    Ok(())
}
