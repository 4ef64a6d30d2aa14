//! `mrtrain tune`: a law's gains tuned for ride comfort over speeds × seeds
//! ([`study::tune::TuneStudy`]); this module parses and prints.

use std::io::Write;
use std::path::PathBuf;

use clap::Args;
use study::tune::{
    Actuation, Assessment, Objective, SearchOptions, TradeOff, TuneProgress, TuneStudy, TunedLaw,
};
use vehicle::simulation::SimulationConfig;

use super::CliError;
use super::progress::Progress;
use super::run_options::parse_seeds;
use super::run_options::read_toml;

/// `mrtrain tune`.
#[derive(Args, Debug)]
pub struct TuneArgs {
    /// The law to tune: nsv, nsf, skyhook, groundhook, hybrid, modal-skyhook or lqg.
    #[arg(long)]
    law: String,
    /// What to minimise (ratio to passive at the floor points): nmv (N_y = 6 a_YP95), wd-rms,
    /// sperling, or weighted (their mean).
    #[arg(long, default_value = "nmv")]
    objective: String,
    /// Running speeds, km/h (comma-separated).
    #[arg(long, value_delimiter = ',', default_value = "300")]
    speeds: Vec<f64>,
    /// Random-track seeds: a comma-separated list of seeds and inclusive ranges (`1..5`).
    #[arg(long, value_delimiter = ',', value_parser = parse_seeds, default_value = "1..5")]
    seeds: Vec<Vec<u64>>,
    /// Limit on the peak damper force, N (exceeding it is penalised).
    #[arg(long)]
    max_force: Option<f64>,
    /// Limit on the peak damper stroke about the static position, m (exceeding it is penalised).
    #[arg(long)]
    max_stroke: Option<f64>,
    /// mr (MR dampers through the controller) or semi-active (the ideal semi-active bound).
    #[arg(long, default_value = "mr")]
    actuation: String,
    /// Simulated time of each run, s (ride comfort needs at least 5 s).
    #[arg(long, default_value_t = 30.0)]
    duration: f64,
    /// Most Nelder–Mead iterations.
    #[arg(long, default_value_t = 40)]
    max_iterations: u64,
    /// Points per gain of the Pareto sweep over the gains' bounds (its grid has this to the
    /// power of the number of gains points, each run at every speed × seed; 0: no front).
    #[arg(long, default_value_t = 5)]
    pareto_points: usize,
    /// TOML base run configuration (vehicle, track, contact, controller settings).
    #[arg(long)]
    config: Option<PathBuf>,
    /// Directory for the convergence history (CSV) and the report (JSON).
    #[arg(long, default_value = "mrtrain-out")]
    out: PathBuf,
    /// Print the report as JSON instead of the text summary.
    #[arg(long)]
    json: bool,
    /// Nothing on stderr but errors (else a counter on a terminal, one line per evaluation
    /// otherwise).
    #[arg(long)]
    quiet: bool,
}

fn name<T: std::str::FromStr<Err = study::names::NameError>>(
    flag: &str,
    value: &str,
) -> Result<T, CliError> {
    value.parse().map_err(|e: study::names::NameError| CliError::input(format!("{flag}: {e}")))
}

fn describe(gains: &[f64], names: &[&str]) -> String {
    names.iter().zip(gains).map(|(n, g)| format!("{n} = {g:.4}")).collect::<Vec<_>>().join(", ")
}

fn line(a: &Assessment) -> String {
    format!(
        "objective {:.4} (comfort {:.4} + penalty {:.4}); ratios to passive (mean ± sd): N_y \
         {:.3} ± {:.3}, Wd RMS {:.3}, Wz {:.3}, body lateral RMS {:.3} ± {:.3}, truck lateral \
         RMS {:.3} ± {:.3}; peak force {:.0} N, peak stroke {:.1} mm, bogie criterion {:.3} of \
         the limit",
        a.value(),
        a.comfort,
        a.penalty,
        a.nmv_ratio,
        a.nmv_ratio_sd,
        a.wd_rms_ratio,
        a.sperling_ratio,
        a.body_lateral_ratio,
        a.body_lateral_ratio_sd,
        a.truck_lateral_ratio,
        a.truck_lateral_ratio_sd,
        a.peak_force_n,
        a.peak_stroke_m * 1e3,
        a.bogie_worst_ratio
    )
}

pub fn tune(args: TuneArgs) -> Result<(), CliError> {
    let mut base: SimulationConfig = match &args.config {
        Some(path) => read_toml(path)?,
        None => SimulationConfig::default(),
    };
    base.duration_s = args.duration;
    base.validate().map_err(|e| CliError::input(e.to_string()))?;
    let study = TuneStudy {
        base,
        law: name::<TunedLaw>("--law", &args.law)?,
        objective: name::<Objective>("--objective", &args.objective)?,
        actuation: name::<Actuation>("--actuation", &args.actuation)?,
        speeds_m_s: args.speeds.iter().map(|v| v / 3.6).collect(),
        seeds: args.seeds.iter().flatten().copied().collect(),
        max_force_n: args.max_force,
        max_stroke_m: args.max_stroke,
        search: SearchOptions { max_iterations: args.max_iterations, ..SearchOptions::default() },
        pareto_points: args.pareto_points,
        threads: study::batch::default_threads(),
    };
    if !args.quiet {
        eprintln!(
            "mrtrain tune: {} ({}) for {}, {} speed(s) × {} seed(s) per evaluation, at most {} \
         iterations",
            args.law,
            args.actuation,
            args.objective,
            study.speeds_m_s.len(),
            study.seeds.len().max(1),
            args.max_iterations
        );
    }
    let evaluations = Progress::new(None, "evaluations", args.quiet);
    let sweep = std::sync::OnceLock::new();
    let report = study
        .run_with(&|| false, |step| match step {
            TuneProgress::Evaluation { count, best } => {
                evaluations.step(&format!("evaluation {count}: best {best:.4}"));
            }
            TuneProgress::ParetoRun { total } => {
                let bar = sweep.get_or_init(|| {
                    evaluations.finish();
                    Progress::new(Some(total as u64), "Pareto sweep", args.quiet)
                });
                bar.step("run done");
            }
        })
        .map_err(|e| CliError::input(e.to_string()))?;
    evaluations.finish();
    if let Some(bar) = sweep.get() {
        bar.finish();
    }
    std::fs::create_dir_all(&args.out)
        .map_err(|e| CliError::run(format!("{}: {e}", args.out.display())))?;
    let stem = format!("tune-{}-{}-{}", args.law, args.actuation, args.objective);
    let history = args.out.join(format!("{stem}-history.csv"));
    let json_path = args.out.join(format!("{stem}.json"));
    let pareto = [
        (TradeOff::BogieAcceleration, args.out.join(format!("{stem}-pareto-bogie.csv"))),
        (TradeOff::DamperForce, args.out.join(format!("{stem}-pareto-force.csv"))),
    ];
    let json = serde_json::to_string_pretty(&report).map_err(|e| CliError::run(e.to_string()))?;
    std::fs::write(&history, report.history_csv())
        .and_then(|()| std::fs::write(&json_path, &json))
        .and_then(|()| {
            pareto.iter().try_for_each(|(trade_off, path)| {
                std::fs::write(path, report.pareto_csv(*trade_off))
            })
        })
        .map_err(|e| CliError::run(format!("{}: {e}", args.out.display())))?;
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    if args.json {
        return writeln!(out, "{json}").map_err(CliError::output);
    }
    let names: Vec<&str> = report.bounds.iter().map(|b| b.name).collect();
    let text = format!(
        "start: {}\n  {}\nbest:  {}\n  {}\n{} iterations, {} evaluations; history {}, report \
         {}, Pareto fronts (comfort vs bogie acceleration / peak damper force) {}, {}",
        describe(&report.start_gains, &names),
        line(&report.start),
        describe(&report.best_gains, &names),
        line(&report.best),
        report.iterations,
        report.history.len(),
        history.display(),
        json_path.display(),
        pareto[0].1.display(),
        pareto[1].1.display()
    );
    writeln!(out, "{text}").map_err(CliError::output)
}
