"""``quaternio explain``: one rotation about an arbitrary axis, worked the lecture's ways.

The lecture opens with the problem: rotating about an axis û that is not x, y or z
takes a chain of elementary rotations. Turn û into the xz-plane about x (by α),
onto z about y (by β), rotate about z by θ, and turn back:

    M = Rx(α)⁻¹ Ry(β)⁻¹ Rz(θ) Ry(β) Rx(α),
    α = atan2(u_y, u_z),  β = atan2(−u_x, √(u_y² + u_z²)).

It then solves it three ways that need no alignment angles: Rodrigues' vector
formula, the quaternion sandwich q v q⁻¹ with q = cos(θ/2) + sin(θ/2) û, and the
homogeneous transform H built from q. Every number here comes from the library's
own functions (the elementary rotations are ``from_axis_angle`` about x, y and z
as homogeneous matrices); this module only arranges and prints them.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np
import numpy.typing as npt

from . import _conversions, _rotation
from ._errors import UsageError
from ._notation import format_quaternion
from ._quaternion import Quaternion

FloatArray = npt.NDArray[np.floating[Any]]

# The lecture's example: x̂ rotated 90° about ẑ gives ŷ.
DEFAULT_AXIS = (0.0, 0.0, 1.0)
DEFAULT_ANGLE = math.pi / 2
DEFAULT_VECTOR = (1.0, 0.0, 0.0)


@dataclasses.dataclass(frozen=True)
class Explanation:
    """The rotation of ``vector`` about ``axis`` by ``angle`` (radians), every way."""

    axis: FloatArray  # as given
    unit_axis: FloatArray  # û
    angle: float  # θ, radians
    vector: FloatArray  # v
    alpha: float  # Rx's alignment angle, radians
    beta: float  # Ry's alignment angle, radians
    elementary: dict[str, FloatArray]  # "Rx(α)", "Ry(β)", "Rz(θ)": 4x4 each
    composite_matrix: FloatArray  # M, 4x4
    q: FloatArray  # (w, x, y, z)
    homogeneous_matrix: FloatArray  # H, 4x4
    results: dict[str, FloatArray]  # "composite", "rodrigues", "sandwich", "homogeneous"

    @property
    def max_disagreement(self) -> float:
        """The largest difference, component-wise, between any two of the results."""
        stacked = np.array(list(self.results.values()))
        return float((stacked.max(axis=0) - stacked.min(axis=0)).max())


def _elementary(axis: int, angle: float) -> FloatArray:
    """The 4x4 homogeneous rotation about coordinate axis 0, 1 or 2 by ``angle``."""
    unit = np.zeros(3)
    unit[axis] = 1.0
    return _conversions.to_homogeneous(_conversions.from_axis_angle(unit, angle))


def explain(
    axis: npt.ArrayLike = DEFAULT_AXIS,
    angle: float = DEFAULT_ANGLE,
    vector: npt.ArrayLike = DEFAULT_VECTOR,
    *,
    degrees: bool = False,
) -> Explanation:
    """Rotate ``vector`` about ``axis`` by ``angle``, the four ways; raise UsageError on bad input."""
    axis = _finite_vector("--axis", axis)
    vector = _finite_vector("--vector", vector)
    if not math.isfinite(angle):
        raise UsageError(f"argument --angle: expected a finite number, got {angle!r}")
    length = float(np.linalg.norm(axis))
    if length == 0.0:
        raise UsageError("argument --axis: the zero vector has no direction")
    theta = math.radians(angle) if degrees else float(angle)
    u = axis / length
    alpha = math.atan2(u[1], u[2])
    beta = math.atan2(-u[0], math.hypot(u[1], u[2]))
    rx, ry, rz = _elementary(0, alpha), _elementary(1, beta), _elementary(2, theta)
    composite = _elementary(0, -alpha) @ _elementary(1, -beta) @ rz @ ry @ rx
    q = _conversions.from_axis_angle(axis, theta)
    h = _conversions.to_homogeneous(q)
    point = np.append(vector, 1.0)
    versor = Quaternion(q)
    # The sandwich as the lecture writes it: v as the pure quaternion (0, v).
    sandwich = versor * Quaternion(0.0, *vector) * versor.inverse()
    return Explanation(
        axis=axis,
        unit_axis=u,
        angle=theta,
        vector=vector,
        alpha=alpha,
        beta=beta,
        elementary={"Rx(α)": rx, "Ry(β)": ry, "Rz(θ)": rz},
        composite_matrix=composite,
        q=q,
        homogeneous_matrix=h,
        results={
            "composite": (composite @ point)[:3],
            "rodrigues": _rotation.rodrigues(vector, axis, theta),
            "sandwich": np.asarray(sandwich.vector, dtype=np.float64),
            "homogeneous": (h @ point)[:3],
        },
    )


def _finite_vector(name: str, value: npt.ArrayLike) -> FloatArray:
    array = np.asarray(value, dtype=np.float64)
    if array.shape != (3,) or not np.isfinite(array).all():
        raise UsageError(f"argument {name}: expected three finite numbers, got {value!r}")
    return array


def as_json(e: Explanation) -> dict[str, Any]:
    """The explanation as one JSON object: every number at full precision."""
    conj = Quaternion(e.q).conj()
    inverse = Quaternion(e.q).inverse()
    return {
        "axis": e.axis.tolist(),
        "unit_axis": e.unit_axis.tolist(),
        "angle": e.angle,
        "angle_degrees": math.degrees(e.angle),
        "vector": e.vector.tolist(),
        "alpha": e.alpha,
        "beta": e.beta,
        "q": e.q.tolist(),
        "q_text": str(Quaternion(e.q)),
        "q_conj": np.asarray(conj.array).tolist(),
        "norm": float(Quaternion(e.q).norm()),
        "q_inv": np.asarray(inverse.array).tolist(),
        "composite_matrix": e.composite_matrix.tolist(),
        "homogeneous_matrix": e.homogeneous_matrix.tolist(),
        **{name: result.tolist() for name, result in e.results.items()},
        "max_disagreement": e.max_disagreement,
    }


def _shown(x: FloatArray | float) -> Any:
    """For display only: what rounding leaves below 1e-12 shown as 0."""
    a = np.where(np.abs(x) < 1e-12, 0.0, x)
    return a + 0.0  # -0.0 → 0.0


def _vec(x: FloatArray) -> str:
    return "[" + ", ".join(f"{v:.6g}" for v in _shown(x)) + "]"


def _quat(q: FloatArray) -> str:
    return format_quaternion(np.asarray(_shown(q)), digits=6)


def _matrix(m: FloatArray, indent: str) -> str:
    rows = [" ".join(f"{v:>10.6g}" for v in row) for row in _shown(m)]
    return "\n".join(indent + "[" + row + " ]" for row in rows)


def _angle(radians: float) -> str:
    degrees, radians = _shown(np.array([math.degrees(radians), radians]))
    return f"{degrees:.6g}° ({radians:.6g} rad)"


def as_text(e: Explanation) -> str:
    """The explanation as the lecture would write it, six significant digits."""
    q = Quaternion(e.q)
    r = e.results
    lines = [
        f"Rotate v = {_vec(e.vector)} by θ = {_angle(e.angle)} about the axis {_vec(e.axis)},"
        f" û = {_vec(e.unit_axis)}.",
        "",
        "0. The hard way: elementary rotations about x, y and z (the lecture's problem)",
        f"   α = atan2(u_y, u_z) = {_angle(e.alpha)}: Rx(α) turns û into the xz-plane",
        f"   β = atan2(−u_x, √(u_y² + u_z²)) = {_angle(e.beta)}: Ry(β) turns it onto z",
        "   M = Rx(α)⁻¹ Ry(β)⁻¹ Rz(θ) Ry(β) Rx(α) =",
        _matrix(e.composite_matrix, "     "),
        f"   M v = {_vec(r['composite'])}",
        "",
        "1. Rodrigues' vector formula: v' = cos θ v + (1 − cos θ)(v·û)û + sin θ (û × v)",
        f"   v' = {_vec(r['rodrigues'])}",
        "",
        "2. The quaternion sandwich: v' = q v q⁻¹, with v the pure quaternion (0, v)",
        f"   q   = cos(θ/2) + sin(θ/2)û = {_quat(e.q)}",
        f"   q̄   = {_quat(np.asarray(q.conj().array))}",
        f"   ‖q‖ = {float(q.norm()):.6g}",
        f"   q⁻¹ = q̄ / ‖q‖² = {_quat(np.asarray(q.inverse().array))}",
        f"   q v q⁻¹ = {_vec(r['sandwich'])}",
        "",
        "3. The homogeneous transform: [v', 1] = H [v, 1], H built from q",
        "   H =",
        _matrix(e.homogeneous_matrix, "     "),
        f"   H v = {_vec(r['homogeneous'])}",
        "",
        f"All four agree: the largest disagreement is {e.max_disagreement:.3g}.",
    ]
    return "\n".join(lines)
