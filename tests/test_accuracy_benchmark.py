"""Smoke test of benchmarks/accuracy.py, and a check of its way of counting ULPs.

No bound on the errors is asserted here (tests/test_accuracy.py has those): what is
checked is that ``--quick`` prints a row for every op, dtype and set, with a worst
input for each row that misses its target, that two runs print the same table, that
a bad ``--ops`` is refused by name, and that the script's vectorized count of ULPs
(a double-double of the exact result over its ULP) agrees with ``oracle.ulp_error``.
"""

from __future__ import annotations

import importlib
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path
from types import ModuleType

import mpmath
import numpy as np
import oracle
import pytest

ROOT = Path(__file__).resolve().parent.parent
SCRIPT = ROOT / "benchmarks" / "accuracy.py"
OPS = [
    "mul",
    "norm",
    "normalize",
    "inv",
    "rotate",
    "rodrigues",
    "to_matrix",
    "from_matrix",
    "from_axis_angle",
    "to_axis_angle",
    "from_rotvec",
    "to_rotvec",
    "slerp",
    "slerp_near",
    "exp",
    "log",
    "from_euler",
    "to_euler",
    "sin_cos",
]


def run(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, str(SCRIPT), *args],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=600,
        check=False,
    )


def table_rows(out: str) -> list[list[str]]:
    """The Markdown table's rows, as cells (the header and the rule left out)."""
    rows = [line.strip("|").split("|") for line in out.splitlines() if line.startswith("| `")]
    return [[cell.strip() for cell in row] for row in rows]


@pytest.fixture(scope="module")
def quick() -> subprocess.CompletedProcess[str]:
    return run("--quick", "--markdown")


def test_quick_run_prints_every_row(quick: subprocess.CompletedProcess[str]) -> None:
    assert quick.returncode == 0, quick.stderr
    rows = table_rows(quick.stdout)
    cells = {(r[0].strip("`"), r[1], r[2]) for r in rows}
    expected = {
        (op, dtype, which)
        for op in OPS
        for dtype in ("float64", "float32")
        for which in ("random", "hostile")
    }
    assert cells == expected
    assert len(rows) == len(expected)
    assert "| op | dtype | set | quaternio max | median | SciPy max |" in quick.stdout
    for row in rows:
        assert len(row) == 9, row
        float(row[4])  # quaternio's median is a number
        assert row[8] in ("yes", "no", "—"), row
        assert (row[8] == "—") == (row[1] == "float32" and row[2] == "hostile"), row


def test_each_missed_target_has_its_worst_input(quick: subprocess.CompletedProcess[str]) -> None:
    rows = {(r[0].strip("`"), r[1], r[2]): r for r in table_rows(quick.stdout)}
    worst = [line for line in quick.stdout.splitlines() if line.startswith("- ")]
    named = [tuple(line[2:].split(" (")[0].split()) for line in worst]
    assert len(set(named)) == len(named)
    # Every miss has its line; a row without a target (float32, hostile) may have one
    # (beyond the hostile bound); a row that meets its target has none.
    assert {key for key, r in rows.items() if r[8] == "no"} <= set(named)
    assert all(rows[key][8] in ("no", "—") for key in named)
    for line in worst:
        assert " ULPs at (" in line
        assert "exact [" in line


def test_two_runs_print_the_same_table() -> None:
    first, second = (run("--quick", "--ops", "norm,to_euler", "--jobs", "1") for _ in range(2))
    assert first.returncode == second.returncode == 0, first.stderr + second.stderr

    def table(out: str) -> list[str]:
        return [line for line in out.splitlines() if line.startswith(("norm ", "to_euler "))]

    assert len(table(first.stdout)) == 8
    assert table(first.stdout) == table(second.stdout)


@pytest.mark.parametrize("ops", ["mul,frobnicate", "frobnicate", ","])
def test_unknown_op_is_refused_by_name(ops: str) -> None:
    result = run("--ops", ops)
    assert result.returncode == 2
    expected = "frobnicate" if "frobnicate" in ops else "(none given)"
    assert f"unknown op(s) {expected}" in result.stderr
    assert "choose from mul," in result.stderr
    assert not result.stdout


# ---------------------------------------------------------------- the count of ULPs


@pytest.fixture
def accuracy(monkeypatch: pytest.MonkeyPatch) -> Iterator[ModuleType]:
    monkeypatch.syspath_prepend(str(SCRIPT.parent))
    sys.modules.pop("accuracy", None)
    yield importlib.import_module("accuracy")
    sys.modules.pop("accuracy", None)


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_count_agrees_with_the_oracle(
    accuracy: ModuleType, rng: np.random.Generator, dtype: type[np.floating[object]]
) -> None:
    op = accuracy.BY_NAME["mul"]
    p = (rng.normal(size=(40, 4)) * 10.0 ** rng.uniform(-20, 20, (40, 1))).astype(dtype)
    q = rng.normal(size=(40, 4)).astype(dtype)
    exact = accuracy.exact_results(None, op, np.dtype(dtype), ["same", "unit"], (p, q))
    # Results off by a few ULPs of each item's largest component, and one far off.
    got = np.array([oracle.rounded(oracle.mul(a, b), dtype) for a, b in zip(p, q, strict=True)])
    largest = np.abs(got).max(axis=-1, keepdims=True)
    got = got + rng.integers(-6, 7, got.shape) * np.spacing(largest).astype(dtype)
    got[3] = -got[3]
    measured = accuracy.errors((got,), exact["same"], np.dtype(dtype), signless=False, angles=False)
    expected = [
        oracle.ulp_error(g, oracle.mul(a, b), dtype) for g, a, b in zip(got, p, q, strict=True)
    ]
    np.testing.assert_allclose(measured, expected, rtol=1e-9)
    assert measured.max() > 1e6  # the negated item
    assert 0 < np.median(measured) < 7
    # A rotation is its quaternion up to sign: the unit reference takes the peer's.
    units = np.array(
        [
            oracle.rounded(oracle.normalize(oracle.mul(a, b)), dtype)
            for a, b in zip(p, q, strict=True)
        ]
    )
    units[::2] *= -1
    signless = accuracy.errors(
        (units,), exact["unit"], np.dtype(dtype), signless=True, angles=False
    )
    assert signless.max() <= 0.5
    signed = accuracy.errors((units,), exact["unit"], np.dtype(dtype), signless=False, angles=False)
    assert signed[::2].min() > 1e6


def test_angles_are_counted_modulo_two_pi(accuracy: ModuleType, rng: np.random.Generator) -> None:
    op = accuracy.BY_NAME["to_euler"]
    (q,) = op.sample(rng, 30, np.dtype(np.float64), None)
    exact = accuracy.exact_results(None, op, np.dtype(np.float64), ["same"], (q,))
    angles = np.array(
        [oracle.rounded(oracle.to_davenport(item, accuracy._ZYX, False), np.float64) for item in q]
    )
    shifted = angles + 2 * np.pi * rng.choice([-1, 1], angles.shape)
    measured = accuracy.errors(
        (shifted,), exact["same"], np.dtype(np.float64), signless=False, angles=True
    )
    # 2π in float64 is off by its rounding (under 1 ULP of 2π, 2 of π), and the sums round.
    assert measured.max() < 4
    off = angles.copy()
    off[:, 0] += 1e-12
    measured = accuracy.errors(
        (off,), exact["same"], np.dtype(np.float64), signless=False, angles=True
    )
    with mpmath.workdps(30):
        one_ulp_of_pi = float(oracle.ulp(mpmath.pi, np.float64))
    assert np.all(np.abs(measured - 1e-12 / one_ulp_of_pi) <= 1.01)


def test_nan_and_inf_are_failures(accuracy: ModuleType) -> None:
    e = np.array([0.5, np.nan, np.inf, 2.0])
    cell = accuracy.cell(e, np.array([False, False, False, True]))
    assert cell.largest == 0.5
    assert cell.failures == {"raises": 1, "nan": 1, "inf": 1}
    assert cell.text() == "0.50; raises ×1; nan ×1; inf ×1"
    assert cell.worst == 1


def test_half_turns_are_measured_up_to_sign(accuracy: ModuleType) -> None:
    # Half-turns (w within an ULP of 0): q and −q both have w ≥ 0 (to rounding), so
    # from_matrix's sign is free there, and only there.
    op = accuracy.BY_NAME["from_matrix"]
    assert op.half_turn_sign_free
    half_turns = np.array([np.diag([1.0, -1.0, -1.0]), np.diag([-1.0, -1.0, 1.0])])
    tilted = np.array(oracle.rounded(oracle.to_matrix([0.6, 0.0, 0.8, 0.0]), np.float64))
    m = np.concatenate([half_turns, tilted[None]])
    exact = accuracy.exact_results(None, op, np.dtype(np.float64), ["same"], (m,))
    got = -np.array([oracle.rounded(oracle.from_matrix(item), np.float64) for item in m])
    x = exact["same"]
    free = np.abs(x.hi[0][:, 0] + x.lo[0][:, 0]) <= 1
    assert free.tolist() == [True, True, False]
    e = accuracy.errors((got,), x, np.dtype(np.float64), signless=free, angles=False)
    assert e[:2].tolist() == [0, 0]
    assert e[2] > 1e15
