"""The keyframes family: interpolators over K keyframes, evaluated at N times."""

from __future__ import annotations

from harness import Array, Op

import quaternio as qn


def slerp_over_keyframes(keyframe_times: Array, keyframes: Array, times: Array) -> Array:
    """``qn.Slerp`` built over the keyframes (timed too: it is cheap) and evaluated."""
    result: Array = qn.Slerp(keyframe_times, keyframes)(times)
    return result


OPS = (
    # The keyframes are few: each time reads one value and writes a quaternion.
    Op(
        "Slerp",
        slerp_over_keyframes,
        ("keyframe_times", "keyframes", "times"),
        reads=1,
        writes=4,
        quaternion_result=True,
        takes_out=False,
        text="qn.Slerp(keyframe_times, keyframes)(times)",
    ),
)
