"""Smoke test of benchmarks/bench_core.py: it runs, checks agreement, prints every row.

No timing is asserted: the numbers depend on the machine.
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path
from types import ModuleType

import pytest

BENCH = Path(__file__).resolve().parent.parent / "benchmarks" / "bench_core.py"
OPS = ("mul", "rotate", "to_matrix", "from_matrix", "from_axis_angle")


def _load(monkeypatch: pytest.MonkeyPatch) -> ModuleType:
    # benchmarks/ is not a package: load the script by path. It goes into sys.modules
    # while it runs (dataclasses look their module up there), and out again afterwards.
    spec = importlib.util.spec_from_file_location("bench_core", BENCH)
    assert spec is not None
    assert spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    monkeypatch.setitem(sys.modules, spec.name, module)
    spec.loader.exec_module(module)
    return module


def test_bench_core_quick_run(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    pytest.importorskip("scipy")
    bench = _load(monkeypatch)
    assert bench.main(["--quick", "--n", "1000", "--repeat", "1"]) == 0
    out = capsys.readouterr().out
    first_cells = {line.split()[0] for line in out.splitlines() if line.strip()}
    for op in OPS:
        assert op in first_cells, f"no table row for {op}:\n{out}"
