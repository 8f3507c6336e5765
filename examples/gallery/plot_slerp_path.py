"""
A slerp path on the sphere
==========================

``slerp(p, q, t)`` walks the great arc from ``p`` to ``q`` at a constant angular
rate. Following what it does to one vector, the rotated vector runs along a
circle on the unit sphere; ``nlerp`` (normalized linear interpolation) takes the
same path but not at the same pace: it is faster in the middle of the arc. The
second plot shows the angle from ``p`` against ``t``: a straight line for
slerp, an S for nlerp.
"""

import matplotlib.pyplot as plt
import numpy as np

import quaternio as qn

p = qn.identity()
q = qn.from_euler("ZYX", [150, -40, 20], degrees=True)
t = np.linspace(0, 1, 13)

by_slerp = qn.slerp(p, q, t)  # (13, 4): t broadcasts against the endpoints
by_nlerp = qn.nlerp(p, q, t)

v = np.array([1.0, 0.0, 0.0])
path_slerp = qn.rotate(by_slerp, v)
path_nlerp = qn.rotate(by_nlerp, v)

# The same rotations at the ends, and the same path in between: only the pace differs.
assert np.allclose(qn.angle_between(by_slerp[[0, -1]], [p, q]), 0, atol=1e-12)
assert np.allclose(np.linalg.norm(path_slerp, axis=-1), 1)

fig = plt.figure(figsize=(10, 4.8))
ax = fig.add_subplot(1, 2, 1, projection="3d")
u, w = np.meshgrid(np.linspace(0, 2 * np.pi, 30), np.linspace(0, np.pi, 15))
ax.plot_wireframe(np.cos(u) * np.sin(w), np.sin(u) * np.sin(w), np.cos(w), color="0.85", lw=0.5)
ax.plot(*path_slerp.T, "o-", color="tab:blue", label="slerp")
ax.plot(*path_nlerp.T, "x", color="tab:orange", ms=8, label="nlerp")
ax.set_box_aspect((1, 1, 1))
ax.set_axis_off()
ax.legend(loc="upper left")
ax.set_title("x̂ rotated by the interpolated rotations")

ax2 = fig.add_subplot(1, 2, 2)
total = qn.angle_between(p, q, degrees=True)
fine = np.linspace(0, 1, 200)
ax2.plot(fine, qn.angle_between(p, qn.slerp(p, q, fine), degrees=True), label="slerp")
ax2.plot(fine, qn.angle_between(p, qn.nlerp(p, q, fine), degrees=True), label="nlerp")
ax2.plot([0, 1], [0, total], "k:", lw=1, label="constant rate")
ax2.set(xlabel="t", ylabel="angle from p (degrees)")
ax2.legend()
ax2.set_title(f"the whole arc: {total:.1f}°")
fig.tight_layout()
plt.show()
