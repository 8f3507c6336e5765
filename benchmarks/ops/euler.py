"""The euler family: rotations from and to Euler angles (intrinsic ZYX: yaw, pitch, roll)."""

from __future__ import annotations

from functools import partial

from harness import Op

import quaternio as qn

SEQ = "ZYX"  # the aerospace sequence, the one most users mean by "Euler angles"

OPS = (
    Op(
        "from_euler",
        partial(qn.from_euler, SEQ),
        ("euler",),
        reads=3,
        writes=4,
        quaternion_result=True,
        latency=True,
    ),
    Op(
        "to_euler",
        partial(qn.to_euler, seq=SEQ),
        ("q",),
        reads=4,
        writes=3,
        quaternion_result=False,
        latency=True,
    ),
)
