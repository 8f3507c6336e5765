"""quaternio: quaternions and 3D rotations as NumPy gufuncs over a small C++ core.

Conventions: a quaternion is the last axis (length 4) of an array, scalar first,
``(w, x, y, z) = w + xi + yj + zk``, with Hamilton's rules (``i j = k``). Vectors
are the last axis of length 3; matrices act on column vectors. Rotations are
active and right-handed; angles are radians unless ``degrees=True``. Scalar-last
data (SciPy, ROS, Unity, Eigen) goes through :func:`from_xyzw` / :func:`to_xyzw`.

>>> import quaternio as qn
>>> q = qn.from_axis_angle([0, 0, 1], 90, degrees=True)
>>> bool(np.allclose(qn.rotate(q, [1, 0, 0]), [0, 1, 0]))
True
>>> qn.i * qn.j == qn.k
True
"""

from ._functions import (
    conj,
    from_axis_angle,
    from_matrix,
    from_xyzw,
    inv,
    mul,
    norm,
    normalize,
    rodrigues,
    rotate,
    to_axis_angle,
    to_homogeneous,
    to_matrix,
    to_xyzw,
)
from ._quaternion import Quaternion, i, j, k
from ._version import __version__

__all__ = [
    "Quaternion",
    "__version__",
    "conj",
    "from_axis_angle",
    "from_matrix",
    "from_xyzw",
    "i",
    "inv",
    "j",
    "k",
    "mul",
    "norm",
    "normalize",
    "rodrigues",
    "rotate",
    "to_axis_angle",
    "to_homogeneous",
    "to_matrix",
    "to_xyzw",
]
