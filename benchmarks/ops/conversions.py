"""The conversions family: quaternions from and to matrices, axis-angle and rotation vectors."""

from __future__ import annotations

from harness import Op

import quaternio as qn

OPS = (
    Op("to_matrix", qn.to_matrix, ("q",), reads=4, writes=9, quaternion_result=False, latency=True),
    Op("from_matrix", qn.from_matrix, ("m",), reads=9, writes=4, quaternion_result=True),
    Op(
        "from_axis_angle",
        qn.from_axis_angle,
        ("axis", "angle"),
        reads=4,
        writes=4,
        quaternion_result=True,
        latency=True,
    ),
    Op("from_rotvec", qn.from_rotvec, ("rotvec",), reads=3, writes=4, quaternion_result=True),
)
