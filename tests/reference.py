"""Independent references: the lecture's formulas written out in plain NumPy.

Nothing here calls quaternio. Each function is the textbook form, chosen for
being obviously right rather than fast or robust, so the tests can compare the
compiled kernels against it. Quaternions are (..., 4) scalar first.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import numpy.typing as npt

Array = npt.NDArray[Any]


# The multiplication table of the basis 1, i, j, k (row times column), as
# (sign, index) pairs, copied from the lecture: ij = k, jk = i, ki = j,
# ji = -k, kj = -i, ik = -j, i² = j² = k² = -1. e_m e_n = sign e_index.
BASIS_TABLE = {
    (0, 0): (1, 0), (0, 1): (1, 1), (0, 2): (1, 2), (0, 3): (1, 3),
    (1, 0): (1, 1), (1, 1): (-1, 0), (1, 2): (1, 3), (1, 3): (-1, 2),
    (2, 0): (1, 2), (2, 1): (-1, 3), (2, 2): (-1, 0), (2, 3): (1, 1),
    (3, 0): (1, 3), (3, 1): (1, 2), (3, 2): (-1, 1), (3, 3): (-1, 0),
}  # fmt: skip


def hamilton(p: npt.ArrayLike, q: npt.ArrayLike) -> Array:
    """p q = Σ p_m q_n (e_m e_n), summed over the sixteen products of the basis table.

    Written from the table rather than from the expanded formula, so that it
    shares no grouping of terms with the kernel.
    """
    p, q = np.broadcast_arrays(np.asarray(p, dtype=float), np.asarray(q, dtype=float))
    r = np.zeros(p.shape)
    for (m, n), (sign, index) in BASIS_TABLE.items():
        r[..., index] += sign * (p[..., m] * q[..., n])
    return r


def conjugate(q: npt.ArrayLike) -> Array:
    q = np.asarray(q, dtype=float)
    return q * np.array([1.0, -1.0, -1.0, -1.0])


def norm(q: npt.ArrayLike) -> Array:
    """‖q‖ by Python's math.hypot, which scales internally (no overflow or underflow)."""
    q = np.asarray(q, dtype=float)
    return np.apply_along_axis(lambda c: math.hypot(*c), -1, q)


def inverse(q: npt.ArrayLike) -> Array:
    """q⁻¹ = q̄ / ‖q‖²."""
    q = np.asarray(q, dtype=float)
    return conjugate(q) / np.sum(q * q, axis=-1, keepdims=True)


def pure(v: npt.ArrayLike) -> Array:
    """The pure quaternion (0, v)."""
    v = np.asarray(v, dtype=float)
    return np.concatenate([np.zeros((*v.shape[:-1], 1)), v], axis=-1)


def sandwich(q: npt.ArrayLike, v: npt.ArrayLike) -> Array:
    """v' = q v q⁻¹, as two Hamilton products, the vector part of the result."""
    return hamilton(hamilton(q, pure(v)), inverse(q))[..., 1:]


def rodrigues(v: npt.ArrayLike, axis: npt.ArrayLike, angle: npt.ArrayLike) -> Array:
    """v' = cos θ v + (1 − cos θ)(v·û)û + sin θ (û × v), the lecture's vector form."""
    v, axis = np.asarray(v, dtype=float), np.asarray(axis, dtype=float)
    theta = np.asarray(angle, dtype=float)[..., None]
    u = axis / np.linalg.norm(axis, axis=-1, keepdims=True)
    vu = np.sum(v * u, axis=-1, keepdims=True)
    return np.cos(theta) * v + (1 - np.cos(theta)) * vu * u + np.sin(theta) * np.cross(u, v)


def versor(axis: npt.ArrayLike, angle: npt.ArrayLike) -> Array:
    """q = cos(θ/2) + sin(θ/2) û."""
    axis = np.asarray(axis, dtype=float)
    half = np.asarray(angle, dtype=float)[..., None] / 2
    u = axis / np.linalg.norm(axis, axis=-1, keepdims=True)
    return np.concatenate([np.cos(half), np.sin(half) * u], axis=-1)


def homogeneous(q: npt.ArrayLike) -> Array:
    """The lecture's 4x4 H for the unit quaternion q / ‖q‖, entry by entry."""
    q = np.asarray(q, dtype=float)
    q0, q1, q2, q3 = np.moveaxis(q / norm(q)[..., None], -1, 0)
    zero, one = np.zeros_like(q0), np.ones_like(q0)
    rows = [
        [q0**2 + q1**2 - q2**2 - q3**2, 2 * (q1 * q2 - q0 * q3), 2 * (q1 * q3 + q0 * q2), zero],
        [2 * (q1 * q2 + q0 * q3), q0**2 - q1**2 + q2**2 - q3**2, 2 * (q2 * q3 - q0 * q1), zero],
        [2 * (q1 * q3 - q0 * q2), 2 * (q2 * q3 + q0 * q1), q0**2 - q1**2 - q2**2 + q3**2, zero],
        [zero, zero, zero, one],
    ]
    return np.stack([np.stack(row, axis=-1) for row in rows], axis=-2)


def same_rotation_distance(p: npt.ArrayLike, q: npt.ArrayLike) -> Array:
    """min(‖p − q‖, ‖p + q‖) of unit quaternions: 0 when they are the same rotation."""
    p, q = np.asarray(p, dtype=float), np.asarray(q, dtype=float)
    return np.minimum(np.linalg.norm(p - q, axis=-1), np.linalg.norm(p + q, axis=-1))


def scipy_rotation(q: npt.ArrayLike) -> Any:
    """SciPy's Rotation of the (..., 4) scalar-first quaternions q, flattened to a 1-D
    stack (SciPy before 1.17 has no other); SciPy orders them scalar last."""
    from scipy.spatial.transform import Rotation

    q = np.asarray(q, dtype=float)
    return Rotation.from_quat(np.roll(q, -1, axis=-1).reshape(-1, 4))
