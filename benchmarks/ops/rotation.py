"""The rotation family: vectors turned by quaternions, and interpolation between them."""

from __future__ import annotations

from functools import partial

from harness import Op

import quaternio as qn

SEED = 7  # random's: each call draws from a fresh generator of this seed, as the peers'

OPS = (
    # Element-wise: vector k by quaternion k.
    Op("rotate", qn.rotate, ("q", "v"), reads=7, writes=3, quaternion_result=False, latency=True),
    # Every vector by one quaternion, broadcast: it counts no reads.
    Op("rotate1", qn.rotate, ("q1", "v"), reads=3, writes=3, quaternion_result=False, latency=True),
    # One t for all pairs: it counts no reads.
    Op("slerp", qn.slerp, ("p", "q_near", "t"), reads=8, writes=4, quaternion_result=True),
    # Normal draws, normalized: its floor is writing the result.
    Op(
        "random",
        partial(qn.random, rng=SEED),
        ("n",),
        reads=0,
        writes=4,
        quaternion_result=True,
        takes_out=False,
        same_values=False,
    ),
)
