"""Rotations are active and right-handed: 90° about ẑ takes x̂ to ŷ and ŷ to −x̂.

The picture on the conventions page, drawn when the documentation is built
(the plot directive of ``docs/conventions.md``); it runs standalone too.
"""

import matplotlib.pyplot as plt
import numpy as np

import quaternio as qn

fig = plt.figure(figsize=(5, 4.5))
ax = fig.add_subplot(projection="3d")
steps = qn.from_axis_angle([0, 0, 1], np.linspace(0, np.pi / 2, 30))
for vector, colour in [([1, 0, 0], "tab:red"), ([0, 1, 0], "tab:green")]:
    arc = qn.rotate(steps, vector)
    end = arc[-1]
    ax.quiver(0, 0, 0, *vector, color=colour, alpha=0.35, arrow_length_ratio=0.1)
    ax.quiver(0, 0, 0, *end, color=colour, arrow_length_ratio=0.1)
    ax.plot(*(0.8 * arc).T, color=colour, ls="--")
ax.quiver(0, 0, 0, 0, 0, 1.2, color="black", arrow_length_ratio=0.08)
ax.text(0, 0, 1.3, "axis ẑ")
ax.set(xlim=(-1, 1), ylim=(-1, 1), zlim=(0, 1.3), xlabel="x", ylabel="y", zlabel="z")
ax.set_box_aspect((2, 2, 1.3))
ax.view_init(elev=35, azim=-60)
plt.show()
