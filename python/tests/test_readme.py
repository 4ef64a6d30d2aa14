"""Every ```python block of the README runs as written against the installed package.

Each block is run as a script (``python block.py``, warnings as errors), as a reader who pastes
it into a file would run it, in a temporary working directory (so a snippet that writes files
leaves nothing in the repository). A block that fails fails the test with its output, and its
traceback names the README's line.
"""

import re
import subprocess
import sys
from pathlib import Path
from typing import List, Tuple

import pytest

README = Path(__file__).resolve().parents[2] / "README.md"

_FENCE = re.compile(r"^```(\w*)\s*$")


def python_blocks(text: str) -> List[Tuple[int, str]]:
    """(first line number, source) of every fenced block tagged ``python``, in file order."""
    blocks: List[Tuple[int, str]] = []
    language = None
    start = 0
    lines: List[str] = []
    for number, line in enumerate(text.splitlines(), start=1):
        fence = _FENCE.match(line)
        if fence and language is None:
            language, start, lines = fence.group(1), number + 1, []
        elif line.strip() == "```" and language is not None:
            if language == "python":
                blocks.append((start, "\n".join(lines) + "\n"))
            language = None
        elif language is not None:
            lines.append(line)
    assert language is None, f"README.md: code block opened on line {start - 1} is not closed"
    return blocks


def test_the_extractor_finds_tagged_blocks_only() -> None:
    text = "a\n```python\nx = 1\n```\n```sh\nls\n```\n```python\ny = 2\nz = 3\n```\n"
    assert python_blocks(text) == [(3, "x = 1\n"), (9, "y = 2\nz = 3\n")]


BLOCKS = python_blocks(README.read_text(encoding="utf-8"))


def test_the_readme_has_python_blocks() -> None:
    assert BLOCKS, "README.md has no ```python block: nothing would be checked"


@pytest.mark.parametrize("line, source", BLOCKS, ids=[f"README.md:{line}" for line, _ in BLOCKS])
def test_readme_python_block_runs(line: int, source: str, tmp_path: Path) -> None:
    script = tmp_path / "README.md"
    # Named and padded so that a traceback names the README and its own line numbers.
    script.write_text("\n" * (line - 1) + source, encoding="utf-8")
    run = subprocess.run(
        [sys.executable, "-W", "error", str(script)],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert run.returncode == 0, f"README.md:{line} failed:\n{run.stdout}\n{run.stderr}"
