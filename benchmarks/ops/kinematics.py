"""The kinematics family: one exact step at a constant angular velocity, and back."""

from __future__ import annotations

from harness import Op

import quaternio as qn

OPS = (
    # One dt for all items: it counts no reads.
    Op("integrate", qn.integrate, ("q", "omega", "dt"), reads=7, writes=4, quaternion_result=True),
    Op(
        "angular_velocity",
        qn.angular_velocity,
        ("p", "q", "dt"),
        reads=8,
        writes=3,
        quaternion_result=False,
    ),
)
