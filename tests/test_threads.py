"""Thread safety: concurrent calls on shared read-only inputs give the serial results.

``THREADS`` threads start together (a ``threading.Barrier``) and each calls every
public function and the ``Quaternion`` operations ``ROUNDS`` times, in an order
rotated per thread so that different functions overlap too. The batches are large
enough that the compiled loops run with the GIL released, concurrently. Every result
must equal, bit for bit, the result of the same call made serially beforehand, and
the shared inputs, which are read-only, must be unchanged afterwards. Nothing here
measures time.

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

import quaternio as qn
from quaternio import Quaternion

THREADS = 8
ROUNDS = 10
BATCH = 4_096


def _read_only(array: np.ndarray) -> np.ndarray:
    array.flags.writeable = False
    return array


_rng = np.random.default_rng(20261214)
Q = _rng.normal(size=(BATCH, 4))
Q[7] = 0.0  # the zero quaternion: NaN and the invalid flag, in each thread separately
Q = _read_only(Q)
Q2 = _read_only(_rng.normal(size=(BATCH, 4)))
Q32 = _read_only(Q.astype(np.float32))
V = _read_only(_rng.normal(size=(BATCH, 3)))
AXIS = _read_only(_rng.normal(size=(BATCH, 3)))
ANGLE = _read_only(_rng.uniform(-7.0, 7.0, size=BATCH))
T = _read_only(_rng.uniform(-0.5, 1.5, size=BATCH))
# Rotation matrices from the textbook formula (any real 3x3 is valid input, these are typical).
_u = np.asarray(Q2) / np.linalg.norm(Q2, axis=-1, keepdims=True)
_w, _x, _y, _z = _u.T
M3 = _read_only(
    np.stack(
        [
            np.stack([1 - 2 * (_y**2 + _z**2), 2 * (_x * _y - _w * _z), 2 * (_x * _z + _w * _y)]),
            np.stack([2 * (_x * _y + _w * _z), 1 - 2 * (_x**2 + _z**2), 2 * (_y * _z - _w * _x)]),
            np.stack([2 * (_x * _z - _w * _y), 2 * (_y * _z + _w * _x), 1 - 2 * (_x**2 + _y**2)]),
        ]
    ).transpose(2, 0, 1)
)
M4 = np.zeros((BATCH, 4, 4))
M4[:, :3, :3] = M3
M4[:, 3, 3] = 1.0
M4 = _read_only(M4)
INPUTS = {"Q": Q, "Q2": Q2, "Q32": Q32, "V": V, "AXIS": AXIS, "ANGLE": ANGLE, "T": T}
INPUTS |= {"M3": M3, "M4": M4}
P = Quaternion(Q)
P2 = Quaternion(Q2)
P1 = Quaternion(Q2[0])

# Every public function, with its operands and, where it takes one, the core shape of out=.
FUNCTIONS: dict[str, tuple[Callable[..., Any], tuple[np.ndarray, ...], tuple[int, ...] | None]] = {
    "mul": (qn.mul, (Q, Q2), (4,)),
    "conj": (qn.conj, (Q,), (4,)),
    "norm": (qn.norm, (Q,), ()),
    "normalize": (qn.normalize, (Q,), (4,)),
    "inv": (qn.inv, (Q,), (4,)),
    "rotate": (qn.rotate, (Q, V), (3,)),
    "rodrigues": (qn.rodrigues, (V, AXIS, ANGLE), (3,)),
    "slerp": (qn.slerp, (Q, Q2, T), (4,)),
    "from_axis_angle": (qn.from_axis_angle, (AXIS, ANGLE), (4,)),
    "to_axis_angle": (qn.to_axis_angle, (Q,), None),
    "from_rotvec": (qn.from_rotvec, (V,), (4,)),
    "to_rotvec": (qn.to_rotvec, (Q,), (3,)),
    "to_matrix": (qn.to_matrix, (Q,), (3, 3)),
    "to_homogeneous": (qn.to_homogeneous, (Q, V), (4, 4)),
    "from_matrix": (qn.from_matrix, (M3,), (4,)),
    "from_xyzw": (qn.from_xyzw, (Q,), (4,)),
    "to_xyzw": (qn.to_xyzw, (Q,), (4,)),
}

CALLS: dict[str, Callable[[], Any]] = {
    name: (lambda f=function, a=args: f(*a)) for name, (function, args, _) in FUNCTIONS.items()
}
CALLS |= {
    # other paths through the same functions: float32 loops, degrees, defaults, broadcasting
    "mul float32": lambda: qn.mul(Q32, Q32[::-1]),
    "rotate one q, many v": lambda: qn.rotate(Q2[3], V),
    "rodrigues degrees": lambda: qn.rodrigues(V, AXIS, ANGLE, degrees=True),
    "from_axis_angle degrees": lambda: qn.from_axis_angle(AXIS, ANGLE, degrees=True),
    "to_axis_angle degrees": lambda: qn.to_axis_angle(Q, degrees=True),
    "to_rotvec degrees": lambda: qn.to_rotvec(Q32, degrees=True),
    "from_rotvec degrees": lambda: qn.from_rotvec(V, degrees=True),
    "to_homogeneous no translation": lambda: qn.to_homogeneous(Q),
    "from_matrix 4x4": lambda: qn.from_matrix(M4),
    "slerp strided": lambda: qn.slerp(Q[::2], Q2[1::2], T[::2]),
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
}
NAMES = list(CALLS)


def arrays_of(result: Any) -> list[Any]:
    """The arrays (or strings) a call returned, for comparison."""
    if isinstance(result, Quaternion):
        return [result.array]
    if isinstance(result, tuple):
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


def test_every_public_function_is_called_from_threads():
    public = {name for name in qn.__all__ if callable(getattr(qn, name)) and name != "Quaternion"}
    assert public == set(FUNCTIONS)


def test_inputs_are_read_only():
    assert not any(array.flags.writeable for array in INPUTS.values())


def test_concurrent_calls_give_the_serial_results():
    snapshots = {name: array.tobytes() for name, array in INPUTS.items()}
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
    assert {name: array.tobytes() for name, array in INPUTS.items()} == snapshots


def test_concurrent_calls_into_per_thread_out_arrays():
    with_out = {name: spec for name, spec in FUNCTIONS.items() if spec[2] is not None}
    expected = {name: function(*args) for name, (function, args, _) in with_out.items()}

    def work(index: int) -> list[dict[str, Any]]:
        with np.errstate(invalid="ignore", divide="ignore"):
            rounds = []
            for _ in range(ROUNDS):
                written = {}
                for name, (function, args, out_core) in with_out.items():
                    # float32 out for some threads: the float64 result is cast on writing
                    dtype = np.float32 if index % 2 else np.float64
                    out = np.full((BATCH, *out_core), np.nan, dtype=dtype)
                    assert function(*args, out=out) is out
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
