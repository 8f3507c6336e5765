"""The lecture's worked example: x̂ rotated 90° about ẑ, by all three methods.

    python examples/worked_example.py

1. Rodrigues' vector formula  v' = cos θ v + (1 − cos θ)(v·û)û + sin θ (û × v)
2. The quaternion sandwich    v' = q v q⁻¹ with q = cos(θ/2) + sin(θ/2) û
3. The homogeneous transform  [v', 1] = H [v, 1] with H built from q

Then the same on 100,000 random axes, angles and vectors, to show the three agree
to rounding error everywhere, not just on one example.
"""

from __future__ import annotations

import numpy as np

import quaternio as qn


def worked_example() -> float:
    """Print the three results for x̂ about ẑ by 90°; return their largest disagreement."""
    v = np.array([1.0, 0.0, 0.0])
    axis = np.array([0.0, 0.0, 1.0])
    angle = np.pi / 2

    by_rodrigues = qn.rodrigues(v, axis, angle)
    q = qn.from_axis_angle(axis, angle)
    by_sandwich = qn.rotate(q, v)
    by_homogeneous = (qn.to_homogeneous(q) @ np.append(v, 1.0))[:3]

    print("x̂ rotated 90° about ẑ (expected ŷ = [0, 1, 0])")
    print(f"  q = {qn.Quaternion(q)}")
    for name, result in [
        ("Rodrigues' formula", by_rodrigues),
        ("q v q⁻¹", by_sandwich),
        ("H @ [v, 1]", by_homogeneous),
    ]:
        print(f"  {name:<20} {np.array2string(result, precision=6, suppress_small=True)}")
    results = np.array([by_rodrigues, by_sandwich, by_homogeneous])
    return float(np.abs(results - [0.0, 1.0, 0.0]).max())


def random_agreement(n: int = 100_000, seed: int = 0) -> float:
    """Largest difference between the three methods on n random rotations."""
    rng = np.random.default_rng(seed)
    axis = rng.normal(size=(n, 3))
    angle = rng.uniform(-np.pi, np.pi, n)
    v = rng.normal(size=(n, 3))
    q = qn.from_axis_angle(axis, angle)
    by_rodrigues = qn.rodrigues(v, axis, angle)
    by_sandwich = qn.rotate(q, v)
    by_homogeneous = np.einsum("nij,nj->ni", qn.to_homogeneous(q), np.c_[v, np.ones(n)])[:, :3]
    return float(
        max(np.abs(by_sandwich - by_rodrigues).max(), np.abs(by_homogeneous - by_rodrigues).max())
    )


def main() -> int:
    worst = worked_example()
    print(f"  largest difference from ŷ: {worst:.1e}")
    spread = random_agreement()
    print(f"100,000 random rotations: the three methods agree to {spread:.1e}")
    agree = worst < 1e-15 and spread < 1e-13
    print("all three methods agree" if agree else "THE METHODS DISAGREE")
    return 0 if agree else 1


if __name__ == "__main__":
    raise SystemExit(main())
