"""
Frames rotating about an arbitrary axis
=======================================

The lecture's problem: rotate about an axis that is none of x, y and z. With a
quaternion it is one call: ``q = (cos θ/2, sin θ/2 û)`` for the unit axis ``û``,
and ``q v q⁻¹`` turns each vector. Here the coordinate frame (x̂, ŷ, ẑ) turns
about ``û = (1, 1, 1)/√3`` in steps of 30°; after 120° the axes have swapped
places (x̂ → ŷ → ẑ → x̂), as the symmetry of that axis says they must.
"""

import matplotlib.pyplot as plt
import numpy as np

import quaternio as qn

axis = np.array([1.0, 1.0, 1.0]) / np.sqrt(3)
angles = np.radians(np.arange(0, 121, 30))  # 0°, 30°, ..., 120°
q = qn.from_axis_angle(axis, angles)  # shape (5, 4): one quaternion per angle
basis = np.eye(3)  # the rows are x̂, ŷ, ẑ

# Broadcasting: (5, 1, 4) quaternions by (3, 3) vectors gives (5, 3, 3) frames.
frames = qn.rotate(q[:, None, :], basis)

# After 120° the frame is the original one with its axes cycled.
print(np.round(frames[-1], 12) + 0.0)  # + 0.0: no signed zeros
assert np.allclose(frames[-1], basis[[1, 2, 0]])

fig = plt.figure(figsize=(6, 6))
ax = fig.add_subplot(projection="3d")
colours = ["tab:red", "tab:green", "tab:blue"]
for step, frame in enumerate(frames):
    alpha = 0.25 + 0.75 * step / (len(frames) - 1)
    for vector, colour in zip(frame, colours, strict=True):
        ax.quiver(0, 0, 0, *vector, color=colour, alpha=alpha, arrow_length_ratio=0.08)

# The axis itself, and the circle the tip of x̂ travels around it.
ax.plot(*np.stack([-0.3 * axis, 1.4 * axis]).T, color="black", lw=2, label="axis û")
path = qn.rotate(qn.from_axis_angle(axis, np.linspace(0, 2 * np.pi, 100)), basis[0])
ax.plot(*path.T, color="tab:red", ls=":", label="path of the tip of x̂")

ax.set(xlim=(-1, 1), ylim=(-1, 1), zlim=(-1, 1), xlabel="x", ylabel="y", zlabel="z")
ax.set_box_aspect((1, 1, 1))
ax.view_init(elev=20, azim=30)
ax.legend(loc="upper left")
ax.set_title("x̂, ŷ, ẑ turned 0°, 30°, …, 120° about (1, 1, 1)/√3")
plt.show()
