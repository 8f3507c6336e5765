"""The rotation family: vectors turned by quaternions, and interpolation between them."""

from __future__ import annotations

from harness import Op

import quaternio as qn

OPS = (
    # Element-wise: vector k by quaternion k.
    Op("rotate", qn.rotate, ("q", "v"), reads=7, writes=3, quaternion_result=False, latency=True),
    # Every vector by one quaternion, broadcast: it counts no reads.
    Op("rotate1", qn.rotate, ("q1", "v"), reads=3, writes=3, quaternion_result=False, latency=True),
    # One t for all pairs: it counts no reads.
    Op("slerp", qn.slerp, ("p", "q_near", "t"), reads=8, writes=4, quaternion_result=True),
)
