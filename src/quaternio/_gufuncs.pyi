# Type stub of the compiled core (src/quaternio/_core/module.cpp): one gufunc per
# operation. Call them through the typed functions in quaternio, which validate.
import numpy as np

mul: np.ufunc
conj: np.ufunc
norm: np.ufunc
normalize: np.ufunc
inv: np.ufunc
rotate: np.ufunc
rodrigues: np.ufunc
slerp: np.ufunc
from_axis_angle: np.ufunc
to_axis_angle: np.ufunc
from_rotvec: np.ufunc
to_rotvec: np.ufunc
to_matrix: np.ufunc
to_homogeneous: np.ufunc
from_matrix: np.ufunc
from_xyzw: np.ufunc
to_xyzw: np.ufunc
