"""No memory or reference leaks: every public entry point called in a long loop.

Each entry of ``CASES`` (every public function, made from its row in the test
registry, and each ``Quaternion`` and ``DualQuaternion`` operator and method) is a list of calls: single
items, batches, ``out=``, and error paths that must raise a named exception (bad
shapes, bad dtypes, bad ``out=``, malformed text).
One test per entry makes ``ITERATIONS`` calls in all, cycling through its list:

* the first ``TRACED_ITERATIONS`` calls run under ``tracemalloc`` (which NumPy reports
  its array buffers to): the traced memory after them may exceed the traced memory
  after a warm-up by at most ``TRACED_BOUND`` bytes;
* the remaining calls run without tracing, which would slow them down several times;
  across all ``ITERATIONS`` calls the peak RSS (``ru_maxrss``) and, where
  ``/proc/self/statm`` exists, the current RSS may grow by at most ``RSS_BOUND``;
* the reference counts of the shared inputs (and of each function's own) must be the
  same before and after, which catches a reference the compiled layer takes and never
  gives back (that leaks no memory when the object is shared, so the two checks above
  would miss it).

A leak of one small array per call is about 100 bytes: 300 kB over the traced calls
and 5 MB over all of them. Under AddressSanitizer (``QUATERNIO_SANITIZED`` set) the
allocator is not the one these bounds are for, and the tests are skipped.
"""

from __future__ import annotations

import gc
import itertools
import os
import pickle
import sys
import tracemalloc
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest
from registry import ROWS, SCALARS, Row, Sub, bad_operands, bad_outs

from quaternio import DualQuaternion, Quaternion

try:
    import resource
except ImportError:  # Windows: no getrusage; tracemalloc and reference counts still run
    resource = None  # type: ignore[assignment]

skip_if_sanitized = pytest.mark.skipif(
    bool(os.environ.get("QUATERNIO_SANITIZED")),
    reason="AddressSanitizer changes allocation behaviour: these bounds are for the normal build",
)

ITERATIONS = 50_000  # calls per entry of CASES, over all its calls, after the warm-ups
TRACED_ITERATIONS = 3_000  # of which the first ones run under tracemalloc
WARM_UP = 1_000  # calls before measuring: NumPy and Python fill their caches once
TRACED_BOUND = 16 * 1024  # bytes: 5 per traced call; without a leak it stays below 2 kB
RSS_BOUND = 4 * 1024 * 1024  # bytes

# ---------------------------------------------------------------- shared inputs

Q = np.array([0.5, -1.0, 2.0, 0.25])
Q32 = Q.astype(np.float32)
QB = np.linspace(-2.0, 3.0, 16 * 4).reshape(16, 4)
QB3 = np.ones((3, 4))
V = np.array([1.0, -2.0, 0.5])
VB = np.linspace(-1.0, 1.0, 16 * 3).reshape(16, 3)
T = np.linspace(0.0, 1.0, 16)
ZERO = np.zeros(4)
COMPLEX = np.ones(4, dtype=complex)

P = Quaternion(Q)
PB = Quaternion(QB)
PB3 = Quaternion(QB3)
P32 = Quaternion(Q32)
PZERO = Quaternion(ZERO)
PAIR = Quaternion(QB[:2])  # a batch short enough for its repr to show it whole


class _BadPickle:
    """Unpickles as ``Quaternion(np.ones(3))``: the constructor's error inside ``loads``."""

    def __reduce__(self) -> tuple[Any, ...]:
        return (Quaternion, (np.ones(3),))


BAD_PICKLE = pickle.dumps(_BadPickle())

DQ = np.array([0.5, -1.0, 2.0, 0.25, 0.1, 0.2, -0.3, 0.4])
DQB = np.linspace(-2.0, 3.0, 16 * 8).reshape(16, 8)
H = np.array([[0.0, -1.0, 0.0, 1.0], [1.0, 0.0, 0.0, 2.0], [0.0, 0.0, 1.0, 3.0], [0, 0, 0, 1]])
D = DualQuaternion(DQ)
DB = DualQuaternion(DQB)
DB3 = DualQuaternion(np.ones((3, 8)))
D32 = DualQuaternion(DQ.astype(np.float32))
DZERO = DualQuaternion(np.zeros(8))
DPAIR = DualQuaternion(DQB[:2])

SHARED = {
    name: value
    for name, value in globals().items()
    if isinstance(value, (np.ndarray, Quaternion, DualQuaternion, bytes)) and name.isupper()
}

Case = tuple[Callable[[], object], type[BaseException] | None]


def ok(call: Callable[[], object]) -> Case:
    return (call, None)


def fails(error: type[BaseException], call: Callable[[], object]) -> Case:
    return (call, error)


def function_cases(row: Row) -> tuple[list[Case], list[object]]:
    """Calls of a module function, and the inputs they share.

    Single items, lists, an ndarray subclass, NumPy scalars, float32, batches,
    single items against batches, the other forms of the call (other core shapes,
    optional operands left out), ``degrees=``, ``out=``, degenerate and NaN input,
    and every bad operand and bad ``out=`` the registry knows, each of which must
    raise.
    """
    f = row.call
    rng = np.random.default_rng(20261215)
    single = row.sample(rng, ())
    float32 = [a.astype(np.float32) for a in single]
    batch = [np.broadcast_to(a, (16, *a.shape)).copy() for a in single]
    lists = [a.tolist() for a in single]
    subclass = [a.view(Sub) for a in single]
    scalar = SCALARS["np.float64"]
    scalars = [a if core else scalar for a, (_, core) in zip(single, row.form, strict=True)]
    zero = [np.zeros_like(single[0]), *single[1:]]  # NaN and the invalid flag, for most
    nan = [np.full_like(single[0], np.nan), *single[1:]]
    forms = [row.sample(rng, b, form=form) for form in row.forms[1:] for b in [(), (16,)]]
    held: list[object] = [
        *single,
        *float32,
        *batch,
        *subclass,
        *scalars,
        *zero,
        *nan,
        *itertools.chain(*forms),
    ]

    cases = [
        ok(lambda: f(*single)),
        ok(lambda: f(*lists)),
        ok(lambda: f(*float32)),
        ok(lambda: f(*batch)),
        ok(lambda: f(batch[0], *single[1:])),  # a batch against single items
        ok(lambda: f(*subclass)),
        ok(lambda: f(*scalars)),  # NumPy scalars where the core shape is ()
        ok(lambda: f(*zero)),
        ok(lambda: f(*nan)),
        *(ok(lambda args=args: f(*args)) for args in forms),
    ]
    if len(single) > 1:
        cases.append(ok(lambda: f(single[0], *batch[1:])))  # one item against batches
    if row.takes_degrees:
        cases += [ok(lambda: f(*single, degrees=True)), ok(lambda: f(*batch, degrees=True))]
    if row.takes_out:
        out_single = np.empty(np.shape(f(*single)))
        out_batch = np.empty(np.shape(f(*batch)))
        held += [out_single, out_batch]
        cases += [ok(lambda: f(*single, out=out_single)), ok(lambda: f(*batch, out=out_batch))]
    for k, (operand, _) in enumerate(row.form):
        for _, value, error, _ in bad_operands(row, operand, single[k]):
            args = [*single[:k], value, *single[k + 1 :]]
            held.append(value)
            cases.append(fails(error, lambda args=args: f(*args)))
    for _, out, error, _ in bad_outs(row, (16,)):
        held.append(out)
        cases.append(fails(error, lambda out=out: f(*batch, out=out)))
    if len(single) > 1:
        unmatched = [np.ones((5, *single[0].shape))] + [np.ones((3, *a.shape)) for a in single[1:]]
        held += unmatched
        cases.append(fails(ValueError, lambda: f(*unmatched)))
    return cases, [x for x in held if isinstance(x, (np.ndarray, np.generic))]


# ---------------------------------------------------------------- the public functions

FUNCTION_CASES: dict[str, list[Case]] = {}
FUNCTION_INPUTS: dict[str, list[object]] = {}
for _name, _row in ROWS.items():
    FUNCTION_CASES[_name], FUNCTION_INPUTS[_name] = function_cases(_row)

# ---------------------------------------------------------------- Quaternion

LONG_TEXT = "1" * 10_001
OPERATOR_CASES: dict[str, list[Case]] = {
    "*": [
        ok(lambda: P * P),
        ok(lambda: PB * P),
        ok(lambda: P32 * P32),
        ok(lambda: P * 2.0),
        ok(lambda: 3 * PB),
        fails(TypeError, lambda: P * "x"),
        fails(TypeError, lambda: P * None),
        fails(ValueError, lambda: PB * PB3),
    ],
    "/": [
        ok(lambda: P / P),
        ok(lambda: PB / P),
        ok(lambda: P / 2.0),
        ok(lambda: 2.0 / PB),
        ok(lambda: P / PZERO),  # NaN
        fails(TypeError, lambda: P / "x"),
        fails(ValueError, lambda: PB / PB3),
    ],
    "+": [
        ok(lambda: P + P),
        ok(lambda: PB + P),
        ok(lambda: P + 1),
        ok(lambda: 1.5 + PB),
        fails(TypeError, lambda: P + "x"),
        fails(TypeError, lambda: P + [1, 2, 3, 4]),  # noqa: RUF005 (a list is no operand)
        fails(ValueError, lambda: PB + PB3),
    ],
    "-": [
        ok(lambda: P - P),
        ok(lambda: PB - P),
        ok(lambda: P - 1),
        ok(lambda: 1.5 - PB),
        fails(TypeError, lambda: P - "x"),
        fails(TypeError, lambda: "x" - P),
        fails(ValueError, lambda: PB - PB3),
    ],
    "unary -": [ok(lambda: -P), ok(lambda: -PB), ok(lambda: -P32)],
    "abs": [ok(lambda: abs(P)), ok(lambda: abs(PB)), ok(lambda: abs(P32))],
    "==": [
        ok(lambda: P == P),
        ok(lambda: PB == P),
        ok(lambda: P == 0.5),
        ok(lambda: P == "x"),  # not comparable: False, not an error
        fails(ValueError, lambda: PB == PB3),
    ],
    "!=": [
        ok(lambda: P != P),
        ok(lambda: PB != P),
        ok(lambda: P != 0.5),
        ok(lambda: P != "x"),
        fails(ValueError, lambda: PB != PB3),
    ],
    "conj": [ok(P.conj), ok(PB.conj), ok(P32.conj)],
    "inverse": [ok(P.inverse), ok(PB.inverse), ok(PZERO.inverse)],
    "norm": [ok(P.norm), ok(PB.norm), ok(P32.norm)],
    "normalized": [ok(P.normalized), ok(PB.normalized), ok(PZERO.normalized)],
    "rotate": [
        ok(lambda: P.rotate(V)),
        ok(lambda: PB.rotate(VB)),
        ok(lambda: P.rotate(VB)),
        ok(lambda: P.rotate(V.tolist())),
        fails(ValueError, lambda: P.rotate(Q)),
        fails(TypeError, lambda: P.rotate(None)),
        fails(ValueError, lambda: PB.rotate(np.ones((3, 3)))),
    ],
    "to_matrix": [ok(P.to_matrix), ok(PB.to_matrix), ok(P32.to_matrix)],
    "to_homogeneous": [
        ok(P.to_homogeneous),
        ok(lambda: PB.to_homogeneous(VB)),
        ok(lambda: P.to_homogeneous(V)),
        fails(ValueError, lambda: P.to_homogeneous(Q)),
    ],
    "to_axis_angle": [
        ok(P.to_axis_angle),
        ok(lambda: PB.to_axis_angle(degrees=True)),
        ok(PZERO.to_axis_angle),
    ],
    "Quaternion(w, x, y, z)": [
        ok(lambda: Quaternion(1, 2, 3, 4)),
        ok(lambda: Quaternion(0.5, T, T, 0)),
        ok(lambda: Quaternion(1, 2, 3, 4, dtype=np.float32)),
        fails(TypeError, lambda: Quaternion(1, 2, 3)),
        fails(ValueError, lambda: Quaternion(np.ones(2), np.ones(3), 0, 0)),
        fails(TypeError, lambda: Quaternion(1, 2, 3, "x")),
        fails(TypeError, lambda: Quaternion(1, 2, 3, None)),
        fails(TypeError, lambda: Quaternion(1, 2, 3, 4, dtype=np.int32)),
    ],
    "Quaternion(array)": [
        ok(lambda: Quaternion(Q)),
        ok(lambda: Quaternion(QB)),
        ok(lambda: Quaternion(Q.tolist())),
        ok(lambda: Quaternion(P)),
        ok(lambda: Quaternion(2.5)),
        ok(lambda: Quaternion(QB, dtype=np.float32)),
        fails(ValueError, lambda: Quaternion(V)),
        fails(TypeError, lambda: Quaternion(COMPLEX)),
        fails(TypeError, lambda: Quaternion(None)),
        fails(ValueError, lambda: Quaternion([[1, 2, 3, 4], [1]])),
        fails(TypeError, lambda: Quaternion(Q, dtype=np.int32)),
    ],
    "Quaternion(text)": [
        ok(lambda: Quaternion("1 + 2i - 3j + 0.5k")),
        ok(lambda: Quaternion("-0.25e3*k + inf*i - nan*j")),
        ok(lambda: Quaternion("j", dtype=np.float32)),
        fails(ValueError, lambda: Quaternion("")),
        fails(ValueError, lambda: Quaternion("   ")),
        fails(ValueError, lambda: Quaternion("1 + 2i x")),
        fails(ValueError, lambda: Quaternion("1i + 2i")),
        fails(ValueError, lambda: Quaternion("\u22121")),
        fails(ValueError, lambda: Quaternion("\u0661 + 2i")),
        fails(ValueError, lambda: Quaternion(LONG_TEXT)),
    ],
    "str/repr": [
        ok(lambda: str(P)),
        ok(lambda: repr(P)),
        ok(lambda: repr(P32)),
        ok(lambda: str(PB)),  # 16 items: only the ends are shown
        ok(lambda: repr(PAIR)),
    ],
    "indexing": [
        ok(lambda: PB[3]),
        ok(lambda: PB[1:5]),
        ok(lambda: PB[None, -1]),
        ok(lambda: PB[...]),
        fails(IndexError, lambda: P[0]),
        fails(IndexError, lambda: PB[0, 0]),
        fails(IndexError, lambda: PB[16]),
    ],
    "pickling": [
        ok(lambda: pickle.loads(pickle.dumps(P))),
        ok(lambda: pickle.loads(pickle.dumps(PB))),
        ok(lambda: pickle.loads(pickle.dumps(P32))),
        fails(ValueError, lambda: pickle.loads(BAD_PICKLE)),
    ],
}

# ---------------------------------------------------------------- DualQuaternion

DUAL_CASES: dict[str, list[Case]] = {
    "DualQuaternion *": [
        ok(lambda: D * D),  # the C fast path
        ok(lambda: D32 * D32),
        ok(lambda: DB * D),
        ok(lambda: D * D32),  # mixed dtypes: the general path
        ok(lambda: D * DZERO),  # NaN-free, but a zero rotation
        fails(TypeError, lambda: D * 2.0),
        fails(TypeError, lambda: 2 * D),
        fails(TypeError, lambda: D * P),
        fails(TypeError, lambda: D * None),
        fails(ValueError, lambda: DB * DB3),
    ],
    "DualQuaternion.transform": [
        ok(lambda: D.transform(V)),  # the C fast path
        ok(lambda: D.transform(V.tolist())),
        ok(lambda: D32.transform(V.astype(np.float32))),
        ok(lambda: D.transform(VB)),
        ok(lambda: DB.transform(VB)),
        ok(lambda: DZERO.transform(V)),  # NaN and the invalid flag: the general path
        fails(ValueError, lambda: D.transform(Q)),
        fails(TypeError, lambda: D.transform(None)),
        fails(ValueError, lambda: DB.transform(np.ones((3, 3)))),
    ],
    "DualQuaternion(array)": [
        ok(lambda: DualQuaternion(DQ)),
        ok(lambda: DualQuaternion(DQB)),
        ok(lambda: DualQuaternion(DQ.tolist())),
        ok(lambda: DualQuaternion(D)),
        ok(lambda: DualQuaternion(DQB, dtype=np.float32)),
        fails(ValueError, lambda: DualQuaternion(Q)),
        fails(TypeError, lambda: DualQuaternion(COMPLEX)),
        fails(TypeError, lambda: DualQuaternion(None)),
        fails(TypeError, lambda: DualQuaternion(DQ, dtype=np.int32)),
    ],
    "DualQuaternion constructors": [
        ok(lambda: DualQuaternion.from_rotation_translation(Q, V)),
        ok(lambda: DualQuaternion.from_rotation_translation(P, VB)),
        ok(lambda: DualQuaternion.from_homogeneous(H)),
        ok(lambda: DualQuaternion.identity((2, 3))),
        fails(ValueError, lambda: DualQuaternion.from_rotation_translation(V, V)),
        fails(ValueError, lambda: DualQuaternion.from_homogeneous(Q)),
    ],
    "DualQuaternion methods": [
        ok(D.inverse),
        ok(DB.conj),
        ok(DB.normalize),
        ok(DZERO.normalize),
        ok(D.to_homogeneous),
        ok(DB.to_rotation_translation),
        ok(lambda: D.rotation),
        ok(lambda: DB.translation),
        ok(lambda: DB.real),
        ok(lambda: D.dual),
        ok(lambda: D == D),
        ok(lambda: DB != D),
        ok(lambda: D == "x"),
        ok(lambda: DB.isclose(D, motion=True)),
        fails(ValueError, lambda: DB == DB3),
        fails(ValueError, lambda: D.isclose(Q)),
    ],
    "DualQuaternion str/repr, indexing, pickling": [
        ok(lambda: str(D)),
        ok(lambda: repr(D32)),
        ok(lambda: repr(DB)),
        ok(lambda: repr(DPAIR)),
        ok(lambda: DB[3]),
        ok(lambda: DB[None, 1:5]),
        ok(lambda: list(DPAIR)),
        ok(lambda: pickle.loads(pickle.dumps(D))),
        ok(lambda: pickle.loads(pickle.dumps(DB))),
        fails(IndexError, lambda: D[0]),
        fails(IndexError, lambda: DB[0, 0]),
    ],
}

CASES = {
    **{f"qn.{name}": cases for name, cases in FUNCTION_CASES.items()},
    **OPERATOR_CASES,
    **DUAL_CASES,
}
INPUTS = {f"qn.{name}": inputs for name, inputs in FUNCTION_INPUTS.items()}


def run(cases: list[Case], calls: int) -> None:
    """Make ``calls`` calls, cycling through ``cases``; each error case must raise."""
    rounds, extra = divmod(calls, len(cases))
    for call, error in cases * rounds + cases[:extra]:
        if error is None:
            call()
            continue
        try:
            call()
        except error:
            continue
        raise AssertionError(f"{call} did not raise {error.__name__}")


def reference_counts(name: str) -> dict[str, int]:
    """The reference counts of the shared inputs and of those of entry ``name``."""
    counts = {key: sys.getrefcount(value) for key, value in SHARED.items()}
    counts |= {f"input {i}": sys.getrefcount(value) for i, value in enumerate(INPUTS.get(name, []))}
    return counts


def peak_rss() -> int | None:
    """The process's peak resident set size in bytes (Linux reports kB, macOS bytes)."""
    if resource is None:
        return None
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return peak if sys.platform == "darwin" else peak * 1024


def current_rss() -> int | None:
    """The resident set size now, where /proc tells it (the peak alone misses a leak
    that stays below an earlier high-water mark)."""
    try:
        with open("/proc/self/statm") as statm:
            return int(statm.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")
    except (OSError, ValueError, IndexError):
        return None


@skip_if_sanitized
@pytest.mark.parametrize("name", list(CASES))
def test_no_leak(name):
    cases = CASES[name]
    # The IEEE flags of the NaN cases would be warnings, which the test settings make errors.
    with np.errstate(invalid="ignore", divide="ignore"):
        run(cases, WARM_UP)
        gc.collect()
        references = reference_counts(name)
        rss_before, peak_before = current_rss(), peak_rss()

        tracemalloc.start()
        try:
            # Free lists and caches refilled under tracing count as traced: refill them first.
            run(cases, WARM_UP)
            gc.collect()
            traced_before = tracemalloc.get_traced_memory()[0]
            run(cases, TRACED_ITERATIONS)
            gc.collect()
            traced_after = tracemalloc.get_traced_memory()[0]
        finally:
            tracemalloc.stop()

        run(cases, ITERATIONS - TRACED_ITERATIONS)
        gc.collect()
        rss_after, peak_after = current_rss(), peak_rss()

    after = reference_counts(name)
    changed = {key: (references[key], after[key]) for key in after if after[key] != references[key]}
    assert not changed, f"reference counts (before, after) of shared inputs: {changed}"
    assert traced_after - traced_before < TRACED_BOUND, (
        f"{traced_after - traced_before} bytes more traced after {TRACED_ITERATIONS} calls"
    )
    if peak_before is not None and peak_after is not None:
        assert peak_after - peak_before < RSS_BOUND, (
            f"peak RSS grew by {peak_after - peak_before} B"
        )
    if rss_before is not None and rss_after is not None:
        assert rss_after - rss_before < RSS_BOUND, f"RSS grew by {rss_after - rss_before} B"
