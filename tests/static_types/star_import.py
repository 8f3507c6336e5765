"""Static check: ``from quaternio import *`` gives the typed functions and the object.

Not run by pytest: `.ci/run` type-checks this file with `mypy --strict`.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt
from typing_extensions import assert_type

from quaternio import *  # noqa: F403

Float64 = npt.NDArray[np.float64]

assert_type(mul([1, 0, 0, 0], [0, 1, 0, 0]), Float64)  # noqa: F405
assert_type(canonical([1, 0, 0, 0]), Float64)  # noqa: F405
assert_type(to_axis_angle([1, 0, 0, 0]), tuple[Float64, np.float64])  # noqa: F405
assert_type(Quaternion(1.0), Quaternion)  # noqa: F405
assert_type(DualQuaternion.identity(), DualQuaternion)  # noqa: F405
