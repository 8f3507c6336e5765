# Type stub of the compiled core (src/quaternio/_core/module.cpp, in the build for
# the CPU that _gufuncs.py imports): one gufunc per table row, their single-item
# fast paths, the kernels' condition channel, the C bases of Quaternion and
# DualQuaternion, and which build it is. Call the gufuncs through the
# typed functions in quaternio, which validate. The gufuncs are not listed one by one: each is an
# np.ufunc named as its kernel, and the tables (_core/*.cpp) are the list.
from collections.abc import Callable
from types import ModuleType
from typing import Any

import numpy as np
import numpy.typing as npt
from typing_extensions import disjoint_base

_FloatArray = npt.NDArray[np.floating[Any]]

# single[gufunc]: the one-item fast path, called with the (name, value) pairs of the inputs.
single: dict[np.ufunc, Callable[[tuple[tuple[str, object], ...]], Any]]
_testing: ModuleType

@disjoint_base
class QuaternionBase:
    # The operators' operand and result types are those that Quaternion declares
    # (src/quaternio/_quaternion.py), which this base serves.
    _q: _FloatArray
    def __mul__(self, other: Any, /) -> Any: ...
    def __rmul__(self, other: Any, /) -> Any: ...
    def __truediv__(self, other: Any, /) -> Any: ...
    def __rtruediv__(self, other: Any, /) -> Any: ...
    def rotate(self, v: npt.ArrayLike, /) -> _FloatArray: ...

@disjoint_base
class DualQuaternionBase:
    # The operand and result types of `*` are those that DualQuaternion declares.
    _dq: _FloatArray
    def __mul__(self, other: Any, /) -> Any: ...
    def __rmul__(self, other: Any, /) -> Any: ...
    def transform(self, points: npt.ArrayLike, /) -> _FloatArray: ...

def take_conditions() -> list[str] | None: ...

# The CPU target of the build in use ("baseline", "x86-64-v3", "x86-64-v4").
cpu_target: str
# The environment variable that forces a target, and how _gufuncs.py picks one.
ENVIRONMENT_VARIABLE: str

def chosen_target(compiled: tuple[str, ...], supported: tuple[str, ...]) -> str: ...

# Every other name is a gufunc of a table row (mul, rotate, ...). stubtest does
# not take this for the runtime names, hence its allowlist (.ci/stubtest-allowlist.txt).
def __getattr__(name: str) -> np.ufunc: ...
