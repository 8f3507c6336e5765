"""The CPU dispatch: the builds of the core, how one is chosen, and that they agree.

The core is compiled once per instruction-set target (``baseline``, and on x86-64
``x86-64-v3`` and ``x86-64-v4``); ``quaternio._gufuncs`` imports the highest the CPU
runs, or the one ``QUATERNIO_CPU_TARGET`` names. Each target that this machine
runs is imported in a subprocess with the variable set, computes every public
function on the same seeded samples, and must give the baseline's bits. Within
one target, the blocks of items that the wider targets compute in SIMD lanes
(``kernels/lanes.hpp``) must give the bits of the same items computed one at a
time, special values, tails and ``out=`` aliasing an input included.
"""

from __future__ import annotations

import importlib.util
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from numpy.testing import assert_array_equal
from registry import NAMES, ROWS, as_tuple

import quaternio as qn
from quaternio import _cpu, _gufuncs

TESTS = Path(__file__).resolve().parent
VARIABLE = "QUATERNIO_CPU_TARGET"
COMPILED = _cpu.compiled_targets()
SUPPORTED = _cpu.supported_targets()


def run_python(
    code: str, target: str | None, tmp_path: Path | None = None
) -> subprocess.CompletedProcess[str]:
    """``python -c code`` with the variable set to ``target`` (unset for None)."""
    env = {k: v for k, v in os.environ.items() if k != VARIABLE}
    if target is not None:
        env[VARIABLE] = target
    return subprocess.run(
        [sys.executable, "-c", code],
        env=env,
        capture_output=True,
        text=True,
        check=False,
        cwd=tmp_path,
    )


# ---------------------------------------------------------------- which build


def test_the_baseline_is_always_compiled_and_runs():
    assert COMPILED[0] == "baseline"
    assert SUPPORTED[0] == "baseline"
    assert set(SUPPORTED) <= set(COMPILED)
    # Lowest first, in the build's order.
    assert list(SUPPORTED) == [t for t in COMPILED if t in SUPPORTED]


def test_every_compiled_target_is_installed():
    for target in COMPILED:
        name = f"quaternio._gufuncs_{target.replace('-', '_')}"
        assert importlib.util.find_spec(name) is not None, name


def test_the_target_in_use_is_the_requested_or_the_best():
    requested = os.environ.get(VARIABLE, "").strip()
    assert _gufuncs.cpu_target == (requested or SUPPORTED[-1])


@pytest.mark.parametrize("target", SUPPORTED)
def test_each_supported_target_can_be_forced(target):
    done = run_python("import quaternio._gufuncs as g; print(g.cpu_target)", target)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == target


def test_without_the_variable_the_best_target_is_used():
    done = run_python("import quaternio._gufuncs as g; print(g.cpu_target)", None)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == SUPPORTED[-1]
    # An empty value is no request either.
    done = run_python("import quaternio._gufuncs as g; print(g.cpu_target)", "")
    assert done.stdout.strip() == SUPPORTED[-1]


def test_an_unknown_target_is_a_clear_error():
    done = run_python("import quaternio", "avx9000")
    assert done.returncode != 0
    message = done.stderr.strip().splitlines()[-1]
    assert message.startswith("RuntimeError")
    assert "QUATERNIO_CPU_TARGET='avx9000'" in message
    assert all(target in message for target in COMPILED)


@pytest.mark.skipif(COMPILED == SUPPORTED, reason="this CPU runs every compiled target")
def test_a_target_the_cpu_lacks_is_refused_without_running_it():
    target = next(t for t in COMPILED if t not in SUPPORTED)
    done = run_python("import quaternio", target)
    assert done.returncode != 0
    message = done.stderr.strip().splitlines()[-1]
    assert "does not support" in message
    assert target in message
    # Its module, imported directly (a pickle naming it, say), refuses before any
    # of its code runs: an ImportError, not an illegal instruction.
    module = f"quaternio._gufuncs_{target.replace('-', '_')}"
    done = run_python(f"import {module}", None)
    assert done.returncode == 1, done.stderr
    assert done.stderr.strip().splitlines()[-1].startswith("ImportError")


def test_show_config_reports_the_build():
    config = qn.show_config(mode="dicts")
    dispatch = config["CPU dispatch"]
    assert dispatch["target in use"] == _gufuncs.cpu_target
    assert dispatch["compiled targets"] == list(COMPILED)
    assert dispatch["targets this CPU runs"] == list(SUPPORTED)
    assert config["quaternio"]["version"] == qn.__version__
    assert config["runtime"]["numpy"] == np.__version__


def test_show_config_prints_the_same_report(capsys):
    assert qn.show_config() is None
    printed = capsys.readouterr().out
    assert f"target in use: {_gufuncs.cpu_target}" in printed
    assert f"compiled targets: {', '.join(COMPILED)}" in printed
    assert printed.startswith("quaternio:\n")


def test_show_config_refuses_an_unknown_mode():
    with pytest.raises(ValueError, match=r"mode must be 'stdout' or 'dicts', got 'json'"):
        qn.show_config(mode="json")  # type: ignore[call-overload]


def test_gufuncs_pickle_by_the_public_module_name():
    import pickle

    pickled = pickle.dumps(_gufuncs.rotate)
    assert pickle.loads(pickled) is _gufuncs.rotate
    if hasattr(_gufuncs.rotate, "__module__"):
        # NumPy 2.1 and later: the gufunc names quaternio._gufuncs, not the build
        # it came from, so that a pickle loads, on another machine, the build
        # that machine runs. (NumPy 2.0's ufuncs have no __module__: pickle then
        # names whichever module it finds them in.)
        assert _gufuncs.rotate.__module__ == "quaternio._gufuncs"
        assert b"_gufuncs_" not in pickled


# ---------------------------------------------------------------- the builds agree

# Every public function on seeded samples, float64 and float32, each result as
# raw bytes. The samples are drawn in the subprocess from the same seed, so
# every target computes on the same numbers.
_EVERY_FUNCTION = """
import sys, warnings
import numpy as np
sys.path.insert(0, {tests!r})
from registry import NAMES, ROWS, as_tuple
warnings.simplefilter("ignore")
np.seterr(all="ignore")
out = {{}}
for name in NAMES:
    row = ROWS[name]
    for dtype in (np.float64, np.float32):
        rng = np.random.default_rng(20261222)
        args = [a.astype(dtype) if a.dtype.kind == "f" else a for a in row.sample(rng, (37,))]
        for k, result in enumerate(as_tuple(row.call(*args))):
            out[f"{{name}}/{{np.dtype(dtype).name}}/{{k}}"] = np.ascontiguousarray(result)
np.savez({path!r}, **out)
"""


@pytest.mark.skipif(len(SUPPORTED) < 2, reason="this CPU runs only the baseline")
def test_every_target_gives_the_baselines_bits(tmp_path):
    results: dict[str, Any] = {}
    for target in SUPPORTED:
        path = tmp_path / f"{target}.npz"
        done = run_python(_EVERY_FUNCTION.format(tests=str(TESTS), path=str(path)), target)
        assert done.returncode == 0, done.stderr
        with np.load(path) as data:
            results[target] = {key: data[key] for key in data.files}
    baseline = results["baseline"]
    assert len(baseline) >= 2 * len(NAMES)
    for target in SUPPORTED[1:]:
        assert results[target].keys() == baseline.keys()
        # Every kernel is bit-identical across targets: the arithmetic is the
        # same IEEE operations in the same order (no contraction into fused
        # multiply-adds), sin, cos and (in to_axis_angle and to_rotvec) atan2
        # are the kernels' own (kernels/trig.hpp, the same operations again),
        # and exp, log, the other atan2 calls, ... come from the same C library
        # on every target.
        differing = [
            key
            for key, value in baseline.items()
            if value.tobytes() != results[target][key].tobytes()
        ]
        assert not differing, f"{target} differs from the baseline in {differing}"


# ---------------------------------------------------------------- lanes against one item at a time

# The functions whose loops run blocks in lanes on the wider targets.
LANE_FUNCTIONS = [
    "norm",
    "normalize",
    "inv",
    "rotate",
    "to_matrix",
    "to_homogeneous",
    "from_axis_angle",
    "from_rotvec",
    "to_axis_angle",
    "to_rotvec",
]


# Values on both sides of the safe range's ends (2^-511 and 2^510 in double,
# 2^-63 and 2^62 in float) and beyond it: a block holding one of them takes the
# one-item path, its neighbours' blocks the lanes.
def special_values(dtype: np.dtype[Any]) -> np.ndarray[Any, Any]:
    info = np.finfo(dtype)
    low = dtype.type(2.0) ** (info.minexp // 2)
    high = dtype.type(2.0) ** (info.maxexp // 2 - 2)
    values = [
        low,
        np.nextafter(low, dtype.type(0)),
        high,
        np.nextafter(high, dtype.type(0)),
        info.max,
        info.tiny,
        info.smallest_subnormal,
        dtype.type(0),
        dtype.type(-0.0),
        dtype.type(np.inf),
        dtype.type(-np.inf),
        dtype.type(np.nan),
        dtype.type(1e-30),
        dtype.type(3e30),
    ]
    return np.array(values, dtype=dtype)


def one_at_a_time(name: str, args: list[np.ndarray[Any, Any]]) -> tuple[np.ndarray[Any, Any], ...]:
    """The function on each item alone, stacked: the one-item paths and the plain loop."""
    row = ROWS[name]
    n = args[0].shape[0]
    items = [as_tuple(row.call(*(a[i] for a in args))) for i in range(n)]
    return tuple(np.stack([item[k] for item in items]) for k in range(len(items[0])))


def flags_raised(call: Any) -> tuple[set[str], Any]:
    raised: set[str] = set()
    with np.errstate(all="call"):
        old = np.seterrcall(lambda kind, flag: raised.add(kind))
        try:
            result = call()
        finally:
            np.seterrcall(old)
    return raised, result


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
@pytest.mark.parametrize("name", LANE_FUNCTIONS)
def test_blocks_in_lanes_give_the_bits_of_single_items(rng, name, dtype):
    dtype = np.dtype(dtype)
    row = ROWS[name]
    specials = special_values(dtype)
    # Every length up to a few blocks of the widest lanes (16 floats), so that
    # every tail length occurs.
    for n in [0, 1, 3, 4, 5, 7, 8, 9, 15, 16, 17, 31, 33, 47, 64, 65]:
        args = [a.astype(dtype) for a in row.sample(rng, (n,))]
        if n:
            # A few special values at random places of the first input, and
            # whole items of them in the others.
            flat = args[0].reshape(-1)
            where = rng.choice(flat.size, size=min(3, flat.size), replace=False)
            flat[where] = rng.choice(specials, size=where.size)
            for a in args[1:]:
                a[rng.integers(n)] = rng.choice(specials)
        batch_flags, batch = flags_raised(lambda a=args: as_tuple(row.call(*a)))
        if not n:
            assert all(r.shape[0] == 0 for r in batch)
            continue
        item_flags, items = flags_raised(lambda a=args: one_at_a_time(name, a))
        for got, expected in zip(batch, items, strict=True):
            assert got.dtype == dtype
            assert_array_equal(got.view(f"u{dtype.itemsize}"), expected.view(f"u{dtype.itemsize}"))
        assert batch_flags == item_flags


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_zero_axes_inside_lane_blocks(rng, dtype):
    # A zero axis lies in the safe range, so its block runs in lanes: with a zero
    # angle it is the identity, with any other NaN and the invalid flag, as one
    # item at a time; its neighbours are unaffected.
    axis = rng.normal(size=(32, 3)).astype(dtype)
    angle = rng.uniform(-3, 3, 32).astype(dtype)
    axis[[5, 17]] = 0.0
    angle[5] = 0.0
    with np.errstate(invalid="raise"), pytest.raises(FloatingPointError):
        qn.from_axis_angle(axis, angle)
    with np.errstate(invalid="ignore"):
        q = qn.from_axis_angle(axis, angle)
    assert_array_equal(q[5], [1.0, 0.0, 0.0, 0.0])
    assert np.isnan(q[17]).all()
    others = np.delete(np.arange(32), [5, 17])
    np.testing.assert_allclose(
        np.linalg.norm(q[others], axis=-1), 1.0, rtol=4 * np.finfo(dtype).eps
    )
    with np.errstate(invalid="raise"):
        qn.from_axis_angle(axis[others], angle[others])


@pytest.mark.parametrize("name", ["normalize", "inv"])
def test_out_may_be_the_input_of_a_lane_block(rng, name):
    q = rng.normal(size=(67, 4))
    expected = getattr(qn, name)(q)
    result = getattr(qn, name)(q, out=q)
    assert result is q
    assert_array_equal(q, expected)


def test_lanes_are_judged_per_block_not_per_call(rng):
    # One huge quaternion in a batch: its block is rescaled one item at a time
    # (no overflow), every other block is computed in lanes; all are unit.
    q = rng.normal(size=(100, 4))
    q[50] *= 1e300
    unit = qn.normalize(q)
    assert_array_equal(np.isfinite(unit), True)
    np.testing.assert_allclose(np.linalg.norm(unit, axis=-1), 1.0, rtol=4e-16)


def test_the_lane_functions_have_rows():
    assert set(LANE_FUNCTIONS) <= set(NAMES)
