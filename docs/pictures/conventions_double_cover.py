"""The double cover: a turn by θ + 2π is −q, the same rotation as q.

The picture on the conventions page, drawn when the documentation is built
(the plot directive of ``docs/conventions.md``); it runs standalone too.
"""

import matplotlib.pyplot as plt
import numpy as np

import quaternio as qn

theta = np.linspace(0, 4 * np.pi, 400)
q = qn.from_axis_angle([0, 0, 1], theta)
tip = qn.rotate(q, [1, 0, 0])
degrees = np.degrees(theta)
fig, (left, right) = plt.subplots(1, 2, figsize=(9, 3.4), sharex=True)
left.plot(degrees, q[:, 0], label="w = cos θ/2")
left.plot(degrees, q[:, 3], label="z = sin θ/2")
left.set(xlabel="θ (degrees)", title="the quaternion")
right.plot(degrees, tip[:, 0], label="x")
right.plot(degrees, tip[:, 1], label="y")
right.set(xlabel="θ (degrees)", title="x̂ rotated by it")
for ax in (left, right):
    ax.axvline(360, color="0.6", ls=":")
    ax.set_xticks([0, 180, 360, 540, 720])
    ax.legend(loc="lower left")
fig.tight_layout()
plt.show()
