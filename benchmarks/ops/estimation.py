"""The estimation family: one rotation from many, the mean of N rotations and the
rotation that best aligns N vector pairs."""

from __future__ import annotations

from harness import Array, Op

import quaternio as qn


def align_vectors_rotation(a: Array, b: Array) -> Array:
    """The rotation of ``qn.align_vectors(a, b)``, without its residual."""
    rotation: Array = qn.align_vectors(a, b)[0]
    return rotation


OPS = (
    # N items in, one result out: the floor is reading them.
    Op("mean", qn.mean, ("q",), reads=4, writes=0, quaternion_result=True),
    Op(
        "align_vectors",
        align_vectors_rotation,
        ("v_turned", "v"),
        reads=6,
        writes=0,
        quaternion_result=True,
        takes_out=False,
        text="qn.align_vectors(a, b)[0]",
    ),
)
