"""
Aligning a point cloud
======================

Two scans of the same object, one turned and shifted and both noisy: which
rotation takes one onto the other? Centring both clouds removes the shift, and
:func:`quaternio.align_vectors` solves the rest (Wahba's problem, the Kabsch
algorithm): the rotation ``q`` minimizing ``Σ ‖aᵢ − q bᵢ q⁻¹‖²``. It returns
``q`` with the residual ``rssd``.
"""

import matplotlib.pyplot as plt
import numpy as np

import quaternio as qn

rng = np.random.default_rng(7)

# An object to scan: points on a trefoil knot, thickened a little.
s = rng.uniform(0, 2 * np.pi, 600)
model = np.stack(
    [np.sin(s) + 2 * np.sin(2 * s), np.cos(s) - 2 * np.cos(2 * s), -np.sin(3 * s)], axis=-1
)
model += rng.normal(scale=0.08, size=model.shape)

true_q = qn.from_axis_angle([1, -2, 0.5], 2.0)  # the unknown pose
shift = np.array([4.0, -1.0, 2.0])
scan = qn.rotate(true_q, model) + shift + rng.normal(scale=0.05, size=model.shape)

# Centre both clouds, then align the model's vectors onto the scan's.
found, rssd = qn.align_vectors(scan - scan.mean(axis=0), model - model.mean(axis=0))
error = qn.angle_between(found, true_q, degrees=True)
print(f"recovered within {error:.3f}°, rssd = {rssd:.3f}")
assert error < 1.0

aligned = qn.rotate(found, model - model.mean(axis=0)) + scan.mean(axis=0)

fig = plt.figure(figsize=(10, 4.8))
for index, (title, cloud) in enumerate(
    [("before: model and scan", model), ("after: the model rotated by q", aligned)]
):
    ax = fig.add_subplot(1, 2, index + 1, projection="3d")
    ax.scatter(*scan.T, s=4, color="tab:blue", label="scan")
    ax.scatter(*cloud.T, s=4, color="tab:orange", label="model")
    ax.set_box_aspect((1, 1, 1))
    ax.set_title(title)
    ax.legend(loc="upper left")
fig.tight_layout()
plt.show()
