"""Thread safety: concurrent calls on shared read-only inputs give the serial results.

``THREADS`` threads start together (a ``threading.Barrier``) and each calls every
public function (every form of its call in the test registry, float32 on reversed
views, one item against a batch, ``degrees=``) and the ``Quaternion`` and
``DualQuaternion`` operations (their C fast paths on single items too) ``ROUNDS``
times, in an order rotated per thread so that different functions overlap too.
The batches are large enough that the compiled loops run with the GIL released,
concurrently. Every result must equal, bit for bit, the result of the same call
made serially beforehand, and the shared inputs, which are read-only, must be
unchanged afterwards. Nothing here measures time.

The expected values come from the serial run of quaternio itself: this module tests
that threads change nothing, the other modules test that the values are right.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from typing import Any

import numpy as np
import pytest
from numpy.testing import assert_array_equal
from registry import ROWS, Form, Row

from quaternio import DualQuaternion, Quaternion, dual

THREADS = 8
ROUNDS = 10
BATCH = 4_096


def _read_only(array: np.ndarray) -> np.ndarray:
    array.flags.writeable = False
    return array


_rng = np.random.default_rng(20261214)


def _inputs(row: Row, form: Form) -> list[np.ndarray]:
    arrays = row.sample(_rng, (BATCH,), form=form)
    # A degenerate item (the zero quaternion: NaN and the invalid flag), in each thread separately
    arrays[0][7] = 0.0
    return [_read_only(a) for a in arrays]


# Every public function's operands, for each form of its call; all read-only.
INPUTS = {
    (name, row.label(form)): _inputs(row, form) for name, row in ROWS.items() for form in row.forms
}
INPUTS32 = {
    key: [_read_only(a.astype(np.float32)) for a in arrays] for key, arrays in INPUTS.items()
}
Q, Q2 = INPUTS["mul", ""]
V = INPUTS["rotate", ""][1]
P = Quaternion(Q)
P2 = Quaternion(Q2)
P1 = Quaternion(Q2[0])
# Rigid motions: a batch (with the zero quaternion's NaN item), single ones for the C fast paths.
with np.errstate(invalid="ignore"):
    M = DualQuaternion(dual.from_rotation_translation(Q, V))
    M2 = DualQuaternion(dual.from_rotation_translation(Q2, V[::-1]))
M1 = M2[5]
M32 = DualQuaternion(M2, dtype=np.float32)


def _function_calls(name: str, row: Row) -> dict[str, Callable[[], Any]]:
    """The calls of one function: each form, float32 on reversed views, one item
    against a batch, degrees=."""
    f, args, args32 = row.call, INPUTS[name, ""], INPUTS32[name, ""]
    calls = {
        name: lambda: f(*args),
        f"{name} float32 reversed": lambda: f(*(a[::-1] for a in args32)),
    }
    for form in row.forms[1:]:
        other = INPUTS[name, row.label(form)]
        calls[f"{name} {row.label(form)}"] = lambda other=other: f(*other)
    if len(args) > 1:
        calls[f"{name} one item, a batch"] = lambda: f(args[0][3], *args[1:])
    if row.takes_degrees:
        calls[f"{name} degrees"] = lambda: f(*args, degrees=True)
    return calls


CALLS: dict[str, Callable[[], Any]] = {}
for _name, _row in ROWS.items():
    CALLS |= _function_calls(_name, _row)
CALLS |= {
    # the object layer
    "p * q": lambda: P * P2,
    "p / q": lambda: P / P2,
    "p + q": lambda: P + P2,
    "p - q": lambda: P - P2,
    "2 * p - 1": lambda: 2 * P - 1,
    "-p": lambda: -P,
    "abs(p)": lambda: abs(P),
    "p == q": lambda: P == P1,
    "p != q": lambda: P != P1,
    "p.conj()": lambda: P.conj(),
    "p.inverse()": lambda: P.inverse(),
    "p.norm()": lambda: P.norm(),
    "p.normalized()": lambda: P.normalized(),
    "p.rotate(v)": lambda: P.rotate(V),
    "p.to_matrix()": lambda: P.to_matrix(),
    "p.to_homogeneous(t)": lambda: P.to_homogeneous(V),
    "p.to_axis_angle()": lambda: P.to_axis_angle(),
    "Quaternion(w, x, y, z)": lambda: Quaternion(Q[:, 0], Q[:, 1], Q[:, 2], Q[:, 3]),
    "Quaternion(text)": lambda: Quaternion(str(P1)),
    "repr(p)": lambda: repr(P),
    "p[index]": lambda: P[3:-3:5],
    "a * b": lambda: M * M2,
    "a * b single": lambda: [M1 * M1 for _ in range(64)],
    "a * b float32": lambda: M32 * M32,
    "m.transform(p)": lambda: M.transform(V),
    "m.transform(p) single": lambda: [M1.transform(V[k]) for k in range(64)],
    "m.inverse()": lambda: M.inverse(),
    "m.normalize()": lambda: M.normalize(),
    "m.to_homogeneous()": lambda: M.to_homogeneous(),
    "m.rotation, m.translation": lambda: (M.rotation, M.translation),
    "DualQuaternion.from_homogeneous(h)": lambda: DualQuaternion.from_homogeneous(
        M2.to_homogeneous()
    ),
    "m == m1": lambda: M == M1,
    "repr(m)": lambda: repr(M),
    "repr(m1)": lambda: repr(M1),
    "m[index]": lambda: M[3:-3:5],
}
NAMES = list(CALLS)


def arrays_of(result: Any) -> list[Any]:
    """The arrays (or strings) a call returned, for comparison."""
    if isinstance(result, (Quaternion, DualQuaternion)):
        return [result.array]
    if isinstance(result, (tuple, list)):
        return [item for part in result for item in arrays_of(part)]
    return [result if isinstance(result, str) else np.asarray(result)]


def assert_same_bits(got: Any, expected: Any) -> None:
    """Identical, bit for bit: the same dtype, shape and bytes, NaN payloads included."""
    if isinstance(expected, str):
        assert got == expected
        return
    assert got.dtype == expected.dtype
    assert got.shape == expected.shape
    unsigned = np.dtype(f"u{expected.dtype.itemsize}")
    assert_array_equal(got.view(unsigned), expected.view(unsigned))


def assert_same_results(got: Any, expected: Any) -> None:
    got, expected = arrays_of(got), arrays_of(expected)
    assert len(got) == len(expected)
    for g, e in zip(got, expected, strict=True):
        assert_same_bits(g, e)


def serial() -> dict[str, Any]:
    return {name: CALLS[name]() for name in NAMES}


def run_threads(work: Callable[[int], Any]) -> list[Any]:
    """``work(index)`` in ``THREADS`` threads that start together; their results in order."""
    barrier = threading.Barrier(THREADS)

    def start(index: int) -> Any:
        barrier.wait()
        return work(index)

    with ThreadPoolExecutor(max_workers=THREADS) as pool:
        return list(pool.map(start, range(THREADS)))


@pytest.fixture(autouse=True)
def _quiet_invalid():
    # The zero quaternion in Q sets the invalid flag; each thread has its own error state.
    with np.errstate(invalid="ignore", divide="ignore"):
        yield


def all_inputs() -> list[np.ndarray]:
    return [a for arrays in (*INPUTS.values(), *INPUTS32.values()) for a in arrays]


def test_inputs_are_read_only():
    assert not any(array.flags.writeable for array in all_inputs())


def test_concurrent_calls_give_the_serial_results():
    snapshots = [array.tobytes() for array in all_inputs()]
    expected = serial()

    def work(index: int) -> list[dict[str, Any]]:
        with np.errstate(invalid="ignore", divide="ignore"):  # error state is per thread
            order = NAMES[index:] + NAMES[:index]  # threads start on different functions
            return [{name: CALLS[name]() for name in order} for _ in range(ROUNDS)]

    for thread_results in run_threads(work):
        assert len(thread_results) == ROUNDS
        for results in thread_results:
            assert results.keys() == expected.keys()
            for name in NAMES:
                assert_same_results(results[name], expected[name])
    assert [array.tobytes() for array in all_inputs()] == snapshots


def test_concurrent_calls_into_per_thread_out_arrays():
    with_out = {name: row for name, row in ROWS.items() if row.takes_out}
    expected = {name: row.call(*INPUTS[name, ""]) for name, row in with_out.items()}

    def work(index: int) -> list[dict[str, Any]]:
        with np.errstate(invalid="ignore", divide="ignore"):
            rounds = []
            for _ in range(ROUNDS):
                written = {}
                for name, row in with_out.items():
                    # float32 out for some threads: the float64 result is cast on writing
                    dtype = np.float32 if index % 2 else np.float64
                    out = np.full(expected[name].shape, np.nan, dtype=dtype)
                    assert row.call(*INPUTS[name, ""], out=out) is out
                    written[name] = out
                rounds.append(written)
            return rounds

    for index, thread_results in enumerate(run_threads(work)):
        for written in thread_results:
            for name, out in written.items():
                reference = expected[name]
                if index % 2:
                    reference = reference.astype(np.float32)
                assert_same_bits(out, reference)
