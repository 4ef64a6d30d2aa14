#!/usr/bin/env bash
# mrtrain's one test command (README, .ci/run). Installs what it needs, then: format, lints, the
# API docs (warnings are errors), all Rust tests (unit, integration, property, doc, benches in
# test mode), the no-std/no-alloc probe for the Cortex-M4F target, the README's commands (on the
# test build's binaries), and the Python package built into a fresh venv with its pytest suite (which runs the
# README's Python snippets).
set -euo pipefail
cd "$(dirname "$0")/.."
export CARGO_TERM_COLOR=never

step() { printf '\n==> %s\n' "$*"; }

step "toolchain components (rustfmt, clippy)"
rustup component add rustfmt clippy >/dev/null 2>&1 || echo "rustup could not add components; using what is installed"

step "cargo fmt --check"
cargo fmt --all -- --check

step "cargo clippy -D warnings"
cargo clippy --workspace --all-targets --locked -- -D warnings

step "cargo doc -D warnings (the API docs build clean: no broken intra-doc links)"
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps --locked

step "Rust tests (workspace, all targets: unit, integration, property, benches in test mode; doc tests)"
# cargo-nextest where it is installed (.config/nextest.toml): every test in its own process, both
# cores busy across the test binaries (cargo test runs the binaries one after the other, so one
# long test leaves a core idle). Doc tests always through cargo test (nextest does not run them).
if cargo nextest --version >/dev/null 2>&1; then
    cargo nextest run --workspace --all-targets --locked
else
    cargo test --workspace --all-targets --locked
fi
cargo test --workspace --doc --locked

step "firmware: ecu-core, controller and mr-model linked without std or an allocator"
firmware=firmware/Cargo.toml
if rustup target add thumbv7em-none-eabihf >/dev/null 2>&1; then
    cargo build --release --manifest-path "$firmware" --target thumbv7em-none-eabihf \
        --target-dir target/firmware
    echo "firmware linked for thumbv7em-none-eabihf (Cortex-M4F)"
else
    echo "thumbv7em-none-eabihf not installable here; linking the firmware for the host with panic=abort"
    host=$(rustc -vV | sed -n 's/^host: //p')
    # --target keeps RUSTFLAGS off build scripts; -nostartfiles: the image brings its own _start.
    RUSTFLAGS="-C panic=abort -C link-arg=-nostartfiles -C link-arg=-lc" \
        cargo build --release --manifest-path "$firmware" --target "$host" \
        --target-dir target/firmware-host
    echo "firmware linked for the host"
fi

# The README's commands and the Python suite's CLI comparisons run the `mrtrain` and
# `mrtrain-ecu` binaries `cargo test` has just built (the numerical crates are optimised in that
# profile, and the results are the release build's bit for bit): a second, release build of the
# workspace would cost five minutes for nothing the tests see.
export MRTRAIN_BIN_DIR="$PWD/target/debug" MRTRAIN_CLI="$PWD/target/debug/mrtrain"

step "README commands: every \`cargo run\` line runs as written and leaves nothing in the root"
scripts/check-readme-commands.sh

if [ -x scripts/test-python.sh ]; then
    step "Python package: wheel into a fresh venv, pytest"
    scripts/test-python.sh
fi

step "all checks passed"
