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

from typing import TYPE_CHECKING

# The module functions, one private module per family (each lists its own in __all__).
from . import (
    _algebra,
    _config,
    _conversions,
    _estimation,
    _euler,
    _interpolation,
    _keyframes,
    _kinematics,
    _rotation,
    _symmetry,
)

# Rigid motions: a namespace of their own (quaternio.dual.mul, ...), whose names
# would otherwise clash with the quaternion functions.
from . import dual as dual
from ._algebra import *  # noqa: F403
from ._config import *  # noqa: F403
from ._conversions import *  # noqa: F403
from ._dual_quaternion import DualQuaternion as DualQuaternion
from ._estimation import *  # noqa: F403
from ._euler import *  # noqa: F403
from ._interpolation import *  # noqa: F403
from ._keyframes import *  # noqa: F403
from ._kinematics import *  # noqa: F403
from ._quaternion import Quaternion as Quaternion  # `as`: re-exported, for type checkers
from ._quaternion import i as i
from ._quaternion import j as j
from ._quaternion import k as k
from ._rotation import *  # noqa: F403
from ._symmetry import *  # noqa: F403
from ._version import __version__ as __version__

if not TYPE_CHECKING:
    # The families' own __all__ lists, joined. Hidden from type checkers, which
    # read only a literal __all__ and would then export nothing else; without
    # one they export what the star imports above re-export, the same names.
    __all__ = [
        "DualQuaternion",
        "Quaternion",
        "__version__",
        "dual",
        "i",
        "j",
        "k",
        *_algebra.__all__,
        *_rotation.__all__,
        *_conversions.__all__,
        *_euler.__all__,
        *_interpolation.__all__,
        *_kinematics.__all__,
        *_keyframes.__all__,
        *_symmetry.__all__,
        *_estimation.__all__,
        *_config.__all__,
    ]
