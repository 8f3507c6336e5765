"""Smoke test of benchmarks/bench_core.py: its --quick run produces every table cell.

No timing is asserted: the numbers depend on the machine. What is checked is that
each operation is timed for quaternio and for every installed peer that has it,
that the peers agree with quaternio, and that a missing peer is skipped cleanly.
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path
from types import ModuleType
from typing import Any

import pytest

import quaternio as qn

BENCH = Path(__file__).resolve().parent.parent / "benchmarks" / "bench_core.py"
OPS = {
    "mul", "conj", "normalize", "inv", "rotate", "rotate1", "to_matrix", "from_matrix",
    "from_axis_angle", "from_rotvec", "slerp",
}  # fmt: skip
LATENCY_OPS = {"mul", "rotate", "rotate1", "to_matrix", "from_axis_angle"}
# The ops each library has a call for; the rest of its cells are "—".
HAS = {
    "quaternio": OPS,
    "Quaternion": OPS - {"from_rotvec", "slerp"},
    "scipy": OPS - {"conj"},
    "numpy-quaternion": OPS,
    "quaternionic": OPS,
    "rowan": OPS - {"from_rotvec"},
}
# Tiny sizes, and every dtype and code path (--quick also times the slow peer calls).
ARGV = ["--quick", "--n", "200", "--repeat", "1", "--dask-n", "4000", "--threads-n", "400"]
# The modules that make each optional library; a run hides some of them.
MODULES = {
    "scipy": ["scipy", "scipy.spatial", "scipy.spatial.transform"],
    "numpy-quaternion": ["quaternion"],
    "quaternionic": ["quaternionic"],
    "rowan": ["rowan"],
    "dask": ["dask", "dask.array"],
}
# Which libraries each run hides: each alone, and all but SciPy (what the test extra has).
HIDDEN = {name: [name] for name in MODULES} | {"all but scipy": [*MODULES][1:]}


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


def _check_cells(bench: ModuleType, rows: list[Any], ops: set[str], dtypes: set[str]) -> None:
    """Every (op, dtype, library) cell is there: timed where the library has the op."""
    installed = {"quaternio"} | {p.name for p in bench.PEERS if p.available}
    for op in ops:
        for dtype in dtypes:
            for library in installed:
                cell = [r for r in rows if (r.op, r.dtype, r.library) == (op, dtype, library)]
                assert cell, f"no row for {op} {dtype} {library}"
                timed = [r for r in cell if r.seconds is not None]
                if op in HAS[library]:
                    assert timed, f"{op} {dtype} {library} not timed: {cell}"
                else:
                    assert [r.call for r in cell] == ["—"], cell
            floor = [r for r in rows if (r.op, r.dtype, r.library) == (op, dtype, "floor")]
            assert len(floor) == 1
            assert floor[0].seconds is not None
    uninstalled = {p.name for p in bench.PEERS if not p.available}
    assert not [r for r in rows if r.library in uninstalled]
    assert {r.op for r in rows} == ops


def test_op_table_is_consistent(monkeypatch: pytest.MonkeyPatch) -> None:
    bench = _load(monkeypatch)
    assert set(bench.OP_NAMES) == OPS
    peers = {p.name for p in bench.PEERS}
    assert peers | {"quaternio"} == set(HAS)
    for op in bench.OPS:
        # quaternio's call is a public module function.
        name = op.function.__name__
        assert name in qn.__all__
        assert getattr(qn, name) is op.function
        assert set(op.args) <= set(bench.Data.__dataclass_fields__)
        # Each peer has calls or a reason it has none, never both or neither.
        assert not set(op.peers) & set(op.lacks), op.name
        assert set(op.peers) | set(op.lacks) == peers, op.name
        assert {p for p in peers if op.name in HAS[p]} == set(op.peers), op.name
        assert op.latency == (op.name in LATENCY_OPS)


def test_quick_run_times_every_cell(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    bench = _load(monkeypatch)
    results = bench.main(ARGV)
    out = capsys.readouterr().out
    assert not results.disagreements, out
    _check_cells(bench, results.throughput, OPS, {"float64", "float32"})
    _check_cells(bench, results.latency, LATENCY_OPS, {"float64"})
    assert len(results.scaling) == (2 if bench.dask is not None else 1)
    assert all(s.one_s > 0 and s.two_s > 0 for s in results.scaling)
    for heading in ("Throughput", "Latency", "Threads", "NumPy", "thread pool"):
        assert heading in out


@pytest.mark.parametrize("case", HIDDEN)
def test_without_peers(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch, case: str
) -> None:
    for library in HIDDEN[case]:
        for module in MODULES[library]:  # a None in sys.modules makes its import fail
            monkeypatch.setitem(sys.modules, module, None)
    bench = _load(monkeypatch)
    results = bench.main([*ARGV, "--ops", "mul,slerp", "--dtype", "float32"])
    out = capsys.readouterr().out
    for library in HIDDEN[case]:
        assert f"{library} not installed" in out
    assert not results.disagreements, out
    _check_cells(bench, results.throughput, {"mul", "slerp"}, {"float32"})
    assert len(results.scaling) == (2 if bench.dask is not None else 1)


def test_markdown_and_op_subset(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    bench = _load(monkeypatch)
    results = bench.main([*ARGV, "--ops", "conj", "--dtype", "float64", "--markdown"])
    out = capsys.readouterr().out
    assert {r.op for r in results.throughput} == {"conj"}
    assert not results.latency  # conj has no latency row
    assert "## Throughput" in out
    assert "| op | dtype | library |" in out


def test_unknown_op_is_refused(monkeypatch: pytest.MonkeyPatch) -> None:
    bench = _load(monkeypatch)
    with pytest.raises(SystemExit):
        bench.parse_args(["--ops", "mul,frobnicate"])
