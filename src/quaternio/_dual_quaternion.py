"""``DualQuaternion``: an immutable object over an array of rigid motions.

It holds one float array of shape ``(..., 8)`` (a single motion has shape
``(8,)``): unit dual quaternions ``r + ε d`` as :mod:`quaternio.dual` stores
them, the real part ``r`` then the dual part ``d = ½ t r``, scalar first in
each. It adds no mathematics of its own: composition, inverses, conversions
and interpolation call the functions of :mod:`quaternio.dual`.

Its storage is the C base class ``DualQuaternionBase``
(``_core/dual_quaternion_type.cpp``, on the value-object template that
``Quaternion``'s storage uses too), which keeps a single motion as eight
numbers and computes ``a * b`` and ``dq.transform(p)`` for single ones with the
kernels the gufuncs use, at the cost of a C call; every other case comes back
to the methods here.
"""

from __future__ import annotations

import numbers
from typing import TYPE_CHECKING, Any, SupportsIndex, cast

import numpy as np
import numpy.typing as npt
from numpy.typing import ArrayLike, DTypeLike

from . import _rotation
from . import dual as _dual
from ._batch import Batch
from ._gufuncs import DualQuaternionBase, QuaternionBase
from ._notation import format_quaternion
from ._quaternion import (
    Quaternion,
    _array_ufunc,
    _BoolResult,
    _float_dtype,
    _frozen,
    _lazy_error,
    _may_answer,
    _ScalarOrArray,
)
from ._validation import FloatArray, as_array, check_core, computation_dtype, is_lazy

DUAL_QUATERNION = (8,)


def _number(value: np.floating[Any]) -> str:
    """``value`` as Python source that reads back to it (the shortest digits)."""
    if np.isfinite(value):
        return repr(float(value)) if value.dtype == np.float64 else str(value)
    return f"float('{float(value)}')"  # float('inf'), float('-inf'), float('nan')


def _dual_array_of(other: DualQuaternion | ArrayLike) -> Any:
    """The array of a DualQuaternion, or any other operand as it is (the
    function of quaternio.dual checks it)."""
    return other._dq if isinstance(other, DualQuaternion) else other


class DualQuaternion(DualQuaternionBase, Batch["DualQuaternion"]):
    """One rigid motion ``p ↦ R p + t`` as a unit dual quaternion, or a batch of them, immutable.

    The convention is :mod:`quaternio.dual`'s: the eight numbers ``(r, d)``, the
    rotation's unit quaternion ``r`` and ``d = ½ t r``, scalar first in each
    (SciPy's ``RigidTransform.as_dual_quat(scalar_first=True)``); ``a * b`` is
    the motion ``b``, then ``a``, as ``a.to_homogeneous() @ b.to_homogeneous()``.
    ``dq`` and ``−dq`` are the same motion. The array is kept as given (only
    copied and frozen): every function reads it as :func:`quaternio.dual.normalize`
    makes it unit.

    Parameters
    ----------
    dq : DualQuaternion or array_like, shape (..., 8)
        The motions; see :meth:`from_rotation_translation` and
        :meth:`from_homogeneous` for the other ways to make them.
    dtype : {float32, float64}, optional
        Overrides the dtype taken from the input: float32 stays float32,
        everything else is float64.

    Notes
    -----
    ``repr`` of a single motion is Python that reads back to the same numbers;
    ``str`` writes the two quaternions in the notation of ``Quaternion``,
    ``r + ε d``. ``==`` is exact and element-wise; :meth:`isclose` compares
    with tolerances. ``*`` takes only another ``DualQuaternion``.

    Examples
    --------
    >>> turn = DualQuaternion.from_rotation_translation([0, 0, 0, 1], [0, 0, 0])
    >>> shift = DualQuaternion.from_rotation_translation([1, 0, 0, 0], [1, 2, 3])
    >>> (shift * turn).transform([1, 0, 0])  # a half-turn about z, then the shift
    array([0., 2., 3.])
    >>> shift
    DualQuaternion([1.0, 0.0, 0.0, 0.0, -0.0, 0.5, 1.0, 1.5])
    """

    # The array lives in DualQuaternionBase (C), which also holds a single motion
    # inline and runs `*` and transform() on single ones without NumPy; it calls
    # the methods _mul, _rmul and _transform below otherwise.
    __slots__ = ()
    __hash__ = None  # type: ignore[assignment]  # compares element-wise, like arrays

    # Batch (the shape, len, indexing, iteration, np.asarray, != and a batch's repr).
    _NAME = "DualQuaternion"
    _NOUN = "dual quaternion"
    _PARTS = ".real, .dual or .array"

    @property
    def _items(self) -> FloatArray:
        return self._dq

    def _result(self, array: FloatArray) -> DualQuaternion:
        return DualQuaternion._wrap(array)

    def __init__(
        self, dq: DualQuaternion | ArrayLike, /, *, dtype: DTypeLike | None = None
    ) -> None:
        if is_lazy(dq):
            raise _lazy_error("DualQuaternion")
        if isinstance(dq, DualQuaternion):
            source: Any = dq._dq
        else:
            source = as_array("dq", dq)
            check_core("dq", source, DUAL_QUATERNION)
        chosen = _float_dtype(dtype, computation_dtype([source], [source]))
        self._dq = _frozen(np.array(source, dtype=chosen), "DualQuaternion")

    def __reduce__(self) -> tuple[type[DualQuaternion], tuple[FloatArray]]:
        # Pickle and copy through the constructor, which copies and freezes the array.
        return (DualQuaternion, (self._dq,))

    @classmethod
    def _wrap(cls, array: FloatArray) -> DualQuaternion:
        """A DualQuaternion over a fresh result array, without copying it."""
        dq = cls.__new__(cls)
        dq._dq = _frozen(array, "DualQuaternion")
        return dq

    # ---------------------------------------------------------------- constructors

    @classmethod
    def identity(
        cls,
        shape: SupportsIndex | tuple[SupportsIndex, ...] = (),
        dtype: DTypeLike = np.float64,
    ) -> DualQuaternion:
        """The identity motion ``(1, 0, 0, 0, 0, 0, 0, 0)``, or a batch of them of ``shape``.

        Parameters
        ----------
        shape : int or tuple of int, optional
            The batch shape; ``()`` (the default) for a single motion.
        dtype : {float64, float32}, optional
            The dtype of the components.

        Returns
        -------
        DualQuaternion

        Examples
        --------
        >>> DualQuaternion.identity()
        DualQuaternion([1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
        """
        real = _rotation.identity(shape, dtype)
        return cls._wrap(np.concatenate([real, np.zeros_like(real)], axis=-1))

    @classmethod
    def from_rotation_translation(cls, q: Quaternion | ArrayLike, t: ArrayLike) -> DualQuaternion:
        """The motion "rotate by ``q``, then translate by ``t``".

        See :func:`quaternio.dual.from_rotation_translation`.

        Parameters
        ----------
        q : Quaternion or array_like, shape (..., 4)
            The rotation; normalized.
        t : array_like, shape (..., 3)
            The translation.

        Returns
        -------
        DualQuaternion

        Examples
        --------
        >>> q = Quaternion.from_axis_angle([0, 0, 1], 90, degrees=True)
        >>> dq = DualQuaternion.from_rotation_translation(q, [0, 0, 1])
        >>> dq.transform([1, 0, 0]).round(12)
        array([0., 1., 1.])
        """
        rotation = q._q if isinstance(q, Quaternion) else q
        return cls._wrap(_dual.from_rotation_translation(rotation, t))

    @classmethod
    def from_homogeneous(cls, h: ArrayLike) -> DualQuaternion:
        """The motion of a homogeneous transform ``[R t; 0 0 0 1]``.

        See :func:`quaternio.dual.from_homogeneous`.

        Parameters
        ----------
        h : array_like, shape (..., 4, 4)
            Homogeneous transforms acting on column vectors ``(p, 1)``.

        Returns
        -------
        DualQuaternion

        Examples
        --------
        >>> h = [[1, 0, 0, 1], [0, 1, 0, 2], [0, 0, 1, 3], [0, 0, 0, 1]]
        >>> DualQuaternion.from_homogeneous(h).translation
        array([1., 2., 3.])
        """
        return cls._wrap(_dual.from_homogeneous(h))

    @classmethod
    def from_screw(
        cls, axis: ArrayLike, angle: ArrayLike, pitch: ArrayLike, moment: ArrayLike
    ) -> DualQuaternion:
        """The screw motion about a line; see :func:`quaternio.dual.from_screw`.

        Parameters
        ----------
        axis : array_like, shape (..., 3)
            The line's direction.
        angle : array_like, shape (...)
            The rotation about it, radians.
        pitch : array_like, shape (...)
            The translation along it per radian.
        moment : array_like, shape (..., 3)
            The line's moment (Plücker coordinates).

        Returns
        -------
        DualQuaternion
        """
        return cls._wrap(_dual.from_screw(axis, angle, pitch, moment))

    @classmethod
    def from_exp_coords(cls, xi: ArrayLike) -> DualQuaternion:
        """The motion of exponential coordinates; see :func:`quaternio.dual.from_exp_coords`.

        Parameters
        ----------
        xi : array_like, shape (..., 6)
            The rotation vector, then the translational part, as SciPy's
            ``RigidTransform.from_exp_coords``.

        Returns
        -------
        DualQuaternion
        """
        return cls._wrap(_dual.from_exp_coords(xi))

    @classmethod
    def blend(cls, dqs: DualQuaternion | ArrayLike, weights: ArrayLike) -> DualQuaternion:
        """Dual-quaternion linear blending of ``k`` motions; see :func:`quaternio.dual.blend`.

        Parameters
        ----------
        dqs : DualQuaternion or array_like, shape (..., k, 8)
            The motions blended, along the last batch axis.
        weights : array_like, shape (..., k)
            Their weights.

        Returns
        -------
        DualQuaternion
        """
        return cls._wrap(_dual.blend(_dual_array_of(dqs), weights))

    # ---------------------------------------------------------------- views

    @property
    def array(self) -> FloatArray:
        """The read-only float array of shape ``(..., 8)``: ``(r, d)``, scalar first in each."""
        return self._dq

    @property
    def real(self) -> Quaternion:
        """The real part ``r``, as stored (the rotation, up to its norm)."""
        return Quaternion._wrap(self._dq[..., :4].copy())

    @property
    def dual(self) -> Quaternion:
        """The dual part ``d``, as stored (``½ t r`` for a unit motion)."""
        return Quaternion._wrap(self._dq[..., 4:].copy())

    @property
    def rotation(self) -> Quaternion:
        """The rotation's unit quaternion ``r / ‖r‖``; see :func:`quaternio.dual.to_rotation_translation`."""
        q, _ = _dual.to_rotation_translation(self._dq)
        return Quaternion._wrap(q)

    @property
    def translation(self) -> FloatArray:
        """The translation ``t``, shape ``(..., 3)``; see :func:`quaternio.dual.to_rotation_translation`."""
        _, t = _dual.to_rotation_translation(self._dq)
        return t

    def __bool__(self) -> bool:
        """A single motion is true unless all eight numbers are zero; a batch is ambiguous."""
        if self.shape:
            raise ValueError(
                f"the truth value of a dual quaternion batch of shape {self.shape} is ambiguous"
            )
        return bool(np.any(self._dq != 0))

    # ---------------------------------------------------------------- text

    def __str__(self) -> str:
        if not self.shape:
            return _dual_text(self._dq, None)
        return repr(self)

    def __repr__(self) -> str:
        if self.shape:
            return self._batch_repr(_dual_text)
        # Python that reads back: DualQuaternion([numbers], dtype='float32')
        numbers = ", ".join(_number(value) for value in self._dq)
        suffix = "" if self._dq.dtype == np.float64 else f", dtype='{self._dq.dtype}'"
        return f"DualQuaternion([{numbers}]{suffix})"

    # ---------------------------------------------------------------- algebra

    # The general cases of DualQuaternionBase's `*`: a DualQuaternion, or the
    # refusal of any other operand.

    if TYPE_CHECKING:
        # The C base implements `*`; these are its types.
        def __mul__(self, other: DualQuaternion, /) -> DualQuaternion: ...
        # Never answers (a left DualQuaternion's __mul__ does): every other left
        # operand is refused, and so is it statically.
        def __rmul__(self, other: DualQuaternion, /) -> DualQuaternion: ...
        def __ne__(self, other: object, /) -> _BoolResult:  # type: ignore[override]
            ...

    def _mul(self, other: object) -> DualQuaternion:
        if isinstance(other, DualQuaternion):
            return DualQuaternion._wrap(_dual.mul(self._dq, other._dq))
        if _may_answer(other, "__rmul__"):
            return cast("DualQuaternion", NotImplemented)
        raise TypeError(_product_message(other, first=True))

    def _rmul(self, other: object) -> DualQuaternion:
        # Only reached for a left operand that is no DualQuaternion.
        raise TypeError(_product_message(other, first=False))

    def __array_ufunc__(
        self, ufunc: np.ufunc, method: str, *inputs: object, **kwargs: object
    ) -> object:
        """NumPy's operators and ufuncs with a DualQuaternion operand: TypeErrors that
        say what to use (``*`` takes only another DualQuaternion)."""
        return _array_ufunc(self, ufunc, method, inputs, kwargs, _in_place_hint)

    def __eq__(self, other: object, /) -> _BoolResult:  # type: ignore[override]
        if not isinstance(other, DualQuaternion):
            return NotImplemented
        equal: npt.NDArray[np.bool_] = np.all(
            self._broadcast(np.equal, self._dq, other._dq), axis=-1
        )
        return bool(equal) if equal.ndim == 0 else equal

    def isclose(
        self,
        other: DualQuaternion | ArrayLike,
        rtol: float = 1e-05,
        atol: float = 1e-08,
        *,
        motion: bool = False,
    ) -> _BoolResult:
        """Component-wise closeness as ``numpy.isclose``, for all eight components.

        With ``motion=True``, ``dq`` and ``−dq`` count as the same (they are the
        same motion).

        Parameters
        ----------
        other : DualQuaternion or array_like
            Broadcasts against this batch.
        rtol, atol : float, optional
            As in ``numpy.isclose``.
        motion : bool, optional
            Compare as motions, up to sign.

        Returns
        -------
        bool or ndarray of bool, shape (...)
            A bool for single ones, a bool array for batches.
        """
        array = DualQuaternion(other)._dq
        close: _BoolResult = self._close(array, rtol, atol, either_sign=motion)
        return close

    def conj(self) -> DualQuaternion:
        """The conjugate of each part, ``r̄ + ε d̄``; see :func:`quaternio.dual.conj`.

        Returns
        -------
        DualQuaternion
        """
        return DualQuaternion._wrap(_dual.conj(self._dq))

    def inverse(self) -> DualQuaternion:
        """The inverse motion ``p ↦ Rᵀ (p − t)``; see :func:`quaternio.dual.inv`.

        Returns
        -------
        DualQuaternion
        """
        return DualQuaternion._wrap(_dual.inv(self._dq))

    def normalize(self) -> DualQuaternion:
        """The unit dual quaternion of the same motion; see :func:`quaternio.dual.normalize`.

        Returns
        -------
        DualQuaternion
        """
        return DualQuaternion._wrap(_dual.normalize(self._dq))

    # ---------------------------------------------------------------- motion

    def _transform(self, points: ArrayLike) -> FloatArray:
        # transform(points) is DualQuaternionBase's; this is its general case.
        return _dual.transform(self._dq, points)

    def to_homogeneous(self) -> FloatArray:
        """The 4x4 homogeneous transform ``[R t; 0 0 0 1]``; see :func:`quaternio.dual.to_homogeneous`.

        Returns
        -------
        ndarray, shape (..., 4, 4)
        """
        return _dual.to_homogeneous(self._dq)

    def to_rotation_translation(self) -> tuple[Quaternion, FloatArray]:
        """The rotation and the translation; see :func:`quaternio.dual.to_rotation_translation`.

        Returns
        -------
        rotation : Quaternion
            Unit quaternions.
        translation : ndarray, shape (..., 3)
        """
        q, t = _dual.to_rotation_translation(self._dq)
        return Quaternion._wrap(q), t

    # ---------------------------------------------------------------- interpolation, screws

    def sclerp(self, other: DualQuaternion | ArrayLike, t: ArrayLike) -> DualQuaternion:
        """Screw linear interpolation from this motion (``t = 0``) to ``other`` (``t = 1``).

        See :func:`quaternio.dual.sclerp`.

        Parameters
        ----------
        other : DualQuaternion or array_like
            Broadcasts against this batch.
        t : array_like, shape (...)
            Where to interpolate.

        Returns
        -------
        DualQuaternion
        """
        array = _dual_array_of(other)
        return DualQuaternion._wrap(_dual.sclerp(self._dq, array, t))

    def mean(
        self, weights: ArrayLike | None = None, axis: int | tuple[int, ...] | None = None
    ) -> DualQuaternion:
        """The mean of this batch of motions; see :func:`quaternio.dual.mean`.

        Parameters
        ----------
        weights : array_like, optional
            Non-negative weights, broadcast against the batch shape.
        axis : int or tuple of int, optional
            The batch axes to average over; all of them by default.

        Returns
        -------
        DualQuaternion
            Of the batch axes not averaged over.
        """
        return DualQuaternion._wrap(_dual.mean(self._dq, weights, axis))

    def to_screw(
        self,
    ) -> tuple[FloatArray, _ScalarOrArray, _ScalarOrArray, FloatArray]:
        """The screw ``(axis, angle, pitch, moment)``; see :func:`quaternio.dual.to_screw`.

        Returns
        -------
        axis : ndarray, shape (..., 3)
        angle, pitch : ndarray, shape (...), or numpy.floating
            NumPy scalars for one motion.
        moment : ndarray, shape (..., 3)
        """
        axis, angle, pitch, moment = _dual.to_screw(self._dq)
        return axis, angle, pitch, moment

    def to_exp_coords(self) -> FloatArray:
        """The exponential coordinates, SciPy's ``as_exp_coords``; see :func:`quaternio.dual.to_exp_coords`.

        Returns
        -------
        ndarray, shape (..., 6)
        """
        xi: FloatArray = _dual.to_exp_coords(self._dq)
        return xi


def _in_place_hint(symbol: str, array: object) -> str:
    """What to write instead of ``arr <symbol>= dq``."""
    return (
        "for an array of motions arr, shape (..., 8), quaternio.dual.mul(arr, dq.array, "
        "out=arr) composes them in place, and DualQuaternion(arr) * dq makes a new object"
    )


def _product_message(other: object, *, first: bool) -> str:
    """Why ``dq * other`` (or ``other * dq``) is refused, and what to write."""
    name = type(other).__name__
    left, right = ("DualQuaternion", name) if first else (name, "DualQuaternion")
    head = (
        f"unsupported operand types for *: {left!r} and {right!r}. DualQuaternion's * "
        "composes two rigid motions and takes only another DualQuaternion"
    )
    if is_lazy(other):
        order = "quaternio.dual.mul(dq.array, x)" if first else "quaternio.dual.mul(x, dq.array)"
        hint = (
            "a DualQuaternion holds its numbers in memory; call the module functions on "
            f"the Dask array, which stay lazy ({order}, quaternio.dual.transform(x, points))"
        )
    elif isinstance(other, QuaternionBase):
        hint = (
            "make the rotation a motion first, DualQuaternion.from_rotation_translation(q, "
            "[0, 0, 0]), or compose the rotations, dq.rotation * q"
        )
    elif isinstance(other, (np.ndarray, list, tuple)):
        hint = (
            "for an array of motions, shape (..., 8), make it a DualQuaternion "
            "(DualQuaternion(arr)) or call quaternio.dual.mul on arrays; to move points, "
            "dq.transform(points)"
        )
    elif isinstance(other, (numbers.Number, np.number)):
        hint = "a scaled dual quaternion is no rigid motion; scale the array: dq.array * s"
    else:
        hint = ""
    return head + (f"; {hint}" if hint else "")


def _dual_text(dq: FloatArray, digits: int | None) -> str:
    """``(r) + ε(d)`` in the quaternion notation, for one dual quaternion of shape (8,)."""
    return f"({format_quaternion(dq[:4], digits)}) + ε({format_quaternion(dq[4:], digits)})"
