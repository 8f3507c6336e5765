"""The inputs every op draws its arguments from: N random items in one dtype.

An op names its arguments by the fields of :class:`Data`; the peers (``peers.py``)
hold the same fields in their own types. Every field is drawn from one seeded
generator, so a run sees the same numbers each time.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from types import SimpleNamespace
from typing import Any

import numpy as np
from harness import Array

import quaternio as qn

SEED = 20240601
# A binary fraction: SciPy's Slerp, evaluated at key times 2k + t (see peers.py), then
# gets t back exactly; 0.3 would lose ~N × 1e-16 to rounding there.
SLERP_T = 0.375

DT = 0.01  # integrate's step: a 100 Hz gyroscope
KEYFRAMES = 1000  # the keyframes of the keyframe interpolators (fewer for small N)
BONES = 4  # the bones blended at each vertex in skinning
# The fields that are not one value per item: first() keeps them whole.
_NOT_PER_ITEM = ("n", "q1", "t", "dt", "keyframe_times", "keyframes", "dq1")

QUATERNIONS = ("p", "q", "q_raw", "q_near", "q1", "half_rotvec")  # the fields that are quaternions


@dataclass(frozen=True)
class Data:
    """The inputs of every operation: N items, or one (:meth:`first`), in one dtype."""

    n: int  # items: 1 for the single item of first()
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
    half_rotvec: Array  # (0, rotvec / 2) (N, 4): the pure quaternion exp turns into q
    euler: Array  # intrinsic z-y'-x'' angles (yaw, pitch, roll) of q (N, 3)
    t: float  # slerp's parameter, one for all pairs
    omega: Array  # angular velocities (N, 3), radians per unit of time
    keyframe_times: Array  # K keyframe times 0, 1, ..., K − 1 (K,)
    keyframes: Array  # K unit quaternions (K, 4), each within 1 radian of the one before
    times: Array  # N times within the keyframes' (N,)
    v_turned: Array  # v turned by q1, with noise of 0.01 (N, 3): align_vectors finds q1
    dt: float  # the time step of integrate and angular_velocity, one for all items
    dq_a: Array  # unit dual quaternions (N, 8): rigid motions of p with translations
    dq_b: Array  # unit dual quaternions (N, 8): rigid motions of q with translations
    dq1: Array  # one rigid motion (8,): transform1 moves every point by it
    bones: Array  # the BONES motions blended at each vertex (N, BONES, 8), signs random
    bone_weights: Array  # their weights (N, BONES), positive, summing to 1

    @property
    def dtype(self) -> np.dtype[Any]:
        return self.p.dtype

    def first(self) -> Data:
        """The first item alone: (4,), (3,) and (3, 3) arrays and a NumPy scalar angle."""
        batched = {k: v[0] for k, v in vars(self).items() if k not in _NOT_PER_ITEM}
        return replace(self, n=1, **batched)

    def held_as(self, wrap: Any, **extra: Any) -> SimpleNamespace:
        """These inputs with the quaternions in a library's own type, and ``extra`` fields."""
        wrapped = {k: wrap(getattr(self, k)) for k in QUATERNIONS}
        return SimpleNamespace(**(vars(self) | wrapped | extra))


def unit(rng: np.random.Generator, count: int, dim: int) -> Array:
    """``count`` random unit vectors of ``dim`` components, in float64."""
    a = rng.standard_normal((count, dim))
    unit: Array = a / np.linalg.norm(a, axis=-1, keepdims=True)
    return unit


def make_data(n: int, dtype: np.dtype[Any], seed: int = SEED) -> Data:
    """``n`` random items in ``dtype``: drawn in float64, then cast."""
    rng = np.random.default_rng(seed)

    def cast(a: Array) -> Array:
        return np.ascontiguousarray(a, dtype=dtype)

    p, q, axis = unit(rng, n, 4), unit(rng, n, 4), unit(rng, n, 3)
    angle = rng.uniform(-np.pi, np.pi, n)
    # quaternio, rowan and SciPy take the shorter arc; numpy-quaternion and quaternionic
    # interpolate the quaternions as given. With p·q > 0 both are the same arc. The nudge
    # towards p keeps every pair off p·q ≈ 0 (rotations 180° apart), where rounding picks
    # the arc: in float32, libraries computing in float64 would then differ by a sign.
    near = np.where(np.sum(p * q, axis=-1, keepdims=True) < 0, -q, q) + 1e-3 * p
    q_near = near / np.linalg.norm(near, axis=-1, keepdims=True)
    v = rng.standard_normal((n, 3))
    # A smooth path: each keyframe turned from the one before by up to a radian.
    k = max(2, min(KEYFRAMES, n // 10))
    steps = qn.from_rotvec(unit(rng, k - 1, 3) * rng.uniform(0, 1, (k - 1, 1)))
    keyframes = [unit(rng, 1, 4)[0]]
    for step in steps:
        keyframes.append(qn.mul(keyframes[-1], step))

    # The rigid motions draw from a generator of their own, so the fields above
    # stay what they were before they existed.
    rigid = np.random.default_rng([seed, 8])

    def motions(rotations: Array) -> Array:
        translations = rigid.standard_normal((*rotations.shape[:-1], 3))
        return qn.dual.from_rotation_translation(rotations, translations)

    # A vertex's bones move it alike (near rotations), as neighbouring bones of a skinned mesh.
    bone_rotations = qn.mul(q[:, None], qn.from_rotvec(0.3 * rigid.standard_normal((n, BONES, 3))))
    bones = motions(bone_rotations) * rigid.choice([-1.0, 1.0], (n, BONES, 1))
    bone_weights = rigid.uniform(0.05, 1, (n, BONES))
    dq_a, dq_b, dq1 = motions(p), motions(q), motions(unit(rigid, 1, 4)[0])
    return Data(
        n=n,
        p=cast(p),
        q=cast(q),
        q_raw=cast(rng.standard_normal((n, 4))),
        q_near=cast(q_near),
        q1=cast(unit(rng, 1, 4)[0]),
        v=cast(v),
        m=qn.to_matrix(cast(q)),  # the to_matrix row checks these against every peer
        axis=cast(axis),
        angle=cast(angle),
        rotvec=cast(axis * angle[:, None]),
        half_rotvec=cast(np.concatenate([np.zeros((n, 1)), axis * angle[:, None] / 2], axis=-1)),
        euler=qn.to_euler(cast(q), "ZYX"),
        t=SLERP_T,
        omega=cast(rng.standard_normal((n, 3))),
        dt=DT,
        keyframe_times=np.arange(k, dtype=np.float64),
        keyframes=cast(np.array(keyframes)),
        times=rng.uniform(0, k - 1, n),
        v_turned=cast(qn.rotate(unit(rng, 1, 4)[0], v) + 0.01 * rng.standard_normal((n, 3))),
        dq_a=cast(dq_a),
        dq_b=cast(dq_b),
        dq1=cast(dq1),
        bones=cast(bones),
        bone_weights=cast(bone_weights / bone_weights.sum(axis=-1, keepdims=True)),
    )
