//! `mrtrain damper loop`: the displacement-driven sinusoid test of the forward model.

use super::CliError;
use clap::{Args, Subcommand};
use mr_model::{SinusoidTest, SinusoidTestError, VepParams};
use std::io::{BufWriter, Write};

#[derive(Subcommand, Debug)]
pub enum DamperCommand {
    /// Sinusoidal displacement test `x = A sin 2πft` from rest at constant current; prints CSV
    /// `t,x,v,force` (s, m, m/s, N) of the last cycle, or its summary.
    Loop(LoopArgs),
}

#[derive(Args, Debug)]
pub struct LoopArgs {
    /// Excitation frequency, Hz.
    #[arg(long, allow_negative_numbers = true)]
    freq: f64,
    /// Displacement amplitude, m.
    #[arg(long, allow_negative_numbers = true)]
    amp: f64,
    /// Coil current, A (clamped to 0 … i_max = 2 A).
    #[arg(long, allow_negative_numbers = true)]
    current: f64,
    /// Cycles simulated from rest; the last is printed.
    #[arg(long, default_value_t = 5)]
    cycles: u32,
    /// Integration step, s.
    #[arg(long, default_value_t = 1e-4, allow_negative_numbers = true)]
    dt: f64,
    /// Print max/min force (N) and energy dissipated per cycle (J) instead of the samples.
    #[arg(long)]
    summary: bool,
}

pub fn run(command: DamperCommand) -> Result<(), CliError> {
    match command {
        DamperCommand::Loop(args) => run_loop(&args),
    }
}

fn run_loop(args: &LoopArgs) -> Result<(), CliError> {
    let params = VepParams::<f64>::default();
    let test = SinusoidTest {
        frequency: args.freq,
        amplitude: args.amp,
        current: args.current,
        cycles: args.cycles,
        dt: args.dt,
    };
    test.validate().map_err(|e| describe(args, e))?;
    if !(0.0..=params.current_max).contains(&args.current) {
        eprintln!("warning: --current {} A clamped to [0, {}] A", args.current, params.current_max);
    }
    let stdout = std::io::stdout();
    let mut out = BufWriter::new(stdout.lock());
    let mut write_result = Ok(());
    if !args.summary {
        write_result = writeln!(out, "t,x,v,force");
    }
    let summary = test
        .run(&params, |s| {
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
    match error {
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
