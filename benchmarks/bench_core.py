"""The performance judge: quaternio next to SciPy, numpy-quaternion, quaternionic and rowan.

Run from the repository root (``pip install ".[bench]"`` installs every peer; a peer
that is not installed is skipped)::

    python benchmarks/bench_core.py                 # full run: N = 10**6, float64 and float32
    python benchmarks/bench_core.py --quick         # smoke run, a few seconds (CI)
    python benchmarks/bench_core.py --ops mul,rotate --dtype float32 --markdown

One process prints, in order:

1. **Header**: date, machine, Python, NumPy and each peer's version, and the native
   thread pools that threadpoolctl finds.
2. **Throughput**: one batched call on N items of each operation in ``OPS``, for each
   library and dtype, single-threaded (``threadpool_limits(1)``). quaternio's module
   functions write into a preallocated ``out=``; the peers have no ``out=`` and
   allocate their result. Inputs are held in each library's own types, built before
   timing (a SciPy user holds ``Rotation`` objects, a numpy-quaternion user quaternion
   arrays); what each peer's timed call includes beyond that is noted in ``OPS``.
   Columns: the median time of one call, M items/s, × floor and × quaternio.
3. **Latency**: the time of one call on a single item (``(4,)`` / ``(3,)`` arrays, one
   ``Quaternion``, one SciPy ``Rotation``, one numpy-quaternion scalar), with
   ``math.hypot(1.0, 2.0)``, a trivial C call from Python, as the floor.
4. **Threads**: a Dask-chunked ``quaternio.rotate`` of ``--dask-n`` points on Dask's
   threaded scheduler with 1 worker and with 2, and two plain threads each rotating
   half of ``--threads-n`` items against one thread rotating both halves.

How it measures:

* **Agreement first.** Each peer call is run once, untimed, and its result compared
  with quaternio's (quaternions up to q/−q, converted to scalar-first): a cell that
  disagrees is reported and not timed, and the command exits with status 1.
* **Round-robin.** Within an operation every cell, the floor included, runs once per
  round, the first of the round rotating, so machine drift hits all alike; each cell
  gets one untimed warm-up call first (which also JIT-compiles quaternionic's numba
  code) and the table reports the median of ``--repeat`` rounds. The garbage
  collector is paused while timing; a result is freed outside the timed region.
* **The floor** of a throughput row is what the op must stream through memory: N ×
  (values read + values written per item) × the dtype's size. It is timed, in the
  same round-robin, as ``np.add(a, b, out=c)`` on three arrays whose total size is
  those bytes (two thirds read, one third written, as in a typical op), so × floor is
  time ÷ that time and the bandwidth shown is bytes ÷ that time. A library needs
  time for arithmetic too; on large N a well-vectorized op comes within a small
  factor of the floor.
* **× quaternio** is a row's time ÷ quaternio's time for the same op and dtype: above
  1, quaternio is that many times faster.
* **Slow calls**: numpy-quaternion's and quaternionic's default ``from_rotation_matrix``
  solve an eigenproblem per matrix, seconds per call at N = 10**6; their rows say so and
  are timed only with ``--slow`` (which ``--quick`` implies).
* **float32**: every peer is given the float32 arrays; SciPy, numpy-quaternion and
  quaternionic (and rowan for some ops) compute and return float64, marked
  "float64 result": that is what a float32 user of them pays.
"""

from __future__ import annotations

import argparse
import contextlib
import datetime
import functools
import gc
import importlib
import importlib.metadata
import inspect
import math
import os
import platform
import statistics
import subprocess
import sys
import time
import timeit
from collections.abc import Callable, Iterator, Mapping, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field, replace
from types import SimpleNamespace
from typing import Any

import numpy as np
import numpy.typing as npt

import quaternio as qn

Array = npt.NDArray[np.floating[Any]]


def _optional(name: str) -> Any:
    """The module ``name``, or None where it is not installed: every peer is optional."""
    try:
        return importlib.import_module(name)
    except ImportError:
        return None


# The peers, under their own module names (numpy-quaternion's module is ``quaternion``).
_transform = _optional("scipy.spatial.transform")
Rotation: Any = getattr(_transform, "Rotation", None)
Slerp: Any = getattr(_transform, "Slerp", None)
quaternion = _optional("quaternion")
quaternionic = _optional("quaternionic")
rowan = _optional("rowan")
dask = _optional("dask")
dask_array = _optional("dask.array")
threadpoolctl = _optional("threadpoolctl")

SEED = 20240601
# A binary fraction: SciPy's Slerp, evaluated at key times 2k + t (see _hold_scipy), then
# gets t back exactly; 0.3 would lose ~N × 1e-16 to rounding there.
SLERP_T = 0.375

# Full run, and the --quick smoke run (tiny sizes; still every code path).
DEFAULTS = SimpleNamespace(
    n=10**6,
    repeat=7,
    dask_n=10**8,
    threads_n=4 * 10**6,
    latency_target_s=0.02,
    slow=False,
    imports=21,
)
QUICK = SimpleNamespace(
    n=500,
    repeat=3,
    dask_n=2 * 10**5,
    threads_n=2 * 10**4,
    latency_target_s=2e-4,
    slow=True,
    imports=3,
)
DASK_CHUNK = 10**6  # points per Dask chunk, fewer where that would leave under 16 chunks
DASK_MAX_REPEAT = 3  # a full Dask run takes seconds: fewer rounds

# Agreement required with quaternio: the data are unit-sized, so float64 libraries
# agree to ~1e-15. float32 leaves ~1e-7; peers given float32 compute in float64.
TOLERANCE = {np.dtype(np.float64): (1e-9, 1e-12), np.dtype(np.float32): (1e-4, 1e-5)}


# ---------------------------------------------------------------- inputs


@dataclass(frozen=True)
class Data:
    """The inputs of every operation: N items, or one (:meth:`first`), in one dtype."""

    p: Array  # unit quaternions (N, 4), scalar first
    q: Array  # unit quaternions (N, 4)
    q_raw: Array  # quaternions of norm ~2 (N, 4): normalize's input
    q_near: Array  # ±q nudged towards p, so p·q > 0 (N, 4): slerp's second input
    q1: Array  # one unit quaternion (4,): rotate1 turns every vector by it
    v: Array  # vectors (N, 3)
    m: Array  # rotation matrices of q (N, 3, 3)
    axis: Array  # unit axes (N, 3)
    angle: Array  # angles in (−π, π) (N,)
    rotvec: Array  # axis × angle (N, 3)
    t: float  # slerp's parameter, one for all pairs

    def first(self) -> Data:
        """The first item alone: (4,), (3,) and (3, 3) arrays and a NumPy scalar angle."""
        batched = {k: v[0] for k, v in vars(self).items() if k not in ("q1", "t")}
        return replace(self, **batched)


def _unit(rng: np.random.Generator, count: int, dim: int) -> Array:
    a = rng.standard_normal((count, dim))
    unit: Array = a / np.linalg.norm(a, axis=-1, keepdims=True)
    return unit


def make_data(n: int, dtype: np.dtype[Any], seed: int = SEED) -> Data:
    """``n`` random items in ``dtype``: drawn in float64, then cast."""
    rng = np.random.default_rng(seed)

    def cast(a: Array) -> Array:
        return np.ascontiguousarray(a, dtype=dtype)

    p, q, axis = _unit(rng, n, 4), _unit(rng, n, 4), _unit(rng, n, 3)
    angle = rng.uniform(-np.pi, np.pi, n)
    # quaternio, rowan and SciPy take the shorter arc; numpy-quaternion and quaternionic
    # interpolate the quaternions as given. With p·q > 0 both are the same arc. The nudge
    # towards p keeps every pair off p·q ≈ 0 (rotations 180° apart), where rounding picks
    # the arc: in float32, libraries computing in float64 would then differ by a sign.
    near = np.where(np.sum(p * q, axis=-1, keepdims=True) < 0, -q, q) + 1e-3 * p
    q_near = near / np.linalg.norm(near, axis=-1, keepdims=True)
    return Data(
        p=cast(p),
        q=cast(q),
        q_raw=cast(rng.standard_normal((n, 4))),
        q_near=cast(q_near),
        q1=cast(_unit(rng, 1, 4)[0]),
        v=cast(rng.standard_normal((n, 3))),
        m=qn.to_matrix(cast(q)),  # the to_matrix row checks these against every peer
        axis=cast(axis),
        angle=cast(angle),
        rotvec=cast(axis * angle[:, None]),
        t=SLERP_T,
    )


# ---------------------------------------------------------------- libraries


_QUATERNIONS = ("p", "q", "q_raw", "q_near", "q1")  # the Data fields that are quaternions


def _wrapped(d: Data, wrap: Callable[[Array], Any], **extra: Any) -> SimpleNamespace:
    """``d`` with its quaternions in a library's own type, and ``extra`` fields."""
    return SimpleNamespace(**(vars(d) | {k: wrap(getattr(d, k)) for k in _QUATERNIONS} | extra))


def _hold_scipy(d: Data) -> SimpleNamespace:
    def rotation(wxyz: Array) -> Any:
        return Rotation.from_quat(qn.to_xyzw(wxyz))

    # Slerp interpolates along one sequence of keys, so N independent pairs become the
    # keys p₀ q₀ p₁ q₁ … at times 0, 1, 2, …, evaluated at 2k + t, inside pair k.
    keys = np.stack([d.p, d.q_near], axis=-2).reshape(-1, 4)
    pairs = len(keys) // 2
    return SimpleNamespace(
        **vars(d),
        rp=rotation(d.p),
        rq=rotation(d.q),
        rq_near=rotation(d.q_near),
        r1=rotation(d.q1),
        xyzw_raw=qn.to_xyzw(d.q_raw),  # SciPy's layout of normalize's input
        keys=rotation(keys),
        key_times=np.arange(2 * pairs),
        at=2 * np.arange(pairs) + d.t,
    )


def _hold_npq(d: Data) -> SimpleNamespace:
    # as_quat_array is a view of float64 data and copies float32 to float64.
    v_pure = quaternion.from_vector_part(d.v)  # v as pure quaternions, for the sandwich
    return _wrapped(d, quaternion.as_quat_array, vq=v_pure)


def _hold_quaternionic(d: Data) -> SimpleNamespace:
    # quaternionic.array is float64 only: float32 is copied to float64.
    v_pure = quaternionic.array.from_vector_part(d.v)
    return _wrapped(d, quaternionic.array, vq=v_pure)


@dataclass(frozen=True)
class Library:
    """A peer: how it holds the inputs (built untimed) and reads back a quaternion result."""

    name: str
    distribution: str  # the package name, for its version
    module: Any  # None where it is not installed
    hold: Callable[[Data], Any]
    as_wxyz: Callable[[Any], Array]  # one of its quaternion results -> (..., 4) scalar first

    @property
    def available(self) -> bool:
        return self.module is not None


OBJECTS, SCIPY, NPQ, QUATERNIONIC, ROWAN = (
    "Quaternion",
    "scipy",
    "numpy-quaternion",
    "quaternionic",
    "rowan",
)
PEERS: tuple[Library, ...] = (
    # quaternio's own object layer: the module functions behind an immutable object
    Library(OBJECTS, "quaternio", qn, lambda d: _wrapped(d, qn.Quaternion), lambda r: r.array),
    Library(SCIPY, "scipy", Rotation, _hold_scipy, lambda r: qn.from_xyzw(r.as_quat())),
    Library(NPQ, "numpy-quaternion", quaternion, _hold_npq, lambda r: quaternion.as_float_array(r)),
    Library(QUATERNIONIC, "quaternionic", quaternionic, _hold_quaternionic, lambda r: r.ndarray),
    Library(ROWAN, "rowan", rowan, lambda d: d, np.asarray),  # plain (..., 4) arrays, w first
)


def has_assume_valid() -> bool:
    """Whether the installed SciPy's ``Rotation.from_matrix`` takes ``assume_valid``."""
    return (
        Rotation is not None
        and "assume_valid" in inspect.signature(Rotation.from_matrix).parameters
    )


# ---------------------------------------------------------------- operations


@dataclass(frozen=True)
class Call:
    """A peer's way of doing an op, as a function of its held inputs."""

    label: str  # the call as its user writes it
    fn: Callable[[Any], Any]
    slow: bool = False  # orders of magnitude slower: timed only with --slow (or --quick)


@dataclass(frozen=True)
class Op:
    """One operation: quaternio's public function, the peers' calls, the bytes it moves."""

    name: str
    function: Callable[..., Any]  # the public quaternio function timed
    args: tuple[str, ...]  # its arguments, as Data fields
    reads: int  # values read per item (an operand broadcast to all items counts 0)
    writes: int  # values written per item
    quaternion_result: bool  # compared up to sign, after the peer's as_wxyz
    peers: Mapping[str, tuple[Call, ...]]
    lacks: Mapping[str, str] = field(default_factory=dict)  # peer -> why there is no call
    latency: bool = False  # also in the single-item latency table


_PRODUCT = Call("p * q", lambda h: h.p * h.q)
_CONJ = Call("q.conj()", lambda h: h.q.conj())
# SciPy's from_matrix skips its orthogonalization with assume_valid=True, where it has it.
_ASSUME_VALID = (
    (
        Call(
            "Rotation.from_matrix(m, assume_valid=True)",
            lambda s: Rotation.from_matrix(s.m, assume_valid=True),
        ),
    )
    if has_assume_valid()
    else ()
)

OPS: tuple[Op, ...] = (
    Op(
        "mul",
        qn.mul,
        ("p", "q"),
        reads=8,
        writes=4,
        quaternion_result=True,
        latency=True,
        peers={
            OBJECTS: (_PRODUCT,),
            SCIPY: (Call("rp * rq", lambda s: s.rp * s.rq),),  # composition
            NPQ: (_PRODUCT,),
            QUATERNIONIC: (_PRODUCT,),
            ROWAN: (Call("rowan.multiply(p, q)", lambda d: rowan.multiply(d.p, d.q)),),
        },
    ),
    Op(
        "conj",
        qn.conj,
        ("q",),
        reads=4,
        writes=4,
        quaternion_result=True,
        peers={
            OBJECTS: (_CONJ,),
            NPQ: (Call("np.conjugate(q)", lambda h: np.conjugate(h.q)),),
            QUATERNIONIC: (_CONJ,),
            ROWAN: (Call("rowan.conjugate(q)", lambda d: rowan.conjugate(d.q)),),
        },
        lacks={SCIPY: "no conjugate; a Rotation's inverse is one (see inv)"},
    ),
    Op(
        "normalize",
        qn.normalize,
        ("q_raw",),
        reads=4,
        writes=4,
        quaternion_result=True,
        peers={
            OBJECTS: (Call("q.normalized()", lambda h: h.q_raw.normalized()),),
            # SciPy normalizes when it builds a Rotation: the construction is the op.
            SCIPY: (Call("Rotation.from_quat(xyzw)", lambda s: Rotation.from_quat(s.xyzw_raw)),),
            # np.normalized is a ufunc that numpy-quaternion registers on NumPy.
            NPQ: (
                Call(
                    "np.normalized(q)",
                    lambda h: np.normalized(h.q_raw),  # type: ignore[attr-defined]
                ),
            ),
            QUATERNIONIC: (Call("q.normalized", lambda h: h.q_raw.normalized),),
            ROWAN: (Call("rowan.normalize(q)", lambda d: rowan.normalize(d.q_raw)),),
        },
    ),
    # Unit inputs: a Rotation holds unit quaternions, so its inv() is a conjugate while
    # the others divide by ‖q‖²; all return the same numbers.
    Op(
        "inv",
        qn.inv,
        ("q",),
        reads=4,
        writes=4,
        quaternion_result=True,
        peers={
            OBJECTS: (Call("q.inverse()", lambda h: h.q.inverse()),),
            SCIPY: (Call("rq.inv()", lambda s: s.rq.inv()),),
            NPQ: (Call("np.reciprocal(q)", lambda h: np.reciprocal(h.q)),),
            QUATERNIONIC: (Call("q.inverse", lambda h: h.q.inverse),),
            ROWAN: (Call("rowan.inverse(q)", lambda d: rowan.inverse(d.q)),),
        },
    ),
    # Element-wise: vector k by quaternion k. numpy-quaternion's rotate_vectors and
    # quaternionic's rotate take the outer product (every q on every v), so they use
    # the sandwich on v held as pure quaternions; taking the vector part is timed.
    Op(
        "rotate",
        qn.rotate,
        ("q", "v"),
        reads=7,
        writes=3,
        quaternion_result=False,
        latency=True,
        peers={
            OBJECTS: (Call("q.rotate(v)", lambda h: h.q.rotate(h.v)),),
            SCIPY: (Call("rq.apply(v)", lambda s: s.rq.apply(s.v)),),
            NPQ: (
                Call(
                    "as_vector_part(q * v * np.conjugate(q))",
                    lambda h: quaternion.as_vector_part(h.q * h.vq * np.conjugate(h.q)),
                ),
            ),
            QUATERNIONIC: (
                Call("(q * v * q.conj()).vector", lambda h: (h.q * h.vq * h.q.conj()).vector),
            ),
            ROWAN: (Call("rowan.rotate(q, v)", lambda d: rowan.rotate(d.q, d.v)),),
        },
    ),
    Op(
        "rotate1",
        qn.rotate,
        ("q1", "v"),
        reads=3,
        writes=3,
        quaternion_result=False,
        latency=True,
        peers={
            OBJECTS: (Call("q1.rotate(v)", lambda h: h.q1.rotate(h.v)),),
            SCIPY: (Call("r1.apply(v)", lambda s: s.r1.apply(s.v)),),
            NPQ: (
                Call(
                    "quaternion.rotate_vectors(q1, v)",
                    lambda h: quaternion.rotate_vectors(h.q1, h.v),
                ),
            ),
            QUATERNIONIC: (Call("q1.rotate(v)", lambda h: h.q1.rotate(h.v)),),
            ROWAN: (Call("rowan.rotate(q1, v)", lambda d: rowan.rotate(d.q1, d.v)),),
        },
    ),
    Op(
        "to_matrix",
        qn.to_matrix,
        ("q",),
        reads=4,
        writes=9,
        quaternion_result=False,
        latency=True,
        peers={
            OBJECTS: (Call("q.to_matrix()", lambda h: h.q.to_matrix()),),
            SCIPY: (Call("rq.as_matrix()", lambda s: s.rq.as_matrix()),),
            NPQ: (
                Call(
                    "quaternion.as_rotation_matrix(q)", lambda h: quaternion.as_rotation_matrix(h.q)
                ),
            ),
            QUATERNIONIC: (Call("q.to_rotation_matrix", lambda h: h.q.to_rotation_matrix),),
            ROWAN: (
                Call("rowan.to_matrix(q)", lambda d: rowan.to_matrix(d.q)),  # checks ‖q‖ = 1
                Call(
                    "rowan.to_matrix(q, require_unit=False)",
                    lambda d: rowan.to_matrix(d.q, require_unit=False),
                ),
            ),
        },
    ),
    Op(
        "from_matrix",
        qn.from_matrix,
        ("m",),
        reads=9,
        writes=4,
        quaternion_result=True,
        peers={
            OBJECTS: (Call("Quaternion.from_matrix(m)", lambda h: qn.Quaternion.from_matrix(h.m)),),
            SCIPY: (
                Call("Rotation.from_matrix(m)", lambda s: Rotation.from_matrix(s.m)),
                *_ASSUME_VALID,
            ),
            # Their default (nonorthogonal=True) solves a 4x4 eigenproblem per matrix
            # (Bar-Itzhack); nonorthogonal=False is Markley's formula, as quaternio's.
            NPQ: (
                Call(
                    "quaternion.from_rotation_matrix(m)",
                    lambda h: quaternion.from_rotation_matrix(h.m),
                    slow=True,
                ),
                Call(
                    "quaternion.from_rotation_matrix(m, nonorthogonal=False)",
                    lambda h: quaternion.from_rotation_matrix(h.m, nonorthogonal=False),
                ),
            ),
            QUATERNIONIC: (
                Call(
                    "quaternionic.array.from_rotation_matrix(m)",
                    lambda h: quaternionic.array.from_rotation_matrix(h.m),
                    slow=True,
                ),
                Call(
                    "quaternionic.array.from_rotation_matrix(m, nonorthogonal=False)",
                    lambda h: quaternionic.array.from_rotation_matrix(h.m, nonorthogonal=False),
                ),
            ),
            ROWAN: (
                Call("rowan.from_matrix(m)", lambda d: rowan.from_matrix(d.m)),  # checks m mᵀ = 1
                Call(
                    "rowan.from_matrix(m, require_orthogonal=False)",
                    lambda d: rowan.from_matrix(d.m, require_orthogonal=False),
                ),
            ),
        },
    ),
    # Peers without an axis-angle constructor take the rotation vector: forming
    # axis * angle is part of their timed call.
    Op(
        "from_axis_angle",
        qn.from_axis_angle,
        ("axis", "angle"),
        reads=4,
        writes=4,
        quaternion_result=True,
        latency=True,
        peers={
            OBJECTS: (
                Call(
                    "Quaternion.from_axis_angle(axis, angle)",
                    lambda h: qn.Quaternion.from_axis_angle(h.axis, h.angle),
                ),
            ),
            SCIPY: (
                Call(
                    "Rotation.from_rotvec(axis * angle[..., None])",
                    lambda s: Rotation.from_rotvec(s.axis * s.angle[..., None]),
                ),
            ),
            NPQ: (
                Call(
                    "quaternion.from_rotation_vector(axis * angle[..., None])",
                    lambda h: quaternion.from_rotation_vector(h.axis * h.angle[..., None]),
                ),
            ),
            # quaternionic's from_axis_angle is its from_rotation_vector: one vector θû.
            QUATERNIONIC: (
                Call(
                    "quaternionic.array.from_axis_angle(axis * angle[..., None])",
                    lambda h: quaternionic.array.from_axis_angle(h.axis * h.angle[..., None]),
                ),
            ),
            ROWAN: (
                Call(
                    "rowan.from_axis_angle(axis, angle)",
                    lambda d: rowan.from_axis_angle(d.axis, d.angle),
                ),
            ),
        },
    ),
    Op(
        "from_rotvec",
        qn.from_rotvec,
        ("rotvec",),
        reads=3,
        writes=4,
        quaternion_result=True,
        peers={
            SCIPY: (
                Call("Rotation.from_rotvec(rotvec)", lambda s: Rotation.from_rotvec(s.rotvec)),
            ),
            NPQ: (
                Call(
                    "quaternion.from_rotation_vector(rotvec)",
                    lambda h: quaternion.from_rotation_vector(h.rotvec),
                ),
            ),
            QUATERNIONIC: (
                Call(
                    "quaternionic.array.from_rotation_vector(rotvec)",
                    lambda h: quaternionic.array.from_rotation_vector(h.rotvec),
                ),
            ),
        },
        lacks={
            OBJECTS: "no rotation-vector constructor",
            ROWAN: "no rotation-vector constructor (see from_axis_angle)",
        },
    ),
    Op(
        "slerp",
        qn.slerp,
        ("p", "q_near", "t"),
        reads=8,
        writes=4,
        quaternion_result=True,
        peers={
            SCIPY: (
                # Building the Slerp is timed: it computes the arcs (and N − 1 unwanted
                # ones between pairs, the price of one key sequence).
                Call("Slerp(key_times, keys)(at)", lambda s: Slerp(s.key_times, s.keys)(s.at)),
                Call("rp * (rp.inv() * rq) ** t", lambda s: s.rp * (s.rp.inv() * s.rq_near) ** s.t),
            ),
            NPQ: (
                Call(
                    "quaternion.slerp(p, q, 0, 1, t)",
                    lambda h: quaternion.slerp(h.p, h.q_near, 0.0, 1.0, h.t),
                ),
            ),
            QUATERNIONIC: (
                Call(
                    "quaternionic.slerp(p, q, t)", lambda h: quaternionic.slerp(h.p, h.q_near, h.t)
                ),
            ),
            ROWAN: (
                Call(
                    "rowan.interpolate.slerp(p, q, t)",
                    lambda d: rowan.interpolate.slerp(d.p, d.q_near, d.t),
                ),
            ),
        },
        lacks={OBJECTS: "no slerp method"},
    ),
)

OP_NAMES = tuple(op.name for op in OPS)


# ---------------------------------------------------------------- checks and timing


@dataclass(frozen=True)
class Cell:
    """One timed call: a library's way of doing an op, ready to run."""

    library: str
    label: str
    thunk: Callable[[], Any]
    note: str = ""


@dataclass(frozen=True)
class Row:
    """One line of a table. ``seconds`` is None for a cell that was not timed."""

    op: str
    dtype: str
    library: str
    call: str
    seconds: float | None  # median time of one call
    items: int
    floor: float | None = None  # the op's floor (throughput) or math.hypot (latency)
    reference: float | None = None  # quaternio's median for the same op and dtype
    note: str = ""  # why a cell is "—", or what differs about it
    problem: str = ""  # how its result disagrees with quaternio's: not timed


def quaternio_cell(op: Op, data: Data, out: Array | None) -> Cell:
    """quaternio's call of ``op``, going through a lambda as the peers' calls do."""
    held = SimpleNamespace(args=tuple(getattr(data, name) for name in op.args), out=out)
    function = op.function
    label = f"qn.{function.__name__}({', '.join(op.args)}{', out=' if out is not None else ''})"
    return Cell("quaternio", label, functools.partial(lambda h: function(*h.args, out=h.out), held))


def disagreement(op: Op, peer: Library, result: Any, reference: Array) -> tuple[str, str]:
    """``(problem, note)``: how ``result`` differs from quaternio's (empty: it agrees)."""
    theirs = peer.as_wxyz(result) if op.quaternion_result else np.asarray(result)
    note = "" if theirs.dtype == reference.dtype else f"{theirs.dtype} result"
    ours = np.asarray(reference, dtype=np.float64)
    theirs = np.asarray(theirs, dtype=np.float64)
    if theirs.shape != ours.shape:
        return f"result shape {theirs.shape}, quaternio's {ours.shape}", note
    if op.quaternion_result:  # q and −q are one rotation: flip theirs into our hemisphere
        theirs = np.where(np.sum(ours * theirs, axis=-1, keepdims=True) < 0, -theirs, theirs)
    rtol, atol = TOLERANCE[reference.dtype]
    if not np.allclose(ours, theirs, rtol=rtol, atol=atol):
        worst = float(np.nanmax(np.abs(ours - theirs)))
        return f"disagrees with quaternio: max |difference| {worst:.2g}", note
    return "", note


def peer_entries(
    op: Op, held: Mapping[str, Any], reference: Array, row: Callable[..., Row], slow: bool
) -> list[Cell | Row]:
    """Each installed peer's calls of ``op``, in PEERS order: a cell to time where its
    result agrees with ``reference``, otherwise a row saying why it is not timed."""
    entries: list[Cell | Row] = []
    for peer in PEERS:
        if not peer.available:
            continue
        if peer.name in op.lacks:
            entries.append(row(peer.name, "—", None, note=op.lacks[peer.name]))
        for call in op.peers.get(peer.name, ()):
            if call.slow and not slow:
                entries.append(row(peer.name, call.label, None, note="slow: --slow times it"))
                continue
            thunk = functools.partial(call.fn, held[peer.name])
            problem, note = disagreement(op, peer, thunk(), reference)
            if problem:
                entries.append(row(peer.name, call.label, None, note=note, problem=problem))
            else:
                entries.append(Cell(peer.name, call.label, thunk, note))
    return entries


@contextlib.contextmanager
def _gc_paused() -> Iterator[None]:
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was_enabled:
            gc.enable()


def round_robin(
    samplers: Sequence[Callable[[], float]], repeat: int, warm_up: bool = True
) -> list[float]:
    """The median of ``repeat`` samples of each sampler, taking turns round by round."""
    if warm_up:
        for sample in samplers:
            sample()
    samples: list[list[float]] = [[] for _ in samplers]
    with _gc_paused():
        for r in range(repeat):
            for k in range(len(samplers)):
                i = (r + k) % len(samplers)  # who goes first rotates
                samples[i].append(samplers[i]())
    return [statistics.median(s) for s in samples]


def _time_once(thunk: Callable[[], Any]) -> float:
    start = time.perf_counter()
    result = thunk()
    elapsed = time.perf_counter() - start
    del result  # freed outside the timed region
    return elapsed


def _once(thunk: Callable[[], Any]) -> Callable[[], float]:
    """A sampler of the time of one call of ``thunk``."""
    return functools.partial(_time_once, thunk)


def _per_call(thunk: Callable[[], Any], target_s: float) -> Callable[[], float]:
    """A sampler of the time per call of ``thunk``, in timeit loops of about ``target_s``."""
    timer = timeit.Timer(thunk)
    number = 1
    while (elapsed := timer.timeit(number)) < target_s / 10:
        number *= 10
    number = max(1, round(number * target_s / elapsed))
    return lambda: timer.timeit(number) / number


def measure(
    floor: Cell,
    entries: Sequence[Cell | Row],
    sampler: Callable[[Callable[[], Any]], Callable[[], float]],
    repeat: int,
    row: Callable[..., Row],
    warm_up: bool = True,
) -> list[Row]:
    """Time the floor and the cells among ``entries`` round-robin; quaternio's comes first."""
    cells = [e for e in entries if isinstance(e, Cell)]
    floor_s, *medians = round_robin([sampler(c.thunk) for c in (floor, *cells)], repeat, warm_up)
    timed = iter(medians)
    rows = [row(floor.library, floor.label, floor_s, floor=floor_s, note=floor.note)]
    for entry in entries:
        if isinstance(entry, Row):
            rows.append(entry)
        else:
            seconds = next(timed)
            rows.append(
                row(
                    entry.library,
                    entry.label,
                    seconds,
                    floor=floor_s,
                    reference=medians[0],
                    note=entry.note,
                )
            )
    return rows


def _single_threaded() -> contextlib.AbstractContextManager[Any]:
    """BLAS and OpenMP pools limited to one thread (threadpoolctl), where it is installed."""
    if threadpoolctl is None:
        return contextlib.nullcontext()
    limits: contextlib.AbstractContextManager[Any] = threadpoolctl.threadpool_limits(limits=1)
    return limits


def _reference(op: Op, data: Data) -> Array:
    """quaternio's result, allocating: what every peer's result is compared with."""
    result: Array = op.function(*(getattr(data, name) for name in op.args))
    return result


def throughput(op: Op, data: Data, held: Mapping[str, Any], repeat: int, slow: bool) -> list[Row]:
    """The rows of ``op`` on ``data``: its floor, quaternio, then each peer's calls."""
    n, dtype = len(data.v), data.v.dtype
    row = functools.partial(Row, op.name, dtype.name, items=n)
    reference = _reference(op, data)
    entries = [
        quaternio_cell(op, data, np.empty_like(reference)),
        *peer_entries(op, held, reference, row, slow),
    ]
    # The floor: np.add streaming the op's bytes (see the module docstring).
    size = -(-n * (op.reads + op.writes) // 3)
    a, b, c = (np.ones(size, dtype=dtype) for _ in range(3))
    floor = Cell("floor", "np.add(a, b, out=c)", lambda: np.add(a, b, out=c))
    rows = measure(floor, entries, _once, repeat, row)
    bandwidth = 3 * size * dtype.itemsize / rows[0].seconds if rows[0].seconds else math.inf
    rows[0] = replace(rows[0], note=f"{bandwidth / 1e9:.1f} GB/s")
    return rows


def latency(
    op: Op, single: Data, held: Mapping[str, Any], repeat: int, target_s: float
) -> list[Row]:
    """Per-call times of ``op`` on one item, with math.hypot through the same harness."""
    row = functools.partial(Row, op.name, single.v.dtype.name, items=1)
    reference = _reference(op, single)
    entries = [quaternio_cell(op, single, None), *peer_entries(op, held, reference, row, True)]
    # Called as every cell is (a partial of a lambda), so it carries the same overhead.
    hypot = functools.partial(lambda _: math.hypot(1.0, 2.0), None)
    floor = Cell("floor", "math.hypot(1.0, 2.0)", hypot)
    # That overhead, timed in the same rounds and then taken off every row, so that
    # the times are those of the calls themselves.
    empty = Cell("harness", "", functools.partial(lambda _: None, None))
    sampler = functools.partial(_per_call, target_s=target_s)
    rows = measure(floor, [*entries, empty], sampler, repeat, row, warm_up=False)
    overhead = rows.pop().seconds or 0.0
    return [_net_of(r, overhead) for r in rows]


def _net_of(r: Row, overhead: float) -> Row:
    """``r`` with the harness's own call overhead taken off its times."""

    def net(seconds: float | None) -> float | None:
        return None if seconds is None else max(seconds - overhead, 0.0)

    note = f"net of {overhead * 1e9:.0f} ns of harness overhead" if r.library == "floor" else r.note
    return replace(
        r, seconds=net(r.seconds), floor=net(r.floor), reference=net(r.reference), note=note
    )


def hold_all(data: Data) -> dict[str, Any]:
    """Every installed peer's own form of ``data``: built before any timing."""
    return {peer.name: peer.hold(data) for peer in PEERS if peer.available}


# ---------------------------------------------------------------- threads


@dataclass(frozen=True)
class Scaling:
    """One thread against two on the same work."""

    label: str
    one_s: float
    two_s: float

    @property
    def speedup(self) -> float:
        return self.one_s / self.two_s


def dask_scaling(points: int, dtype: np.dtype[Any], repeat: int) -> Scaling:
    """``quaternio.rotate`` of ``points`` lazily generated points, 1 Dask worker vs 2.

    The points are drawn chunk by chunk and the rotated ones summed, so memory stays at
    a few chunks per worker; drawing and summing are timed with the rotation.
    """
    chunk = max(1, min(DASK_CHUNK, points // 16))
    rng = np.random.default_rng(SEED)
    v = dask_array.random.default_rng(rng).random((points, 3), dtype=dtype, chunks=(chunk, 3))
    total = qn.rotate(_unit(rng, 1, 4)[0].astype(dtype), v).sum(axis=0)

    def compute(workers: int) -> None:
        with dask.config.set(scheduler="threads", num_workers=workers):
            total.compute()

    runs = [_once(functools.partial(compute, workers)) for workers in (1, 2)]
    one, two = round_robin(runs, min(repeat, DASK_MAX_REPEAT), warm_up=False)
    label = f"Dask: rotate {points:_} points by one q, chunks of {chunk:_}, threaded scheduler"
    return Scaling(label, one, two)


def thread_scaling(points: int, dtype: np.dtype[Any], repeat: int) -> Scaling:
    """``quaternio.rotate`` of the two halves of a batch: by one thread, by two at once."""
    rng = np.random.default_rng(SEED)
    q = _unit(rng, points, 4).astype(dtype)
    v = rng.standard_normal((points, 3)).astype(dtype)
    out = np.empty_like(v)
    halves = (slice(0, points // 2), slice(points // 2, points))

    def rotate(half: slice) -> None:
        qn.rotate(q[half], v[half], out=out[half])

    def one_thread() -> None:
        for half in halves:
            rotate(half)

    with ThreadPoolExecutor(max_workers=2) as pool:  # its threads start in the warm-up

        def two_threads() -> None:
            list(pool.map(rotate, halves))

        one, two = round_robin([_once(one_thread), _once(two_threads)], repeat)
    label = f"ThreadPoolExecutor: rotate(q, v, out=) of {points:_} items in two halves"
    return Scaling(label, one, two)


# ---------------------------------------------------------------- report


def _cpu_model() -> str:
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as cpuinfo:
            for line in cpuinfo:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def header_lines() -> list[str]:
    """Date, machine, versions and native thread pools."""
    usable = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()

    def version(distribution: str, module: Any) -> str:
        if module is None:
            return f"{distribution} not installed"
        return f"{distribution} {importlib.metadata.version(distribution)}"

    numba = _optional("numba") if quaternionic is not None else None  # quaternionic's JIT
    others = (("dask", dask), ("threadpoolctl", threadpoolctl), ("numba", numba))
    lines = [
        f"date: {datetime.datetime.now().astimezone().isoformat(timespec='seconds')}",
        f"machine: {platform.platform()}; {_cpu_model()}; "
        f"{os.cpu_count()} logical CPUs, {usable} usable by this process",
        f"Python {platform.python_version()} ({platform.python_implementation()}), "
        f"NumPy {np.__version__}, quaternio {qn.__version__}",
        "peers: " + ", ".join(version(p.distribution, p.module) for p in PEERS[1:]),
        "also: " + ", ".join(version(name, module) for name, module in others),
    ]
    if threadpoolctl is None:
        lines.append("thread pools: threadpoolctl not installed, not reported or limited")
    else:
        for pool in threadpoolctl.threadpool_info():
            lines.append(
                f"thread pool: {pool.get('prefix')} ({pool.get('internal_api')}, "
                f"{pool.get('user_api')}) {pool.get('version')}: "
                f"num_threads={pool.get('num_threads')}"
            )
    return lines


# A table column: its header, whether it is right-aligned (numbers), and its text.
Column = tuple[str, bool, Callable[[Row], str]]


def _ratio(value: float | None, base: float | None) -> str:
    return "—" if value is None or not base else f"{value / base:.2f}"


def _time(scale: float, digits: int) -> Callable[[Row], str]:
    return lambda r: "—" if r.seconds is None else f"{r.seconds * scale:.{digits}f}"


def _note(r: Row) -> str:
    return "; ".join(text for text in (r.problem, r.note) if text)


THROUGHPUT_COLUMNS: tuple[Column, ...] = (
    ("op", False, lambda r: r.op),
    ("dtype", False, lambda r: r.dtype),
    ("library", False, lambda r: r.library),
    ("call", False, lambda r: r.call),
    ("median ms", True, _time(1e3, 3)),
    ("M items/s", True, lambda r: "—" if not r.seconds else f"{r.items / r.seconds / 1e6:.3g}"),
    ("× floor", True, lambda r: _ratio(r.seconds, r.floor)),
    ("× quaternio", True, lambda r: _ratio(r.seconds, r.reference)),
    ("note", False, _note),
)
LATENCY_COLUMNS: tuple[Column, ...] = (
    ("op", False, lambda r: r.op),
    ("library", False, lambda r: r.library),
    ("call", False, lambda r: r.call),
    ("median ns", True, _time(1e9, 0)),
    ("× hypot", True, lambda r: _ratio(r.seconds, r.floor)),
    ("× quaternio", True, lambda r: _ratio(r.seconds, r.reference)),
    ("note", False, _note),
)


def render(columns: Sequence[Column], rows: Sequence[Row], markdown: bool) -> list[str]:
    """``rows`` as lines of text: aligned columns, or a Markdown table."""
    headers = [header for header, _, _ in columns]
    right = [is_right for _, is_right, _ in columns]
    cells = [[text(r) for _, _, text in columns] for r in rows]
    if markdown:
        rule = "|" + "|".join("---:" if r else "---" for r in right) + "|"
        return [
            "| " + " | ".join(headers) + " |",
            rule,
            *("| " + " | ".join(c) + " |" for c in cells),
        ]
    widths = [max(len(line[i]) for line in (headers, *cells)) for i in range(len(columns))]

    def line(texts: Sequence[str]) -> str:
        padded = (
            text.rjust(width) if is_right else text.ljust(width)
            for text, width, is_right in zip(texts, widths, right, strict=True)
        )
        return "  ".join(padded).rstrip()

    return [line(headers), "  ".join("-" * w for w in widths), *(line(c) for c in cells)]


# ---------------------------------------------------------------- command line


def _op_list(text: str) -> tuple[str, ...]:
    names = tuple(name.strip() for name in text.split(",") if name.strip())
    unknown = sorted(set(names) - set(OP_NAMES))
    if unknown or not names:
        raise argparse.ArgumentTypeError(
            f"unknown op(s) {', '.join(unknown) or '(none given)'}; "
            f"choose from {', '.join(OP_NAMES)}"
        )
    return names


def parse_args(argv: Sequence[str] | None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(
        description="Time quaternio next to SciPy, numpy-quaternion, quaternionic and rowan."
    )
    q, d = QUICK, DEFAULTS
    parser.add_argument("--n", type=int, help=f"items per batched call (default {d.n:_})")
    parser.add_argument("--repeat", type=int, help=f"timed rounds per op (default {d.repeat})")
    parser.add_argument(
        "--quick",
        action="store_true",
        help=f"smoke run: --n {q.n}, --repeat {q.repeat}, --dask-n {q.dask_n:_}, "
        f"--threads-n {q.threads_n:_}, --slow (options given explicitly still apply)",
    )
    parser.add_argument(
        "--dtype", choices=("float64", "float32", "both"), default="both", help="default both"
    )
    parser.add_argument(
        "--ops",
        type=_op_list,
        default=OP_NAMES,
        help=f"comma-separated subset of {','.join(OP_NAMES)}",
    )
    parser.add_argument("--markdown", action="store_true", help="print the tables as Markdown")
    parser.add_argument("--dask-n", type=int, help=f"points in the Dask run (default {d.dask_n:_})")
    parser.add_argument(
        "--threads-n", type=int, help=f"items in the two-thread run (default {d.threads_n:_})"
    )
    parser.add_argument(
        "--slow",
        action="store_true",
        default=None,
        help="also time the peer calls marked slow (numpy-quaternion's and quaternionic's "
        "default from_rotation_matrix: seconds per call at N = 10**6)",
    )
    args = parser.parse_args(argv)
    preset = QUICK if args.quick else DEFAULTS
    for name in ("n", "repeat", "dask_n", "threads_n", "slow"):
        if getattr(args, name) is None:
            setattr(args, name, getattr(preset, name))
    args.latency_target_s = preset.latency_target_s
    args.imports = preset.imports
    for name, least in (("n", 1), ("repeat", 1), ("dask_n", 1), ("threads_n", 2)):
        if getattr(args, name) < least:
            parser.error(f"--{name.replace('_', '-')} must be at least {least}")
    args.dtypes = [
        np.dtype(t) for t in (("float64", "float32") if args.dtype == "both" else (args.dtype,))
    ]
    return args


@dataclass(frozen=True)
class Results:
    """What one run measured, as printed."""

    throughput: list[Row]
    latency: list[Row]
    scaling: list[Scaling]

    @property
    def disagreements(self) -> list[Row]:
        return [r for r in (*self.throughput, *self.latency) if r.problem]


def dtype_rows(ops: Sequence[Op], dtype: np.dtype[Any], args: argparse.Namespace) -> list[Row]:
    """The throughput rows of ``ops`` in one dtype; its inputs are freed on return."""
    data = make_data(args.n, dtype)
    held = hold_all(data)
    return [r for op in ops for r in throughput(op, data, held, args.repeat, args.slow)]


def run_tables(args: argparse.Namespace) -> tuple[list[Row], list[Row]]:
    """The throughput rows (op by op, each dtype in turn) and the latency rows."""
    ops = [op for op in OPS if op.name in args.ops]
    with _single_threaded():
        by_dtype = [dtype_rows(ops, dtype, args) for dtype in args.dtypes]
        single = make_data(1, np.dtype(np.float64)).first()
        held = hold_all(single)
        target = args.latency_target_s
        latency_rows = [
            r for op in ops if op.latency for r in latency(op, single, held, args.repeat, target)
        ]
    order = {op.name: i for i, op in enumerate(ops)}
    rows = sorted((r for rows in by_dtype for r in rows), key=lambda r: order[r.op])
    return rows, latency_rows  # sorted() is stable: within an op, dtypes keep their order


def run_scaling(args: argparse.Namespace) -> list[Scaling]:
    dtype = args.dtypes[0]
    scaling = [thread_scaling(args.threads_n, dtype, args.repeat)]
    if dask is not None:
        scaling.insert(0, dask_scaling(args.dask_n, dtype, args.repeat))
    return scaling


# The single-item latency targets, as a user writes them: timeit statements, so
# the times hold no harness call at all (the table above goes through lambdas).
STATEMENTS = {
    "math.hypot(1.0, 2.0)": "math.hypot(1.0, 2.0)",
    "qn.mul(p, q)": "qn.mul(p, q)",
    "qn.rotate(p, v)": "qn.rotate(p, v)",
    "qn.to_matrix(p)": "qn.to_matrix(p)",
    "qn.from_axis_angle(v, angle)": "qn.from_axis_angle(v, angle)",
    "Quaternion: P * Q": "P * Q",
    "Quaternion: P.rotate(v)": "P.rotate(v)",
    "numpy-quaternion: a * b": "a * b",
}


def statement_latency(repeat: int, target_s: float) -> list[tuple[str, float]]:
    """Median ns per execution of each of STATEMENTS, taking turns."""
    p, q, v = (
        np.array([1.0, 2.0, 3.0, 4.0]),
        np.array([0.5, 0.1, 0.2, 0.3]),
        np.array([1.0, 2.0, 3.0]),
    )
    names: dict[str, Any] = {
        "math": math,
        "qn": qn,
        "p": p,
        "q": q,
        "v": v,
        "angle": np.float64(0.5),
        "P": qn.Quaternion(p),
        "Q": qn.Quaternion(q),
    }
    statements = dict(STATEMENTS)
    if quaternion is not None:
        names["a"], names["b"] = quaternion.quaternion(*p), quaternion.quaternion(*q)
    else:
        del statements["numpy-quaternion: a * b"]
    samplers = []
    for statement in statements.values():
        timer = timeit.Timer(statement, globals=names)
        number = max(1, round(target_s / max(timer.timeit(1000) / 1000, 1e-9)))
        samplers.append(lambda timer=timer, number=number: timer.timeit(number) / number)
    medians = round_robin(samplers, repeat, warm_up=True)
    return [(label, seconds * 1e9) for label, seconds in zip(statements, medians, strict=True)]


def arithmetic_cost(
    ops: Sequence[Op], dtype: np.dtype[Any], n: int, calls: int
) -> list[tuple[str, float]]:
    """ns per item of quaternio's call of each op on ``n`` items that stay in cache.

    The best of ``calls`` back-to-back calls: the cost of the arithmetic alone,
    with no memory traffic to wait for (the throughput table takes turns between
    libraries, so there every call starts with a cold cache).
    """
    data = make_data(n, dtype)
    costs = []
    for op in ops:
        cell = quaternio_cell(op, data, np.empty_like(_reference(op, data)))
        best = min(_time_once(cell.thunk) for _ in range(calls))
        costs.append((op.name, best / n * 1e9))
    return costs


def import_cost(runs: int) -> tuple[float, float]:
    """Medians over fresh interpreters of what ``import numpy`` and then ``import
    quaternio`` take, in seconds, from ``python -X importtime`` (cumulative times
    of the two top-level imports, so interpreter start-up noise is left out)."""
    numpy_s: list[float] = []
    quaternio_s: list[float] = []
    command = [sys.executable, "-X", "importtime", "-c", "import numpy, quaternio"]
    for _ in range(runs):
        report = subprocess.run(command, check=True, capture_output=True, text=True).stderr
        cumulative = {}
        for line in report.splitlines():  # "import time: self [us] | cumulative | name"
            parts = line.split("|")
            if len(parts) == 3 and parts[2].strip() in ("numpy", "quaternio"):
                cumulative[parts[2].strip()] = int(parts[1]) * 1e-6
        numpy_s.append(cumulative["numpy"])
        quaternio_s.append(cumulative["quaternio"])
    return statistics.median(numpy_s), statistics.median(quaternio_s)


def main(argv: Sequence[str] | None = None) -> Results:
    """Run the benchmark and print it; the exit status is 1 where a peer disagrees."""
    args = parse_args(argv)
    bullet = "- " if args.markdown else ""

    def heading(text: str) -> None:
        print()
        print(f"## {text}" if args.markdown else text)
        print()

    for line in header_lines():
        print(f"{bullet}{line}")

    throughput_rows, latency_rows = run_tables(args)
    heading(
        f"Throughput: one call on N = {args.n:_} items, single-threaded, "
        f"median of {args.repeat} round-robin rounds"
    )
    print("\n".join(render(THROUGHPUT_COLUMNS, throughput_rows, args.markdown)))
    heading(
        f"Latency: one call on one float64 item, ns per call (timeit loops), "
        f"median of {args.repeat} round-robin rounds"
    )
    print("\n".join(render(LATENCY_COLUMNS, latency_rows, args.markdown)))

    n_cache = min(args.n, 10**4)
    heading(
        f"Arithmetic alone: quaternio on {n_cache:_} items in cache, ns per item, best of 200 calls"
    )
    for dtype in args.dtypes:
        costs = arithmetic_cost([op for op in OPS if op.name in args.ops], dtype, n_cache, 200)
        print(f"{bullet}{dtype.name}: " + ", ".join(f"{name} {ns:.1f}" for name, ns in costs))

    heading(f"Latency of the statements themselves: ns, timeit, median of {args.repeat} rounds")
    with _single_threaded():
        statements = statement_latency(args.repeat, args.latency_target_s)
    for label, ns in statements:
        print(f"{bullet}`{label}`: {ns:.0f} ns")

    heading("Threads: one against two")
    scaling = run_scaling(args)
    if dask is None:
        print(f"{bullet}Dask not installed: no Dask run")
    for s in scaling:
        print(
            f"{bullet}{s.label} ({args.dtypes[0].name}): 1 thread {s.one_s * 1e3:.1f} ms, "
            f"2 threads {s.two_s * 1e3:.1f} ms, speedup {s.speedup:.2f}"
        )

    heading("Import")
    numpy_s, quaternio_s = import_cost(args.imports)
    print(
        f"{bullet}`python -X importtime`, median of {args.imports} fresh interpreters: "
        f"`import numpy` {numpy_s * 1e3:.1f} ms, then `import quaternio` adds "
        f"{quaternio_s * 1e3:.1f} ms"
    )

    results = Results(throughput_rows, latency_rows, scaling)
    if results.disagreements:
        heading("Disagreements with quaternio (not timed)")
        for r in results.disagreements:
            print(f"{bullet}{r.op} {r.dtype} {r.library} {r.call}: {r.problem}")
    return results


if __name__ == "__main__":
    raise SystemExit(1 if main().disagreements else 0)
