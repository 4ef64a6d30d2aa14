//! `mrtrain compare`, the main job: suspensions side by side on the same track, in parallel
//! threads, in the layout of thesis Tables 5.5/5.6; CSV, spectra, MCAP and summaries on disk.
//! The study itself is [`study::comparison::Comparison`]; this module parses and prints.

use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

use clap::Args;
use study::comparison::{Comparison, DEFAULT_SUSPENSIONS};
use study::report::{ComparisonTables, SeedTable};
use study::run::Run;
use study::writers::{
    WriteError, comparison_rows, write_seed_ratios, write_series, write_summary_files,
};

use super::CliError;
use super::progress::Progress;
use super::run_options::{RunOptions, describe_track, parse_seeds};

/// `mrtrain compare`.
#[derive(Args, Debug)]
pub struct CompareArgs {
    #[command(flatten)]
    options: RunOptions,
    /// Suspensions to compare (comma-separated presets; the first is the reference).
    #[arg(long, value_delimiter = ',', default_values = DEFAULT_SUSPENSIONS)]
    suspensions: Vec<String>,
    /// Output directory for CSV time series, MCAP logs and the summary.
    #[arg(long, default_value = "mrtrain-out")]
    out: PathBuf,
    /// Also write each run's full-rate time series (CSV and MCAP, about 80 MB per 30 s run) and
    /// its amplitude spectra; by default only the summary is written.
    #[arg(long)]
    series: bool,
    /// Repeat the comparison on several random-track seeds and report each seed's ratios to the
    /// reference with their mean and standard deviation (summary only): a comma-separated list
    /// of seeds and inclusive ranges, e.g. `1..32` or `1,4,10..12`.
    #[arg(long, value_delimiter = ',', value_parser = parse_seeds, conflicts_with = "seed")]
    seeds: Vec<Vec<u64>>,
    /// No progress on stderr (a bar on a terminal, one line per run otherwise).
    #[arg(long)]
    quiet: bool,
}

pub fn compare(args: CompareArgs) -> Result<(), CliError> {
    let base = args.options.config()?;
    let seeds: Vec<u64> = args.seeds.iter().flatten().copied().collect();
    if args.suspensions.is_empty() {
        return Err(CliError::input("--suspensions: name at least one suspension"));
    }
    for (i, name) in args.suspensions.iter().enumerate() {
        if args.suspensions[..i].contains(name) {
            return Err(CliError::input(format!(
                "--suspensions: `{name}` is named twice (its outputs would overwrite each other)"
            )));
        }
    }
    let presets = args.options.suspensions(&args.suspensions)?;
    let suspensions: Vec<_> = args.suspensions.iter().cloned().zip(presets).collect();
    let over_seeds = !seeds.is_empty();
    if over_seeds {
        eprintln!(
            "mrtrain compare: {} suspensions × {} seeds, {}",
            args.suspensions.len(),
            seeds.len(),
            describe_track(&base)
        );
    } else {
        eprintln!(
            "mrtrain compare: CRH3 15-DOF at {:.0} km/h for {} s (RK4 {} ms, control {} ms), {}",
            base.speed_m_s * 3.6,
            base.duration_s,
            base.dt_s * 1e3,
            base.control_period_s * 1e3,
            describe_track(&base)
        );
    }
    let started = Instant::now();
    let total = (suspensions.len() * seeds.len().max(1)) as u64;
    let progress = Progress::new(Some(total), "runs", args.quiet);
    let comparison = Comparison::run(
        &Run { config: base.clone(), rails: None },
        &suspensions,
        &seeds,
        study::batch::default_threads(),
        !over_seeds && args.series,
        &|| false,
        |name, seed| match seed {
            Some(seed) => progress.step(&format!("{name:<16} seed {seed} done")),
            None => progress.step(&format!("{name:<16} done")),
        },
    )
    .map_err(|e| CliError::input(e.to_string()))?;
    progress.finish();
    let elapsed = started.elapsed().as_secs_f64();
    eprintln!("{} runs in {elapsed:.2} s wall time", comparison.runs.len());
    std::fs::create_dir_all(&args.out)
        .map_err(|e| CliError::run(format!("cannot create {}: {e}", args.out.display())))?;
    let written = |e: WriteError| CliError::run(e.to_string());
    let mut out = std::io::stdout().lock();
    if over_seeds {
        let statistics = comparison.seed_statistics();
        let reference = &args.suspensions[0];
        let table = SeedTable { reference, seeds: &seeds, statistics: &statistics };
        write!(out, "{table}").map_err(CliError::output)?;
        write_seed_ratios(&args.out, &comparison).map_err(written)?;
        if args.options.json {
            writeln!(out, "{}", serde_json::json!({ "seeds": seeds, "runs": statistics }))
                .map_err(CliError::output)?;
        }
        return Ok(());
    }
    for run in &comparison.runs {
        if let Some(result) = &run.result {
            let [csv, mcap] = [".csv", ".mcap"].map(|e| args.out.join(run.suspension.clone() + e));
            write_series(result, &run.suspension, &csv, &mcap).map_err(written)?;
        }
    }
    let rows = comparison_rows(&comparison);
    write_summary_files(&args.out, &base, &rows).map_err(written)?;
    if args.options.json {
        let json = serde_json::json!({ "config": base, "runs": rows });
        let text = serde_json::to_string_pretty(&json).map_err(|e| CliError::run(e.to_string()))?;
        return writeln!(out, "{text}").map_err(CliError::output);
    }
    let files = match args.series {
        true => ", <suspension>.csv, <suspension>_spectrum.csv and <suspension>.mcap",
        false => " (--series adds the time series)",
    };
    write!(out, "{}", ComparisonTables(&rows)).map_err(CliError::output)?;
    writeln!(out, "\nwritten: {}/summary.csv, summary.json{files}", args.out.display())
        .map_err(CliError::output)
}
