"""The euler family: rotations from and to Euler angles (intrinsic ZYX: yaw, pitch, roll)."""

from __future__ import annotations

from typing import Any

from harness import Array, Op

import quaternio as qn

SEQ = "ZYX"  # the aerospace sequence, the one most users mean by "Euler angles"


def from_euler(euler: Array, out: Array | None = None) -> Any:
    return qn.from_euler(SEQ, euler, out=out)


def to_euler(q: Array, out: Array | None = None) -> Any:
    return qn.to_euler(q, SEQ, out=out)


OPS = (
    Op(
        "from_euler",
        from_euler,
        ("euler",),
        reads=3,
        writes=4,
        quaternion_result=True,
        latency=True,
        label=f"qn.from_euler({SEQ!r}, angles)",
    ),
    Op(
        "to_euler",
        to_euler,
        ("q",),
        reads=4,
        writes=3,
        quaternion_result=False,
        latency=True,
        label=f"qn.to_euler(q, {SEQ!r})",
    ),
)
