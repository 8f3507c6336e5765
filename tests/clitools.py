"""Running the installed ``quaternio`` command as a user would: its entry point, in a subprocess."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path


def command() -> list[str]:
    """The console script pip installed beside this interpreter (or the one on PATH)."""
    beside = Path(sys.executable).with_name("quaternio")
    if beside.exists():
        return [str(beside)]
    found = shutil.which("quaternio")
    assert found is not None, "the quaternio console script is not installed"
    return [found]


def run(
    *args: str,
    cwd: Path | None = None,
    stdin: str | None = None,
    env: dict[str, str] | None = None,
    timeout: float = 300,
) -> subprocess.CompletedProcess[str]:
    """``quaternio ARGS...``; its exit status, standard output and error as text."""
    environment = {**os.environ, "COLUMNS": "100", **(env or {})}
    return subprocess.run(
        [*command(), *args],
        cwd=cwd,
        input="" if stdin is None else stdin,
        capture_output=True,
        text=True,
        env=environment,
        timeout=timeout,
        check=False,
    )


def error_line(result: subprocess.CompletedProcess[str]) -> str:
    """The one line a failure prints on standard error (asserting that it is one)."""
    lines = result.stderr.splitlines()
    assert len(lines) == 1, result.stderr
    assert lines[0].startswith("quaternio: error: "), result.stderr
    assert "Traceback" not in result.stderr
    return lines[0]
