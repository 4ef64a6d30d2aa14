"""Shared fixtures of the mrtrain pytest suite (run by scripts/test-python.sh)."""

from __future__ import annotations

import os
import pathlib
import shutil
from typing import Optional

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]


def _cli_path() -> Optional[pathlib.Path]:
    """The `mrtrain` CLI binary: $MRTRAIN_CLI, else <repo>/target/release/mrtrain, else on PATH."""
    explicit = os.environ.get("MRTRAIN_CLI")
    if explicit:
        return pathlib.Path(explicit)
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    built = target / "release" / "mrtrain"
    if built.exists():
        return built
    found = shutil.which("mrtrain")
    return pathlib.Path(found) if found else None


@pytest.fixture(scope="session")
def cli() -> pathlib.Path:
    """Path of the Rust CLI; the test is skipped (with the reason) when it has not been built."""
    path = _cli_path()
    if path is None or not path.exists():
        pytest.skip(
            "Rust CLI not built: run `cargo build --release --bin mrtrain` "
            "(scripts/test-python.sh does) or set MRTRAIN_CLI"
        )
    return path


def argument_named(error: BaseException, name: str) -> bool:
    """Whether an exception names argument `name` in its message or its notes.

    pyo3 reports a failed conversion of a typed argument (e.g. a str for a float) as the
    conversion's TypeError with a note "while processing 'name'"; the bindings' own checks put
    the name in the message.
    """
    text = str(error) + " ".join(getattr(error, "__notes__", []))
    return f"`{name}" in text or f"'{name}'" in text
