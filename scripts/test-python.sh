#!/usr/bin/env bash
# The Python package's test: `pip install ".[test,validate]"` from the repo root into a fresh venv (which
# builds the wheel with maturin, the `wheel` profile (release without debug info), into the shared target dir), then its pytest
# suite with warnings as errors. Also builds the `mrtrain` CLI that the suite compares against.
# Needs python3 (>= 3.9) with the venv module, cargo, and PyPI for maturin/numpy/pytest/mcap/dask.
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$PWD
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$repo/target}"
export CARGO_TERM_COLOR=never
venv="$repo/.venv-test"

if [ -z "${MRTRAIN_CLI:-}" ]; then
    echo "--> Rust CLI (reference for the comparison tests)"
    cargo build --release --locked -p mrtrain -p ecu --bins
    export MRTRAIN_CLI="$CARGO_TARGET_DIR/release/mrtrain"
else
    echo "--> Rust CLI given: MRTRAIN_CLI=$MRTRAIN_CLI"
fi

echo "--> fresh venv $venv"
rm -rf "$venv"
python3 -m venv "$venv"
py="$venv/bin/python"
"$py" -m pip install --quiet --disable-pip-version-check --upgrade pip

echo "--> pip install \".[test,validate]\" (maturin builds the abi3 wheel, profile wheel; matplotlib for mrtrain.validate; dask, pandas, tqdm for the sweeps)"
"$py" -m pip install --disable-pip-version-check --progress-bar off ".[test,validate]"

echo "--> pytest"
# Run from outside the source tree so `import mrtrain` is the installed wheel, not python/.
cd "$venv"
"$py" -c 'import mrtrain, sys; print("mrtrain", mrtrain.__version__, "from", mrtrain.__file__)'
"$py" -m pytest -c "$repo/pyproject.toml" --rootdir "$repo" -p no:cacheprovider "$repo/python/tests"
