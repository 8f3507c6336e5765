"""The dual family: rigid motions (rotation, then translation) as unit dual quaternions."""

from __future__ import annotations

from harness import Op

import quaternio as qn

from .inputs import BONES

# Dual quaternions are compared up to sign, as quaternions are: dq and −dq are one motion.
OPS = (
    Op(
        "dual_mul",
        qn.dual.mul,
        ("dq_a", "dq_b"),
        reads=16,
        writes=8,
        quaternion_result=True,
        latency=True,
    ),
    Op(
        "dual_transform",
        qn.dual.transform,
        ("dq_a", "v"),
        reads=11,
        writes=3,
        quaternion_result=False,
        latency=True,
    ),
    # One motion moving a point cloud: the motion is read once.
    Op(
        "dual_transform1",
        qn.dual.transform,
        ("dq1", "v"),
        reads=3,
        writes=3,
        quaternion_result=False,
    ),
    # Skinning: each vertex's BONES motions and weights in, one motion out.
    Op(
        "dual_blend",
        qn.dual.blend,
        ("bones", "bone_weights"),
        reads=9 * BONES,
        writes=8,
        quaternion_result=True,
    ),
)
