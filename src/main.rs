//! `mrtrain`: the command-line front of the MR-damper train suspension toolkit.
mod cli;

fn main() -> std::process::ExitCode {
    cli::main()
}
