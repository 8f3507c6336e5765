"""The typed module functions, one module per family, re-exported here.

``_algebra``, ``_rotation`` and ``_conversions`` (and each new family) hold the
functions; each validates its arguments and calls one compiled gufunc
(``_validation.call``). The conventions they share are in ``quaternio``'s
module docstring.
"""

from ._algebra import *  # noqa: F403
from ._algebra import __all__ as _algebra_all
from ._conversions import *  # noqa: F403
from ._conversions import __all__ as _conversions_all
from ._rotation import *  # noqa: F403
from ._rotation import __all__ as _rotation_all

__all__ = sorted([*_algebra_all, *_rotation_all, *_conversions_all])
