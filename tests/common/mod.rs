//! What the CLI tests share: running the `mrtrain` binary and a scratch directory per test.

use std::path::PathBuf;
use std::process::{Command, Output};

/// Runs the `mrtrain` binary of this build with `args`.
pub fn mrtrain(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_mrtrain")).args(args).output().expect("run mrtrain")
}

/// A fresh directory under the system temp dir for the test `name` (of this process).
pub fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("mrtrain-cli-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}
