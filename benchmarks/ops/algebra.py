"""The algebra family: products, conjugates, norms and inverses."""

from __future__ import annotations

from harness import Op

import quaternio as qn

OPS = (
    Op("mul", qn.mul, ("p", "q"), reads=8, writes=4, quaternion_result=True, latency=True),
    Op("conj", qn.conj, ("q",), reads=4, writes=4, quaternion_result=True),
    Op("normalize", qn.normalize, ("q_raw",), reads=4, writes=4, quaternion_result=True),
    # Unit inputs: a SciPy Rotation holds unit quaternions, so its inv() is a conjugate
    # while the others divide by ‖q‖²; all return the same numbers.
    Op("inv", qn.inv, ("q",), reads=4, writes=4, quaternion_result=True),
    # exp of a pure quaternion (the rotation of twice its vector); log of a unit one.
    # Quaternion results, read back through each peer's own type.
    Op("exp", qn.exp, ("half_rotvec",), reads=4, writes=4, quaternion_result=True),
    Op("log", qn.log, ("q",), reads=4, writes=4, quaternion_result=True),
)
