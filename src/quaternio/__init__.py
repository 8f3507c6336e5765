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

from . import _functions
from ._functions import *  # noqa: F403  (the module functions; see _functions.__all__)
from ._quaternion import Quaternion, i, j, k
from ._version import __version__

__all__ = ["Quaternion", "__version__", "i", "j", "k"]
__all__ += _functions.__all__
