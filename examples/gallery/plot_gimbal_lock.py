"""
Euler angles and gimbal lock
============================

Yaw, pitch and roll (the intrinsic sequence ``"ZYX"``) describe every rotation,
but not always uniquely. At a pitch of ±90° the first and last axes line up,
and only a combination of yaw and roll matters: one degree of freedom is lost.

The maps show, for a fixed pitch, how far each (yaw, roll) pair is from the
rotation (yaw, roll) = (0°, 0°), measured by :func:`quaternio.angle_between`
(the geodesic distance on the rotations, in degrees). At a pitch of 45° only
the origin is at distance zero; at 90° a whole line of pairs is the same
rotation, along which ``yaw − roll`` is constant.
"""

import warnings

import matplotlib.pyplot as plt
import numpy as np

import quaternio as qn

yaw, roll = np.meshgrid(np.linspace(-180, 180, 121), np.linspace(-180, 180, 121))

fig, axes = plt.subplots(1, 2, figsize=(10, 4.6), sharey=True)
for ax, pitch in zip(axes, [45, 90], strict=True):
    angles = np.stack([yaw, np.full_like(yaw, pitch), roll], axis=-1)
    q = qn.from_euler("ZYX", angles, degrees=True)  # (121, 121, 4)
    reference = qn.from_euler("ZYX", [0, pitch, 0], degrees=True)
    distance = qn.angle_between(q, reference, degrees=True)
    image = ax.pcolormesh(yaw, roll, distance, cmap="viridis", shading="auto")
    ax.contour(yaw, roll, distance, levels=[1.0], colors="white", linewidths=1)
    ax.set(xlabel="yaw (degrees)", title=f"pitch = {pitch}°", aspect="equal")
axes[0].set_ylabel("roll (degrees)")
fig.colorbar(image, ax=axes, label="angle to (yaw, roll) = (0°, 0°), degrees")
plt.show()

# %%
# At the lock, the angles cannot be recovered: :func:`quaternio.to_euler`
# gives one of the equivalent triples (the third angle set to zero, as SciPy
# does) and says so with a ``UserWarning``.

q = qn.from_euler("ZYX", [30, 90, 10], degrees=True)
with warnings.catch_warnings(record=True) as caught:
    warnings.simplefilter("always")
    back = qn.to_euler(q, "ZYX", degrees=True)
print("angles read back:", np.round(back, 10))
print("warning:", caught[0].message)
assert np.allclose(qn.angle_between(qn.from_euler("ZYX", back, degrees=True), q), 0, atol=1e-7)
