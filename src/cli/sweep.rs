//! `mrtrain sweep`: a sweep description (TOML: a grid on a base run, or a list of runs) run on
//! every core into a tidy table ([`study::sweep`]); this module parses, reports progress and
//! writes.

use std::io::Write;
use std::path::PathBuf;

use clap::Args;
use study::sweep::{Sweep, execute, table_csv, table_json};

use super::CliError;
use super::progress::Progress;
use super::run_options::read_toml;

/// `mrtrain sweep`.
#[derive(Args, Debug)]
pub struct SweepArgs {
    /// TOML sweep description: `[base]` (a run config) and `[grid]` (`speeds_kmh`,
    /// `suspensions`, `currents_a`, `[grid.gains]` with `law`, `actuation` and
    /// `[grid.gains.values]`, `seeds`, `contacts`), or `[[runs]]` with `label` and `[runs.config]`.
    #[arg(long)]
    config: PathBuf,
    /// Write the table to this CSV file (else it is printed).
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Print the table as JSON (an array of rows; NaN as null).
    #[arg(long)]
    json: bool,
    /// Threads (default: every core).
    #[arg(long)]
    threads: Option<usize>,
    /// Nothing on stderr but errors (else a progress bar on a terminal, one line per run
    /// otherwise).
    #[arg(long)]
    quiet: bool,
}

pub fn sweep(args: SweepArgs) -> Result<(), CliError> {
    let description: Sweep = read_toml(&args.config)?;
    let runs = description
        .runs()
        .map_err(|e| CliError::input(format!("{}: {e}", args.config.display())))?;
    let threads = match args.threads {
        Some(0) => return Err(CliError::input("--threads 0: must be >= 1")),
        Some(n) => n,
        None => study::batch::default_threads(),
    };
    if !args.quiet {
        eprintln!("mrtrain sweep: {} runs on {threads} thread(s)", runs.len());
    }
    let progress = Progress::new(Some(runs.len() as u64), "runs", args.quiet);
    let rows = execute(&runs, threads, &|| false, |i| {
        let c = &runs[i].columns;
        progress.step(&format!("run {i} done ({} at {} km/h)", c.suspension, c.speed_kmh));
    })
    .map_err(|e| CliError::run(e.to_string()))?;
    progress.finish();
    if let Some(path) = &args.csv {
        study::writers::atomically(path, |p| std::fs::write(p, table_csv(&rows)))
            .map_err(|e| CliError::run(e.to_string()))?;
    }
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    if args.json {
        let text = serde_json::to_string_pretty(&table_json(&rows))
            .map_err(|e| CliError::run(e.to_string()))?;
        writeln!(out, "{text}").map_err(CliError::output)
    } else if args.csv.is_none() {
        write!(out, "{}", table_csv(&rows)).map_err(CliError::output)
    } else {
        Ok(())
    }
}
