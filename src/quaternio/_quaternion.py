"""``Quaternion``: an immutable object over an array of quaternions.

It holds one float array of shape ``(..., 4)`` (a single quaternion has shape
``(4,)``) and writes the algebra as the lecture does: ``p * q``, ``q.conj()``,
``q.rotate(v)``. It adds no mathematics of its own: products, inverses, norms
and conversions call the module functions in ``quaternio``; sums and real
scalings are NumPy's element-wise arithmetic on the four components.

Its storage is the C base class ``QuaternionBase`` (``_core/quaternion_type.cpp``),
which keeps a single quaternion as four numbers and computes ``p * q``, ``p / q``
and ``q.rotate(v)`` for single ones with the same kernels the gufuncs use, at
the cost of a C call; every other case comes back to the methods here.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Callable
from typing import TYPE_CHECKING, Any, Literal, SupportsIndex, TypeAlias, cast, overload

import numpy as np
import numpy.typing as npt
from numpy.typing import ArrayLike, DTypeLike

from . import (
    _algebra,
    _conversions,
    _estimation,
    _euler,
    _interpolation,
    _kinematics,
    _rotation,
    _symmetry,
)
from ._batch import Batch
from ._gufuncs import DualQuaternionBase, QuaternionBase
from ._notation import format_quaternion, parse_quaternion
from ._validation import (
    QUATERNION,
    FloatArray,
    as_array,
    check_core,
    computation_dtype,
    huge_int_as_float,
    is_lazy,
)

# What the operators take beside a Quaternion: another one, or a real scalar
# (bool and int are float's subtypes to a type checker).
_RealScalar: TypeAlias = float | np.integer[Any] | np.floating[Any] | np.bool_
_BoolResult: TypeAlias = bool | npt.NDArray[np.bool_]
_IntArray: TypeAlias = npt.NDArray[np.int64]
# A result with no core axes (an angle, align_vectors' rssd): a NumPy scalar for
# one item, an array for a batch.
_ScalarOrArray: TypeAlias = FloatArray | np.floating[Any]


def _real(value: object) -> Any:
    """``value`` as a real scalar NumPy computes with, or None if it is not a real number.

    Python and NumPy ints, floats and bools pass as they are (so NumPy's promotion
    rules apply); other ``numbers.Real`` such as ``Fraction`` become floats.
    """
    if type(value) is int and not -(2**63) <= value < 2**63:
        return huge_int_as_float("the real operand", value)  # NumPy cannot hold it as an int
    if type(value) in (int, float, bool) or isinstance(value, (np.integer, np.floating, np.bool_)):
        return None if isinstance(value, np.timedelta64) else value
    if isinstance(value, numbers.Real):
        return float(value)
    return None


def _float_dtype(dtype: DTypeLike | None, default: np.dtype[Any]) -> np.dtype[Any]:
    if dtype is None:
        return default
    chosen = np.dtype(dtype)
    if chosen not in (np.dtype(np.float32), np.dtype(np.float64)):
        raise TypeError(f"dtype must be float32 or float64; got {chosen}")
    return chosen


def _frozen(array: FloatArray, name: str = "Quaternion") -> FloatArray:
    """``array``'s values, read-only for good.

    A single quaternion is copied into an immutable bytes object: the C base keeps
    it inline too, and no flag may ever let the two differ. A batch becomes a
    read-only view of itself made read-only (a view of a read-only array cannot be
    made writeable again; only its owner, ``.base``, could be).
    """
    if is_lazy(array):  # a classmethod or method given a Dask operand
        raise _lazy_error(name)
    if array.ndim == 1:
        single: FloatArray = np.frombuffer(array.tobytes(), dtype=array.dtype)
        return single
    array.flags.writeable = False
    view: FloatArray = array.view()
    view.flags.writeable = False
    return view


def _lazy_error(name: str) -> TypeError:
    """The refusal of a Dask operand by the object layer, which holds its numbers in memory."""
    functions = (
        "quaternio.dual.mul(a, b), quaternio.dual.transform(dq, points), ..."
        if name == "DualQuaternion"
        else "qn.mul(p, q), qn.rotate(q, v), qn.slerp(p, q, t), ..."
    )
    return TypeError(
        f"{name} holds its numbers in memory and would compute a Dask array at once; "
        f"call the module functions on the Dask arrays instead, which stay lazy "
        f"({functions}), or compute it first ({name}(x.compute()))"
    )


def _scalar_or_array(array: FloatArray) -> float | FloatArray:
    return float(array) if array.ndim == 0 else _frozen(array)


class Quaternion(QuaternionBase, Batch["Quaternion"]):
    """One quaternion ``w + xi + yj + zk``, or a batch of them, immutable.

    Conventions are those of the module functions: scalar first ``(w, x, y, z)``,
    Hamilton's rules (``i * j == k``), active right-handed rotations, radians.

    Construct from four components (scalars or broadcastable arrays), from one
    array of shape ``(..., 4)``, from text in the notation ``repr`` prints, from a
    real number, or from another ``Quaternion``.

    Parameters
    ----------
    *components : Quaternion, array_like, str, or four array_like
        One value (a ``Quaternion``, an array of shape ``(..., 4)``, text such as
        ``"1 + 2i - 3j + 0.5k"``, or a real number), or the four components
        ``w, x, y, z`` (scalars or arrays that broadcast together).
    dtype : {float32, float64}, optional
        Overrides the dtype taken from the input, which follows the module
        functions: float32 stays float32, everything else is float64.

    Notes
    -----
    ``str(q)`` is the notation alone, with the shortest digits that read back to the
    same numbers, so ``Quaternion(str(q)) == q``; text parses as float64, so a
    float32 quaternion reads back with ``Quaternion(str(q), dtype=np.float32)``.
    Products with ``*`` and ``/`` (``p / q`` is ``p * q⁻¹``), sums, differences and
    negation work between quaternions and with real scalars; ``abs(q)`` is the
    norm; ``==`` is exact and element-wise. ``q ** n`` for an integer ``n`` is
    the product of ``|n|`` factors (then its inverse for ``n < 0``), exact where
    the products are (``i ** 2 == -1``); ``q ** t`` for another real ``t`` is
    :meth:`power`; ``b ** q`` for a real ``b > 0`` is ``exp(q ln b)``. The
    constants ``i``, ``j`` and ``k`` take the dtype of the quaternion beside
    them (0 and 1 are exact in float32), so ``q32 * i`` stays float32. Any
    other operand (an array, a list, text, a complex number, a
    ``DualQuaternion``) raises a ``TypeError`` that says what to write instead,
    such as ``Quaternion(arr) * q`` or the module functions on arrays
    (``qn.mul(arr, q.array)``). A Dask array is refused with a ``TypeError``:
    the object holds its numbers in memory; the module functions keep Dask
    arrays lazy.

    Examples
    --------
    >>> Quaternion(1, 2, -3, 0.5)
    Quaternion(1 + 2i - 3j + 0.5k)
    >>> Quaternion("1 + 2i - 3j + 0.5k") == Quaternion([1, 2, -3, 0.5])
    True
    """

    # The array lives in QuaternionBase (C), which also holds a single quaternion
    # inline and runs `*`, `/` and rotate() on single ones without NumPy; it calls
    # the methods _mul, _rmul, _truediv, _rtruediv and _rotate below otherwise.
    __slots__ = ()
    __hash__ = None  # type: ignore[assignment]  # compares element-wise, like arrays

    # Batch (the shape, len, indexing, iteration, np.asarray, != and a batch's repr).
    _NAME = "Quaternion"
    _NOUN = "quaternion"
    _PARTS = ".w, .x, .y, .z or .array"

    @property
    def _items(self) -> FloatArray:
        return self._q

    def _result(self, array: FloatArray) -> Quaternion:
        return Quaternion._wrap(array)

    @overload
    def __init__(
        self, value: Quaternion | ArrayLike | str, /, *, dtype: DTypeLike | None = None
    ) -> None: ...
    @overload
    def __init__(
        self,
        w: ArrayLike,
        x: ArrayLike,
        y: ArrayLike,
        z: ArrayLike,
        /,
        *,
        dtype: DTypeLike | None = None,
    ) -> None: ...
    def __init__(self, *components: Any, dtype: DTypeLike | None = None) -> None:
        if any(is_lazy(c) for c in components):
            raise _lazy_error("Quaternion")
        if len(components) == 4:
            given = [as_array(name, c) for name, c in zip("wxyz", components, strict=True)]
            try:
                arrays = np.broadcast_arrays(*given)
            except ValueError:
                shapes = ", ".join(str(np.shape(a)) for a in given)
                raise ValueError(
                    f"w, x, y and z do not broadcast together: shapes {shapes}"
                ) from None
            chosen = _float_dtype(dtype, computation_dtype(components, arrays))
            self._q = _frozen(np.stack(arrays, axis=-1).astype(chosen))
            return
        if len(components) != 1:
            raise TypeError(
                "Quaternion() takes one value or the four components w, x, y, z; "
                f"got {len(components)} arguments"
            )
        (value,) = components
        if isinstance(value, Quaternion):
            source: Any = value._q
        elif isinstance(value, str):
            source = np.array(parse_quaternion(value))
        elif (real := _real(value)) is not None:
            scalar = as_array("value", real)  # refuses long double, as arrays are
            source = np.zeros(4, dtype=computation_dtype([real], [scalar]))
            source[0] = real
        else:
            source = as_array("value", value)
            check_core("value", source, QUATERNION)
        chosen = _float_dtype(dtype, computation_dtype([source], [source]))
        self._q = _frozen(np.array(source, dtype=chosen))

    def __reduce__(self) -> tuple[type[Quaternion], tuple[FloatArray]]:
        # Pickle and copy through the constructor, which copies and freezes the array.
        return (Quaternion, (self._q,))

    @classmethod
    def _wrap(cls, array: FloatArray) -> Quaternion:
        """A Quaternion over a fresh result array, without copying it."""
        q = cls.__new__(cls)
        q._q = _frozen(array)
        return q

    # ---------------------------------------------------------------- constructors

    @classmethod
    def identity(
        cls,
        shape: SupportsIndex | tuple[SupportsIndex, ...] = (),
        dtype: DTypeLike = np.float64,
    ) -> Quaternion:
        """The identity rotation ``1 + 0i + 0j + 0k``, or a batch of them of ``shape``.

        See :func:`quaternio.identity`.

        Parameters
        ----------
        shape : int or tuple of int, optional
            The batch shape; ``()`` (the default) for a single quaternion.
        dtype : {float64, float32}, optional
            The dtype of the components.

        Returns
        -------
        Quaternion

        Examples
        --------
        >>> Quaternion.identity()
        Quaternion(1 + 0i + 0j + 0k)
        """
        return cls._wrap(_rotation.identity(shape, dtype))

    @classmethod
    def random(
        cls,
        shape: SupportsIndex | tuple[SupportsIndex, ...] = (),
        rng: int | np.random.Generator | None = None,
        dtype: DTypeLike = np.float64,
    ) -> Quaternion:
        """Random rotations, uniform on SO(3); see :func:`quaternio.random`.

        Parameters
        ----------
        shape : int or tuple of int, optional
            The batch shape; ``()`` (the default) for a single quaternion.
        rng : int, numpy.random.Generator or None, optional
            A seed or a Generator; None for fresh entropy.
        dtype : {float64, float32}, optional
            The dtype of the components.

        Returns
        -------
        Quaternion

        Examples
        --------
        >>> Quaternion.random(rng=3) == Quaternion.random(rng=3)
        True
        """
        return cls._wrap(_rotation.random(shape, rng, dtype))

    @classmethod
    def from_two_vectors(cls, a: ArrayLike, b: ArrayLike) -> Quaternion:
        """The shortest-arc rotation from ``a`` to ``b``; see :func:`quaternio.from_two_vectors`.

        Parameters
        ----------
        a, b : array_like, shape (..., 3)
            Non-zero vectors.

        Returns
        -------
        Quaternion

        Examples
        --------
        >>> q = Quaternion.from_two_vectors([1, 0, 0], [0, 0, 5])
        >>> bool(np.allclose(q.rotate([1, 0, 0]), [0, 0, 1]))
        True
        """
        return cls._wrap(_rotation.from_two_vectors(a, b))

    @overload
    @classmethod
    def align_vectors(
        cls,
        a: ArrayLike,
        b: ArrayLike,
        weights: ArrayLike | None = None,
        return_sensitivity: Literal[False] = False,
    ) -> tuple[Quaternion, _ScalarOrArray]: ...
    @overload
    @classmethod
    def align_vectors(
        cls,
        a: ArrayLike,
        b: ArrayLike,
        weights: ArrayLike | None = None,
        *,
        return_sensitivity: Literal[True],
    ) -> tuple[Quaternion, _ScalarOrArray, FloatArray]: ...
    @overload
    @classmethod
    def align_vectors(
        cls,
        a: ArrayLike,
        b: ArrayLike,
        weights: ArrayLike | None,
        return_sensitivity: Literal[True],
    ) -> tuple[Quaternion, _ScalarOrArray, FloatArray]: ...
    @overload
    @classmethod
    def align_vectors(
        cls,
        a: ArrayLike,
        b: ArrayLike,
        weights: ArrayLike | None = None,
        return_sensitivity: bool = False,
    ) -> tuple[Quaternion, _ScalarOrArray] | tuple[Quaternion, _ScalarOrArray, FloatArray]: ...
    @classmethod
    def align_vectors(
        cls,
        a: ArrayLike,
        b: ArrayLike,
        weights: ArrayLike | None = None,
        return_sensitivity: bool = False,
    ) -> tuple[Quaternion, _ScalarOrArray] | tuple[Quaternion, _ScalarOrArray, FloatArray]:
        """The rotation that best maps ``b`` onto ``a``, with its rssd (and sensitivity).

        ``(Quaternion, rssd)`` or ``(Quaternion, rssd, sensitivity)``, as SciPy's
        ``Rotation.align_vectors``; see :func:`quaternio.align_vectors`.

        Parameters
        ----------
        a, b : array_like, shape (..., n, 3)
            Target vectors and the vectors to rotate onto them.
        weights : array_like, shape (..., n), optional
            Non-negative weights; equal by default.
        return_sensitivity : bool, optional
            Also return the sensitivity matrix.

        Returns
        -------
        tuple
            The rotation as a Quaternion, then the arrays rssd (and sensitivity).

        Examples
        --------
        >>> q, rssd = Quaternion.align_vectors([[0, 1, 0]], [[1, 0, 0]])
        >>> bool(np.allclose(q.rotate([1, 0, 0]), [0, 1, 0]))
        True
        """
        if return_sensitivity:
            q, rssd, sensitivity = _estimation.align_vectors(a, b, weights, True)
            return cls._wrap(q), rssd, sensitivity
        q, rssd = _estimation.align_vectors(a, b, weights, False)
        return cls._wrap(q), rssd

    @classmethod
    def look_at(
        cls,
        forward: ArrayLike,
        up: ArrayLike,
        forward_axis: ArrayLike | None = None,
        up_axis: ArrayLike | None = None,
    ) -> Quaternion:
        """The rotation of a body looking along ``forward``; see :func:`quaternio.look_at`.

        Parameters
        ----------
        forward : array_like, shape (..., 3)
            The direction to look along.
        up : array_like, shape (..., 3)
            Not parallel to ``forward``.
        forward_axis : array_like, shape (..., 3), optional
            The body's forward direction; ``(0, 0, −1)`` (OpenGL's) by default.
        up_axis : array_like, shape (..., 3), optional
            The body's up direction; ``(0, 1, 0)`` by default.

        Returns
        -------
        Quaternion

        Examples
        --------
        >>> q = Quaternion.look_at([0, 1, 0], [0, 0, 1])
        >>> bool(np.allclose(q.rotate([0, 0, -1]), [0, 1, 0]))
        True
        """
        return cls._wrap(_rotation.look_at(forward, up, forward_axis, up_axis))

    @classmethod
    def from_axis_angle(
        cls, axis: ArrayLike, angle: ArrayLike, *, degrees: bool = False
    ) -> Quaternion:
        """The rotation by ``angle`` about ``axis``; see :func:`quaternio.from_axis_angle`.

        Parameters
        ----------
        axis : array_like, shape (..., 3)
            Need not be unit length.
        angle : array_like, shape (...)
            Right-handed about ``axis``; radians unless ``degrees=True``.
        degrees : bool, optional
            Angles in degrees instead of radians (default ``False``).

        Returns
        -------
        Quaternion

        Examples
        --------
        >>> Quaternion.from_axis_angle([0, 0, 1], 180, degrees=True).isclose(Quaternion(0, 0, 0, 1))
        True
        """
        return cls._wrap(_conversions.from_axis_angle(axis, angle, degrees=degrees))

    @classmethod
    def from_matrix(cls, m: ArrayLike, *, assume_valid: bool = False) -> Quaternion:
        """The unit quaternion of a rotation matrix; see :func:`quaternio.from_matrix`.

        A matrix that is not a rotation gives its nearest rotation, or NaN where
        ``det m ≤ 0``.

        Parameters
        ----------
        m : array_like, shape (..., 3, 3) or (..., 4, 4)
        assume_valid : bool, optional
            Skip the checks (orthogonality, ``det m > 0``), as SciPy's ``assume_valid=True``.

        Returns
        -------
        Quaternion

        Examples
        --------
        >>> Quaternion.from_matrix(np.eye(3))
        Quaternion(1 + 0i + 0j + 0k)
        """
        return cls._wrap(_conversions.from_matrix(m, assume_valid=assume_valid))

    @classmethod
    def from_rotvec(cls, rotvec: ArrayLike, *, degrees: bool = False) -> Quaternion:
        """The rotation by the rotation vector ``θ û``; see :func:`quaternio.from_rotvec`.

        Parameters
        ----------
        rotvec : array_like, shape (..., 3)
            Radians unless ``degrees=True``.
        degrees : bool, optional
            Angles in degrees instead of radians (default ``False``).

        Returns
        -------
        Quaternion

        Examples
        --------
        >>> Quaternion.from_rotvec([0, 0, np.pi]).isclose(Quaternion(0, 0, 0, 1))
        True
        """
        return cls._wrap(_conversions.from_rotvec(rotvec, degrees=degrees))

    @classmethod
    def from_euler(cls, seq: str, angles: ArrayLike, *, degrees: bool = False) -> Quaternion:
        """The rotation by Euler angles about the axes of ``seq``; see :func:`quaternio.from_euler`.

        Parameters
        ----------
        seq : str
            One to three axes, lower case extrinsic (``"xyz"``), upper case intrinsic (``"ZYX"``).
        angles : array_like, shape (..., len(seq))
            Plain angles, shape ``(...)``, for a one-axis ``seq``.
        degrees : bool, optional
            Angles in degrees instead of radians (default ``False``).

        Returns
        -------
        Quaternion

        Examples
        --------
        >>> Quaternion.from_euler("x", 180, degrees=True).isclose(Quaternion(0, 1, 0, 0))
        True
        """
        return cls._wrap(_euler.from_euler(seq, angles, degrees=degrees))

    @classmethod
    def from_davenport(
        cls, axes: ArrayLike, order: str, angles: ArrayLike, *, degrees: bool = False
    ) -> Quaternion:
        """The rotation by angles about axes in turn; see :func:`quaternio.from_davenport`.

        Parameters
        ----------
        axes : array_like, shape (..., n, 3) or (3,)
            One to three axes, each perpendicular to the next.
        order : {"extrinsic", "intrinsic"}
            About the fixed axes or about the moving body's.
        angles : array_like, shape (..., n)
            Plain angles, shape ``(...)``, for a single axis of shape ``(3,)``.
        degrees : bool, optional
            Angles in degrees instead of radians (default ``False``).

        Returns
        -------
        Quaternion

        Examples
        --------
        >>> q = Quaternion.from_davenport([[0, 0, 1], [1, 0, 0]], "intrinsic", [90, 90], degrees=True)
        >>> bool(np.allclose(q.rotate([1, 0, 0]), [0, 1, 0]))
        True
        """
        return cls._wrap(_euler.from_davenport(axes, order, angles, degrees=degrees))

    # ---------------------------------------------------------------- views

    @property
    def array(self) -> FloatArray:
        """The read-only float array of shape ``(..., 4)``, scalar first."""
        return self._q

    @property
    def w(self) -> float | FloatArray:
        """The scalar part; a float for a single quaternion."""
        return _scalar_or_array(self._q[..., 0])

    @property
    def x(self) -> float | FloatArray:
        """The i component."""
        return _scalar_or_array(self._q[..., 1])

    @property
    def y(self) -> float | FloatArray:
        """The j component."""
        return _scalar_or_array(self._q[..., 2])

    @property
    def z(self) -> float | FloatArray:
        """The k component."""
        return _scalar_or_array(self._q[..., 3])

    @property
    def scalar(self) -> float | FloatArray:
        """The scalar (real) part ``s`` of ``(s, u)``; the same as ``w``."""
        return self.w

    @property
    def vector(self) -> FloatArray:
        """The vector (imaginary) part ``u`` of ``(s, u)``, shape ``(..., 3)``."""
        return self._q[..., 1:]

    # ---------------------------------------------------------------- text

    def __str__(self) -> str:
        if not self.shape:
            return format_quaternion(self._q)
        return repr(self)

    def __repr__(self) -> str:
        if self.shape:
            return self._batch_repr(format_quaternion)
        suffix = "" if self._q.dtype == np.float64 else f", dtype={self._q.dtype}"
        return f"Quaternion({format_quaternion(self._q)}{suffix})"

    # ---------------------------------------------------------------- algebra

    def _is_unit(self) -> bool:
        """Whether this is one of the constants i, j, k, exact in every float type."""
        return self is i or self is j or self is k

    def _pair(self, other: object) -> tuple[FloatArray, FloatArray] | None:
        """The arrays of this and a Quaternion operand, or None for what is not one.

        The constants i, j and k take the other operand's dtype, so that
        ``q32 * qn.i`` stays float32: their components (0 and 1) are exact in
        both. Any other pair follows NumPy's promotion.
        """
        if not isinstance(other, Quaternion):
            return None
        a, b = self._q, other._q
        if a.dtype != b.dtype:
            if other._is_unit():
                b = b.astype(a.dtype)
            elif self._is_unit():
                a = a.astype(b.dtype)
        return a, b

    def _with_real_part(self, op: np.ufunc, value: Any) -> Quaternion:
        """``op(q, value)`` for a real scalar value, which acts on w alone."""
        result = self._q.astype(np.result_type(self._q, value))  # NumPy's promotion, a copy
        op(result[..., 0], value, out=result[..., 0])
        return Quaternion._wrap(result)

    def _refuse(self, symbol: str, other: object, *, first: bool) -> Quaternion:
        """The answer to an operand the operator does not take: NotImplemented where
        ``other``'s own reflected operator may still answer, else a TypeError that
        says what is supported and what to write instead."""
        if first and _may_answer(other, _REFLECTED[symbol]):
            return cast("Quaternion", NotImplemented)
        raise TypeError(_operand_message(symbol, other, quaternion_first=first))

    if TYPE_CHECKING:
        # The C base implements `*` and `/` (its general cases are _mul, _rmul,
        # _truediv and _rtruediv below); these are their types.
        def __mul__(self, other: Quaternion | _RealScalar, /) -> Quaternion: ...
        def __rmul__(self, other: _RealScalar, /) -> Quaternion: ...
        def __truediv__(self, other: Quaternion | _RealScalar, /) -> Quaternion: ...
        def __rtruediv__(self, other: _RealScalar, /) -> Quaternion: ...
        def __ne__(self, other: object, /) -> _BoolResult:  # type: ignore[override]  # pyright: ignore[reportIncompatibleMethodOverride]
            ...

    def __add__(self, other: Quaternion | _RealScalar, /) -> Quaternion:
        pair = self._pair(other)
        if pair is not None:
            return Quaternion._wrap(self._broadcast(np.add, *pair))
        if (real := _real(other)) is not None:
            return self._with_real_part(np.add, real)
        return self._refuse("+", other, first=True)

    def __radd__(self, other: _RealScalar, /) -> Quaternion:
        if (real := _real(other)) is not None:
            return self._with_real_part(np.add, real)
        return self._refuse("+", other, first=False)

    def __sub__(self, other: Quaternion | _RealScalar, /) -> Quaternion:
        pair = self._pair(other)
        if pair is not None:
            return Quaternion._wrap(self._broadcast(np.subtract, *pair))
        if (real := _real(other)) is not None:
            return self._with_real_part(np.subtract, real)
        return self._refuse("-", other, first=True)

    def __rsub__(self, other: _RealScalar, /) -> Quaternion:
        if (real := _real(other)) is not None:
            return (-self)._with_real_part(np.add, real)
        return self._refuse("-", other, first=False)

    def __neg__(self) -> Quaternion:
        return Quaternion._wrap(-self._q)

    def __pos__(self) -> Quaternion:
        return self

    # The general cases of QuaternionBase's `*` and `/`: a Quaternion, or the
    # refusal of an operand that is not a quaternion or a real number.

    def _mul(self, other: object) -> Quaternion:
        pair = self._pair(other)
        if pair is not None:
            return Quaternion._wrap(_algebra.mul(*pair))
        if (real := _real(other)) is not None:
            return Quaternion._wrap(self._q * real)
        return self._refuse("*", other, first=True)

    def _rmul(self, other: object) -> Quaternion:
        if (real := _real(other)) is not None:  # a real scalar commutes with every quaternion
            return Quaternion._wrap(self._q * real)
        return self._refuse("*", other, first=False)

    def _truediv(self, other: object) -> Quaternion:
        pair = self._pair(other)
        if pair is not None:
            a, b = pair
            return Quaternion._wrap(_algebra.mul(a, _algebra.inv(b)))
        if (real := _real(other)) is not None:
            return Quaternion._wrap(self._q / real)
        return self._refuse("/", other, first=True)

    def _rtruediv(self, other: object) -> Quaternion:
        if (real := _real(other)) is not None:
            return Quaternion._wrap(_algebra.inv(self._q) * real)
        return self._refuse("/", other, first=False)

    def __array_ufunc__(
        self, ufunc: np.ufunc, method: str, *inputs: object, **kwargs: object
    ) -> object:
        """NumPy's operators and ufuncs with a Quaternion operand.

        An ndarray or NumPy scalar on the left of ``+ - * / ** == !=`` gets the
        Quaternion's operator (``np.float64(2) * q`` is ``q`` scaled); anything
        else (``arr *= q``, which would store quaternions in a real array, or a
        ufunc such as ``np.sqrt(q)``) is a TypeError that says what to use.
        """
        return _array_ufunc(self, ufunc, method, inputs, kwargs, _in_place_hint)

    def __abs__(self) -> float | FloatArray:
        return self.norm()

    def __eq__(self, other: object, /) -> _BoolResult:  # type: ignore[override]  # pyright: ignore[reportIncompatibleMethodOverride]
        pair = self._pair(other)
        if pair is not None:
            equal: npt.NDArray[np.bool_] = np.all(self._broadcast(np.equal, *pair), axis=-1)
        elif (real := _real(other)) is not None:
            # w == real under NumPy's promotion (no rounding of real to our dtype)
            equal = np.equal(self._q[..., 0], real) & np.all(self._q[..., 1:] == 0, axis=-1)
        else:
            return NotImplemented
        return bool(equal) if equal.ndim == 0 else equal

    def __bool__(self) -> bool:
        """A single quaternion is true unless it is zero; a batch is ambiguous, as in NumPy."""
        if self.shape:
            raise ValueError(
                f"the truth value of a quaternion batch of shape {self.shape} is ambiguous"
            )
        return bool(np.any(self._q != 0))

    def conj(self) -> Quaternion:
        """The conjugate ``(s, −u)``; see :func:`quaternio.conj`.

        Returns
        -------
        Quaternion
        """
        return Quaternion._wrap(_algebra.conj(self._q))

    def canonical(self) -> Quaternion:
        """The same rotation with ``w ≥ 0`` (SciPy's canonical form); see :func:`quaternio.canonical`.

        Returns
        -------
        Quaternion
        """
        return Quaternion._wrap(_algebra.canonical(self._q))

    def inverse(self) -> Quaternion:
        """``q⁻¹ = q̄ / ‖q‖²``; see :func:`quaternio.inv`.

        Returns
        -------
        Quaternion
        """
        return Quaternion._wrap(_algebra.inv(self._q))

    def norm(self) -> float | FloatArray:
        """``‖q‖``, a float for a single quaternion; see :func:`quaternio.norm`.

        Returns
        -------
        float or ndarray, shape (...)
        """
        return _scalar_or_array(np.asarray(_algebra.norm(self._q)))

    def normalized(self) -> Quaternion:
        """The versor ``q / ‖q‖``; see :func:`quaternio.normalize`.

        Returns
        -------
        Quaternion
        """
        return Quaternion._wrap(_algebra.normalize(self._q))

    def isclose(
        self,
        other: Quaternion | ArrayLike,
        rtol: float = 1e-05,
        atol: float = 1e-08,
        *,
        rotation: bool = False,
    ) -> _BoolResult:
        """Component-wise closeness as ``numpy.isclose``, for all four components.

        With ``rotation=True``, ``q`` and ``−q`` count as the same (they are the
        same rotation).

        Parameters
        ----------
        other : Quaternion or array_like
            Broadcasts against this batch.
        rtol, atol : float, optional
            As in ``numpy.isclose``.
        rotation : bool, optional
            Compare as rotations, up to sign.

        Returns
        -------
        bool or ndarray of bool, shape (...)
            A bool for single quaternions, a bool array for batches.

        Examples
        --------
        >>> q = Quaternion.from_axis_angle([1, 0, 0], 0.5)
        >>> q.isclose(-q), q.isclose(-q, rotation=True)
        (False, True)
        """
        array = Quaternion(other)._q if not isinstance(other, Quaternion) else other._q
        close: _BoolResult = self._close(array, rtol, atol, either_sign=rotation)
        return close

    # ---------------------------------------------------------------- rotation

    def angle(self, degrees: bool = False) -> float | FloatArray:
        """The rotation angle in [0, π], a float for a single quaternion; see :func:`quaternio.angle`.

        Parameters
        ----------
        degrees : bool, optional
            Return the angle in degrees.

        Returns
        -------
        float or ndarray, shape (...)
        """
        return _scalar_or_array(np.asarray(_rotation.angle(self._q, degrees=degrees)))

    def angle_between(
        self, other: Quaternion | ArrayLike, degrees: bool = False
    ) -> float | FloatArray:
        """The angle in [0, π] of the rotation from this one to ``other``.

        See :func:`quaternio.angle_between`.

        Parameters
        ----------
        other : Quaternion or array_like
            Broadcasts against this batch.
        degrees : bool, optional
            Return the angle in degrees.

        Returns
        -------
        float or ndarray, shape (...)
        """
        array = _array_of(other)
        return _scalar_or_array(
            np.asarray(_rotation.angle_between(self._q, array, degrees=degrees))
        )

    def mean(
        self, weights: ArrayLike | None = None, axis: int | tuple[int, ...] | None = None
    ) -> Quaternion:
        """The chordal L2 mean of this batch of rotations; see :func:`quaternio.mean`.

        Parameters
        ----------
        weights : array_like, optional
            Non-negative weights, broadcast against the batch shape.
        axis : int or tuple of int, optional
            The batch axes to average over; all of them by default.

        Returns
        -------
        Quaternion
            Of the batch axes not averaged over.

        Examples
        --------
        >>> q = Quaternion.from_axis_angle([0, 0, 1], [10, 30], degrees=True)
        >>> q.mean().approx_equal(Quaternion.from_axis_angle([0, 0, 1], 20, degrees=True))
        True
        """
        return type(self)._wrap(_estimation.mean(self._q, weights, axis))

    def approx_equal(
        self, other: Quaternion | ArrayLike, atol: float | None = None, degrees: bool = False
    ) -> _BoolResult:
        """Whether ``other`` is the same rotation to within ``atol``, as SciPy's.

        ``angle_between(other) < atol`` (1e-8 radians by default); see
        :func:`quaternio.approx_equal`.

        Parameters
        ----------
        other : Quaternion or array_like
            Broadcasts against this batch.
        atol : float, optional
            The angular tolerance; radians unless ``degrees=True``.
        degrees : bool, optional
            ``atol`` is in degrees.

        Returns
        -------
        bool or ndarray of bool, shape (...)
            A bool for single quaternions, a bool array for batches.

        Examples
        --------
        >>> q = Quaternion.from_axis_angle([0, 1, 0], 1.0)
        >>> q.approx_equal(-q), q.approx_equal(Quaternion.identity())
        (True, False)
        """
        array = _array_of(other)
        equal = np.asarray(_rotation.approx_equal(self._q, array, atol, degrees=degrees))
        return bool(equal) if equal.ndim == 0 else equal

    # ---------------------------------------------------------------- interpolation, motion

    def slerp(self, other: Quaternion | ArrayLike, t: ArrayLike) -> Quaternion:
        """Spherical linear interpolation from this rotation (``t = 0``) to ``other`` (``t = 1``).

        The shorter arc at a constant angular speed; see :func:`quaternio.slerp`.

        Parameters
        ----------
        other : Quaternion or array_like
            Broadcasts against this batch.
        t : array_like, shape (...)
            Where to interpolate.

        Returns
        -------
        Quaternion

        Examples
        --------
        >>> q = Quaternion.from_axis_angle([0, 0, 1], 90, degrees=True)
        >>> print(Quaternion.identity().slerp(q, 0.5).to_rotvec(degrees=True).round(9))
        [ 0.  0. 45.]
        """
        array = _array_of(other)
        return self._wrap(_rotation.slerp(self._q, array, t))

    def nlerp(self, other: Quaternion | ArrayLike, t: ArrayLike) -> Quaternion:
        """Normalized linear interpolation from this rotation to ``other``, the shorter arc.

        See :func:`quaternio.nlerp`.

        Parameters
        ----------
        other : Quaternion or array_like
            Broadcasts against this batch.
        t : array_like, shape (...)
            Where to interpolate.

        Returns
        -------
        Quaternion
        """
        array = _array_of(other)
        return self._wrap(_interpolation.nlerp(self._q, array, t))

    def integrate(self, omega: ArrayLike, dt: ArrayLike, frame: str = "body") -> Quaternion:
        """The rotation after turning from this one at the angular velocity ``omega`` for ``dt``.

        ``q exp(ω dt / 2)`` in the body frame, ``exp(ω dt / 2) q`` in the world
        frame; see :func:`quaternio.integrate`.

        Parameters
        ----------
        omega : array_like, shape (..., 3)
            Angular velocity, radians per unit of time.
        dt : array_like, shape (...)
            The time step.
        frame : {"body", "world"}, optional
            The axes ``omega`` is given in (default ``"body"``).

        Returns
        -------
        Quaternion

        Examples
        --------
        >>> q = Quaternion.identity().integrate([0, 0, np.pi], 0.5)
        >>> q.approx_equal(Quaternion.from_axis_angle([0, 0, 1], 90, degrees=True))
        True
        """
        return self._wrap(_kinematics.integrate(self._q, omega, dt, frame))

    def angular_velocity(
        self, other: Quaternion | ArrayLike, dt: ArrayLike, frame: str = "body"
    ) -> FloatArray:
        """The constant angular velocity that turns this rotation into ``other`` in ``dt``.

        The inverse of :meth:`integrate`; see :func:`quaternio.angular_velocity`.

        Parameters
        ----------
        other : Quaternion or array_like
            The rotation after the step; broadcasts against this batch.
        dt : array_like, shape (...)
            The time between them.
        frame : {"body", "world"}, optional
            The axes of the result (default ``"body"``).

        Returns
        -------
        ndarray, shape (..., 3)
        """
        array = _array_of(other)
        return _kinematics.angular_velocity(self._q, array, dt, frame)

    def _rotate(self, v: ArrayLike) -> FloatArray:
        # rotate(v) is QuaternionBase's; this is its general case.
        return _rotation.rotate(self._q, v)

    def to_matrix(self) -> FloatArray:
        """The 3x3 rotation matrix; see :func:`quaternio.to_matrix`.

        Returns
        -------
        ndarray, shape (..., 3, 3)
        """
        return _conversions.to_matrix(self._q)

    def to_homogeneous(self, translation: ArrayLike | None = None) -> FloatArray:
        """The 4x4 homogeneous transform; see :func:`quaternio.to_homogeneous`.

        Parameters
        ----------
        translation : array_like, shape (..., 3), optional
            The translation column; zero by default.

        Returns
        -------
        ndarray, shape (..., 4, 4)
        """
        return _conversions.to_homogeneous(self._q, translation)

    def to_rotvec(self, *, degrees: bool = False) -> FloatArray:
        """The rotation vector ``θ û``, θ in [0, π]; see :func:`quaternio.to_rotvec`.

        Parameters
        ----------
        degrees : bool, optional
            Return the vector in degrees.

        Returns
        -------
        ndarray, shape (..., 3)
        """
        return _conversions.to_rotvec(self._q, degrees=degrees)

    def to_axis_angle(self, degrees: bool = False) -> tuple[FloatArray, _ScalarOrArray]:
        """``(axis, angle)`` with the angle in [0, π]; see :func:`quaternio.to_axis_angle`.

        Parameters
        ----------
        degrees : bool, optional
            Return the angle in degrees.

        Returns
        -------
        axis : ndarray, shape (..., 3)
        angle : ndarray, shape (...), or numpy.floating
            A NumPy scalar for one quaternion.
        """
        return _conversions.to_axis_angle(self._q, degrees=degrees)

    def to_euler(self, seq: str, *, degrees: bool = False) -> FloatArray:
        """The Euler angles about the axes of ``seq``; see :func:`quaternio.to_euler`.

        Parameters
        ----------
        seq : str
            Three axes, lower case extrinsic (``"xyz"``), upper case intrinsic (``"ZYX"``).
        degrees : bool, optional
            Return the angles in degrees.

        Returns
        -------
        ndarray, shape (..., 3)
        """
        return _euler.to_euler(self._q, seq, degrees=degrees)

    def to_davenport(self, axes: ArrayLike, order: str, *, degrees: bool = False) -> FloatArray:
        """The Davenport angles about three axes; see :func:`quaternio.to_davenport`.

        Parameters
        ----------
        axes : array_like, shape (..., 3, 3)
            The axes as rows, each perpendicular to the next.
        order : {"extrinsic", "intrinsic"}
            About the fixed axes or about the moving body's.
        degrees : bool, optional
            Return the angles in degrees.

        Returns
        -------
        ndarray, shape (..., 3)
        """
        return _euler.to_davenport(self._q, axes, order, degrees=degrees)

    # ---------------------------------------------------------------- exp, log, power; MRPs

    def exp(self) -> Quaternion:
        """The exponential ``e^w (cos ‖u‖, sin ‖u‖ u/‖u‖)``; see :func:`quaternio.exp`.

        Returns
        -------
        Quaternion

        Examples
        --------
        >>> (Quaternion(0, 0, 0, np.pi) / 2).exp().isclose(Quaternion(0, 0, 0, 1))
        True
        """
        return Quaternion._wrap(_algebra.exp(self._q))

    def log(self) -> Quaternion:
        """The principal logarithm ``(ln ‖q‖, θ u/‖u‖)``; see :func:`quaternio.log`.

        Returns
        -------
        Quaternion

        Examples
        --------
        >>> Quaternion(0, 0, 0, 1).log().isclose(Quaternion(0, 0, 0, np.pi / 2))
        True
        """
        return Quaternion._wrap(_algebra.log(self._q))

    def power(self, t: ArrayLike) -> Quaternion:
        """The real power ``qᵗ = exp(t log q)``; see :func:`quaternio.power`.

        ``q ** t`` is the same for a real scalar ``t``; this also takes an array
        of exponents, broadcast against the batch.

        Parameters
        ----------
        t : array_like, shape (...)
            Real exponents.

        Returns
        -------
        Quaternion

        Examples
        --------
        >>> q = Quaternion.from_axis_angle([0, 0, 1], np.pi / 2)
        >>> q.power(0.5).isclose(Quaternion.from_axis_angle([0, 0, 1], np.pi / 4))
        True
        """
        return Quaternion._wrap(_algebra.power(self._q, t))

    def __pow__(self, t: _RealScalar, /) -> Quaternion:
        """``q ** t`` for a real scalar ``t``.

        An integer ``t`` (an int, a NumPy integer, or a float with an integral
        value) is the product of ``|t|`` factors ``q`` (by repeated squaring),
        then its inverse for ``t < 0``, and ``1`` for ``t = 0``: exact wherever
        the products are (``i ** 2 == -1``; integer-valued quaternions stay
        integers while they fit in the float's mantissa). Any other real ``t``
        is :meth:`power`, ``exp(t log q)``.

        Examples
        --------
        >>> from quaternio import i, j, k
        >>> i ** 2 == j ** 2 == k ** 2 == -1
        True
        >>> Quaternion(1, 1, 0, 0) ** 4
        Quaternion(-4 + 0i + 0j + 0k)
        >>> (Quaternion.from_axis_angle([0, 0, 1], 1.0) ** 0.5).isclose(
        ...     Quaternion.from_axis_angle([0, 0, 1], 0.5))
        True
        """
        real = _real(t)
        if real is None:
            return self._refuse("**", t, first=True)
        n = _integer_exponent(real)
        if n is None:
            return self.power(real)
        return Quaternion._wrap(_integer_power(self._q, n))

    def __rpow__(self, b: _RealScalar, /) -> Quaternion:
        """``b ** q`` for a real base ``b > 0``: ``exp(q ln b)`` (``ln b`` is real, so
        it commutes with ``q``); see :meth:`exp`.

        Examples
        --------
        >>> (2 ** Quaternion(3, 0, 0, 0)).isclose(Quaternion(8, 0, 0, 0))
        True
        """
        real = _real(b)
        if real is None:
            return self._refuse("**", b, first=False)
        if not real > 0:
            raise ValueError(
                f"b ** q takes a real base b > 0, as exp(q ln b); got b = {real!r}: the "
                "logarithm of a real b <= 0 is no single quaternion (any unit axis would do)"
            )
        return Quaternion._wrap(_algebra.exp(self._q * math.log(real)))

    @classmethod
    def from_mrp(cls, p: ArrayLike) -> Quaternion:
        """The rotation of modified Rodrigues parameters; see :func:`quaternio.from_mrp`.

        Parameters
        ----------
        p : array_like, shape (..., 3)
            ``n̂ tan(θ/4)`` for the rotation by θ about the unit axis ``n̂``.

        Returns
        -------
        Quaternion

        Examples
        --------
        >>> Quaternion.from_mrp([0, 0, 1])
        Quaternion(0 + 0i + 0j + 1k)
        """
        return cls._wrap(_conversions.from_mrp(p))

    def to_mrp(self) -> FloatArray:
        """The modified Rodrigues parameters, ``‖p‖ ≤ 1``; see :func:`quaternio.to_mrp`.

        Returns
        -------
        ndarray, shape (..., 3)
        """
        return _conversions.to_mrp(self._q)

    # ---------------------------------------------------------------- symmetry

    @classmethod
    def rotation_group(
        cls, name: str, axis: str = "z", dtype: DTypeLike = np.float64
    ) -> Quaternion:
        """A finite rotation group as a batch; see :func:`quaternio.rotation_group`.

        Parameters
        ----------
        name : str
            ``"C<n>"``, ``"D<n>"``, ``"T"``, ``"O"`` or ``"I"``.
        axis : {"x", "y", "z"}, optional
            The main axis of the cyclic and dihedral groups.
        dtype : {float64, float32}, optional
            The dtype of the components.

        Returns
        -------
        Quaternion, shape (k,)

        Examples
        --------
        >>> Quaternion.rotation_group("D2")
        Quaternion(shape=(4,), [1 + 0i + 0j + 0k, 0 + 0i + 0j + 1k, 0 + 1i + 0j + 0k, 0 + 0i + 1j + 0k])
        """
        return cls._wrap(_symmetry.rotation_group(name, axis, dtype))

    @overload
    def reduce(
        self,
        left: Quaternion | ArrayLike | None = ...,
        right: Quaternion | ArrayLike | None = ...,
        return_indices: Literal[False] = ...,
    ) -> Quaternion: ...
    @overload
    def reduce(
        self,
        left: Quaternion | ArrayLike | None,
        right: Quaternion | ArrayLike | None,
        return_indices: Literal[True],
    ) -> tuple[Quaternion, _IntArray | None, _IntArray | None]: ...
    @overload
    def reduce(
        self,
        left: Quaternion | ArrayLike | None = ...,
        right: Quaternion | ArrayLike | None = ...,
        *,
        return_indices: Literal[True],
    ) -> tuple[Quaternion, _IntArray | None, _IntArray | None]: ...
    def reduce(
        self,
        left: Quaternion | ArrayLike | None = None,
        right: Quaternion | ArrayLike | None = None,
        return_indices: bool = False,
    ) -> Quaternion | tuple[Quaternion, _IntArray | None, _IntArray | None]:
        """The equivalent rotation of smallest angle under the groups; see :func:`quaternio.reduce`.

        Parameters
        ----------
        left, right : Quaternion or array_like, shape (..., m, 4) and (..., k, 4), optional
            The groups (:meth:`rotation_group`); None: the identity only.
        return_indices : bool, optional
            Also return the indices of the chosen elements (None for a missing group).

        Returns
        -------
        Quaternion, or (Quaternion, indices, indices)

        Examples
        --------
        >>> q = Quaternion.from_axis_angle([0, 0, 1], 190, degrees=True)
        >>> round(q.reduce(Quaternion.rotation_group("C2")).angle(degrees=True), 9)
        10.0
        """
        a = left._q if isinstance(left, Quaternion) else left
        b = right._q if isinstance(right, Quaternion) else right
        if not return_indices:
            return self._wrap(_symmetry.reduce(self._q, a, b))
        p, i, j = _symmetry.reduce(self._q, a, b, return_indices=True)
        return self._wrap(p), i, j


# ---------------------------------------------------------------- operands refused

_REFLECTED = {
    "+": "__radd__",
    "-": "__rsub__",
    "*": "__rmul__",
    "/": "__rtruediv__",
    "**": "__rpow__",
}

# What NumPy's operators on an ndarray or NumPy scalar beside one of our objects
# stand for: the ufunc, then our operator's names with the object on the right,
# on the left.
_UFUNC_OPERATORS: dict[np.ufunc, tuple[str, str, str]] = {
    np.add: ("+", "__radd__", "__add__"),
    np.subtract: ("-", "__rsub__", "__sub__"),
    np.multiply: ("*", "__rmul__", "__mul__"),
    np.true_divide: ("/", "__rtruediv__", "__truediv__"),
    np.power: ("**", "__rpow__", "__pow__"),
    np.equal: ("==", "__eq__", "__eq__"),
    np.not_equal: ("!=", "__ne__", "__ne__"),
}


def _may_answer(other: object, reflected: str) -> bool:
    """Whether ``other``'s type has a reflected operator of its own that Python
    should still try (a user's type); not for the types we know refuse us."""
    known = (np.ndarray, np.generic, str, bytes, list, tuple, numbers.Number)
    if other is None or isinstance(other, (*known, QuaternionBase, DualQuaternionBase)):
        return False
    if is_lazy(other):  # a Dask array would take us as an array, then decline
        return False
    return getattr(type(other), reflected, None) is not None


def _written(symbol: str, left: str, right: str) -> str:
    return f"{left} {symbol} {right}"


def _operand_message(symbol: str, other: object, *, quaternion_first: bool) -> str:
    """Why ``q <symbol> other`` (or ``other <symbol> q``) is refused, and what to write."""
    name = type(other).__name__
    left, right = ("Quaternion", name) if quaternion_first else (name, "Quaternion")
    head = f"unsupported operand types for {symbol}: {left!r} and {right!r}"
    if symbol == "**":
        supported = (
            "q ** t takes a real exponent t (an integer power is exact, by repeated products)"
            if quaternion_first
            else "b ** q takes a real base b > 0 (it is exp(q ln b))"
        )
    else:
        supported = (
            f"Quaternion's {symbol} takes another Quaternion or a real scalar "
            "(int, float, a NumPy integer or float scalar)"
        )

    def order(mine: str, theirs: str) -> str:
        return (
            _written(symbol, mine, theirs) if quaternion_first else _written(symbol, theirs, mine)
        )

    if is_lazy(other):
        hint = (
            "a Quaternion holds its numbers in memory; call the module functions on "
            f"the Dask array, which stay lazy ({_lazy_function(symbol, quaternion_first)})"
        )
    elif isinstance(other, DualQuaternionBase):
        hint = (
            "a rotation and a rigid motion do not combine with this operator; make the "
            "rotation a motion first, DualQuaternion.from_rotation_translation(q, [0, 0, 0]), "
            "then compose the two DualQuaternions with *"
        )
    elif isinstance(other, QuaternionBase) and symbol == "**":
        hint = (
            "a quaternion exponent is ambiguous, as products do not commute: write "
            "(p.log() * q).exp() or (q * p.log()).exp() for the one meant"
        )
    elif isinstance(other, (complex, np.complexfloating)):
        hint = (
            "a complex number is not taken as a real scalar; the complex number a + bi is "
            "the quaternion Quaternion(a, b, 0, 0)"
        )
    elif isinstance(other, str):
        hint = f"the constructor reads text: {order('q', 'Quaternion(text)')}"
    elif isinstance(other, (list, tuple)):
        hint = (
            "make the components a Quaternion first: "
            f"{order('q', 'Quaternion(values)')} (values of shape (..., 4))"
        )
    elif isinstance(other, (np.ndarray, np.generic)) and not isinstance(other, np.timedelta64):
        hint = _array_hint(symbol, other, quaternion_first)
    elif isinstance(other, (numbers.Number, np.timedelta64)):
        hint = "convert it to a float first: float(value)"
    else:
        hint = ""
    return f"{head}. {supported}" + (f"; {hint}" if hint else "")


def _lazy_function(symbol: str, first: bool) -> str:
    """The module function call that computes ``q <symbol> x`` (or ``x <symbol> q``) lazily."""
    calls = {
        "*": ("qn.mul(q.array, x)", "qn.mul(x, q.array)"),
        "/": ("qn.mul(q.array, qn.inv(x))", "qn.mul(x, qn.inv(q.array))"),
        "**": ("qn.power(x, t)", "qn.power(x, t)"),
    }
    default = ("q.array + x", "x + q.array") if symbol == "+" else ("q.array - x", "x - q.array")
    return calls.get(symbol, default)[0 if first else 1]


def _in_place_hint(symbol: str, array: object) -> str:
    """What to write instead of ``arr <symbol>= q`` for an ndarray ``arr``."""
    if symbol == "**" or not isinstance(array, np.ndarray):
        return "the result is a new Quaternion: bind it to a name"
    hint = _array_hint(symbol, array, False).split("; for one real")[0]
    return hint.replace("for an array", "for an array arr", 1)


def _array_hint(symbol: str, array: np.ndarray[Any, Any] | np.generic, first: bool) -> str:
    """What to write for an operator between a Quaternion and an array."""
    if symbol == "**":
        return "for an array of exponents, q.power(t) (or qn.power(q.array, t)) broadcasts them"
    if np.ndim(array) == 0:
        return "a 0-d array or a non-real scalar is not taken; write a real scalar: float(x)"
    module = {
        "*": ("qn.mul(q.array, arr)", "qn.mul(arr, q.array)"),
        "/": ("qn.mul(q.array, qn.inv(arr))", "qn.mul(arr, qn.inv(q.array))"),
        "+": ("q.array + arr", "arr + q.array"),
        "-": ("q.array - arr", "arr - q.array"),
    }[symbol][0 if first else 1]
    wrapped = f"q {symbol} Quaternion(arr)" if first else f"Quaternion(arr) {symbol} q"
    hint = (
        f"for an array of quaternions, shape (..., 4), make it a Quaternion ({wrapped}) "
        f"or call the module functions on arrays ({module})"
    )
    if symbol in "*/":
        hint += f"; for one real number per quaternion, Quaternion(q.array {symbol} r[..., None])"
    return hint


def _array_ufunc(
    obj: object,
    ufunc: np.ufunc,
    method: str,
    inputs: tuple[object, ...],
    kwargs: dict[str, object],
    in_place: Callable[[str, object], str],
) -> object:
    """``__array_ufunc__`` of Quaternion and DualQuaternion (``obj``).

    NumPy calls it instead of deferring, for ``arr * q``, ``np.float64(2) * q``,
    ``arr *= q`` and ``np.sqrt(q)``. Operators between ``obj`` and the other
    operand go to ``obj``'s own (so what they take and refuse is theirs, the
    refusals teaching); ``==`` and ``!=`` fall back to identity as Python's do.
    ``in_place(symbol, array)`` says what to write instead of ``array <symbol>= obj``.
    """
    name = type(obj).__name__
    entry = _UFUNC_OPERATORS.get(ufunc)
    if entry is not None and method == "__call__" and len(inputs) == 2:
        symbol, on_right, on_left = entry
        out = kwargs.pop("out", None)
        if out is not None:  # arr <symbol>= obj, or an explicit out=
            held = out[0] if isinstance(out, tuple) and out else out
            raise TypeError(
                f"a NumPy {type(held).__name__} cannot hold {name} results in place "
                f"({symbol}= or out=); {in_place(symbol, held)}"
            )
        if kwargs:
            raise TypeError(
                f"NumPy's keyword arguments ({', '.join(sorted(kwargs))}) do not apply to "
                f"{name}'s operators; write the operator itself ({symbol})"
            )
        a, b = inputs
        # The object's own operator: the left-hand one where it is on the left
        # (also when it is on both sides, np.add(q, q)), else the reflected one.
        first = a is obj
        operator = getattr(obj, on_left if first else on_right, None)
        result = NotImplemented if operator is None else operator(b if first else a)
        if result is NotImplemented:
            if symbol in ("==", "!="):
                return (a is b) == (symbol == "==")
            raise TypeError(
                f"unsupported operand types for {symbol}: {type(a).__name__!r} and "
                f"{type(b).__name__!r}"
            )
        return result
    raise TypeError(
        f"NumPy's ufunc {ufunc.__name__!r} ({method}) does not apply to a {name}; use its "
        f"operators and methods, or the module functions on its read-only array "
        f"({name.lower()[0]}.array)"
    )


def _integer_exponent(t: Any) -> int | None:
    """``t`` as an int where it is an integer (int, NumPy integer, integral float)."""
    if isinstance(t, (bool, np.bool_)):
        return int(t)
    if isinstance(t, (int, np.integer)):
        return int(t)
    if isinstance(t, (float, np.floating)):
        value = float(t)
        # Beyond 2^64 a float exponent is no exact count of products; exp(t log q)
        # is as good (and overflows or vanishes just the same).
        if math.isfinite(value) and value.is_integer() and abs(value) <= 2.0**64:
            return int(value)
    return None


def _integer_power(q: FloatArray, n: int) -> FloatArray:
    """``q ** n`` by repeated squaring with the module's products: exact where
    each product is."""
    if n == 0:
        one = np.zeros_like(q)
        one[..., 0] = 1
        return one
    result: FloatArray | None = None
    base, count = q, abs(n)
    while True:
        if count & 1:
            result = base if result is None else _algebra.mul(result, base)
        count >>= 1
        if not count:
            break
        base = _algebra.mul(base, base)
    assert result is not None
    if n < 0:
        return _algebra.inv(result)
    return result.copy() if result is q else result


def _array_of(other: Quaternion | ArrayLike) -> Any:
    """The array of a Quaternion, or any other operand as it is (the module
    function checks it)."""
    return other._q if isinstance(other, Quaternion) else other


i = Quaternion(0.0, 1.0, 0.0, 0.0)
j = Quaternion(0.0, 0.0, 1.0, 0.0)
k = Quaternion(0.0, 0.0, 0.0, 1.0)
