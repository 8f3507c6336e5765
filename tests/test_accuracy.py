"""Accuracy in ULPs against the mpmath oracle, for every public function, float64 and float32.

Each case draws seeded random input (several magnitudes, down to 1e±300 in
float64 and 1e±30 in float32 where the function promises no overflow there,
small angles where trigonometry is involved), evaluates the public function on
the batch and the oracle (tests/oracle.py) on every item, and bounds the worst
error in ULPs. The oracle is the mathematics, not the kernels' order of
operations, so a correct rewrite of a kernel (FMA, SIMD, another grouping of
terms) keeps these tests passing as long as it stays within the bounds.

Three ways of counting ULPs (see oracle.ulp_error):

* ``largest``: ULPs of the result's largest component. For results whose
  components cancel (a product, a rotation, a matrix entry such as
  w² + x² − y² − z²) a small error relative to the whole result is all that can
  be promised.
* ``each``: ULPs of every component's own magnitude, for results that are
  products of accurately computed factors (q_i / ‖q‖, sin(θ/2) û_i, θ û_i):
  every component, however small, keeps its relative accuracy.
* ``of=π``: ULPs of π, an absolute error, for angles: Euler angles are sums
  and differences of polar angles of up to π, so a small one is only as
  accurate as π is.

The bounds were set from the worst error measured on these samples and on
100 times as many (``python tests/test_accuracy.py 16000`` prints both), with
modest headroom. Measured worst cases (x86-64 Linux, GCC, the default release build):

    function                  float64 160 / 16000   float32 160 / 16000   bound
    mul                         1.61 /  2.34          1.58 /  2.37        3
    canonical, conj,            0                     0                   0
    from_xyzw, to_xyzw
    norm                        1.22 /  1.53          1.00 /  1.49        2
    normalize                   2.56 /  2.81          2.54 /  2.50        3.5
    inv                         2.59 /  3.91          2.13 /  3.47        5
    rotate                      2.76 /  4.38          3.03 /  4.53        6
    rodrigues                   2.70 /  5.71          0.49 /  0.50        7.5 (float32: 1)
    slerp, t in [0, 1]          2.61 /  4.37          3.22 /  4.99        6
    slerp, extrapolating        5.37 /  7.32          6.38 /  5.50        9
    from_axis_angle             2.17 /  3.01          2.27 /  3.08        4
    to_axis_angle               2.06 /  2.59          1.83 /  2.73        3.5
    from_rotvec                 2.19 /  2.69          1.88 /  2.44        3.5
    from_rotvec, vector part    2.02 /  2.28          1.61 /  2.45        3.5
    to_rotvec                   2.48 /  3.06          2.13 /  2.90        4
    to_matrix                   3.20 /  4.56          3.05 /  4.32        6
    to_homogeneous (block)      3.22 /  4.30          3.28 /  4.49        6
    from_matrix                 1.73 /  2.41          1.87 /  2.24        3.5
    from_matrix, other          1.71 /  2.81          2.06 /  2.59        4
    matrices (nearest rotation)
    from_euler                  1.99 /  2.34*         1.77 /  2.63*       3.5
    from_davenport              3.06 /  3.46*         2.97 /  2.28*       4.5
    to_euler (ULPs of π)        1.47 /  2.58*         1.34 /  1.66*       4
    to_euler proper             1.02 /  1.05*         1.02 /  1.26*       3.5
    to_davenport                2.30 /  3.12*         2.04 /  3.13*       4.5
    exp                         1.93 /  2.55          1.61 /  2.87        4
    exp, vector part            2.33 /  2.85          2.01 /  2.63        4
    log                         1.94 /  2.87          1.93 /  2.81        3.5
    log, vector part            1.75 /  3.33          2.32 /  3.44        4
    power, |t| ≤ 1              1.95 /  4.46          2.50 /  4.09        6
    power, |t| ≤ 8              11.54 / 25.02         13.60 / 30.60       36
    from_mrp                    2.41 /  3.12          2.63 /  2.85        4
    from_mrp, vector part       3.89 /  4.42          3.15 /  4.80        5.5
    to_mrp                      1.91 /  2.80          1.99 /  2.87        3.5
    from_two_vectors            2.43 /  4.91          2.70 /  4.99        7
    look_at                     2.10 /  2.56          1.80 /  2.78        4
    angle                       1.25 /  2.00          1.42 /  2.01        3
    angle_between               1.94 /  4.09          2.27 /  3.54        6
    approx_equal                0                     0                   0
    nlerp                       2.03 /  2.46**        2.13 /  2.30**      4
    squad                       2.89 /  3.94**        3.19 /  4.16**      6
    squad_control_points        2.59 /  3.02**        2.75 /  3.12**      4.5
    integrate                   2.10 /  3.87**        2.31 /  4.03**      6
    integrate, world frame      1.88 /  2.79**        2.95 /  2.91**      5
    angular_velocity            2.27 /  3.14**        2.37 /  3.71**      5
    angular_velocity, world     2.80 /  3.16**        3.24 /  4.31**      6
    reduce                      1.08 /  2.25          1.87 /  3.83        5
    mean                        2.43 /  4.14**        0.50 /  0.50**      6 (f32: 1)
    align_vectors               3.63 /  5.95**        0.50 /  0.50**      8 (f32: 1)
    align_vectors rssd          19.66 / 67.84**       0.49 /  0.50**      100 (f32: 1)
    dual.from_rotation_translation
      real part                 1.73 /  2.58****       1.63 /  2.71****     3.5
      dual part                 2.91 /  3.12****       2.41 /  2.69****     4
    dual.to_rotation_translation
      rotation                  2.10 /  2.60****       1.98 /  2.30****     3.5
      translation               3.00 /  3.62****       2.73 /  4.01****     5
    dual.mul, real part         1.44 /  2.25****       1.38 /  1.74****     3
    dual.mul, dual part         2.00 /  2.25****       1.77 /  2.96****     4
      (ULPs of its terms' size)
    dual.conj                   0                     0                   0
    dual.inv, real part         2.86 /  2.97****       1.79 /  3.41****     5
    dual.inv, dual part         5.38 /  6.00****       3.80 /  8.00****     10
    dual.normalize, real part   2.08 /  2.43****       1.59 /  2.59****     3.5
    dual.normalize, dual part   3.92 /  5.04****       2.71 /  5.38****     7
    dual.transform              13.65 / 12.58****      3.19 / 11.23****     16
    dual.to_homogeneous
      block                     2.84 /  4.07****       3.86 /  4.12****     6
      translation               3.10 /  3.45****       2.01 /  4.42****     6
    dual.from_homogeneous
      real part                 1.71 /  2.70****       1.88 /  2.31****     3.5
      dual part                 2.13 /  2.98****       3.04 /  2.96****     4
    dual.to_exp_coords          4.41 /  6.78*         4.67 /  5.66*       9
    dual.to_exp_coords rho      5.19 /  6.34*         3.79 /  6.74*       9
    dual.from_exp_coords        2.99 /  6.24          3.48 /  8.09**      8 (f32: 10)
    dual.to_screw (axis, angle) 1.40 /  1.85*         1.25 /  2.34*       3.5
    dual.to_screw pitch,        1.00 /  2.50*         2.09 /  2.02*       4
    moment (ULPs of ‖t‖ (1 + cot(θ/2)))
    dual.from_screw             2.23 /  2.66**        2.04 /  2.69**      4
    dual.sclerp (ULPs of        1.50 /  2.50***       2.02 /  1.85***     4
    max(1, ‖t_a‖, ‖t_b‖))
    dual.sclerp extrapolating   2.50 /  4.00***       2.13 /  3.04***     6
    dual.blend                  2.05 /  2.26**        2.10 /  2.39**      3.5
    dual.blend dual part        2.66 /  3.49**        3.00 /  3.49**      5
    dual.mean                   4.11 /  3.92**        0.50 /  0.50**      6 (f32: 1)
    dual.mean dual part         4.10 /  5.00**        0.50 /  0.50**      7 (f32: 1)

(* on 3000 samples, not 16000; ** on 2000; *** on 1500. The estimation kernels compute in
double for float32 input too, so their float32 results are correctly rounded
but for the rare double rounding: bound 1. **** on 5000 samples. A dual
quaternion's real and dual parts, whose sizes are unrelated, are measured
apart.)
"""

from __future__ import annotations

import sys
import zlib
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import mpmath
import numpy as np
import oracle
import pytest
import registry
from reference import hamilton

import quaternio as qn

F64, F32 = np.dtype(np.float64), np.dtype(np.float32)
SAMPLES = 160  # per function and dtype: mpmath is slow

# The decimal exponent range a function promises to handle without overflow.
WIDE = {F64: 300, F32: 30}


# ---------------------------------------------------------------- random input


def scales(rng: np.random.Generator, n: int, dtype: np.dtype[Any], wide: bool) -> np.ndarray:
    """One scale per item: 1 for half of them and, if ``wide``, 10^e with e spread
    evenly over the whole promised range (its ends included) for the other half."""
    s = np.ones(n)
    if wide:
        e = WIDE[dtype]
        s[n // 2 :] = 10.0 ** np.linspace(-e, e, n - n // 2)
    rng.shuffle(s)
    return s


def components(rng: np.random.Generator, shape: tuple[int, ...], scale: np.ndarray) -> np.ndarray:
    """Random signs and magnitudes spread over 10^-4 .. 10 (components of very
    different sizes within one item), times the item's scale."""
    magnitude = 10.0 ** rng.uniform(-4, 1, size=shape)
    sign = rng.choice([-1.0, 1.0], size=shape)
    return sign * magnitude * scale.reshape(scale.shape + (1,) * (len(shape) - 1))


def quaternions(rng, n, dtype, wide=True):
    return components(rng, (n, 4), scales(rng, n, dtype, wide)).astype(dtype)


def leading_zeros(rng, n, dtype):
    """quaternions() with w, or w and x, or w, x and y zeroed (±0) in a quarter each."""
    q = quaternions(rng, n, dtype)
    zeros = rng.integers(0, 4, n)
    signs = rng.choice(np.array([0.0, -0.0], dtype=dtype), (n, 4))
    for k in (1, 2, 3):
        q[zeros >= k, k - 1] = signs[zeros >= k, k - 1]
    return q


def vectors(rng, n, dtype, wide=True):
    return components(rng, (n, 3), scales(rng, n, dtype, wide)).astype(dtype)


def rotation_quaternions(rng, n, dtype):
    """A third as quaternions(); a third near the identity, ‖u‖ / |w| from 10^-1
    down to 10^-290 (float32 10^-25), and a third near half-turns, |w| / ‖u‖ as small."""
    q = quaternions(rng, n, dtype).astype(F64)
    third = n // 3
    e = {F64: 290, F32: 25}[np.dtype(dtype)]
    ratio = 10.0 ** -rng.uniform(1, e, (2 * third, 1))
    scale = 10.0 ** rng.uniform(-5, 5, (2 * third, 1))
    q[: 2 * third] = components(rng, (2 * third, 4), scale[:, 0])
    q[:third, 1:] *= ratio[:third]
    q[third : 2 * third, :1] *= ratio[third:]
    return q.astype(dtype)


def angles(rng, n, dtype):
    """A third ordinary angles in (−4π, 4π), a third tiny ones (10^-300 .. 10^-1 in
    float64, 10^-30 .. 10^-1 in float32, either sign), a third within 10^-3 of ±π."""
    a = rng.uniform(-4 * np.pi, 4 * np.pi, n)
    third = n // 3
    e = WIDE[np.dtype(dtype)]
    a[:third] = rng.choice([-1, 1], third) * 10.0 ** rng.uniform(-e, -1, third)
    a[third : 2 * third] = rng.choice([-np.pi, np.pi], third) + rng.uniform(-1e-3, 1e-3, third)
    return a.astype(dtype)


def rotations(rng, n, dtype):
    """Unit quaternions: uniformly random, near the identity and near half-turns."""
    q = rng.normal(size=(n, 4))
    third = n // 3
    q[:third, 0] = 10.0 ** rng.uniform(1, 8, third)  # small angles
    q[third : 2 * third, 0] *= 10.0 ** rng.uniform(-8, -1, third)  # angles near π
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def sample_mul(rng, n, dtype):
    # A product is not rescaled: the scales 10^a of p and 10^b of q are drawn
    # with |a|, |b| and |a + b| within the range, so every product of components
    # is a normal number.
    e = {F64: 290, F32: 28}[dtype]
    a = rng.uniform(-e, e, n)
    b = rng.uniform(np.maximum(-e, -e - a), np.minimum(e, e - a))
    return (
        components(rng, (n, 4), 10.0**a).astype(dtype),
        components(rng, (n, 4), 10.0**b).astype(dtype),
    )


def sample_rodrigues(rng, n, dtype):
    return vectors(rng, n, dtype), vectors(rng, n, dtype), angles(rng, n, dtype)


def directions(q):
    """q / ‖q‖ in float64 NumPy, scaled by the largest component first (no underflow)."""
    q = q.astype(F64)
    q = q / np.abs(q).max(axis=-1, keepdims=True)
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def sample_slerp(rng, n, dtype, extrapolate=False):
    """t in [0, 1], or with ``extrapolate`` in [−1/2, 0) and (1, 3/2]; a quarter of
    the q nearly equal to p (a rotation of 10^-7 .. 10^-2 after it, float32 10^-3 ..)."""
    p = quaternions(rng, n, dtype)
    q = quaternions(rng, n, dtype)
    near = n // 4
    small = 10.0 ** rng.uniform(-7 if dtype == F64 else -3, -2, near)
    d = versors(rng.normal(size=(near, 3)), small)
    q[:near] = (hamilton(p[:near], d) * rng.uniform(0.5, 2, (near, 1))).astype(dtype)
    t = rng.uniform(0, 1, n)
    if extrapolate:
        t = np.where(t < 0.5, -t, 0.5 + t)
    # Where p̂ · q̂ is within rounding of 0 (a half-turn apart) the input does
    # not determine the shorter arc; keep away from it.
    keep = np.abs(np.sum(directions(p) * directions(q), axis=-1)) > 1e-3
    return p[keep], q[keep], t[keep].astype(dtype)


def versors(axis, angle):
    """(cos θ/2, sin θ/2 û) in float64 NumPy, only to build input."""
    u = axis / np.linalg.norm(axis, axis=-1, keepdims=True)
    return np.concatenate([np.cos(angle / 2)[:, None], np.sin(angle / 2)[:, None] * u], -1)


def sample_from_rotvec(rng, n, dtype):
    """Rotation vectors of length in (0, π] (a third tiny: from 10^-300, float32 10^-30).

    Beyond π the rounding of θ = ‖r‖ alone, up to θ/2 ULPs of θ in cos θ/2 and
    sin θ/2, grows with θ; the principal range is what a bound can speak for.
    """
    axis = vectors(rng, n, dtype, wide=False).astype(F64)
    length = rng.uniform(0, np.pi, n)
    third = n // 3
    length[:third] = 10.0 ** rng.uniform(-WIDE[dtype], -1, third)
    return ((axis / np.linalg.norm(axis, axis=-1, keepdims=True)) * length[:, None]).astype(dtype)


def sample_other_matrices(rng, n, dtype):
    """Matrices that are not rotations, det > 0: a third rotations with noise of
    10^-10 .. 10^-3 (float32 10^-4 .. 10^-2, beyond the tolerance), a third
    scaled rotations (from 10^-300 to 10^300, float32 10^±30), a third sheared
    (singular values in [1/2, 2]), at the scales of scales()."""
    r = np.stack(
        [np.array(oracle.rounded(oracle.to_matrix(q), F64)) for q in rotations(rng, n, F64)]
    )
    third = n // 3
    low = -10 if dtype == F64 else -4
    noise = 10.0 ** rng.uniform(low, -3 if dtype == F64 else -2, (third, 1, 1))
    r[:third] += noise * rng.normal(size=(third, 3, 3))
    e = WIDE[dtype]
    r[third : 2 * third] *= 10.0 ** rng.uniform(-e, e, (third, 1, 1))
    rest = n - 2 * third
    u, _, vt = np.linalg.svd(rng.normal(size=(rest, 3, 3)))
    u *= np.sign(np.linalg.det(u))[:, None, None]
    vt *= np.sign(np.linalg.det(vt))[:, None, None]
    r[2 * third :] = u @ (rng.uniform(0.5, 2, (rest, 3, 1)) * vt)
    r[:third] *= scales(rng, third, dtype, True)[:, None, None]
    r[2 * third :] *= scales(rng, rest, dtype, True)[:, None, None]
    return r.astype(dtype)


def sample_matrices(rng, n, dtype):
    """Rotation matrices correctly rounded from the oracle's matrix of a float64
    unit quaternion: orthogonal to rounding, at every angle (near 0 and π too)."""
    q = rotations(rng, n, dtype)
    return np.stack([oracle.rounded(oracle.to_matrix(item), dtype) for item in q])


# ---------------------------------------------------------------- the cases


@dataclass(frozen=True)
class Case:
    name: str
    sample: Callable[[np.random.Generator, int, np.dtype[Any]], tuple[np.ndarray, ...]]
    call: Callable[..., np.ndarray]  # the public function on the batch
    exact: Callable[..., Any]  # the oracle on one item
    each: bool  # ULPs of every component (else of the largest one)
    bound: dict[np.dtype[Any], float]
    why: str
    of: float | None = None  # ULPs of this value (absolute errors), for angles: π


def sample_euler_rotations(rng, n, dtype, seq):
    """Rotations by uniformly random angles about ``seq``, of random norm, the second
    angle at least 1/4 from gimbal lock: within δ of it the first and third
    angles' condition number grows as 1/sin δ, which no fixed bound covers (the
    agreement with SciPy near the lock is tested in test_euler.py)."""
    low, high = (0.0, np.pi) if seq[0].lower() == seq[2].lower() else (-np.pi / 2, np.pi / 2)
    a = rng.uniform(-np.pi, np.pi, (n, 3))
    a[:, 1] = rng.uniform(low + 0.25, high - 0.25, n)
    norms = 10.0 ** rng.uniform(-3, 3, (n, 1))
    return ((qn.from_euler(seq, a) * norms).astype(dtype),)


def sample_frames(rng, n, dtype, count=3):
    """``count`` perpendicular unit axes, the rows of a rotation matrix, not unit after
    a random scaling."""
    frames = np.stack(
        [oracle.rounded(oracle.to_matrix(item), F64) for item in rotations(rng, n, dtype)]
    )
    return (frames[:, :count] * rng.uniform(0.5, 2, (n, count, 1))).astype(dtype)


def sample_from_davenport(rng, n, dtype):
    count = rng.integers(1, 4)
    return sample_frames(rng, n, dtype, count), rng.uniform(
        -2 * np.pi, 2 * np.pi, (n, count)
    ).astype(dtype)


def sample_to_davenport(rng, n, dtype):
    axes = sample_frames(rng, n, dtype)
    q = rotations(rng, n, dtype)
    second = qn.to_davenport(q, axes, "e")[:, 1]
    keep = np.abs(np.abs(second) - np.pi / 2) > 0.25  # away from gimbal lock
    return q[keep].astype(dtype), axes[keep]


_ZYX = np.eye(3)[[2, 1, 0]]
_ZXZ = np.eye(3)[[2, 0, 2]]


def _axis_angle(q):
    axis, angle = qn.to_axis_angle(q)
    return np.concatenate([axis, angle[..., None]], axis=-1)


def _exact_axis_angle(q):
    axis, angle = oracle.to_axis_angle(q)
    return [*axis, angle]


def _homogeneous_block(q, t):
    return qn.to_homogeneous(q, t)[..., :3, :3]


def _exact_homogeneous_block(q, t):
    return [row[:3] for row in oracle.to_homogeneous(q, t)[:3]]


CASES = [
    Case(
        "mul",
        sample_mul,
        qn.mul,
        oracle.mul,
        False,
        {F64: 3, F32: 3},
        "four products summed per component; each term is at most ‖p‖‖q‖ and the "
        "largest component at least ‖pq‖/2 = ‖p‖‖q‖/2, so a few roundings of that size",
    ),
    Case(
        "canonical",
        lambda rng, n, d: (leading_zeros(rng, n, d),),
        qn.canonical,
        oracle.canonical,
        True,
        {F64: 0, F32: 0},
        "a choice of sign is exact",
    ),
    Case(
        "conj",
        lambda rng, n, d: (quaternions(rng, n, d),),
        qn.conj,
        oracle.conj,
        True,
        {F64: 0, F32: 0},
        "negation is exact",
    ),
    Case(
        "norm",
        lambda rng, n, d: (quaternions(rng, n, d),),
        qn.norm,
        oracle.norm,
        True,
        {F64: 2, F32: 2},
        "a sum of four squares (positive terms, no cancellation: a relative error "
        "of a few ε, halved by the square root), the root's rounding, and an exact "
        "power-of-two rescaling",
    ),
    Case(
        "normalize",
        lambda rng, n, d: (quaternions(rng, n, d),),
        qn.normalize,
        oracle.normalize,
        True,
        {F64: 3.5, F32: 3.5},
        "the norm's error plus one reciprocal and one product per component",
    ),
    Case(
        "inv",
        lambda rng, n, d: (quaternions(rng, n, d),),
        qn.inv,
        oracle.inv,
        True,
        {F64: 5, F32: 5},
        "a sum of four squares (up to ~2 ULPs), one reciprocal and one product "
        "per component; the rescaling is by an exact power of two",
    ),
    Case(
        "rotate",
        lambda rng, n, d: (quaternions(rng, n, d), vectors(rng, n, d)),
        qn.rotate,
        oracle.rotate,
        False,
        {F64: 6, F32: 6},
        "R(q) v: each entry of R is a sum of squares or products over ‖q‖² to a "
        "few roundings of 1 (as to_matrix), and each component a dot product of a "
        "row with v, three more roundings of terms up to ‖v‖; the largest "
        "component is at least ‖v‖/√3",
    ),
    Case(
        "rodrigues",
        sample_rodrigues,
        qn.rodrigues,
        oracle.rodrigues,
        False,
        {F64: 7.5, F32: 1},
        "the matrix cos θ I + sin θ [û]× + (1 − cos θ) û ûᵀ, each entry a few "
        "roundings of 1 (sin θ/2 and cos θ/2, ‖axis‖²), times v: three terms up to ‖v‖; "
        "float32 is computed in float64 and rounded once",
    ),
    Case(
        "slerp",
        sample_slerp,
        qn.slerp,
        oracle.slerp,
        False,
        {F64: 6, F32: 6},
        "two normalizations, the angle Ω from atan2, two sine ratios (1 − t rounded "
        "once) and a sum of two unit vectors with weights in [0, 1]",
    ),
    Case(
        "slerp extrapolating",
        lambda rng, n, d: sample_slerp(rng, n, d, extrapolate=True),
        qn.slerp,
        oracle.slerp,
        False,
        {F64: 9, F32: 9},
        "as slerp, but for t in [−1/2, 0) or (1, 3/2] the weights reach 3/2 and −1/2 "
        "and amplify the normalizations' rounding",
    ),
    Case(
        "from_axis_angle",
        lambda rng, n, d: (vectors(rng, n, d), angles(rng, n, d)),
        qn.from_axis_angle,
        oracle.from_axis_angle,
        True,
        {F64: 4, F32: 4},
        "cos θ/2 and sin θ/2 of an exact θ/2 (correctly rounded or nearly, even "
        "near zeros of cos and sin) times the unit axis: every component keeps its "
        "relative accuracy, tiny angles included",
    ),
    Case(
        "to_axis_angle",
        lambda rng, n, d: (rotation_quaternions(rng, n, d),),
        _axis_angle,
        _exact_axis_angle,
        True,
        {F64: 3.5, F32: 3.5},
        "axis u / ‖u‖ per component; angle 2 atan2(‖u‖, |w|), whose relative "
        "condition number is at most 1, so near 0 and π alike (results: 3 axis "
        "components, then the angle)",
    ),
    Case(
        "from_rotvec",
        lambda rng, n, d: (sample_from_rotvec(rng, n, d),),
        qn.from_rotvec,
        oracle.from_rotvec,
        False,
        {F64: 3.5, F32: 3.5},
        "θ = ‖r‖ (rounded, up to ~1.5 ULPs of θ) moves cos θ/2 and sin θ/2 by up "
        "to θ/2 ULPs of θ: a few ULPs of 1 for θ ≤ π",
    ),
    Case(
        "from_rotvec vector part",
        lambda rng, n, d: (sample_from_rotvec(rng, n, d),),
        lambda r: qn.from_rotvec(r)[..., 1:],
        lambda r: oracle.from_rotvec(r)[1:],
        True,
        {F64: 3.5, F32: 3.5},
        "sin(θ/2) r / θ per component: for θ ≤ π the rounding of θ changes "
        "sin(θ/2)/θ by at most its own relative size, so every component, tiny "
        "rotations included, keeps a few ULPs",
    ),
    Case(
        "to_rotvec",
        lambda rng, n, d: (rotation_quaternions(rng, n, d),),
        qn.to_rotvec,
        oracle.to_rotvec,
        True,
        {F64: 4, F32: 4},
        "the axis and angle of to_axis_angle multiplied: their errors add, plus one rounding",
    ),
    Case(
        "to_matrix",
        lambda rng, n, d: (quaternions(rng, n, d),),
        qn.to_matrix,
        oracle.to_matrix,
        False,
        {F64: 6, F32: 6},
        "sums of up to four rounded products (the diagonal w² + x² − y² − z² "
        "cancels), times a rounded 1/‖q‖²; entries are at most 1 and the "
        "largest at least 1/√3",
    ),
    Case(
        "to_homogeneous",
        lambda rng, n, d: (quaternions(rng, n, d), vectors(rng, n, d)),
        _homogeneous_block,
        _exact_homogeneous_block,
        False,
        {F64: 6, F32: 6},
        "the rotation block, as to_matrix (the translation and the last row are "
        "copied, checked exactly in test_conversions.py)",
    ),
    Case(
        "from_matrix",
        lambda rng, n, d: (sample_matrices(rng, n, d),),
        qn.from_matrix,
        oracle.from_matrix,
        False,
        {F64: 3.5, F32: 3.5},
        "Shepperd's largest divisor is at least 1/2 of its largest possible value, "
        "so the matrix's own rounding (it is orthogonal only to rounding) is not "
        "amplified; against the quaternion of the nearest rotation",
    ),
    Case(
        "from_matrix of other matrices",
        lambda rng, n, d: (sample_other_matrices(rng, n, d),),
        qn.from_matrix,
        oracle.from_matrix,
        False,
        {F64: 4, F32: 4},
        "the nearest rotation: Newton's polar iteration converges to rounding "
        "(its error is that of the polar factor, whose condition number is at "
        "most 2 here), then Shepperd's formula on it",
    ),
    Case(
        "from_euler",
        lambda rng, n, d: (rng.uniform(-2 * np.pi, 2 * np.pi, (n, 3)).astype(d),),
        lambda a: qn.from_euler("ZYX", a),
        lambda a: oracle.from_davenport(_ZYX, False, a),
        False,
        {F64: 3.5, F32: 3.5},
        "three versors of cos and sin of exact half angles, multiplied: two "
        "Hamilton products of unit quaternions, whose components are at most 1",
    ),
    Case(
        "from_davenport",
        sample_from_davenport,
        lambda axes, a: qn.from_davenport(axes, "extrinsic", a),
        lambda axes, a: oracle.from_davenport(axes, True, a),
        False,
        {F64: 4.5, F32: 4.5},
        "as from_euler, with each axis normalized first (one rounded reciprocal of a "
        "norm per axis)",
    ),
    Case(
        "to_euler",
        lambda rng, n, d: sample_euler_rotations(rng, n, d, "xyz"),
        lambda q: qn.to_euler(q, "xyz"),
        lambda q: oracle.to_davenport(q, np.eye(3), True),
        False,
        {F64: 4, F32: 4},
        "atan2 of components of one product of q with a rotation by π/4: a few "
        "roundings of the largest angle; at 10^-3 from gimbal lock the outer angles' "
        "condition number is about 10^3 relative to that angle, which the bound "
        "does not cover, so that case is its own",
        of=np.pi,
    ),
    Case(
        "to_euler proper",
        lambda rng, n, d: sample_euler_rotations(rng, n, d, "ZXZ"),
        lambda q: qn.to_euler(q, "ZXZ"),
        lambda q: oracle.to_davenport(q, _ZXZ, False),
        False,
        {F64: 3.5, F32: 3.5},
        "as to_euler; for a proper Euler sequence λ = 0 and no product is needed",
        of=np.pi,
    ),
    Case(
        "to_davenport",
        sample_to_davenport,
        lambda q, axes: qn.to_davenport(q, axes, "extrinsic"),
        lambda q, axes: oracle.to_davenport(q, axes, True),
        False,
        {F64: 4.5, F32: 4.5},
        "as to_euler, with the axes normalized and λ = atan2(n3·(n1×n2), n3·n1) "
        "rounded: a few more roundings of the angles",
        of=np.pi,
    ),
    Case(
        "from_xyzw",
        lambda rng, n, d: (quaternions(rng, n, d),),
        qn.from_xyzw,
        oracle.from_xyzw,
        True,
        {F64: 0, F32: 0},
        "a permutation is exact",
    ),
    Case(
        "to_xyzw",
        lambda rng, n, d: (quaternions(rng, n, d),),
        qn.to_xyzw,
        oracle.to_xyzw,
        True,
        {F64: 0, F32: 0},
        "a permutation is exact",
    ),
]


# ---------------------------------------------------------------- exp, log, power, MRPs


def sample_exp(rng, n, dtype, longest=np.pi):
    """w in [−20, 20] and a vector part of length in (0, ``longest``], a third
    tiny (from 10^-300, float32 10^-30, with w in [−1, 1] so that no component
    of the result is subnormal)."""
    u = vectors(rng, n, dtype, wide=False).astype(F64)
    length = rng.uniform(0, longest, n)
    w = rng.uniform(-20, 20, n)
    third = n // 3
    length[:third] = 10.0 ** rng.uniform(-WIDE[dtype], -1, third)
    w[:third] = rng.uniform(-1, 1, third)
    u *= (length / np.linalg.norm(u, axis=-1))[:, None]
    return (np.concatenate([w[:, None], u], axis=-1).astype(dtype),)


def sample_log(rng, n, dtype):
    """A third quaternions() (1e±300), a third unit quaternions (near the identity
    and half-turns too), a third off the unit sphere by 10^-15 .. 10^-1 (float32
    10^-7 ..), where ln ‖q‖ is small."""
    q = quaternions(rng, n, dtype).astype(F64)
    third = n // 3
    q[:third] = rotations(rng, third, dtype)
    e = {F64: 15, F32: 7}[dtype]
    off = 1 + rng.choice([-1, 1], third) * 10.0 ** -rng.uniform(1, e, third)
    q[third : 2 * third] = rotations(rng, third, dtype) * off[:, None]
    return (q.astype(dtype),)


def sample_power(rng, n, dtype, largest_t=1.0):
    """t in [−largest_t, largest_t]; a third unit quaternions, the rest of norm
    10^±(300 / max(1, |t|)) (float32 10^±36 ..), so that ‖q‖ᵗ stays normal."""
    t = rng.uniform(-largest_t, largest_t, n)
    e = {F64: 300, F32: 36}[dtype] / np.maximum(1, np.abs(t))
    q = directions(components(rng, (n, 4), np.ones(n))) * 10.0 ** (
        rng.uniform(-1, 1, (n, 1)) * e[:, None]
    )
    third = n // 3
    q[:third] = rotations(rng, third, dtype)
    return q.astype(dtype), t.astype(dtype)


CASES += [
    Case(
        "exp",
        sample_exp,
        qn.exp,
        oracle.exp,
        False,
        {F64: 4, F32: 4},
        "e^w (correctly rounded or nearly) times cos a and sin(a)/a u, with a = ‖u‖ "
        "as hi + lo and the first-order correction in lo (the rounding of a alone "
        "would move cos a by up to a ULPs of 1)",
    ),
    Case(
        "exp vector part",
        lambda rng, n, d: sample_exp(rng, n, d, longest=np.pi / 2),
        lambda q: qn.exp(q)[..., 1:],
        lambda q: oracle.exp(q)[1:],
        True,
        {F64: 4, F32: 4},
        "e^w (sin a / a) u_i per component: for a ≤ π/2 the rounding of a changes "
        "sin(a)/a by at most its own relative size (|a cot a − 1| ≤ 1), and u_i is "
        "exact, so tiny vector parts keep every digit",
    ),
    Case(
        "log",
        sample_log,
        qn.log,
        oracle.log,
        False,
        {F64: 3.5, F32: 3.5},
        "ln ‖q‖ to a few ε absolute (½ log1p(‖q‖² − 1) near the unit sphere, so it "
        "is small only where the rest is), θ = atan2(‖u‖, w) (relative condition "
        "at most 1) times the unit u/‖u‖",
    ),
    Case(
        "log vector part",
        sample_log,
        lambda q: qn.log(q)[..., 1:],
        lambda q: oracle.log(q)[1:],
        True,
        {F64: 4, F32: 4},
        "θ u_i/‖u‖ per component: the angle and the unit vector, each a few ULPs",
    ),
    Case(
        "power",
        sample_power,
        qn.power,
        oracle.power,
        False,
        {F64: 6, F32: 6},
        "‖q‖ᵗ from pow of the rescaled ‖q‖² (its rounding raised to t/2), times "
        "cos tθ and sin tθ n, |tθ| ≤ π: tθ rounds by a few ULPs of itself",
    ),
    Case(
        "power wide exponents",
        lambda rng, n, d: sample_power(rng, n, d, largest_t=8.0),
        qn.power,
        oracle.power,
        False,
        {F64: 36, F32: 36},
        "as power, but for |t| ≤ 8 the angle tθ reaches 8π and its rounding (a few "
        "ULPs of tθ) grows with it, as in from_rotvec beyond π",
    ),
    Case(
        "from_mrp",
        lambda rng, n, d: (vectors(rng, n, d),),
        qn.from_mrp,
        oracle.from_mrp,
        False,
        {F64: 4, F32: 4},
        "(1 − g²)/(1 + g²) and 2g/(1 + g²) for g = min(‖p‖, 1/‖p‖) ≤ 1: no "
        "cancellation but in 1 − g², whose error is small against the vector part "
        "near ‖p‖ = 1",
    ),
    Case(
        "from_mrp vector part",
        lambda rng, n, d: (vectors(rng, n, d),),
        lambda p: qn.from_mrp(p)[..., 1:],
        lambda p: oracle.from_mrp(p)[1:],
        True,
        {F64: 5.5, F32: 5.5},
        "2p/(1 + ‖p‖²) per component (for ‖p‖ > 1 in 1/‖p‖): products and "
        "quotients of positive terms",
    ),
    Case(
        "to_mrp",
        lambda rng, n, d: (rotation_quaternions(rng, n, d),),
        qn.to_mrp,
        oracle.to_mrp,
        True,
        {F64: 3.5, F32: 3.5},
        "u_i / (‖q‖ + |w|): a norm (up to ~1.5 ULPs) plus a non-negative term, and "
        "one quotient per component",
    ),
]
# ---------------------------------------------------------------- rotations from vectors, angles


def _unit_rows(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def sample_two_vectors(rng, n, dtype):
    """a and b of independent magnitudes (10^±300, float32 10^±30): a third unrelated,
    a third nearly antiparallel (b = −a turned by 10^-1 .. 10^-13), a third nearly
    parallel (turned as little), and a few exactly antiparallel and parallel."""
    a = vectors(rng, n, dtype)
    ua = directions(a)
    ub = directions(vectors(rng, n, dtype, wide=False))
    third = n // 3
    turn = _unit_rows(np.cross(ua, rng.normal(size=(n, 3)))) * 10.0 ** -rng.uniform(1, 13, (n, 1))
    ub[:third] = -ua[:third] + turn[:third]
    ub[third : 2 * third] = ua[third : 2 * third] + turn[third : 2 * third]
    b = (ub * scales(rng, n, dtype, True)[:, None]).astype(dtype)
    b[:4] = -a[:4] * dtype.type(4)  # exactly antiparallel (a power of two keeps it exact)
    b[third : third + 4] = a[third : third + 4] / dtype.type(8)  # exactly parallel
    return a, b


def sample_look_at(rng, n, dtype):
    """forward and up of any magnitudes, at least ~6° apart (the roll's condition
    number is 1 / sin of that angle); body axes: OpenGL's in half, the +z convention in
    a quarter, any pair at least ~6° apart in a quarter; away from half-turns, where the
    sign of the quaternion is not determined by w >= 0."""
    k = 4 * n
    forward, up = vectors(rng, k, dtype), vectors(rng, k, dtype)
    fa = np.tile(np.array([0.0, 0.0, -1.0]), (k, 1))
    ua = np.tile(np.array([0.0, 1.0, 0.0]), (k, 1))
    quarter = k // 4
    fa[:quarter], ua[:quarter] = [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]
    fa[quarter : 2 * quarter] = rng.normal(size=(quarter, 3))
    ua[quarter : 2 * quarter] = rng.normal(size=(quarter, 3))
    fa, ua = fa.astype(dtype), ua.astype(dtype)

    def frame(f, u):
        f = _unit_rows(directions(f))
        u = directions(u)
        u = _unit_rows(u - np.sum(u * f, axis=-1, keepdims=True) * f)
        return np.stack([f, u, np.cross(f, u)], axis=-1)

    def sine(x, y):
        return np.linalg.norm(
            np.cross(_unit_rows(directions(x)), _unit_rows(directions(y))), axis=-1
        )

    r = frame(forward, up) @ np.swapaxes(frame(fa, ua), -1, -2)
    w = np.sqrt(np.maximum(0, 1 + np.trace(r, axis1=-2, axis2=-1))) / 2
    keep = (sine(forward, up) > 0.1) & (sine(fa, ua) > 0.1) & (w > 1e-3)
    index = np.flatnonzero(keep)[:n]
    return forward[index], up[index], fa[index], ua[index]


def sample_angle_between(rng, n, dtype):
    """p of any magnitude; q = p d (rescaled): d random in a third, a rotation by
    10^-1 .. 10^-14 (float32 10^-6) in a third, within as little of a half-turn in a third."""
    p = quaternions(rng, n, dtype).astype(F64)
    third = n // 3
    e = {F64: 14, F32: 6}[np.dtype(dtype)]
    d = rng.normal(size=(n, 4))
    small = 10.0 ** -rng.uniform(1, e, third)
    d[:third] = versors(rng.normal(size=(third, 3)), small)
    d[third : 2 * third] = versors(rng.normal(size=(third, 3)), np.pi - small)
    q = hamilton(p, d) * 10.0 ** rng.uniform(-3, 3, (n, 1))
    return p.astype(dtype), q.astype(dtype)


def sample_approx_equal(rng, n, dtype):
    """The pairs of sample_angle_between and atol within 10^-7 .. 10^-10 (float32
    10^-3 .. 10^-5) of their exact angle, on either side: the decision at the edge."""
    p, q = sample_angle_between(rng, n, dtype)
    theta = np.array([float(oracle.angle_between(a, b)) for a, b in zip(p, q, strict=True)])
    low, high = {F64: (7, 10), F32: (3, 5)}[np.dtype(dtype)]
    margin = rng.choice([-1, 1], n) * 10.0 ** -rng.uniform(low, high, n)
    return p, q, (theta * (1 + margin)).astype(dtype)


def _approx_equal_as_float(p, q, atol):
    return qn.approx_equal(p, q, atol).astype(p.dtype)  # 1 or 0, for measure()


def sample_nearby_rotations(rng, n, dtype, count):
    """``count`` quaternions per item, of random norms, each the one before turned by
    up to 2.5 radians: far enough from a half-turn apart that the shorter arc
    between neighbours is never a matter of rounding."""
    first = rotations(rng, n, F64)
    items = [first]
    for _ in range(count - 1):
        step = versors(rng.normal(size=(n, 3)), rng.uniform(0, 2.5, n))
        items.append(hamilton(items[-1], step))
    q = np.stack(items, axis=1) * 10.0 ** rng.uniform(-3, 3, (n, count, 1))
    return q.astype(dtype)


def sample_squad(rng, n, dtype):
    """Keyframes q0, q1 and control points s0, s1 near them, t in [0, 1]."""
    q = sample_nearby_rotations(rng, n, F64, 2)
    s = [
        hamilton(q[:, i], versors(rng.normal(size=(n, 3)), rng.uniform(0, 0.5, n))) for i in (0, 1)
    ]
    t = rng.uniform(0, 1, n)
    return (*(a.astype(dtype) for a in (q[:, 0], q[:, 1], *s)), t.astype(dtype))


def sample_integrate(rng, n, dtype):
    """q of any magnitude; ω dt a rotation vector as sample_from_rotvec's, dt from
    10^-3 to 10^2."""
    dt = 10.0 ** rng.uniform(-3, 2, n)
    omega = sample_from_rotvec(rng, n, dtype).astype(F64) / dt[:, None]
    return quaternions(rng, n, dtype), omega.astype(dtype), dt.astype(dtype)


def sample_angular_velocity(rng, n, dtype):
    """The pairs of sample_angle_between (nearly equal, random, nearly a half-turn
    apart), dt from 10^-3 to 10^2."""
    p, q = sample_angle_between(rng, n, dtype)
    return p, q, (10.0 ** rng.uniform(-3, 2, n)).astype(dtype)


def _world(function):
    return lambda *args: function(*args, frame="world")


GEOMETRY_CASES = [
    Case(
        "from_two_vectors",
        sample_two_vectors,
        qn.from_two_vectors,
        oracle.from_two_vectors,
        True,
        {F64: 7, F32: 7},
        "a × b with every component to about one rounding (fused multiply-adds), a·b "
        "and ‖a‖‖b‖ without cancellation in the pair chosen for (cos θ/2, sin θ/2), "
        "one normalization of each: every component keeps its relative accuracy, w "
        "of a nearly antiparallel pair included",
    ),
    Case(
        "look_at",
        sample_look_at,
        qn.look_at,
        oracle.look_at,
        False,
        {F64: 4, F32: 4},
        "two frames of three rounded unit vectors, their product (sums of three "
        "products) and Shepperd's method; the roll's rounding grows as 1 / sin of the "
        "angle between forward and up (sampled at least ~6° apart)",
    ),
    Case(
        "angle",
        lambda rng, n, d: (rotation_quaternions(rng, n, d),),
        qn.angle,
        oracle.angle,
        True,
        {F64: 3, F32: 3},
        "the angle of to_axis_angle: 2 atan2(‖u‖, |w|), relative condition at most 1",
    ),
    Case(
        "angle_between",
        sample_angle_between,
        qn.angle_between,
        oracle.angle_between,
        True,
        {F64: 6, F32: 6},
        "the vector part of conj(p) q from differences of products to one rounding "
        "each (so small angles keep relative accuracy), its dot product cancelling "
        "only near π, then atan2",
    ),
    Case(
        "approx_equal",
        sample_approx_equal,
        _approx_equal_as_float,
        oracle.approx_equal,
        True,
        {F64: 0, F32: 0},
        "the decision is exact for atol within 10^-7 (float32 10^-3) of the exact angle, "
        "relative: the angle is that accurate",
    ),
]
CASES += GEOMETRY_CASES
MOTION_CASES = [
    Case(
        "nlerp",
        sample_slerp,
        qn.nlerp,
        oracle.nlerp,
        False,
        {F64: 4, F32: 4},
        "normalize of a sum of two normalized quaternions with weights 1 − t and t",
    ),
    Case(
        "squad",
        sample_squad,
        qn.squad,
        oracle.squad,
        False,
        {F64: 6, F32: 6},
        "three slerps, the outer one at 2t(1 − t), each a few ULPs",
    ),
    Case(
        "squad_control_points",
        lambda rng, n, dtype: (sample_nearby_rotations(rng, n, dtype, 4),),
        qn.squad_control_points,
        oracle.squad_control_points,
        False,
        {F64: 4.5, F32: 4.5},
        "products, a canonical sign, a logarithm and an exponential of unit quaternions",
    ),
    Case(
        "integrate",
        sample_integrate,
        qn.integrate,
        oracle.integrate,
        False,
        {F64: 6, F32: 6},
        "the product of q with from_rotvec(ω dt), ω dt rounded once",
    ),
    Case(
        "integrate world",
        sample_integrate,
        _world(qn.integrate),
        lambda *args: oracle.integrate(*args, "world"),
        False,
        {F64: 5, F32: 5},
        "as in the body frame, the product the other way round",
    ),
    Case(
        "angular_velocity",
        sample_angular_velocity,
        qn.angular_velocity,
        oracle.angular_velocity,
        False,
        {F64: 5, F32: 5},
        "the relative rotation's vector part from differences of products (small "
        "rotations keep their accuracy), then to_rotvec and a division by dt",
    ),
    Case(
        "angular_velocity world",
        sample_angular_velocity,
        _world(qn.angular_velocity),
        lambda *args: oracle.angular_velocity(*args, "world"),
        False,
        {F64: 6, F32: 6},
        "as in the body frame, the product the other way round",
    ),
]
CASES += MOTION_CASES


def sample_reduce(rng, n, dtype):
    """Rotations of random norm, reduced by the octahedral group on the left and
    the thirds of a turn about x on the right (the two share only the identity,
    so no two pairs give equal |w|); without near-ties: the two largest |w|
    (float64) at least 10^-4 apart, where the choice cannot depend on rounding."""
    left, right = qn.rotation_group("O", dtype=dtype), qn.rotation_group("C3", "x", dtype=dtype)
    q = rotation_quaternions(rng, 4 * n, dtype)
    products = qn.mul(
        qn.mul(left[:, None].astype(F64), qn.normalize(q.astype(F64))[:, None, None]),
        right.astype(F64),
    )
    key = np.sort(np.abs(products[..., 0]).reshape(len(q), -1), axis=-1)
    q = q[key[:, -1] - key[:, -2] > 1e-4][:n]
    assert len(q) == n
    return q, np.broadcast_to(left, (n, *left.shape)), np.broadcast_to(right, (n, *right.shape))


SYMMETRY_CASES = [
    Case(
        "reduce",
        sample_reduce,
        qn.reduce,
        oracle.reduce,
        False,
        {F64: 5, F32: 5},
        "three normalizations and two products (sums of four products, which may "
        "cancel) of which the largest |w| is chosen: the product's accuracy",
    ),
]
CASES += SYMMETRY_CASES
# ---------------------------------------------------------------- estimation


def sample_mean(rng, n, dtype, k=5):
    """Sets of k rotations within 0.5 rad of a random centre, each of either sign and
    a norm from 10^-3 to 10^3, with weights in [0.1, 2]: the largest eigenvalue
    well apart from the next (the eigenvector's condition is their gap)."""
    centre = rotations(rng, n, F64)
    offsets = versors(rng.normal(size=(n * k, 3)), rng.uniform(0, 0.5, n * k)).reshape(n, k, 4)
    q = hamilton(centre[:, None], offsets)
    q *= rng.choice([-1.0, 1.0], (n, k, 1)) * 10.0 ** rng.uniform(-3, 3, (n, k, 1))
    return q.astype(dtype), rng.uniform(0.1, 2, (n, k)).astype(dtype)


def sample_align(rng, n, dtype, k=6, noise=0.1, noisy=0.5):
    """k random vectors b (norms 1/3 .. 3) and a = R b plus noise of ``noise`` times
    |b| (a fraction ``noisy`` of them; the others a = R b rounded), weights in [0.1, 2]; only
    problems whose condition Σ w |a||b| / (s2 + s3) (the rotation's sensitivity to
    rounding of B, s the singular values of B) is at most 8: the bound is in ULPs
    times that (test_estimation.py tests ill-conditioned problems against SciPy)."""
    m = 4 * n
    b = rng.normal(size=(m, k, 3)) * 10.0 ** rng.uniform(-0.5, 0.5, (m, k, 1))
    r = rotations(rng, m, F64)
    a = hamilton_rotate(r, b)
    size = np.linalg.norm(b, axis=-1, keepdims=True)
    h = int(m * noisy)
    a[:h] += noise * size[:h] * rng.normal(size=(h, k, 3))
    w = rng.uniform(0.1, 2, (m, k))
    big = np.einsum("...n,...ni,...nj->...ij", w, a, b)
    s = np.linalg.svd(big, compute_uv=False)
    total = np.sum(w * np.linalg.norm(a, axis=-1) * size[..., 0], axis=-1)
    keep = np.flatnonzero(total / (s[:, 1] + np.sign(np.linalg.det(big)) * s[:, 2]) <= 8)
    keep = np.sort(rng.permutation(keep)[:n])  # noisy ones first, as drawn
    return a[keep].astype(dtype), b[keep].astype(dtype), w[keep].astype(dtype)


def sample_align_noisy(rng, n, dtype):
    """sample_align's noisy problems only: there rssd is the size of the noise."""
    return sample_align(rng, n, dtype, noisy=1.0)


def hamilton_rotate(q, v):
    """q v q⁻¹ in float64 NumPy for unit q of shape (n, 4) and v of shape (n, k, 3)."""
    p = np.concatenate([np.zeros((*v.shape[:-1], 1)), v], axis=-1)
    conj = q * np.array([1, -1, -1, -1])
    return hamilton(hamilton(q[:, None], p), conj[:, None])[..., 1:]


ESTIMATION_CASES = [
    Case(
        "mean",
        sample_mean,
        lambda q, w: qn.mean(q, w, axis=-1),
        oracle.mean,
        False,
        {F64: 6, F32: 1},
        "M summed in double from the normalized quaternions, cyclic Jacobi to "
        "convergence: rounding of ‖M‖ over the gap of its two largest eigenvalues",
    ),
    Case(
        "align_vectors",
        sample_align,
        lambda a, b, w: qn.align_vectors(a, b, w)[0],
        oracle.align_vectors,
        False,
        {F64: 8, F32: 1},
        "B summed in double, Davenport's K, cyclic Jacobi: rounding of Σ w|a||b| over "
        "the gap 2(s2 + s3); half noise-free (then to rounding of the data)",
    ),
    Case(
        "align_vectors rssd",
        sample_align_noisy,
        lambda a, b, w: qn.align_vectors(a, b, w)[1],
        oracle.align_vectors_rssd,
        False,
        {F64: 100, F32: 1},
        "the residuals a − R b summed directly: each rounded to eps |a|, which is "
        "10 times the residual here (noise 0.1 |b|)",
    ),
]
CASES += ESTIMATION_CASES


# ---------------------------------------------------------------- dual: rigid motions
# Each dual-quaternion result is measured as two parts, the real part (the
# rotation, of size 1 or 1/‖r‖) and the dual part (the translation's size),
# whose magnitudes are unrelated: ULPs of the largest of all eight would hide
# the errors of the smaller part.


def dual_quaternions(rng, n, dtype, scale=None):
    """(r, d) with components as components() gives them, r and d at one scale
    per item (from 10^-300 to 10^300 in float64, 10^±30 in float32), so that
    the translation 2 vec(d r̄) / ‖r‖² is of order 1."""
    s = scales(rng, n, dtype, True) if scale is None else scale
    return components(rng, (n, 8), s).astype(dtype)


def sample_dual_mul(rng, n, dtype):
    # As sample_mul: the scales of a and b and of their product within the range.
    e = {F64: 290, F32: 28}[dtype]
    a = rng.uniform(-e, e, n)
    b = rng.uniform(np.maximum(-e, -e - a), np.minimum(e, e - a))
    return dual_quaternions(rng, n, dtype, 10.0**a), dual_quaternions(rng, n, dtype, 10.0**b)


def sample_dual_inv(rng, n, dtype):
    # r⁻¹ d r⁻¹ is of order 1/s for r and d of order s: s within the range's square root.
    e = {F64: 150, F32: 15}[dtype]
    return (dual_quaternions(rng, n, dtype, 10.0 ** rng.uniform(-e, e, n)),)


def sample_unit_plus_along(rng, n, dtype):
    """‖q‖ (r̂ + ε (½ t r̂ + λ r̂)): a unit dual quaternion with a part λ r̂ along
    r̂ added to its dual part, |λ| up to |t| / 2, at the scales of quaternions().

    Every reading of the motion drops that part: normalize by a subtraction,
    the translation 2 vec(d r̄) / ‖r‖² by cancellation within the vector part.
    Either is accurate to rounding of ‖d‖ / ‖r‖, not of what is left, so a d
    almost along r leaves a translation that is all rounding (the problem's
    condition, not the kernels'). With at most |t| / 2 along r, ULPs of the
    result stay near those of ‖d‖ / ‖r‖.
    """
    q = quaternions(rng, n, dtype).astype(F64)
    t = vectors(rng, n, dtype, wide=False).astype(F64)
    length = np.linalg.norm(q / np.abs(q).max(-1, keepdims=True), axis=-1, keepdims=True)
    length *= np.abs(q).max(-1, keepdims=True)
    unit = q / length
    d = 0.5 * hamilton(np.concatenate([np.zeros((n, 1)), t], -1), unit)
    along = rng.uniform(-0.5, 0.5, (n, 1)) * np.linalg.norm(t, axis=-1, keepdims=True)
    return (np.concatenate([unit, d + along * unit], -1) * length).astype(dtype)


def sample_rigid_matrices(rng, n, dtype):
    """[R t; 0 0 0 1] with R correctly rounded from the oracle's matrix of a random
    rotation (|w| > 0.05: near a half-turn w ≥ 0 does not fix the sign of the
    result, which the dual part inherits) and t as vectors() gives them."""
    q = rng.normal(size=(4 * n, 4))
    q = q[np.abs(q[:, 0]) > 0.05 * np.linalg.norm(q, axis=-1)][:n]
    h = np.zeros((n, 4, 4))
    h[:, :3, :3] = np.stack([oracle.rounded(oracle.to_matrix(item), F64) for item in q])
    h[:, :3, 3] = vectors(rng, n, dtype).astype(F64)
    h[:, 3, 3] = 1
    return (h.astype(dtype),)


def _terms_exponent(a, b):
    """e with 2^e ≤ max(‖a_r‖∞ ‖b_d‖∞, ‖a_d‖∞ ‖b_r‖∞) < 2^(e+1), per item."""
    a, b = np.abs(np.asarray(a, dtype=F64)), np.abs(np.asarray(b, dtype=F64))
    size = np.maximum(
        a[..., :4].max(-1) * b[..., 4:].max(-1), a[..., 4:].max(-1) * b[..., :4].max(-1)
    )
    return np.frexp(size)[1] - 1


def _real(f):
    return lambda *args: np.asarray(f(*args))[..., :4]


def _dual_part(f):
    return lambda *args: np.asarray(f(*args))[..., 4:]


def _exact_real(f):
    return lambda *args: f(*args)[:4]


def _exact_dual(f):
    return lambda *args: f(*args)[4:]


def _dual_case(name, sample, real_each, bounds, why):
    """The cases "dual.<name>" (the real part) and "dual.<name> dual part"."""
    function, exact = getattr(qn.dual, name), getattr(oracle, f"dual_{name}")
    real_bound, dual_bound = bounds
    return [
        Case(
            f"dual.{name}", sample, _real(function), _exact_real(exact), real_each, real_bound, why
        ),
        Case(
            f"dual.{name} dual part",
            sample,
            _dual_part(function),
            _exact_dual(exact),
            False,
            dual_bound,
            why,
        ),
    ]


def _to_homogeneous_translation(dq):
    return qn.dual.to_homogeneous(dq)[..., :3, 3]


DUAL_CASES = [
    *_dual_case(
        "from_rotation_translation",
        lambda rng, n, d: (quaternions(rng, n, d), vectors(rng, n, d)),
        True,
        ({F64: 3.5, F32: 3.5}, {F64: 4, F32: 4}),
        "the real part is normalize(q); the dual part ½ (−t·v, w t + t × v) sums "
        "three products of components of t and of the rounded unit r",
    ),
    Case(
        "dual.to_rotation_translation",
        lambda rng, n, d: (dual_quaternions(rng, n, d),),
        lambda dq: qn.dual.to_rotation_translation(dq)[0],
        lambda dq: oracle.dual_to_rotation_translation(dq)[0],
        True,
        {F64: 3.5, F32: 3.5},
        "normalize(r)",
    ),
    Case(
        "dual.to_rotation_translation translation",
        lambda rng, n, d: (sample_unit_plus_along(rng, n, d),),
        lambda dq: qn.dual.to_rotation_translation(dq)[1],
        lambda dq: oracle.dual_to_rotation_translation(dq)[1],
        False,
        {F64: 5, F32: 5},
        "2 vec(d r̄) / ‖r‖²: three products per component, which may cancel, and an "
        "exact power-of-two rescaling of r and d",
    ),
    Case(
        "dual.mul",
        sample_dual_mul,
        _real(qn.dual.mul),
        _exact_real(oracle.dual_mul),
        False,
        {F64: 3, F32: 3},
        "one Hamilton product, as mul",
    ),
    Case(
        "dual.mul dual part",
        sample_dual_mul,
        lambda a, b: np.ldexp(qn.dual.mul(a, b)[..., 4:], -_terms_exponent(a, b)[..., None]),
        lambda a, b: [
            c * mpmath.mpf(2) ** -int(_terms_exponent(a, b)) for c in oracle.dual_mul(a, b)[4:]
        ],
        False,
        {F64: 4, F32: 4},
        "the sum of two Hamilton products a_r b_d + a_d b_r, which may cancel each "
        "other (to 0 for b = a⁻¹): ULPs of the terms' size 2^e (the result scaled "
        "by 2^-e exactly, ULPs of 1), a few roundings of each product and the sum",
        of=1.0,
    ),
    *_dual_case(
        "conj",
        lambda rng, n, d: (dual_quaternions(rng, n, d),),
        True,
        ({F64: 0, F32: 0}, {F64: 0, F32: 0}),
        "negation is exact",
    ),
    *_dual_case(
        "inv",
        sample_dual_inv,
        True,
        ({F64: 5, F32: 5}, {F64: 10, F32: 10}),
        "r⁻¹ as inv; the dual part two Hamilton products with the rounded r⁻¹",
    ),
    *_dual_case(
        "normalize",
        lambda rng, n, d: (sample_unit_plus_along(rng, n, d),),
        True,
        ({F64: 3.5, F32: 3.5}, {F64: 7, F32: 7}),
        "r / ‖r‖ as normalize; d / ‖r‖ less its part along r̂, which may cancel",
    ),
    Case(
        "dual.transform",
        lambda rng, n, d: (sample_unit_plus_along(rng, n, d), vectors(rng, n, d)),
        qn.dual.transform,
        oracle.dual_transform,
        False,
        {F64: 16, F32: 16},
        "as rotate: R from the rounded unit r (entries to a few ε, as to_matrix), "
        "three products of up to ‖p‖ each that may cancel, plus the translation",
    ),
    Case(
        "dual.to_homogeneous",
        lambda rng, n, d: (dual_quaternions(rng, n, d),),
        lambda dq: qn.dual.to_homogeneous(dq)[..., :3, :3],
        lambda dq: [row[:3] for row in oracle.dual_to_homogeneous(dq)[:3]],
        False,
        {F64: 6, F32: 6},
        "the rotation block as to_matrix",
    ),
    Case(
        "dual.to_homogeneous translation",
        lambda rng, n, d: (sample_unit_plus_along(rng, n, d),),
        _to_homogeneous_translation,
        lambda dq: [row[3] for row in oracle.dual_to_homogeneous(dq)[:3]],
        False,
        {F64: 6, F32: 6},
        "the translation as to_rotation_translation's",
    ),
    *_dual_case(
        "from_homogeneous",
        sample_rigid_matrices,
        False,
        ({F64: 3.5, F32: 3.5}, {F64: 4, F32: 4}),
        "the rotation as from_matrix reads it; ½ (0, t) r of the rounded r",
    ),
]
CASES += DUAL_CASES


# ---------------------------------------------------------------- dual: screws, exponential coordinates


def motions(rng, n, dtype, length=None):
    """Dual quaternions of rotations() (near the identity and near half-turns too)
    and translations of length 10^-3 .. 10^3 (or about ``length``, one per item),
    each times a norm in 10^-3 .. 10^3 (read as normalize() makes them unit)."""
    r = rotations(rng, n, dtype)
    if length is None:
        length = 10.0 ** rng.uniform(-3, 3, (n, 1))
    t = rng.normal(size=(n, 3)) * length
    d = hamilton(np.concatenate([np.zeros((n, 1)), t], axis=-1), r) / 2
    return (np.concatenate([r, d], axis=-1) * 10.0 ** rng.uniform(-3, 3, (n, 1))).astype(dtype)


def sample_motions(rng, n, dtype):
    return (motions(rng, n, dtype),)


def sample_exp_coords(rng, n, dtype):
    """Rotation vectors of sample_from_rotvec (θ ≤ π, a third tiny), ρ of length 10^-3 .. 10^3."""
    rho = rng.normal(size=(n, 3)) * 10.0 ** rng.uniform(-3, 3, (n, 1))
    return (np.concatenate([sample_from_rotvec(rng, n, dtype), rho.astype(dtype)], axis=-1),)


def sample_screws(rng, n, dtype):
    """Axes of vectors(), angles(), pitches and moments of 10^-3 .. 10^3, the moments
    perpendicular to the axes (to rounding): a moment's part along the axis, which
    from_screw drops, would cancel (‖m‖ ε against the part kept)."""
    axis = vectors(rng, n, dtype, wide=False)
    scale = 10.0 ** rng.uniform(-3, 3, n)
    pitch = (rng.normal(size=n) * scale).astype(dtype)
    moment = np.cross(rng.normal(size=(n, 3)), axis.astype(F64))
    moment *= (scale / np.linalg.norm(moment, axis=-1))[:, None]
    return axis, angles(rng, n, dtype), pitch, moment.astype(dtype)


def sample_sclerp(rng, n, dtype, extrapolate=False):
    """Two motions, a quarter of the b near a (a motion of 10^-7 .. 10^-2 after it,
    float32 10^-3 ..); t in [0, 1] or, with ``extrapolate``, in [−1/2, 0) and (1, 3/2].
    Away from a half-turn apart, where the shorter path is not determined."""
    # The translations of a and b of one size per item: the result's rounding is
    # that of the larger, which ULPs of the result's largest component measure.
    length = 10.0 ** rng.uniform(-3, 3, (n, 1))
    a = motions(rng, n, dtype, length).astype(F64)
    b = motions(rng, n, dtype, length).astype(F64)
    near = n // 4
    small = 10.0 ** rng.uniform(-7 if dtype == F64 else -3, -2, (near, 1))
    step = qn.dual.from_exp_coords(rng.normal(size=(near, 6)) * small)
    b[:near] = qn.dual.mul(a[:near], step) * rng.uniform(0.5, 2, (near, 1))
    t = rng.uniform(0, 1, n)
    if extrapolate:
        t = np.where(t < 0.5, -t, 0.5 + t)
    keep = np.abs(np.sum(directions(a[:, :4]) * directions(b[:, :4]), axis=-1)) > 1e-3
    return a[keep].astype(dtype), b[keep].astype(dtype), t[keep].astype(dtype)


def _screw_rotation(dq):
    axis, angle, _, _ = qn.dual.to_screw(dq)
    return np.concatenate([axis, angle[..., None]], axis=-1)


def _translation_length(dq):
    """‖t‖ = ‖2 vec(d r̄)‖ / ‖r‖² in float64 NumPy (a scale for the measure, not a result)."""
    dq = np.asarray(dq, dtype=F64)
    r, d = dq[..., :4], dq[..., 4:]
    t = 2 * hamilton(d, r * np.array([1, -1, -1, -1]))[..., 1:] / np.sum(r * r, -1)[..., None]
    return np.linalg.norm(t, axis=-1)


def _screw_line_scale(dq):
    """‖t‖ (1 + cot(θ/2)) in float64 NumPy: what the pitch's and moment's rounding
    scales with (t's rounding across the axis, eps ‖t‖, carried by cot(θ/2))."""
    r = np.asarray(dq, dtype=F64)[..., :4]
    half = np.arctan2(np.linalg.norm(r[..., 1:], axis=-1), np.abs(r[..., 0]))
    return _translation_length(dq) * (1 + 1 / np.tan(half))


def _sclerp_scale(a, b):
    """max(1, ‖t_a‖, ‖t_b‖): the result's rounding is that of the larger translation
    (and of the relative motion, their difference), whatever the result's own size."""
    return np.maximum(1, np.maximum(_translation_length(a), _translation_length(b)))


def _scaled_sclerp(a, b, t):
    return (qn.dual.sclerp(a, b, t) / _sclerp_scale(a, b)[..., None]).astype(a.dtype)


def _exact_scaled_sclerp(a, b, t):
    scale = mpmath.mpf(float(_sclerp_scale(a, b)))
    return [c / scale for c in oracle.dual_sclerp(a, b, t)]


def _screw_line(dq):
    _, _, pitch, moment = qn.dual.to_screw(dq)
    line = np.concatenate([pitch[..., None], moment], axis=-1)
    return (line / _screw_line_scale(dq)[..., None]).astype(dq.dtype)


def _exact_screw_rotation(dq):
    axis, angle, _, _ = oracle.dual_to_screw(dq)
    return [*axis, angle]


def _exact_screw_line(dq):
    _, _, pitch, moment = oracle.dual_to_screw(dq)
    scale = mpmath.mpf(float(_screw_line_scale(dq)))
    return [c / scale for c in (pitch, *moment)]


DUAL_SCREW_CASES = [
    Case(
        "dual.to_exp_coords",
        sample_motions,
        qn.dual.to_exp_coords,
        oracle.dual_to_exp_coords,
        False,
        {F64: 9, F32: 9},
        "to_rotvec, the translation, and a t − φ × t / 2 + k (φ·t) φ, k a series below θ = 1/4",
    ),
    Case(
        "dual.to_exp_coords rho",
        sample_motions,
        lambda dq: qn.dual.to_exp_coords(dq)[..., 3:],
        lambda dq: oracle.dual_to_exp_coords(dq)[3:],
        False,
        {F64: 9, F32: 9},
        "ρ alone: three terms of the size of t",
    ),
    Case(
        "dual.from_exp_coords",
        sample_exp_coords,
        qn.dual.from_exp_coords,
        oracle.dual_from_exp_coords,
        False,
        {F64: 8, F32: 10},
        "from_rotvec, t = sinc θ ρ + k1 φ × ρ + k2 (φ·ρ) φ (k2 a series below θ = 1/4), d = t r / 2",
    ),
    Case(
        "dual.to_screw",
        sample_motions,
        _screw_rotation,
        _exact_screw_rotation,
        False,
        {F64: 3.5, F32: 3.5},
        "the axis and angle: to_axis_angle's",
    ),
    Case(
        "dual.to_screw pitch, moment",
        sample_motions,
        _screw_line,
        _exact_screw_line,
        False,
        {F64: 4, F32: 4},
        "t·l and (t × l + cot(θ/2) (t − pitch l)) / 2, in ULPs of ‖t‖ (1 + cot(θ/2)) "
        "(both divided by it, ULPs of 1): t's rounding across the axis carried by cot(θ/2)",
        of=1.0,
    ),
    Case(
        "dual.from_screw",
        sample_screws,
        qn.dual.from_screw,
        oracle.dual_from_screw,
        False,
        {F64: 4, F32: 4},
        "sin and cos of angle/2 times the unit axis, the moment's perpendicular part and the pitch",
    ),
    Case(
        "dual.sclerp",
        sample_sclerp,
        _scaled_sclerp,
        _exact_scaled_sclerp,
        False,
        {F64: 4, F32: 4},
        "two products, to_exp_coords of the relative motion, from_exp_coords of t times "
        "it; in ULPs of max(1, ‖t_a‖, ‖t_b‖) (the result divided by it, ULPs of 1)",
        of=1.0,
    ),
    Case(
        "dual.sclerp extrapolating",
        lambda rng, n, dtype: sample_sclerp(rng, n, dtype, extrapolate=True),
        _scaled_sclerp,
        _exact_scaled_sclerp,
        False,
        {F64: 6, F32: 6},
        "as dual.sclerp, for t in [−1/2, 0) and (1, 3/2]",
        of=1.0,
    ),
]
CASES += DUAL_SCREW_CASES
# ---------------------------------------------------------------- dual: blend and mean
# The real part (the rotation, unit) and the dual part (half the translation
# turned, of the translations' size) are measured apart: ULPs of the largest of
# all eight would hide the errors of the smaller part.


def sample_rigid_sets(rng, n, dtype, k, spread):
    """n sets of k motions: rotations within ``spread`` rad of a random centre (so
    that blending has no sign to guess and the mean rotation's eigenvalue gap is
    wide), translations within 30% of a common one whose components are as
    components() gives them (10^-4 .. 10; the weighted sum of translations does
    not cancel, whose condition is no kernel's), each motion r + ε ½ (0, t) r of
    either sign and times a norm from 10^-3 to 10^3 (the same motion); weights
    in [0.1, 2]."""
    centre = rotations(rng, n, F64)
    offsets = versors(rng.normal(size=(n * k, 3)), rng.uniform(0, spread, n * k)).reshape(n, k, 4)
    r = hamilton(centre[:, None], offsets)
    common = components(rng, (n, 1, 3), np.ones(n))
    t = common + 0.3 * np.linalg.norm(common, axis=-1, keepdims=True) * rng.uniform(
        -1, 1, (n, k, 3)
    )
    d = hamilton(np.concatenate([np.zeros((n, k, 1)), t], axis=-1), r) / 2
    dq = np.concatenate([r, d], axis=-1)
    dq *= rng.choice([-1.0, 1.0], (n, k, 1)) * 10.0 ** rng.uniform(-3, 3, (n, k, 1))
    return dq.astype(dtype), rng.uniform(0.1, 2, (n, k)).astype(dtype)


def sample_dual_blend(rng, n, dtype):
    return sample_rigid_sets(rng, n, dtype, 4, 1.0)  # four bones a vertex, as in skinning


def sample_dual_mean(rng, n, dtype):
    return sample_rigid_sets(rng, n, dtype, 5, 0.5)


DUAL_AVERAGING_CASES = [
    Case(
        "dual.blend",
        sample_dual_blend,
        lambda dq, w: qn.dual.blend(dq, w)[..., :4],
        lambda dq, w: oracle.dual_blend(dq, w)[:4],
        False,
        {F64: 3.5, F32: 3.5},
        "each motion normalized, the signed weighted sum, normalized: a few "
        "roundings of each term over the sum's length",
    ),
    Case(
        "dual.blend dual part",
        sample_dual_blend,
        lambda dq, w: qn.dual.blend(dq, w)[..., 4:],
        lambda dq, w: oracle.dual_blend(dq, w)[4:],
        False,
        {F64: 5, F32: 5},
        "as the real part, and its projection off the summed real part",
    ),
    Case(
        "dual.mean",
        sample_dual_mean,
        lambda dq, w: qn.dual.mean(dq, w, axis=-1)[..., :4],
        lambda dq, w: oracle.dual_mean(dq, w)[:4],
        False,
        {F64: 6, F32: 1},
        "the kernel of mean on the real parts: in double, rounding of ‖M‖ over the "
        "gap of its two largest eigenvalues",
    ),
    Case(
        "dual.mean dual part",
        sample_dual_mean,
        lambda dq, w: qn.dual.mean(dq, w, axis=-1)[..., 4:],
        lambda dq, w: oracle.dual_mean(dq, w)[4:],
        False,
        {F64: 7, F32: 1},
        "the translations' weighted mean in double, ½ (0, t) m with the mean rotation's "
        "error times |t|",
    ),
]
CASES += DUAL_AVERAGING_CASES
BY_NAME = {case.name: case for case in CASES}


def measure(case: Case, dtype: np.dtype[Any], n: int, seed: int = 0) -> tuple[float, int, tuple]:
    """The worst error in ULPs over n samples, with the index and input where it occurs."""
    rng = np.random.default_rng([zlib.crc32(case.name.encode()), dtype.itemsize, seed])
    inputs = case.sample(rng, n, dtype)
    with np.errstate(under="ignore"):  # a tiny component squared may underflow harmlessly
        got = case.call(*inputs)
    assert got.dtype == dtype
    worst, where = -1.0, 0
    for index in range(len(got)):
        item = tuple(x[index] for x in inputs)
        exact = case.exact(*item)
        if case.name.startswith("from_matrix"):
            # Near a half-turn w is within rounding of 0 and the matrix does not
            # determine the sign: compare with whichever of ±q is nearer (w ≥ 0 is
            # checked on its own below).
            flipped = [-c for c in exact]
            error = min(
                oracle.ulp_error(got[index], exact, dtype),
                oracle.ulp_error(got[index], flipped, dtype),
            )
        else:
            error = oracle.ulp_error(got[index], exact, dtype, each=case.each, of=case.of)
        if error > worst:
            worst, where = error, index
    return worst, where, tuple(x[where] for x in inputs)


# ---------------------------------------------------------------- the oracle itself
# Its definitions agree with the lecture's closed forms and with each other to
# far below a float64 ULP, so an error found above is the kernel's.


def agree(a, b, scale=1):
    assert max(abs(x - y) for x, y in zip(oracle.flat(a), oracle.flat(b), strict=True)) < (
        mpmath.mpf(10) ** (20 - oracle.DPS) * scale
    )


ORACLE_INPUT = np.random.default_rng(3).normal(size=(20, 3, 4))


@pytest.mark.parametrize(("p", "q", "r"), ORACLE_INPUT)
def test_the_oracle_agrees_with_the_lectures_closed_forms(p, q, r):
    with mpmath.workdps(oracle.DPS):
        # p q = [s1 s2 − u1·u2] + [s1 u2 + s2 u1 + u1 × u2]
        (s1, *u1), (s2, *u2) = oracle.exact(p), oracle.exact(q)
        cross = oracle.cross(u1, u2)
        product = [s1 * s2 - oracle.dot(u1, u2)]
        product += [s1 * u2[i] + s2 * u1[i] + cross[i] for i in range(3)]
        agree(oracle.mul(p, q), product, 10)
        # the lecture's H for the unit quaternion q / ‖q‖
        q0, q1, q2, q3 = oracle.normalize(q)
        h = [
            [q0**2 + q1**2 - q2**2 - q3**2, 2 * (q1 * q2 - q0 * q3), 2 * (q1 * q3 + q0 * q2)],
            [2 * (q1 * q2 + q0 * q3), q0**2 - q1**2 + q2**2 - q3**2, 2 * (q2 * q3 - q0 * q1)],
            [2 * (q1 * q3 - q0 * q2), 2 * (q2 * q3 + q0 * q1), q0**2 - q1**2 - q2**2 + q3**2],
        ]
        agree(oracle.to_matrix(q), h)
        # Rodrigues' formula is the sandwich with the versor (the lecture's lemma)
        v, axis, angle = r[:3], q[1:], p[0]
        agree(
            oracle.rodrigues(v, axis, angle),
            oracle.rotate(oracle.from_axis_angle(axis, angle), v),
            10,
        )
        # slerp is [sin((1 − t)Ω) a + sin(tΩ) b] / sin Ω, Ω = acos(a·b) ≥ 0 on the shorter arc
        t = mpmath.mpf(float(r[3]))
        a, b = oracle.normalize(p), oracle.normalize(q)
        if oracle.dot(a, b) < 0:
            b = [-c for c in b]
        omega = mpmath.acos(oracle.dot(a, b))
        weights = mpmath.sin((1 - t) * omega), mpmath.sin(t * omega)
        sines = [
            (weights[0] * x + weights[1] * y) / mpmath.sin(omega) for x, y in zip(a, b, strict=True)
        ]
        agree(oracle.slerp(p, q, r[3]), sines, 10)


@pytest.mark.parametrize(("p", "q", "r"), ORACLE_INPUT)
def test_the_oracle_inverts_itself(p, q, r):
    with mpmath.workdps(oracle.DPS):
        unit = oracle.normalize(q)
        w_positive = [-c for c in unit] if unit[0] < 0 else unit
        agree(oracle.from_matrix(oracle.to_matrix(q)), w_positive)
        # For a matrix that is not a rotation (but near one: det > 0),
        # Bar-Itzhack's quaternion is that of the polar factor from mpmath's SVD.
        perturbation = 0.05 * np.tanh(r[:3, None] * p[None, 1:])  # entries below 0.05
        m = np.array(oracle.rounded(oracle.to_matrix(q), F64)) + perturbation
        agree(oracle.from_matrix(m), oracle.from_matrix(oracle.polar_factor(m)), 10)
        agree(oracle.from_rotvec(oracle.to_rotvec(q)), w_positive)
        axis, angle = oracle.to_axis_angle(q)
        agree(oracle.from_axis_angle(axis, angle), w_positive)
        agree(oracle.mul(q, oracle.inv(q)), [1, 0, 0, 0])
        agree(oracle.rotate(q, r[:3]), oracle.rotate(oracle.normalize(q), r[:3]), 10)
        agree(oracle.from_xyzw(oracle.to_xyzw(q)), oracle.exact(q))


# ---------------------------------------------------------------- the kernels
@pytest.mark.parametrize(("p", "q", "r"), ORACLE_INPUT)
def test_the_dual_oracle_agrees_with_matrix_products(p, q, r):
    # Rigid motions: the dual-number algebra against 4x4 homogeneous matrices.
    with mpmath.workdps(oracle.DPS):
        a, b = [*p, *q], [*q, *r]
        ha, hb = (mpmath.matrix(oracle.dual_to_homogeneous(x)) for x in (a, b))
        product = ha * hb
        agree(oracle.dual_to_homogeneous(oracle.dual_mul(a, b)), product.tolist(), 100)
        inverse = ha**-1
        agree(oracle.dual_to_homogeneous(oracle.dual_inv(a)), inverse.tolist(), 100)
        agree(oracle.dual_mul(a, oracle.dual_inv(a)), [1, 0, 0, 0, 0, 0, 0, 0], 10)
        v = [*oracle.exact(r[:3]), mpmath.mpf(1)]
        moved = ha * mpmath.matrix(v)
        agree(oracle.dual_transform(a, r[:3]), [moved[i] for i in range(3)], 10)
        # t = 2 vec(d r̄) / ‖r‖², the documented closed form
        d_conj_r = oracle.mul(q, oracle.conj(p))
        n2 = oracle.dot(oracle.exact(p), oracle.exact(p))
        t = [2 * c / n2 for c in d_conj_r[1:]]
        agree(oracle.dual_to_rotation_translation(a)[1], t, 10)
        # round trips
        unit = oracle.dual_normalize(a)
        w_positive = [-c for c in unit] if unit[0] < 0 else unit
        agree(oracle.dual_from_homogeneous(oracle.dual_to_homogeneous(a)), w_positive, 10)
        q_back, t_back = oracle.dual_to_rotation_translation(
            oracle.dual_from_rotation_translation(p, r[:3])
        )
        agree(q_back, oracle.normalize(p))
        agree(t_back, oracle.exact(r[:3]), 10)


@pytest.mark.parametrize("dtype", [F64, F32], ids=["float64", "float32"])
@pytest.mark.parametrize("name", list(BY_NAME))
def test_accuracy_in_ulps(name, dtype):
    case = BY_NAME[name]
    worst, _, item = measure(case, dtype, SAMPLES)
    assert worst <= case.bound[dtype], (
        f"{name} ({dtype}): {worst:.3g} ULPs > {case.bound[dtype]} at input {item!r}"
    )


def test_every_public_function_has_an_accuracy_case():
    # A case is named by its function, then what it varies ("slerp extrapolating").
    assert {name.split()[0] for name in BY_NAME} == set(registry.NAMES)


def test_from_matrix_gives_w_at_least_zero():
    for dtype in (F64, F32):
        m = sample_matrices(np.random.default_rng(7), SAMPLES, dtype)
        assert (qn.from_matrix(m)[:, 0] >= 0).all()


if __name__ == "__main__":  # re-measure: python tests/test_accuracy.py [samples]
    many = int(sys.argv[1]) if len(sys.argv) > 1 else 100 * SAMPLES
    np.set_printoptions(precision=17, linewidth=200)
    for case in CASES:
        for dtype in (F64, F32):
            small = measure(case, dtype, SAMPLES)[0]
            large, _, item = measure(case, dtype, many, seed=1)
            print(
                f"{case.name:24} {dtype.name:8} {small:6.2f} {large:6.2f}  bound {case.bound[dtype]}"
            )
            print("    worst at", *(repr(np.asarray(x).tolist()) for x in item))
