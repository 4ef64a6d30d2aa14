//! `mrtrain damper loop|fit|check|rig`: the sinusoid test of the forward model, identification of
//! a model from rig records, the errors of a parameter file on records, and one damper under a
//! law's controller on the rig in closed loop ([`study::damper_rig`]).

use super::CliError;
use clap::{Args, Subcommand, ValueEnum};
use identification::{ColumnSpec, CsvOptions, FitOptions, Record, TestError, load_csv};
use mr_model::{
    BoucWenParams, DamperModel, SinusoidTest, SinusoidTestError, SpencerParams, VepParams,
};
use std::io::{BufWriter, Write};
use std::path::PathBuf;
use study::damper_rig::{RigError, SinusoidStroke};
use vehicle::simulation::{PerDamper, SensorBias, SensorNoise, SimulationError};

#[derive(Subcommand, Debug)]
pub enum DamperCommand {
    /// Sinusoidal displacement test `x = A sin 2πft` from rest at constant current; prints CSV
    /// `t,x,v,force` (s, m, m/s, N) of the last cycle, or its summary.
    Loop(LoopArgs),
    /// Fit a damper model to rig records (CSV) by bounded least squares over all tests jointly;
    /// prints parameters with standard errors and per-test errors, writes the parameter TOML.
    Fit(FitArgs),
    /// Per-test errors (NRMSE, peak force, energy per cycle) of a parameter file on records.
    Check(CheckArgs),
    /// One MR damper on the test rig in closed loop: a law's controller commands it along the
    /// stroke `x = A sin 2πft` from rest; prints CSV `t [s],displacement [m],current [A],
    /// desired_force [N],force [N]` of every sample, and logs it as MCAP on request. The
    /// controller sees the stroke and the force, with seeded sensor noise and a constant bias on
    /// request.
    Rig(RigArgs),
}

#[derive(Args, Debug)]
pub struct RigArgs {
    /// The law: an MR preset (passive-off, passive-on, clipped-nsv, nsf, …).
    #[arg(long)]
    law: String,
    /// Stroke frequency, Hz.
    #[arg(long)]
    freq: f64,
    /// Stroke amplitude, m.
    #[arg(long)]
    amp: f64,
    /// Cycles from rest.
    #[arg(long, default_value_t = 5)]
    cycles: u32,
    /// Sample interval of the rig and the controller, s.
    #[arg(long, default_value_t = 1e-3)]
    dt: f64,
    /// Seed of the sensor noise (a 15-DOF run's `sensor_noise.seed`).
    #[arg(long, default_value_t = 0)]
    noise_seed: u64,
    /// Standard deviation of the noise on the stroke the controller sees (LVDT), m (a 15-DOF
    /// run's `sensor_noise.displacement_m`; 0 = none).
    #[arg(long, default_value_t = 0.0)]
    noise_displacement: f64,
    /// Standard deviation of the noise on the force the controller sees (strain gauge), N (a
    /// 15-DOF run's `sensor_noise.force_n`; 0 = none).
    #[arg(long, default_value_t = 0.0)]
    noise_force: f64,
    /// Constant bias on the stroke the controller sees (LVDT), m (a 15-DOF run's
    /// `sensor_bias.displacement_m`; 0 = none).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    bias_displacement: f64,
    /// Constant bias on the force the controller sees (strain gauge), N (a 15-DOF run's
    /// `sensor_bias.force_n`; 0 = none).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    bias_force: f64,
    /// Also log the run as MCAP here (channels `/<law>/rig` and `/<law>/damper`).
    #[arg(long, value_name = "PATH")]
    mcap: Option<PathBuf>,
}

/// The current-law kind of a Bouc–Wen or Spencer fit.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum LawChoice {
    /// `p0 + p1 i + p2 i²`.
    Polynomial,
    /// `p0 + Δp (1 − exp(−i/i_s))`.
    Saturating,
    /// Fit both, keep the lower AIC.
    Both,
}

/// The model family to fit.
#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum ModelChoice {
    /// The thesis's VEP model (the controller's inverse uses it).
    Vep,
    /// The simple Bouc–Wen model.
    BoucWen,
    /// Spencer's phenomenological model.
    Spencer,
}

#[derive(Args, Debug)]
pub struct RecordArgs {
    /// CSV files of rig tests (several, and/or a `test` column).
    #[arg(long, num_args = 1.., required = true)]
    csv: Vec<PathBuf>,
    /// Column mappings `signal=header[:unit]` (signal t x v f i u test).
    #[arg(long, num_args = 1..)]
    columns: Vec<String>,
    /// Gain of the current driver, A/V, for a voltage column.
    #[arg(long)]
    voltage_gain: Option<f64>,
    /// Coil current of files without a current column, A.
    #[arg(long)]
    current: Option<f64>,
    /// Moving-average window (samples) before differentiating the displacement.
    #[arg(long, default_value_t = 0)]
    smoothing: usize,
    /// Longest integration step, s: longer record intervals are substepped.
    #[arg(long, default_value_t = 1e-3)]
    max_step: f64,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
}

#[derive(Args, Debug)]
pub struct FitArgs {
    #[command(flatten)]
    records: RecordArgs,
    /// Model to fit.
    #[arg(long, value_enum, default_value = "vep")]
    model: ModelChoice,
    /// Hold a parameter: `name=value` (SI).
    #[arg(long, num_args = 1..)]
    fix: Vec<String>,
    /// Current law of the Bouc–Wen/Spencer parameters; `both` fits each and keeps the better (AIC).
    #[arg(long, value_enum, default_value = "both")]
    current_law: LawChoice,
    /// Write the fitted parameters as TOML here.
    #[arg(long)]
    out: Option<PathBuf>,
}

#[derive(Args, Debug)]
pub struct CheckArgs {
    #[command(flatten)]
    records: RecordArgs,
    /// Parameter file (a fit's TOML, or a config's `[damper]` table).
    #[arg(long)]
    params: PathBuf,
}

#[derive(Args, Debug)]
pub struct LoopArgs {
    /// Excitation frequency, Hz.
    #[arg(long)]
    freq: f64,
    /// Displacement amplitude, m.
    #[arg(long)]
    amp: f64,
    /// Coil current, A (clamped to 0 … i_max = 2 A).
    #[arg(long)]
    current: f64,
    /// Cycles simulated from rest; the last is printed.
    #[arg(long, default_value_t = 5)]
    cycles: u32,
    /// Integration step, s.
    #[arg(long, default_value_t = 1e-4)]
    dt: f64,
    /// Print max/min force (N) and energy dissipated per cycle (J) instead of the samples.
    #[arg(long)]
    summary: bool,
    /// Parameter file of any model (a fit's TOML or a config's `[damper]` table); default: the
    /// VEP with Table 4.2.
    #[arg(long)]
    params: Option<PathBuf>,
}

pub fn run(command: DamperCommand) -> Result<(), CliError> {
    match command {
        DamperCommand::Loop(args) => run_loop(&args),
        DamperCommand::Fit(args) => run_fit(&args),
        DamperCommand::Check(args) => run_check(&args),
        DamperCommand::Rig(args) => run_rig(&args),
    }
}

fn run_rig(args: &RigArgs) -> Result<(), CliError> {
    let stroke = SinusoidStroke {
        frequency_hz: args.freq,
        amplitude_m: args.amp,
        cycles: args.cycles,
        dt_s: args.dt,
    };
    let noise = SensorNoise {
        seed: args.noise_seed,
        displacement_m: args.noise_displacement,
        force_n: args.noise_force,
        ..SensorNoise::default()
    };
    let bias = SensorBias {
        displacement_m: PerDamper::Every(args.bias_displacement),
        force_n: PerDamper::Every(args.bias_force),
        ..SensorBias::default()
    };
    let record =
        study::damper_rig::run_law(&args.law, &stroke, noise, bias).map_err(|e| match e {
            RigError::Law(e) => CliError::input(format!("--law: {e}")),
            RigError::Run(SimulationError::Invalid(e)) => CliError::input(format!(
                "--{} {}: must be {}",
                rig_flag(e.field),
                e.value,
                e.requirement
            )),
            RigError::Run(e) => CliError::run(e.to_string()),
        })?;
    if let Some(path) = &args.mcap {
        record.write_mcap(&args.law, path).map_err(|e| CliError::run(format!("--mcap: {e}")))?;
    }
    record.write_csv(BufWriter::new(std::io::stdout().lock())).map_err(CliError::output)
}

/// The flag of a [`SinusoidStroke`], [`SensorNoise`] or [`SensorBias`] field.
fn rig_flag(field: &str) -> &str {
    match field {
        "frequency_hz" => "freq",
        "amplitude_m" => "amp",
        "dt_s" => "dt",
        "sensor_noise.displacement_m" => "noise-displacement",
        "sensor_noise.force_n" => "noise-force",
        "sensor_bias.displacement_m" => "bias-displacement",
        "sensor_bias.force_n" => "bias-force",
        other => other,
    }
}

fn read_params(path: &std::path::Path) -> Result<DamperModel<f64>, CliError> {
    study::damper_file::read(path).map_err(CliError::input)
}

fn load(args: &RecordArgs) -> Result<Vec<Record>, CliError> {
    let columns = args
        .columns
        .iter()
        .map(|c| ColumnSpec::parse(c).map_err(|e| CliError::input(format!("--columns {e}"))))
        .collect::<Result<Vec<_>, _>>()?;
    if !(args.max_step.is_finite() && args.max_step > 0.0) {
        return Err(CliError::input(format!(
            "--max-step {}: must be finite and > 0",
            args.max_step
        )));
    }
    let options = CsvOptions {
        columns,
        voltage_gain: args.voltage_gain,
        current: args.current,
        smoothing: args.smoothing,
    };
    let mut records = Vec::new();
    for path in &args.csv {
        records.extend(load_csv(path, &options).map_err(|e| CliError::input(e.to_string()))?);
    }
    Ok(records)
}

fn print_errors(out: &mut impl Write, tests: &[TestError]) -> std::io::Result<()> {
    writeln!(
        out,
        "test,current_a,frequency_hz,nrmse,peak_force_error,energy_per_cycle_j,energy_error"
    )?;
    for t in tests {
        writeln!(
            out,
            "{},{:.3},{:.3},{:.5},{:+.5},{:.4},{:+.5}",
            t.name,
            t.current_a,
            t.frequency_hz,
            t.nrmse,
            t.peak_force_error,
            t.energy_per_cycle_measured_j,
            t.energy_error
        )?;
    }
    Ok(())
}

fn run_fit(args: &FitArgs) -> Result<(), CliError> {
    let records = load(&args.records)?;
    let template = match args.model {
        ModelChoice::Vep => DamperModel::Vep(VepParams::default()),
        ModelChoice::BoucWen => DamperModel::BoucWen(BoucWenParams::default()),
        ModelChoice::Spencer => DamperModel::Spencer(SpencerParams::default()),
    };
    let template = match (args.current_law, &template) {
        (LawChoice::Saturating, DamperModel::BoucWen(_) | DamperModel::Spencer(_)) => {
            identification::with_current_law(&template, "saturating").unwrap_or(template)
        }
        _ => template,
    };
    let fixed =
        args.fix
            .iter()
            .map(|f| {
                let (name, value) = f
                    .split_once('=')
                    .ok_or_else(|| CliError::input(format!("--fix {f}: expected name=value")))?;
                let value: f64 = value.trim().parse().map_err(|_| {
                    CliError::input(format!("--fix {f}: `{value}` is not a number"))
                })?;
                Ok((name.trim().to_string(), value))
            })
            .collect::<Result<Vec<_>, CliError>>()?;
    let options = FitOptions {
        fixed,
        max_step: args.records.max_step,
        compare_laws: args.current_law == LawChoice::Both,
        ..FitOptions::default()
    };
    let fit = identification::fit(&template, &records, &options).map_err(|e| match e {
        identification::FitError::Solver(_) => CliError::run(e.to_string()),
        other => CliError::input(other.to_string()),
    })?;
    if let Some(path) = &args.out {
        let comment = format!(
            "mrtrain damper fit: {} ({} current law), NRMSE {:.4} over {} tests",
            fit.report.model,
            fit.report.current_law,
            fit.report.nrmse,
            fit.report.tests.len()
        );
        std::fs::write(path, identification::to_toml(&fit.model, &comment))
            .map_err(|e| CliError::run(format!("{}: {e}", path.display())))?;
    }
    let stdout = std::io::stdout();
    let mut out = BufWriter::new(stdout.lock());
    if args.records.json {
        let text =
            serde_json::to_string_pretty(&fit.report).map_err(|e| CliError::run(e.to_string()))?;
        writeln!(out, "{text}").map_err(CliError::output)?;
    } else {
        let r = &fit.report;
        (|| -> std::io::Result<()> {
            writeln!(
                out,
                "model {} ({} current law): NRMSE {:.5}, RMS residual {:.3} N, {} evaluations, {}",
                r.model, r.current_law, r.nrmse, r.residual_rms_n, r.evaluations, r.termination
            )?;
            for c in &r.law_comparison {
                writeln!(out, "current law {}: NRMSE {:.5}, AIC {:.1}", c.law, c.nrmse, c.aic)?;
            }
            writeln!(out, "parameter,value,standard_error,fixed")?;
            for p in &r.parameters {
                let se = p.standard_error.map(|s| format!("{s:.6e}")).unwrap_or_default();
                writeln!(out, "{},{:.6e},{se},{}", p.name, p.value, p.fixed)?;
            }
            print_errors(&mut out, &r.tests)
        })()
        .map_err(CliError::output)?;
    }
    out.flush().map_err(CliError::output)
}

fn run_check(args: &CheckArgs) -> Result<(), CliError> {
    let model = read_params(&args.params)?;
    let records = load(&args.records)?;
    let tests = identification::check(&model, &records, args.records.max_step)
        .map_err(|e| CliError::input(e.to_string()))?;
    let stdout = std::io::stdout();
    let mut out = BufWriter::new(stdout.lock());
    if args.records.json {
        let text =
            serde_json::to_string_pretty(&tests).map_err(|e| CliError::run(e.to_string()))?;
        writeln!(out, "{text}").map_err(CliError::output)?;
    } else {
        print_errors(&mut out, &tests).map_err(CliError::output)?;
    }
    out.flush().map_err(CliError::output)
}

fn run_loop(args: &LoopArgs) -> Result<(), CliError> {
    let model = match &args.params {
        None => DamperModel::Vep(VepParams::<f64>::default()),
        Some(path) => read_params(path)?,
    };
    let test = SinusoidTest {
        frequency: args.freq,
        amplitude: args.amp,
        current: args.current,
        cycles: args.cycles,
        dt: args.dt,
    };
    test.validate().map_err(|e| describe(args, e))?;
    if !(0.0..=model.current_max()).contains(&args.current) {
        eprintln!(
            "warning: --current {} A clamped to [0, {}] A",
            args.current,
            model.current_max()
        );
    }
    let stdout = std::io::stdout();
    let mut out = BufWriter::new(stdout.lock());
    let mut write_result = Ok(());
    if !args.summary {
        write_result = writeln!(out, "t,x,v,force");
    }
    let summary = test
        .run_model(&model, |s| {
            if !args.summary && write_result.is_ok() {
                write_result = writeln!(
                    out,
                    "{:.6},{:.9},{:.9},{:.6}",
                    s.time, s.displacement, s.velocity, s.force
                );
            }
        })
        .map_err(|e| describe(args, e))?;
    write_result.map_err(CliError::output)?;
    if args.summary {
        writeln!(out, "force_max_n,force_min_n,dissipated_energy_j")
            .and_then(|_| {
                writeln!(
                    out,
                    "{:.3},{:.3},{:.6}",
                    summary.force_max, summary.force_min, summary.dissipated_energy
                )
            })
            .map_err(CliError::output)?;
    }
    out.flush().map_err(CliError::output)
}

fn describe(args: &LoopArgs, error: SinusoidTestError) -> CliError {
    let samples_per_cycle = 1.0 / (args.freq * args.dt);
    match error {
        // A frequency so low that one cycle needs more samples than a loop can hold: the
        // frequency is what is wrong, not the step.
        SinusoidTestError::Invalid("dt")
            if args.dt > 0.0 && samples_per_cycle.is_finite() && samples_per_cycle > 4e9 =>
        {
            CliError::input(format!(
                "--freq {}: one cycle at --dt {} would take {samples_per_cycle:.3e} samples (at \
                 most 4e9); raise the frequency or the step",
                args.freq, args.dt
            ))
        }
        SinusoidTestError::Invalid(field) => CliError::input(format!(
            "--{} {}: must be finite and > 0{}",
            flag_of(field),
            value_of(args, field),
            if field == "dt" { " and give at least 4 samples per cycle" } else { "" }
        )),
        SinusoidTestError::Step(e) => CliError::run(e.to_string()),
    }
}

fn flag_of(field: &str) -> &str {
    match field {
        "frequency" => "freq",
        "amplitude" => "amp",
        other => other,
    }
}

fn value_of(args: &LoopArgs, field: &str) -> String {
    match field {
        "frequency" => args.freq.to_string(),
        "amplitude" => args.amp.to_string(),
        "dt" => args.dt.to_string(),
        "cycles" => args.cycles.to_string(),
        _ => args.current.to_string(),
    }
}
