"""The shipped example, the README's first command, runs and reports agreement."""

from __future__ import annotations

import runpy
from pathlib import Path

import pytest

EXAMPLE = Path(__file__).resolve().parent.parent / "examples" / "worked_example.py"


def test_worked_example_reports_agreement(capsys: pytest.CaptureFixture[str]) -> None:
    namespace = runpy.run_path(str(EXAMPLE))
    assert namespace["main"]() == 0
    printed = capsys.readouterr().out
    assert "all three methods agree" in printed
    assert printed.count("[0. 1. 0.]") == 3  # Rodrigues, q v q⁻¹ and H @ [v, 1]
