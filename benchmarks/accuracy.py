"""The accuracy judge: every kernel's ULPs against mpmath, beside SciPy and numpy-quaternion.

Run from the repository root (``pip install ".[test,bench]"``: mpmath comes with the
test extra, the peers with the bench extra; a peer that is not installed is skipped)::

    python benchmarks/accuracy.py                   # full run: 10**4 random items per op and dtype
    python benchmarks/accuracy.py --quick           # a few hundred items, seconds
    python benchmarks/accuracy.py --ops mul,slerp --markdown

**The reference** is ``tests/oracle.py``, the mathematics of each function evaluated
in mpmath, here at 50 significant digits (``oracle.DPS = 50``), on the very floats
each library is given.

**The count.** An item's error is max |got − exact| over its components, in ULPs of
its largest exact component (in the dtype under test): what a rotation or a product,
whose components cancel, can promise. Where a result has parts of unrelated size,
each part is counted so and the item's error is the larger: ``to_axis_angle`` (the
axis, and the angle alone, so a tiny angle keeps its relative accuracy). Euler angles
(``to_euler``) are counted in ULPs of π (an absolute error: a small angle is a
difference of larger ones), the difference taken modulo 2π (π and −π are one angle).
An item whose exact result overflows the dtype is left out (and counted). A
quaternion from a matrix is measured up to sign where its exact w is within an ULP
of 0 (a half-turn, where w ≥ 0 holds for q and −q and rounding decides).

**The rows.** For each op, dtype (float64, float32) and set: quaternio's largest and
median error over the items, SciPy's and numpy-quaternion's largest on the same
floats ("—" where the library has no such call; "nan", "inf" or "raises", with a
count, where some items gave that; the largest of the rest beside it), the target and
whether it is met. Targets: float64 ≤ 4 ULPs on the random set and ≤ 16 on the
hostile set, and where quaternio is above 1 ULP, at most 2× the best peer's largest;
float32 ≤ 4 ULPs on the random set (its hostile set is measured, with no target).
For a row that misses its target the input of the worst item is printed (the repr
of its floats), with what quaternio returned and the exact result.

**The peers** get the same floats (float32 arrays too: they compute in float64; their
result is rounded to float32, what a float32 user stores). A SciPy ``Rotation`` is a
unit quaternion up to sign: its results are measured against the oracle's result
normalized, with the sign of the peer's. Where a peer has no axis-angle call, the
call is ``from_rotvec(axis / ‖axis‖ * angle)`` (the axis normalized in NumPy, as its
user would). numpy-quaternion's ``as_rotation_vector`` is ``2 log(q̂)`` (no w ≥ 0
flip: angles up to 2π) and its ``slerp`` ``(q p⁻¹)ᵗ p``, not normalized, with
q → −q where ‖p − q‖ > √2: each is measured against the oracle of that
definition. SciPy's slerp is what ``Slerp([0, 1], [p, q])([t])`` evaluates, for all pairs
at once.

**The sets.** All seeded (the seed of a row depends on the op's name only), so two
runs, and any ``--ops`` subset, print the same table. "random": 10**4 items (200 with
``--quick``):

* quaternions: components N(0, 1), each item scaled by 10^U(−1, 1); vectors alike;
* angles U(−2π, 2π); rotation vectors: a uniform direction times a length U(0, π);
* matrices: the rotation matrix of a random unit quaternion, formed in float64
  (orthogonal to rounding; float32: then rounded), against the exact quaternion of
  the nearest rotation;
* exp: components N(0, 1); slerp: two random quaternions (|p̂ · q̂| ≥ 10^-3, where
  the shorter arc is determined) and t U(0, 1); "slerp_near": q = p times a rotation
  by 10^U(−8, −2), scaled by U(1/2, 2);
* to_euler: rotations by Euler angles (ZYX, intrinsic) whose middle one is at least
  1/4 from gimbal lock, where the outer angles' condition number grows as 1/δ and
  no fixed target holds; scaled by 10^U(−1, 1).

"hostile": 100 items (15 with ``--quick``) of each of seven kinds, with each op's
inputs made as follows (float32: the exponents 150, 300, and the subnormal range
10^-320 .. 10^-310 become 18, 36 and 10^-44 .. 10^-39, the same fractions of its
range):

* ``angle≈0``: rotations by θ = ±10^U(−9, −7) (quaternions (≈1, ≈5e-9 û); angles
  themselves that small);
* ``angle≈π``: half-turns less θ: quaternions with w = ±10^U(−9, −7) (≈5e-8); angles
  π ± 10^U(−9, −7), and π itself in a tenth;
* ``angle≈2π``: quaternions −(≈1, ≈5e-9 û); angles 2π ± 10^U(−9, −7);
* ``1e±150``: quaternions and vectors of norm 10^(±150 + U(−1, 1)); angles,
  rotation vectors and exp's vector part that small (never that large); matrices
  so scaled;
* ``1e±300``: as 1e±150;
* ``subnormal``: half the items with every component subnormal, half with w ≈ ±1 (a
  vector or an axis ≈ 1) and the rest subnormal; angles subnormal; matrices of
  rotations by subnormal angles, or subnormal multiples of rotations;
* ``mixed``: every component ±10^U(−300, 300) on its own (angles, rotation vectors
  and exp's components ±10^U(−300, 0.5); matrices: rotations by 10^U(−300, −20)).

mul's second factor is of the kind too for the angle kinds and 1e±150 (products
from 1e-300 to 1e300), random for the others.

For rotate and rodrigues the vector takes the kind's magnitude too. slerp's
endpoints take the kind (``angle≈0``: q a rotation by θ after p; ``angle≈2π``: q ≈
−p; ``angle≈π``: two such quaternions, not a half-turn apart, where the shorter
arc would be undetermined). "slerp_near" takes p of the kind's magnitude and q a
rotation by 10^U(−8, −2) after it, scaled by U(1/2, 2), or for the angle kinds by
10^U(−12, −10) (angle≈2π: then negated). to_euler keeps away from gimbal lock as
above. Kinds that mean nothing for an op give it random input of that kind's
magnitude.

Each item's reference costs milliseconds of mpmath (from_matrix's eigensolver the
most), so the items are shared among ``--jobs`` processes (default: every core).
"""

from __future__ import annotations

import argparse
import contextlib
import math
import os
import sys
import time
import warnings
import zlib
from collections.abc import Callable, Iterable, Iterator, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

TESTS = Path(__file__).resolve().parent.parent / "tests"
sys.path.insert(0, str(TESTS))

import mpmath  # noqa: E402
import oracle  # noqa: E402
from reference import hamilton  # noqa: E402

import quaternio as qn  # noqa: E402
from quaternio import _gufuncs  # noqa: E402

try:
    from scipy.spatial.transform import Rotation, Slerp
except ImportError:  # a peer that is not installed is skipped
    Rotation = Slerp = None
try:
    import quaternion
except ImportError:
    quaternion = None

# The reference's digits: oracle.DPS is read at each of its calls, and set to this
# around the measurement (not at import: the test suite's oracle keeps its own).
DPS = 50

Array = npt.NDArray[np.float64]
F64, F32 = np.dtype(np.float64), np.dtype(np.float32)
DTYPES = (F64, F32)
RANDOM_N, QUICK_RANDOM_N = 10**4, 200
KIND_N, QUICK_KIND_N = 100, 15
KINDS = ("angle≈0", "angle≈π", "angle≈2π", "1e±150", "1e±300", "subnormal", "mixed")
# Per dtype: the two magnitude exponents and the subnormal exponent range.
EXPONENTS = {F64: (150, 300, (-320, -310)), F32: (18, 36, (-44, -39))}
SCIPY, NPQ = "SciPy", "numpy-quaternion"
PEER_NAMES = (SCIPY, NPQ)
TARGET_RANDOM, TARGET_HOSTILE, PEER_FACTOR = 4.0, 16.0, 2.0


# ---------------------------------------------------------------- input


def _signs(rng: np.random.Generator, shape: Any) -> Array:
    return rng.choice([-1.0, 1.0], size=shape)


def _directions(rng: np.random.Generator, n: int, k: int) -> Array:
    d = rng.normal(size=(n, k))
    return d / np.linalg.norm(d, axis=-1, keepdims=True)


def _versors(axis: Array, angle: Array) -> Array:
    """(cos θ/2, sin θ/2 û) in float64 NumPy: input only, never a reference."""
    u = axis / np.linalg.norm(axis, axis=-1, keepdims=True)
    return np.concatenate([np.cos(angle / 2)[:, None], np.sin(angle / 2)[:, None] * u], -1)


def _tiny_angles(rng: np.random.Generator, n: int) -> Array:
    return _signs(rng, n) * 10.0 ** rng.uniform(-9, -7, n)


def _magnitude(kind: str, dtype: np.dtype[Any]) -> int:
    small, large, _ = EXPONENTS[dtype]
    return small if kind == "1e±150" else large


def _subnormals(rng: np.random.Generator, shape: Any, dtype: np.dtype[Any]) -> Array:
    low, high = EXPONENTS[dtype][2]
    return _signs(rng, shape) * 10.0 ** rng.uniform(low, high, shape)


def _scaled(rng: np.random.Generator, x: Array, exponent: int) -> Array:
    """x times 10^(±exponent + U(−1, 1)), the sign of the exponent random per item."""
    n = len(x)
    e = _signs(rng, n) * exponent + rng.uniform(-1, 1, n)
    return x * 10.0 ** e.reshape((n,) + (1,) * (x.ndim - 1))


def quats(rng: np.random.Generator, n: int, dtype: np.dtype[Any], kind: str | None) -> Array:
    if kind is None:
        return rng.normal(size=(n, 4)) * 10.0 ** rng.uniform(-1, 1, (n, 1))
    if kind in ("angle≈0", "angle≈2π"):
        q = _versors(rng.normal(size=(n, 3)), _tiny_angles(rng, n))
        return -q if kind == "angle≈2π" else q
    if kind == "angle≈π":
        w = _tiny_angles(rng, n)[:, None]
        return np.concatenate([w, _directions(rng, n, 3)], -1)
    if kind in ("1e±150", "1e±300"):
        return _scaled(rng, _directions(rng, n, 4), _magnitude(kind, dtype))
    if kind == "subnormal":
        q = _subnormals(rng, (n, 4), dtype)
        q[: n // 2, 0] = _signs(rng, n // 2) * rng.uniform(0.5, 2, n // 2)
        return q
    assert kind == "mixed", kind
    e = EXPONENTS[dtype][1]
    return _signs(rng, (n, 4)) * 10.0 ** rng.uniform(-e, e, (n, 4))


def vectors(rng: np.random.Generator, n: int, dtype: np.dtype[Any], kind: str | None) -> Array:
    if kind in ("1e±150", "1e±300"):
        return _scaled(rng, _directions(rng, n, 3), _magnitude(kind, dtype))
    if kind == "subnormal":
        v = _subnormals(rng, (n, 3), dtype)
        v[: n // 2, 0] = _signs(rng, n // 2) * rng.uniform(0.5, 2, n // 2)
        return v
    if kind == "mixed":
        e = EXPONENTS[dtype][1]
        return _signs(rng, (n, 3)) * 10.0 ** rng.uniform(-e, e, (n, 3))
    return rng.normal(size=(n, 3)) * 10.0 ** rng.uniform(-1, 1, (n, 1))


def angles(rng: np.random.Generator, n: int, dtype: np.dtype[Any], kind: str | None) -> Array:
    if kind is None:
        return rng.uniform(-2 * np.pi, 2 * np.pi, n)
    if kind == "angle≈0":
        return _tiny_angles(rng, n)
    if kind in ("angle≈π", "angle≈2π"):
        base = np.pi if kind == "angle≈π" else 2 * np.pi
        a = _signs(rng, n) * (base + _tiny_angles(rng, n))
        if kind == "angle≈π":
            a[: n // 10] = _signs(rng, n // 10) * np.pi
        return a
    if kind in ("1e±150", "1e±300"):
        e = _magnitude(kind, dtype)
        return _signs(rng, n) * 10.0 ** (-e + rng.uniform(-1, 1, n))
    if kind == "subnormal":
        return _subnormals(rng, n, dtype)
    assert kind == "mixed", kind
    return _signs(rng, n) * 10.0 ** rng.uniform(-EXPONENTS[dtype][1], 0.5, n)


def rotvecs(rng: np.random.Generator, n: int, dtype: np.dtype[Any], kind: str | None) -> Array:
    if kind == "mixed":
        e = EXPONENTS[dtype][1]
        return _signs(rng, (n, 3)) * 10.0 ** rng.uniform(-e, 0.5, (n, 3))
    length = rng.uniform(0, np.pi, n) if kind is None else np.abs(angles(rng, n, dtype, kind))
    return _directions(rng, n, 3) * length[:, None]


def _matrix(q: Array) -> Array:
    """The rotation matrix of unit quaternions in float64 NumPy: input only."""
    w, x, y, z = np.moveaxis(q / np.linalg.norm(q, axis=-1, keepdims=True), -1, 0)
    rows = [
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ]
    return np.stack([np.stack(row, -1) for row in rows], -2)


def matrices(rng: np.random.Generator, n: int, dtype: np.dtype[Any], kind: str | None) -> Array:
    if kind in (None, "angle≈0", "angle≈π", "angle≈2π"):
        return _matrix(quats(rng, n, dtype, kind))
    if kind in ("1e±150", "1e±300"):
        return _scaled(rng, _matrix(_directions(rng, n, 4)), _magnitude(kind, dtype))
    if kind == "subnormal":
        half = n // 2
        low, high = EXPONENTS[dtype][2]
        turns = _matrix(_versors(rng.normal(size=(half, 3)), _subnormals(rng, half, dtype)))
        tiny = _matrix(_directions(rng, n - half, 4)) * 10.0 ** rng.uniform(
            low + 3, high, (n - half, 1, 1)
        )
        return np.concatenate([turns, tiny])
    assert kind == "mixed", kind
    e = EXPONENTS[dtype][1]
    theta = _signs(rng, n) * 10.0 ** rng.uniform(-e, -20, n)
    return _matrix(_versors(rng.normal(size=(n, 3)), theta))


def _short_arc_ok(p: Array, q: Array) -> Any:
    def unit(a: Array) -> Array:
        a = a / np.abs(a).max(axis=-1, keepdims=True)
        return a / np.linalg.norm(a, axis=-1, keepdims=True)

    return np.abs(np.sum(unit(p) * unit(q), axis=-1)) > 1e-3


def _redrawn(
    draw: Callable[[int], tuple[Array, ...]], keep: Callable[..., Any], n: int
) -> tuple[Array, ...]:
    """n items of ``draw`` that ``keep`` accepts (drawn again until there are n)."""
    parts: list[tuple[Array, ...]] = []
    count = 0
    while count < n:
        items = draw(n)
        mask = keep(*items)
        parts.append(tuple(a[mask] for a in items))
        count += int(mask.sum())
    return tuple(np.concatenate([p[i] for p in parts])[:n] for i in range(len(parts[0])))


def sample_mul(rng: np.random.Generator, n: int, d: np.dtype[Any], kind: str | None) -> Any:
    same = kind in ("angle≈0", "angle≈π", "angle≈2π", "1e±150")
    return quats(rng, n, d, kind), quats(rng, n, d, kind if same else None)


def sample_slerp(rng: np.random.Generator, n: int, d: np.dtype[Any], kind: str | None) -> Any:
    def draw(m: int) -> tuple[Array, ...]:
        t = rng.uniform(0, 1, m)
        if kind in ("angle≈0", "angle≈2π"):
            p = quats(rng, m, d, None)
            q = hamilton(p, _versors(rng.normal(size=(m, 3)), _tiny_angles(rng, m)))
            return p, -q if kind == "angle≈2π" else q, t
        return quats(rng, m, d, kind), quats(rng, m, d, kind), t

    return _redrawn(draw, lambda p, q, t: _short_arc_ok(p, q), n)


def sample_slerp_near(rng: np.random.Generator, n: int, d: np.dtype[Any], kind: str | None) -> Any:
    p = quats(rng, n, d, kind if kind in ("1e±150", "1e±300", "subnormal", "mixed") else None)
    theta = 10.0 ** rng.uniform(-8, -2, n)
    if kind in ("angle≈0", "angle≈π", "angle≈2π"):
        theta = np.abs(_tiny_angles(rng, n)) * 1e-3  # 1e-12 .. 1e-10 apart
    q = hamilton(p, _versors(rng.normal(size=(n, 3)), theta)) * rng.uniform(0.5, 2, (n, 1))
    if kind == "angle≈2π":
        q = -q
    return p, q, rng.uniform(0, 1, n)


def sample_exp(rng: np.random.Generator, n: int, d: np.dtype[Any], kind: str | None) -> Any:
    if kind is None:
        return (rng.normal(size=(n, 4)),)
    w = rng.uniform(-1, 1, (n, 1))
    if kind == "mixed":
        w = _signs(rng, (n, 1)) * 10.0 ** rng.uniform(-EXPONENTS[d][1], 0.5, (n, 1))
    return (np.concatenate([w, rotvecs(rng, n, d, kind)], -1),)


_ZYX = np.eye(3)[[2, 1, 0]]


def _zyx_middle(q: Array) -> Array:
    """The middle ZYX angle of q in float64 NumPy (to keep away from gimbal lock)."""
    q = q / np.abs(q).max(axis=-1, keepdims=True)
    w, x, y, z = np.moveaxis(q, -1, 0)
    s = 2 * (w * y - x * z) / np.sum(q * q, axis=-1)
    return np.arcsin(np.clip(s, -1, 1))


def sample_to_euler(rng: np.random.Generator, n: int, d: np.dtype[Any], kind: str | None) -> Any:
    def draw(m: int) -> tuple[Array, ...]:
        if kind is not None:
            return (quats(rng, m, d, kind),)
        a = rng.uniform(-np.pi, np.pi, (m, 3))
        a[:, 1] = rng.uniform(-np.pi / 2, np.pi / 2, m)
        e = np.eye(3)
        q = hamilton(
            hamilton(
                _versors(np.tile(e[2], (m, 1)), a[:, 0]), _versors(np.tile(e[1], (m, 1)), a[:, 1])
            ),
            _versors(np.tile(e[0], (m, 1)), a[:, 2]),
        )
        return (q * 10.0 ** rng.uniform(-1, 1, (m, 1)),)

    return _redrawn(draw, lambda q: np.abs(np.abs(_zyx_middle(q)) - np.pi / 2) > 0.25, n)


# ---------------------------------------------------------------- ops


Sampler = Callable[[np.random.Generator, int, np.dtype[Any], "str | None"], tuple[Array, ...]]
Parts = tuple[Array, ...]  # a result: one (n, k) array per part


def _parts(*arrays: Any) -> Parts:
    return tuple(np.asarray(a, dtype=np.float64).reshape(len(a), -1) for a in arrays)


@dataclass(frozen=True)
class PeerCall:
    text: str
    call: Callable[..., Any]  # the batch -> array
    reference: str = "same"  # "same", "unit" (normalized, the peer's sign) or a variant name


@dataclass(frozen=True)
class Op:
    name: str
    sample: Sampler
    ours: Callable[..., Parts]
    exact: Callable[..., Any]  # the oracle on one item: a list of parts (lists of mpf)
    peers: dict[str, PeerCall] = field(default_factory=dict)
    angles: bool = False  # ULPs of π, modulo 2π
    half_turn_sign_free: bool = False  # a result with |w| ≤ 1 ULP is measured up to sign


def _unit_axis(axis: Array) -> Array:
    return axis / np.linalg.norm(axis, axis=-1, keepdims=True)


def _xyzw(q: Array) -> Array:
    return np.concatenate([q[..., 1:], q[..., :1]], -1)


def _wxyz(r: Any) -> Array:
    q = r.as_quat()
    return np.concatenate([q[..., 3:], q[..., :3]], -1)


def _rot(q: Array) -> Any:
    return Rotation.from_quat(_xyzw(q))


def _npq(q: Array) -> Any:
    return quaternion.as_quat_array(np.asarray(q, dtype=np.float64))


def _npq_float(r: Any) -> Array:
    return np.asarray(quaternion.as_float_array(r))


def _npq_pure(v: Array) -> Any:
    return quaternion.from_vector_part(np.asarray(v, dtype=np.float64))


def _npq_sandwich(q: Any, v: Array) -> Array:
    return np.asarray(quaternion.as_vector_part(q * _npq_pure(v) * np.reciprocal(q)))


def _scipy_slerp(p: Array, q: Array, t: Array) -> Array:
    """SciPy's Slerp between p and q at t, for many pairs at once: what
    ``Slerp([0, 1], [p, q])([t])`` evaluates, r_p · from_rotvec(t (r_p⁻¹ r_q).as_rotvec())
    (scipy/spatial/transform/_rotation.py, Slerp.__call__), one key pair per item."""
    rp, rq = _rot(p), _rot(q)
    return _wxyz(rp * Rotation.from_rotvec((rp.inv() * rq).as_rotvec() * t[:, None]))


def _unit_exact(args: tuple[Any, ...], main: Any) -> Any:
    """The oracle's quaternion over its length: what a unit-quaternion library computes
    (the length of the mpf values directly: oracle.normalize would take ‖q‖² as the
    Hamilton product q q̄, sixteen products for four)."""
    q = main[0]
    length = mpmath.sqrt(mpmath.fsum(c * c for c in q))
    return [[c / length for c in q]]


def _npq_rotvec_exact(args: tuple[Any, ...], main: Any) -> Any:
    """2 log(q̂): numpy-quaternion's as_rotation_vector (no w ≥ 0 flip)."""
    return [[2 * c for c in oracle.log(oracle.normalize(args[0]))[1:]]]


def _npq_slerp_exact(args: tuple[Any, ...], main: Any) -> Any:
    """(q p⁻¹)ᵗ p = p (p⁻¹ q)ᵗ, q → −q where ‖p − q‖ > √2: numpy-quaternion's
    slerp_evaluate, which does not normalize and takes the sign by its "rotor
    chordal distance". Where that sign is the oracle's shorter arc, the positive
    scalars commute out (p = ‖p‖ p̂, q = ‖q‖ q̂): ‖p‖^(1 − t) ‖q‖^t p̂ (p̂⁻¹ q̂)ᵗ,
    the oracle's slerp so scaled; elsewhere the power is taken as written."""
    p, q, t = (oracle.exact(a) for a in args)
    with mpmath.workdps(oracle.DPS):
        flip = mpmath.fsum((a - b) ** 2 for a, b in zip(p, q, strict=True)) > 2
        if flip == (oracle.dot(p, q) < 0):
            norm_p, norm_q = (mpmath.sqrt(mpmath.fsum(c * c for c in x)) for x in (p, q))
            scale = norm_p ** (1 - t) * norm_q**t
            return [[c * scale for c in main[0]]]
        if flip:
            q = [-c for c in q]
        return [oracle.mul(p, oracle.power(oracle.mul(oracle.inv(p), q), t))]


def _sin_cos_exact(x: Any) -> Any:
    with mpmath.workdps(oracle.DPS):
        a = oracle.exact(x)
        return [[mpmath.sin(a)], [mpmath.cos(a)]]


VARIANTS: dict[str, Callable[[tuple[Any, ...], Any], Any]] = {
    "same": lambda args, main: main,
    "unit": _unit_exact,
    "npq_rotvec": _npq_rotvec_exact,
    "npq_slerp": _npq_slerp_exact,
}


def _ops() -> list[Op]:
    s = Rotation is not None
    n = quaternion is not None

    def peers(**calls: PeerCall | None) -> dict[str, PeerCall]:
        named = {SCIPY: calls.get("scipy"), NPQ: calls.get("npq")}
        return {k: v for k, v in named.items() if v is not None}

    def sc(text: str, call: Callable[..., Any], ref: str = "same") -> Any:
        return PeerCall(text, call, ref) if s else None

    def nq(text: str, call: Callable[..., Any], ref: str = "same") -> Any:
        return PeerCall(text, call, ref) if n else None

    q1 = lambda rng, k, d, kind: (quats(rng, k, d, kind),)  # noqa: E731
    return [
        Op(
            "mul",
            sample_mul,
            lambda p, q: _parts(qn.mul(p, q)),
            lambda p, q: [oracle.mul(p, q)],
            peers(
                scipy=sc("rp * rq", lambda p, q: _wxyz(_rot(p) * _rot(q)), "unit"),
                npq=nq("p * q", lambda p, q: _npq_float(_npq(p) * _npq(q))),
            ),
        ),
        Op(
            "norm",
            q1,
            lambda q: _parts(qn.norm(q)),
            lambda q: [[oracle.norm(q)]],
            peers(npq=nq("np.abs(q)", lambda q: np.abs(_npq(q)))),
        ),
        Op(
            "normalize",
            q1,
            lambda q: _parts(qn.normalize(q)),
            lambda q: [oracle.normalize(q)],
            peers(
                scipy=sc("Rotation.from_quat(xyzw)", lambda q: _wxyz(_rot(q)), "unit"),
                npq=nq("np.normalized(q)", lambda q: _npq_float(np.normalized(_npq(q)))),  # type: ignore[attr-defined]
            ),
        ),
        Op(
            "inv",
            q1,
            lambda q: _parts(qn.inv(q)),
            lambda q: [oracle.inv(q)],
            peers(
                scipy=sc("rq.inv()", lambda q: _wxyz(_rot(q).inv()), "unit"),
                npq=nq("np.reciprocal(q)", lambda q: _npq_float(np.reciprocal(_npq(q)))),
            ),
        ),
        Op(
            "rotate",
            lambda rng, k, d, kind: (quats(rng, k, d, kind), vectors(rng, k, d, kind)),
            lambda q, v: _parts(qn.rotate(q, v)),
            lambda q, v: [oracle.rotate(q, v)],
            peers(
                scipy=sc("rq.apply(v)", lambda q, v: _rot(q).apply(v)),
                npq=nq("q * v * np.reciprocal(q)", lambda q, v: _npq_sandwich(_npq(q), v)),
            ),
        ),
        Op(
            "rodrigues",
            lambda rng, k, d, kind: (
                vectors(rng, k, d, kind),
                vectors(rng, k, d, kind),
                angles(rng, k, d, kind),
            ),
            lambda v, axis, angle: _parts(qn.rodrigues(v, axis, angle)),
            lambda v, axis, angle: [oracle.rodrigues(v, axis, angle)],
            peers(
                scipy=sc(
                    "Rotation.from_rotvec(û θ).apply(v)",
                    lambda v, axis, angle: Rotation.from_rotvec(
                        _unit_axis(axis) * angle[:, None]
                    ).apply(v),
                ),
                npq=nq(
                    "from_rotation_vector(û θ), sandwich",
                    lambda v, axis, angle: _npq_sandwich(
                        quaternion.from_rotation_vector(_unit_axis(axis) * angle[:, None]), v
                    ),
                ),
            ),
        ),
        Op(
            "to_matrix",
            q1,
            lambda q: _parts(qn.to_matrix(q)),
            lambda q: [oracle.flat(oracle.to_matrix(q))],
            peers(
                scipy=sc("rq.as_matrix()", lambda q: _rot(q).as_matrix()),
                npq=nq("as_rotation_matrix(q)", lambda q: quaternion.as_rotation_matrix(_npq(q))),
            ),
        ),
        Op(
            "from_matrix",
            lambda rng, k, d, kind: (matrices(rng, k, d, kind),),
            lambda m: _parts(qn.from_matrix(m)),
            lambda m: [oracle.from_matrix(m)],
            peers(
                scipy=sc(
                    "Rotation.from_matrix(m)", lambda m: _wxyz(Rotation.from_matrix(m)), "unit"
                ),
                npq=nq(
                    "from_rotation_matrix(m)",
                    lambda m: _npq_float(quaternion.from_rotation_matrix(m)),
                    "unit",
                ),
            ),
            half_turn_sign_free=True,
        ),
        Op(
            "from_axis_angle",
            lambda rng, k, d, kind: (vectors(rng, k, d, kind), angles(rng, k, d, kind)),
            lambda axis, angle: _parts(qn.from_axis_angle(axis, angle)),
            lambda axis, angle: [oracle.from_axis_angle(axis, angle)],
            peers(
                scipy=sc(
                    "Rotation.from_rotvec(û θ)",
                    lambda axis, angle: _wxyz(
                        Rotation.from_rotvec(_unit_axis(axis) * angle[:, None])
                    ),
                    "unit",
                ),
                npq=nq(
                    "from_rotation_vector(û θ)",
                    lambda axis, angle: _npq_float(
                        quaternion.from_rotation_vector(_unit_axis(axis) * angle[:, None])
                    ),
                    "unit",
                ),
            ),
        ),
        Op(
            "to_axis_angle",
            q1,
            lambda q: _parts(*qn.to_axis_angle(q)),
            lambda q: [oracle.to_axis_angle(q)[0], [oracle.to_axis_angle(q)[1]]],
        ),
        Op(
            "from_rotvec",
            lambda rng, k, d, kind: (rotvecs(rng, k, d, kind),),
            lambda r: _parts(qn.from_rotvec(r)),
            lambda r: [oracle.from_rotvec(r)],
            peers(
                scipy=sc(
                    "Rotation.from_rotvec(r)", lambda r: _wxyz(Rotation.from_rotvec(r)), "unit"
                ),
                npq=nq(
                    "from_rotation_vector(r)",
                    lambda r: _npq_float(quaternion.from_rotation_vector(r)),
                    "unit",
                ),
            ),
        ),
        Op(
            "to_rotvec",
            q1,
            lambda q: _parts(qn.to_rotvec(q)),
            lambda q: [oracle.to_rotvec(q)],
            peers(
                scipy=sc("rq.as_rotvec()", lambda q: _rot(q).as_rotvec()),
                npq=nq(
                    "as_rotation_vector(q)",
                    lambda q: quaternion.as_rotation_vector(_npq(q)),
                    "npq_rotvec",
                ),
            ),
        ),
        *(
            Op(
                name,
                sampler,
                lambda p, q, t: _parts(qn.slerp(p, q, t)),
                lambda p, q, t: [oracle.slerp(p, q, t)],
                peers(
                    scipy=sc("Slerp([0, 1], [p, q])([t])", _scipy_slerp, "unit"),
                    npq=nq(
                        "quaternion.slerp(p, q, 0, 1, t)",
                        lambda p, q, t: _npq_float(quaternion.slerp(_npq(p), _npq(q), 0.0, 1.0, t)),
                        "npq_slerp",
                    ),
                ),
            )
            for name, sampler in (("slerp", sample_slerp), ("slerp_near", sample_slerp_near))
        ),
        Op(
            "exp",
            sample_exp,
            lambda q: _parts(qn.exp(q)),
            lambda q: [oracle.exp(q)],
            peers(npq=nq("np.exp(q)", lambda q: _npq_float(np.exp(_npq(q))))),
        ),
        Op(
            "log",
            q1,
            lambda q: _parts(qn.log(q)),
            lambda q: [oracle.log(q)],
            peers(npq=nq("np.log(q)", lambda q: _npq_float(np.log(_npq(q))))),
        ),
        Op(
            "from_euler",
            lambda rng, k, d, kind: (np.stack([angles(rng, k, d, kind) for _ in range(3)], -1),),
            lambda a: _parts(qn.from_euler("ZYX", a)),
            lambda a: [oracle.from_davenport(_ZYX, False, a)],
            peers(
                scipy=sc(
                    "Rotation.from_euler('ZYX', a)",
                    lambda a: _wxyz(Rotation.from_euler("ZYX", a)),
                    "unit",
                )
            ),
        ),
        Op(
            "to_euler",
            sample_to_euler,
            lambda q: _parts(qn.to_euler(q, "ZYX")),
            lambda q: [oracle.to_davenport(q, _ZYX, False)],
            peers(scipy=sc("rq.as_euler('ZYX')", lambda q: _rot(q).as_euler("ZYX"))),
            angles=True,
        ),
        # The kernels' own sine and cosine (kernels/trig.hpp), through the test-only
        # gufunc that returns them: sin and cos are two parts, each in ULPs of itself.
        Op(
            "sin_cos",
            lambda rng, k, d, kind: (angles(rng, k, d, kind),),
            lambda x: _parts(*_gufuncs._testing.sine_cosine(x)),
            _sin_cos_exact,
        ),
    ]


OPS = _ops()
OP_NAMES = tuple(op.name for op in OPS)
BY_NAME = {op.name: op for op in OPS}


# ---------------------------------------------------------------- the reference


@contextlib.contextmanager
def _digits() -> Iterator[None]:
    previous, oracle.DPS = oracle.DPS, DPS
    try:
        yield
    finally:
        oracle.DPS = previous


@dataclass
class Exact:
    """Per item and part, the exact result over its unit (a power of two: an ULP of
    the largest exact component, or of π) as a double-double hi + lo."""

    hi: list[Array]  # per part, (n, k)
    lo: list[Array]
    unit: list[Array]  # per part, (n,)
    ok: Array  # (n,) bool: False where the exact result overflows the dtype


_LARGEST = {F64: float(np.finfo(F64).max), F32: float(np.finfo(F32).max)}


def _to_double_double(
    parts: Sequence[Sequence[Any]], dtype: np.dtype[Any], angles: bool
) -> tuple[list[list[float]], list[list[float]], list[float], bool]:
    """Each part's values over its unit (a power of two, so exactly) as hi + lo."""
    his, los, units = [], [], []
    ok = True
    with mpmath.workdps(DPS):
        for values in parts:
            largest = max(abs(v) for v in values)
            if not largest <= _LARGEST[dtype]:  # beyond the dtype: no ULP to count in
                ok = False
                largest = mpmath.mpf(1)
            unit = float(oracle.ulp(mpmath.pi if angles else largest, dtype))
            exponent = math.frexp(unit)[1] - 1  # unit = 2^exponent
            scaled = [mpmath.ldexp(v, -exponent) for v in values]
            hi = [float(v) for v in scaled]
            his.append(hi)
            los.append([float(v - h) for v, h in zip(scaled, hi, strict=True)])
            units.append(unit)
    return his, los, units, ok


def _exact_chunk(task: tuple[str, str, Sequence[str], list[tuple[Any, ...]]]) -> list[Any]:
    """The reference of a chunk of items, for each variant (run in a worker process)."""
    op_name, dtype_name, variants, items = task
    op, dtype = BY_NAME[op_name], np.dtype(dtype_name)
    out = []
    with _digits(), mpmath.workdps(DPS):  # the oracle's digits, and the variants' own
        for args in items:
            main = op.exact(*args)
            out.append(
                [_to_double_double(VARIANTS[v](args, main), dtype, op.angles) for v in variants]
            )
    return out


def submit_exact(
    pool: ProcessPoolExecutor | None,
    op: Op,
    dtype: np.dtype[Any],
    variants: Sequence[str],
    args: tuple[Array, ...],
) -> Callable[[], dict[str, Exact]]:
    """Starts the reference of every item (in chunks, on the pool); the function
    returned waits for them. Every row is submitted before the first is awaited,
    so the workers never wait for the main process's share (the peers' calls)."""
    n = len(args[0])
    items = [tuple(a[i].tolist() for a in args) for i in range(n)]
    chunk = 50
    tasks = [(op.name, dtype.name, variants, items[i : i + chunk]) for i in range(0, n, chunk)]
    if pool is None:
        return lambda: _collect(map(_exact_chunk, tasks), variants)
    futures = [pool.submit(_exact_chunk, task) for task in tasks]
    return lambda: _collect((f.result() for f in futures), variants)


def exact_results(
    pool: ProcessPoolExecutor | None,
    op: Op,
    dtype: np.dtype[Any],
    variants: Sequence[str],
    args: tuple[Array, ...],
) -> dict[str, Exact]:
    return submit_exact(pool, op, dtype, variants, args)()


def _collect(done: Iterable[list[Any]], variants: Sequence[str]) -> dict[str, Exact]:
    per_item = [result for chunk_results in done for result in chunk_results]
    results = {}
    for j, v in enumerate(variants):
        rows = [item[j] for item in per_item]
        count = len(rows[0][0])
        results[v] = Exact(
            hi=[np.array([r[0][k] for r in rows]) for k in range(count)],
            lo=[np.array([r[1][k] for r in rows]) for k in range(count)],
            unit=[np.array([r[2][k] for r in rows]) for k in range(count)],
            ok=np.array([r[3] for r in rows]),
        )
    return results


# ---------------------------------------------------------------- errors

TWO_PI: dict[np.dtype[Any], tuple[float, float]] = {}


def _period(dtype: np.dtype[Any]) -> tuple[float, float]:
    """2π in ULPs of π, as a double-double."""
    if dtype not in TWO_PI:
        with _digits(), mpmath.workdps(DPS):
            p = 2 * mpmath.pi / oracle.ulp(mpmath.pi, dtype)
            hi = float(p)
            TWO_PI[dtype] = (hi, float(p - hi))
    return TWO_PI[dtype]


def errors(
    got: Parts, exact: Exact, dtype: np.dtype[Any], *, signless: bool | Array, angles: bool
) -> Array:
    """Per item, the error in ULPs (inf where a result is not finite, nan where nan)."""
    got = tuple(np.array(g, dtype=np.float64) for g in got)
    if np.any(signless):  # a rotation's quaternion: the library's sign
        flip = signless & (np.sum(got[0] * exact.hi[0], axis=-1) < 0)
        got[0][flip] *= -1
    worst = np.zeros(len(got[0]))
    with np.errstate(all="ignore"):
        for g, hi, lo, unit in zip(got, exact.hi, exact.lo, exact.unit, strict=True):
            d = (g / unit[:, None] - hi) - lo
            if angles:
                p_hi, p_lo = _period(dtype)
                k = np.round(d / p_hi)
                d = (d - k * p_hi) - k * p_lo
            e = np.abs(d).max(axis=-1)
            e[~np.isfinite(g).all(axis=-1)] = np.inf
            e[np.isnan(g).any(axis=-1)] = np.nan
            worst = np.where(np.isnan(worst) | np.isnan(e), np.nan, np.fmax(worst, e))
    return worst


@dataclass
class Cell:
    """A library's errors on a row: the largest finite one and the failures."""

    largest: float
    median: float
    failures: dict[str, int]
    worst: int  # the index of the worst item

    def text(self) -> str:
        parts = [_number(self.largest)] if not math.isnan(self.largest) else []
        parts += [f"{kind} ×{count}" for kind, count in self.failures.items() if count]
        return "; ".join(parts) or "—"

    @property
    def failed(self) -> bool:
        return any(self.failures.values())


def _number(x: float) -> str:
    return f"{x:.2f}" if x < 1e4 else f"{x:.1e}"


def cell(e: Array, raised: Array | None = None) -> Cell:
    raised = np.zeros(len(e), bool) if raised is None else raised
    finite = np.isfinite(e) & ~raised
    failures = {
        "raises": int(raised.sum()),
        "nan": int((np.isnan(e) & ~raised).sum()),
        "inf": int((np.isinf(e) & ~raised).sum()),
    }
    if finite.any():
        largest = float(e[finite].max())
        median = float(np.median(np.where(raised, np.inf, np.nan_to_num(e, nan=np.inf))))
    else:
        largest = median = math.nan
    bad = ~finite
    worst = int(np.flatnonzero(bad)[0]) if bad.any() else int(np.argmax(np.where(finite, e, -1)))
    return Cell(largest, median, failures, worst)


# ---------------------------------------------------------------- rows


@dataclass
class Row:
    op: str
    dtype: str
    set: str
    items: int
    dropped: int
    ours: Cell
    peers: dict[str, Cell | None]  # None: the library has no such call
    target: str
    met: str
    worst_input: str = ""


def _call_peer(peer: PeerCall, args: tuple[Array, ...], n: int) -> tuple[Parts, Array]:
    """The peer's results (nan where an item raised) and which items raised: the
    batch at once, or where it raises, one item at a time."""
    raised = np.zeros(n, bool)
    try:
        with np.errstate(all="ignore"), warnings.catch_warnings():
            warnings.simplefilter("ignore")  # SciPy's gimbal-lock warning, say
            return _parts(peer.call(*args)), raised
    except Exception:
        pass
    results: list[Array | None] = []
    for i in range(n):
        try:
            with np.errstate(all="ignore"), warnings.catch_warnings():
                warnings.simplefilter("ignore")
                one = peer.call(*(a[i : i + 1] for a in args))
            results.append(np.asarray(one, dtype=np.float64).ravel())
        except Exception:
            raised[i] = True
            results.append(None)
    size = next((len(r) for r in results if r is not None), 1)
    stacked = np.array([r if r is not None else np.full(size, np.nan) for r in results])
    return (stacked,), raised


def _rounded(parts: Parts, dtype: np.dtype[Any]) -> Parts:
    with np.errstate(all="ignore"):
        return tuple(p.astype(dtype).astype(np.float64) for p in parts)


def _target(
    dtype: np.dtype[Any], which: str, ours: Cell, peers: dict[str, Cell | None]
) -> tuple[str, str]:
    if dtype == F32 and which == "hostile":
        return "—", "—"
    bound = TARGET_RANDOM if which == "random" else TARGET_HOSTILE
    text = f"≤ {bound:g}"
    met = not ours.failed and ours.largest <= bound
    if dtype == F64:
        text += ", ≤ 2× best peer"
        best = [c.largest for c in peers.values() if c is not None and not math.isnan(c.largest)]
        if ours.largest > 1 and best and ours.largest > PEER_FACTOR * min(best):
            met = False
    return text, "yes" if met else "no"


def _repr_item(args: tuple[Array, ...], i: int, dtype: np.dtype[Any]) -> str:
    def one(x: Any) -> str:
        values = [
            repr(float(v)) if dtype == F64 else f"np.float32({float(v)!r})" for v in np.ravel(x)
        ]
        return "[" + ", ".join(values) + "]" if np.ndim(x) else values[0]

    return ", ".join(one(a[i]) for a in args)


def measure(
    pool: ProcessPoolExecutor | None,
    op: Op,
    dtype: np.dtype[Any],
    which: str,
    random_n: int,
    kind_n: int,
) -> Row:
    return start_row(pool, op, dtype, which, random_n, kind_n)()


def start_row(
    pool: ProcessPoolExecutor | None,
    op: Op,
    dtype: np.dtype[Any],
    which: str,
    random_n: int,
    kind_n: int,
) -> Callable[[], Row]:
    """Draws the row's input and submits its reference; the function returned
    measures the libraries on it."""
    rng = np.random.default_rng(
        [zlib.crc32(op.name.encode()), DTYPES.index(dtype), int(which == "hostile")]
    )
    if which == "random":
        raw = op.sample(rng, random_n, dtype, None)
        kinds = ["random"] * random_n
    else:
        per_kind = [op.sample(rng, kind_n, dtype, kind) for kind in KINDS]
        raw = tuple(np.concatenate([k[i] for k in per_kind]) for i in range(len(per_kind[0])))
        kinds = [kind for kind in KINDS for _ in range(kind_n)]
    with np.errstate(all="ignore"):
        args = tuple(np.asarray(a).astype(dtype) for a in raw)
    variants = sorted({"same"} | {p.reference for p in op.peers.values()})
    pending = submit_exact(pool, op, dtype, variants, args)
    return lambda: _finish_row(op, dtype, which, args, kinds, pending())


def _finish_row(
    op: Op,
    dtype: np.dtype[Any],
    which: str,
    args: tuple[Array, ...],
    kinds: list[str],
    exact: dict[str, Exact],
) -> Row:
    ok = exact["same"].ok

    def keep(x: Exact) -> Exact:
        return Exact(
            [h[ok] for h in x.hi], [v[ok] for v in x.lo], [u[ok] for u in x.unit], x.ok[ok]
        )

    exact = {k: keep(v) for k, v in exact.items()}
    kept = tuple(a[ok] for a in args)
    with np.errstate(all="ignore"):
        ours_got = op.ours(*kept)
    # The quaternion of a half-turn (w = 0) has no preferred sign: w ≥ 0 holds for q and
    # −q; within an ULP of it (of the largest component) rounding decides the sign. There
    # the sign is quaternio's.
    x = exact["same"]
    half_turn = op.half_turn_sign_free & (np.abs(x.hi[0][:, 0] + x.lo[0][:, 0]) <= 1)
    ours_e = errors(ours_got, x, dtype, signless=half_turn, angles=op.angles)
    ours = cell(ours_e)
    peers: dict[str, Cell | None] = {}
    for name in PEER_NAMES:
        peer = op.peers.get(name)
        if peer is None:
            peers[name] = None
            continue
        got, raised = _call_peer(peer, kept, len(kept[0]))
        e = errors(
            _rounded(got, dtype),
            exact[peer.reference],
            dtype,
            signless=peer.reference == "unit",
            angles=op.angles,
        )
        peers[name] = cell(e, raised)
    target, met = _target(dtype, which, ours, peers)
    row = Row(op.name, dtype.name, which, int(ok.sum()), int((~ok).sum()), ours, peers, target, met)
    # Rows without a target (float32's hostile set) show theirs where a float64 row
    # would miss: beyond the hostile bound.
    if met == "no" or (met == "—" and (ours.failed or ours.largest > TARGET_HOSTILE)):
        i = ours.worst
        x = exact["same"]
        exact_values = np.concatenate(
            [h[i] * u[i] + v[i] * u[i] for h, v, u in zip(x.hi, x.lo, x.unit, strict=True)]
        )
        got = np.concatenate([g[i] for g in ours_got])
        row.worst_input = (
            f"{op.name} {dtype.name} {which} ({np.array(kinds)[ok][i]}): {ours_e[i]:.3g} ULPs at "
            f"({_repr_item(kept, i, dtype)}); got {got.tolist()!r}, exact {exact_values.tolist()!r}"
        )
    return row


# ---------------------------------------------------------------- the report

HEADER = (
    "op",
    "dtype",
    "set",
    "quaternio max",
    "median",
    f"{SCIPY} max",
    f"{NPQ} max",
    "target",
    "met",
)


def _cells(row: Row) -> list[str]:
    peers = [row.peers[name].text() if row.peers[name] is not None else "—" for name in PEER_NAMES]  # type: ignore[union-attr]
    median = _number(row.ours.median) if math.isfinite(row.ours.median) else str(row.ours.median)
    return [row.op, row.dtype, row.set, row.ours.text(), median, *peers, row.target, row.met]


def table(rows: Sequence[Row], markdown: bool) -> str:
    body = [_cells(r) for r in rows]
    if markdown:
        lines = [
            "| " + " | ".join(HEADER) + " |",
            "|" + "|".join(["---"] * 3 + ["---:"] * 4 + ["---", ":--:"]) + "|",
        ]
        lines += [
            "| " + " | ".join(f"`{c}`" if j == 0 else c for j, c in enumerate(r)) + " |"
            for r in body
        ]
        return "\n".join(lines)
    widths = [max(len(str(x[j])) for x in [HEADER, *body]) for j in range(len(HEADER))]
    return "\n".join(
        "  ".join(str(c).ljust(w) for c, w in zip(r, widths, strict=True)).rstrip()
        for r in [list(HEADER), *body]
    )


def _op_list(text: str) -> tuple[str, ...]:
    names = tuple(name.strip() for name in text.split(",") if name.strip())
    unknown = sorted(set(names) - set(OP_NAMES))
    if unknown or not names:
        raise argparse.ArgumentTypeError(
            f"unknown op(s) {', '.join(unknown) or '(none given)'}; choose from {', '.join(OP_NAMES)}"
        )
    return names


def parse_args(argv: Sequence[str] | None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(
        description="Errors in ULPs against mpmath, beside SciPy and numpy-quaternion."
    )
    parser.add_argument(
        "--quick",
        action="store_true",
        help=f"{QUICK_RANDOM_N} random items and {QUICK_KIND_N} of each hostile kind (default {RANDOM_N} and {KIND_N})",
    )
    parser.add_argument(
        "--ops",
        type=_op_list,
        default=OP_NAMES,
        help=f"comma-separated subset of {','.join(OP_NAMES)}",
    )
    parser.add_argument(
        "--dtype", choices=("float64", "float32", "both"), default="both", help="default both"
    )
    parser.add_argument("--markdown", action="store_true", help="print the table as Markdown")
    parser.add_argument(
        "--jobs",
        type=int,
        default=os.cpu_count() or 1,
        help="processes for the mpmath reference (default: every core)",
    )
    args = parser.parse_args(argv)
    if args.jobs < 1:
        parser.error("--jobs must be at least 1")
    return args


def main(argv: Sequence[str] | None = None) -> list[Row]:
    args = parse_args(argv)
    random_n, kind_n = (QUICK_RANDOM_N, QUICK_KIND_N) if args.quick else (RANDOM_N, KIND_N)
    dtypes = [d for d in DTYPES if args.dtype in ("both", d.name)]
    start = time.perf_counter()
    missing = [name for name, module in ((SCIPY, Rotation), (NPQ, quaternion)) if module is None]
    pool = ProcessPoolExecutor(args.jobs) if args.jobs > 1 else None
    try:
        pending = [
            start_row(pool, BY_NAME[name], dtype, which, random_n, kind_n)
            for name in OP_NAMES
            if name in args.ops
            for dtype in dtypes
            for which in ("random", "hostile")
        ]
        rows = [finish() for finish in pending]
    finally:
        if pool is not None:
            pool.shutdown()
    print(
        f"Accuracy against mpmath at {DPS} digits: {random_n} random items per op and dtype, {kind_n} of each of {len(KINDS)} hostile kinds ({', '.join(KINDS)})"
    )
    print(
        f"quaternio {qn.__version__}, NumPy {np.__version__}"
        + "".join(f", {name} {version}" for name, version in _versions())
    )
    for name in missing:
        print(f"{name} not installed: its column is —")
    print()
    print(table(rows, args.markdown))
    dropped = [r for r in rows if r.dropped]
    if dropped:
        print()
        print(
            "Items left out (exact result beyond the dtype's range): "
            + ", ".join(f"{r.op} {r.dtype} {r.set} {r.dropped}" for r in dropped)
        )
    misses = [r for r in rows if r.worst_input]
    print()
    print(
        f"Worst inputs of the {len(misses)} rows that miss their target (or, without "
        f"one, exceed {TARGET_HOSTILE:g} ULPs):"
        if misses
        else "Every row meets its target."
    )
    for r in misses:
        print(("- " if args.markdown else "  ") + r.worst_input)
    print()
    print(f"({time.perf_counter() - start:.0f} s, {args.jobs} processes)")
    return rows


def _versions() -> list[tuple[str, str]]:
    out = []
    if Rotation is not None:
        import scipy

        out.append((SCIPY, scipy.__version__))
    if quaternion is not None:
        out.append((NPQ, quaternion.__version__))
    out.append(("mpmath", mpmath.__version__))
    return out


if __name__ == "__main__":
    main()
