"""Smoke test of benchmarks/bench_core.py: its --quick run produces every table cell.

No timing is asserted: the numbers depend on the machine. What is checked is that
each operation is timed for quaternio and for every installed peer that has it,
that the peers agree with quaternio, and that a missing peer is skipped cleanly.
"""

from __future__ import annotations

import functools
import importlib
import sys
from collections.abc import Callable, Iterator
from pathlib import Path
from types import ModuleType
from typing import Any

import numpy as np
import pytest
from registry import public, qualified_name

import quaternio as qn

# The names a benchmark may call quaternio by: ``mul``, ``Slerp``, ``dual.mul``.
PUBLIC = {*qn.__all__, *(f"dual.{name}" for name in qn.dual.__all__)}

BENCHMARKS = Path(__file__).resolve().parent.parent / "benchmarks"
# Tiny sizes, and every dtype and code path (--quick also times the slow peer calls).
# The file section (interpreters started, a file written) only where a test asks for it.
ARGV = [
    "--quick",
    "--n",
    "200",
    "--repeat",
    "1",
    "--dask-n",
    "4000",
    "--threads-n",
    "400",
    "--file-n",
    "0",
]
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


def _forget_benchmark_modules() -> None:
    """Take the modules loaded from benchmarks/ out of sys.modules."""
    for name, module in list(sys.modules.items()):
        path = getattr(module, "__file__", None)
        if path is not None and Path(path).resolve().is_relative_to(BENCHMARKS):
            del sys.modules[name]


@pytest.fixture
def load(monkeypatch: pytest.MonkeyPatch) -> Iterator[Callable[[], ModuleType]]:
    """Loads benchmarks/bench_core.py afresh, as ``python benchmarks/bench_core.py`` does:
    with benchmarks/ first on the path, so that it finds the modules beside it. They
    are loaded again on each call (a test may hide peers first) and forgotten after."""
    monkeypatch.syspath_prepend(str(BENCHMARKS))

    def load() -> ModuleType:
        _forget_benchmark_modules()
        return importlib.import_module("bench_core")

    yield load
    _forget_benchmark_modules()


def _check_cells(bench: ModuleType, rows: list[Any], ops: set[str], dtypes: set[str]) -> None:
    """Every (op, dtype, library) cell is there: timed where the library has the op."""
    installed = {p.name: p for p in bench.PEERS if p.available}
    for op in ops:
        for dtype in dtypes:
            for library in {"quaternio", *installed}:
                cell = [r for r in rows if (r.op, r.dtype, r.library) == (op, dtype, library)]
                assert cell, f"no row for {op} {dtype} {library}"
                timed = [r for r in cell if r.seconds is not None]
                if library == "quaternio" or op in installed[library].calls:
                    assert timed, f"{op} {dtype} {library} not timed: {cell}"
                else:
                    assert [r.call for r in cell] == ["—"], cell
            floor = [r for r in rows if (r.op, r.dtype, r.library) == (op, dtype, "floor")]
            assert len(floor) == 1
            assert floor[0].seconds is not None
    uninstalled = {p.name for p in bench.PEERS if not p.available}
    assert not [r for r in rows if r.library in uninstalled]
    assert {r.op for r in rows} == ops


def test_declarations_are_consistent(load: Callable[[], ModuleType]) -> None:
    bench = load()
    inputs = importlib.import_module("ops.inputs")
    assert len(set(bench.OP_NAMES)) == len(bench.OPS)
    assert len({p.name for p in bench.PEERS}) == len(bench.PEERS)
    for op in bench.OPS:
        # quaternio's call is a public module function (or one with arguments fixed),
        # or a call its text spells out, of a public name (a class built and called).
        function = op.function.func if isinstance(op.function, functools.partial) else op.function
        if op.text:
            assert op.text.startswith("qn."), op.name
            assert op.text.removeprefix("qn.").split("(")[0] in PUBLIC, op.name
        else:
            assert public(qualified_name(function)) is function, op.name
        assert set(op.args) <= set(inputs.Data.__dataclass_fields__)
        assert set(op.tolerance) == {np.dtype(np.float64), np.dtype(np.float32)}, op.name
    for peer in bench.PEERS:
        # Calls and reasons for their absence are of known ops, never both for one op.
        assert set(peer.calls) <= set(bench.OP_NAMES), peer.name
        assert set(peer.lacks) <= set(bench.OP_NAMES), peer.name
        assert not set(peer.calls) & set(peer.lacks), peer.name
        assert all(peer.calls.values()), peer.name


def test_quick_run_times_every_cell(
    capsys: pytest.CaptureFixture[str], load: Callable[[], ModuleType]
) -> None:
    bench = load()
    ops = set(bench.OP_NAMES)
    latency_ops = {op.name for op in bench.OPS if op.latency}
    results = bench.main([*ARGV, "--file-n", "1000"])
    out = capsys.readouterr().out
    assert not results.disagreements, out
    labels = [run.label for run in results.files]
    assert labels[:2] == ["quaternio transform (streamed)", "copy the file (the floor)"]
    assert all(run.seconds > 0 and run.peak_mib > 0 for run in results.files)
    _check_cells(bench, results.throughput, ops, {"float64", "float32"})
    _check_cells(bench, results.latency, latency_ops, {"float64"})
    assert len(results.scaling) == (2 if bench.sections.dask is not None else 1)
    assert all(s.one_s > 0 and s.two_s > 0 for s in results.scaling)
    for heading in ("Throughput", "Latency", "Threads", "NumPy", "thread pool", "on a file"):
        assert heading in out


@pytest.mark.parametrize("case", HIDDEN)
def test_without_peers(
    capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
    load: Callable[[], ModuleType],
    case: str,
) -> None:
    for library in HIDDEN[case]:
        for module in MODULES[library]:  # a None in sys.modules makes its import fail
            monkeypatch.setitem(sys.modules, module, None)
    bench = load()
    results = bench.main([*ARGV, "--ops", "mul,slerp", "--dtype", "float32"])
    out = capsys.readouterr().out
    for library in HIDDEN[case]:
        assert f"{library} not installed" in out
    assert not results.disagreements, out
    _check_cells(bench, results.throughput, {"mul", "slerp"}, {"float32"})
    assert len(results.scaling) == (2 if bench.sections.dask is not None else 1)


def test_markdown_and_op_subset(
    capsys: pytest.CaptureFixture[str], load: Callable[[], ModuleType]
) -> None:
    bench = load()
    results = bench.main([*ARGV, "--ops", "conj", "--dtype", "float64", "--markdown"])
    out = capsys.readouterr().out
    assert {r.op for r in results.throughput} == {"conj"}
    assert not results.latency  # conj has no latency row
    assert "## Throughput" in out
    assert "| op | dtype | library |" in out


def test_unknown_op_is_refused(load: Callable[[], ModuleType]) -> None:
    bench = load()
    with pytest.raises(SystemExit):
        bench.parse_args(["--ops", "mul,frobnicate"])


def test_op_without_calls_gets_a_dash_row(load: Callable[[], ModuleType]) -> None:
    # A new op needs no entry in the peers: those without a call show "—" rows.
    bench = load()
    harness, inputs = (importlib.import_module(name) for name in ("harness", "ops.inputs"))
    op = harness.Op("new_op", qn.conj, ("q",), reads=4, writes=4, quaternion_result=True)
    data = inputs.make_data(50, np.dtype(np.float64))
    rows = harness.throughput(op, data, bench.PEERS, harness.hold_all(bench.PEERS, data), 1, False)
    assert [r.library for r in rows[:2]] == ["floor", "quaternio"]
    assert all(r.seconds is not None for r in rows[:2])
    installed = [p.name for p in bench.PEERS if p.available]
    assert [(r.library, r.call, r.seconds, r.note) for r in rows[2:]] == [
        (name, "—", None, "no call") for name in installed
    ]
