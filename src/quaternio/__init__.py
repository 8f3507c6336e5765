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

# The module functions, one private module per family (each lists its own in __all__).
from . import _algebra, _conversions, _rotation
from ._algebra import *  # noqa: F403
from ._conversions import *  # noqa: F403
from ._quaternion import Quaternion, i, j, k
from ._rotation import *  # noqa: F403
from ._version import __version__

__all__ = ["Quaternion", "__version__", "i", "j", "k"]
__all__ += _algebra.__all__
__all__ += _rotation.__all__
__all__ += _conversions.__all__
