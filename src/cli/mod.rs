//! Command-line interface: one module per subcommand; errors are printed as one line.

use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};
use std::process::ExitCode;

mod comfort;
mod compare;
mod damper;
mod hil;
mod progress;
mod quarter_car;
mod rig;
mod run_options;
mod simulate;
mod stability;
mod sweep;
mod track;
mod tune;

/// Semi-active MR-damper suspensions for high-speed trains (after the CRH3 thesis).
#[derive(Parser, Debug)]
#[command(name = "mrtrain", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// MR damper model: hysteresis loops, identification from rig records, checks, the rig in
    /// closed loop.
    #[command(subcommand)]
    Damper(damper::DamperCommand),
    /// Ride comfort of an acceleration record (CSV): UIC 513 / EN 12299 N_MV with its rating,
    /// continuous comfort C_c statistics and Sperling Wz.
    Comfort(comfort::ComfortArgs),
    /// The main job: passive vs MR suspensions on the CRH3 15-DOF vehicle (thesis Tables
    /// 5.5/5.6), in parallel; writes CSV, MCAP and a summary to `mrtrain-out/`.
    Compare(compare::CompareArgs),
    /// One 15-DOF run from a TOML config and/or flags.
    Simulate(simulate::SimulateArgs),
    /// The quarter car of thesis §5.2 under a 10 mm, 2 Hz track: a law against passive.
    QuarterCar(quarter_car::QuarterCarArgs),
    /// Linear running stability with creep contact: least-damped modes per speed, critical
    /// speed, root locus.
    Stability(stability::StabilityArgs),
    /// The roller-rig grid of thesis ch. 3: passive-on MR currents × speeds with creep contact.
    Rig(rig::RigArgs),
    /// The track a run would use (random tracks from their seed) as a measured-track CSV.
    Track(track::TrackArgs),
    /// A sweep (TOML: a grid of speeds × suspensions, currents, gains × seeds × contact, or a
    /// list of runs) on every core: one row per run as CSV or JSON.
    Sweep(sweep::SweepArgs),
    /// Tune a law's gains for ride comfort (Nelder–Mead over speeds × seeds): best gains,
    /// objective, constraints and the convergence history.
    Tune(tune::TuneArgs),
}

/// A user-facing failure: printed as `error: …`, exit code 2 (bad input) or 1 (failed run).
#[derive(Debug)]
pub struct CliError {
    message: String,
    code: u8,
}

impl CliError {
    /// Bad input from the user (flag value, config field, data file): exit code 2.
    pub fn input(message: impl Into<String>) -> Self {
        Self { message: message.into(), code: 2 }
    }
    /// A run that failed for another reason (I/O while writing results): exit code 1.
    pub fn run(message: impl Into<String>) -> Self {
        Self { message: message.into(), code: 1 }
    }
    /// An output error; a closed pipe (`mrtrain … | head`) ends the run quietly and successfully.
    pub fn output(error: std::io::Error) -> Self {
        if error.kind() == std::io::ErrorKind::BrokenPipe {
            Self { message: String::new(), code: 0 }
        } else {
            Self::run(error.to_string())
        }
    }
}

/// The command line, with one rule for numbers: a flag's value may be negative (`--speed -5`
/// reaches the run's check, which names the field), instead of being taken for an unknown flag.
fn command() -> clap::Command {
    negative_numbers_are_values(Cli::command())
}

fn negative_numbers_are_values(command: clap::Command) -> clap::Command {
    command
        .mut_args(|arg| {
            let takes_values = arg.get_action().takes_values();
            arg.allow_negative_numbers(takes_values)
        })
        .mut_subcommands(negative_numbers_are_values)
}

/// Parses the command line, runs the subcommand and maps errors to exit codes.
pub fn main() -> ExitCode {
    let cli = Cli::from_arg_matches(&command().get_matches()).unwrap_or_else(|error| error.exit());
    let result = match cli.command {
        Command::Damper(command) => damper::run(command),
        Command::Compare(args) => compare::compare(args),
        Command::Simulate(args) => simulate::simulate_command(args),
        Command::QuarterCar(args) => quarter_car::quarter_car(args),
        Command::Comfort(args) => comfort::run(args),
        Command::Stability(args) => stability::stability(args),
        Command::Rig(args) => rig::rig(args),
        Command::Track(args) => track::track(args),
        Command::Sweep(args) => sweep::sweep(args),
        Command::Tune(args) => tune::tune(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) if error.code == 0 => ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("error: {}", error.message);
            ExitCode::from(error.code)
        }
    }
}

#[cfg(test)]
mod tests {
    /// clap's own consistency checks over every command, with the negative-number rule applied.
    #[test]
    fn the_command_line_is_well_formed() {
        super::command().debug_assert();
    }
}
