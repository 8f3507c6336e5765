"""Composition: x̂ turned by p q (q first, then p) and by q p.

The picture on the conventions page, drawn when the documentation is built
(the plot directive of ``docs/conventions.md``); it runs standalone too.
"""

import matplotlib.pyplot as plt
import numpy as np

import quaternio as qn

q = qn.from_axis_angle([0, 0, 1], np.pi / 2)
p = qn.from_axis_angle([1, 0, 0], np.pi / 2)
s = np.linspace(0, 1, 30)
fig = plt.figure(figsize=(9, 4.2))
for index, (title, first, second) in enumerate([("p q", q, p), ("q p", p, q)]):
    ax = fig.add_subplot(1, 2, index + 1, projection="3d")
    start = np.array([1.0, 0.0, 0.0])
    leg1 = qn.rotate(qn.slerp(qn.identity(), first, s), start)
    leg2 = qn.rotate(qn.slerp(qn.identity(), second, s), leg1[-1])
    ax.plot(*leg1.T, "k--")
    ax.plot(*leg2.T, "k:")
    for point, colour, label in [(start, "tab:red", "x̂"), (leg2[-1], "tab:blue", "result")]:
        ax.quiver(0, 0, 0, *point, color=colour, arrow_length_ratio=0.1, label=label)
    ax.set(xlim=(-1, 1), ylim=(-1, 1), zlim=(-1, 1), xlabel="x", ylabel="y", zlabel="z")
    ax.set_box_aspect((1, 1, 1))
    ax.set_title(f"x̂ rotated by {title}")
    ax.legend(loc="upper left")
fig.tight_layout()
plt.show()
