# mypy: disable-error-code="overload-overlap"
# (Each float32 overload is narrower than the float64 one after it, by design: see _typing.)
"""The estimation family: the mean of many rotations and the rotation that best
aligns two sets of vectors (Wahba's problem), each the eigenvector of the
largest eigenvalue of a symmetric 4x4 matrix (kernels:
``_core/kernels/estimation.hpp``; gufunc table: ``_core/estimation.cpp``;
tests: ``tests/test_estimation.py``).
"""

from __future__ import annotations

import operator
from typing import Any, Literal, overload

import numpy as np
from numpy.typing import ArrayLike

from . import _gufuncs
from ._conversions import from_axis_angle  # noqa: F401  (the doctests use it)
from ._docstrings import fill
from ._rotation import angle_between, rotate  # noqa: F401  (the doctests use them)
from ._typing import Float32, Float32In, Float64, Floats, Out, Out1, Out2, UnknownFloat
from ._validation import FloatArray, as_array, call, check_core, is_lazy

__all__ = ["align_vectors", "mean"]

# The default weight: float32, so that it never raises the computation's dtype.
_ONE = np.ones((), dtype=np.float32)
_ONE.flags.writeable = False


def _refuse_negative(weights: Any) -> None:
    """ValueError naming ``weights`` if a concrete array holds a negative weight.

    A Dask array is not computed for this: its kernels give NaN (with a
    ``RuntimeWarning``) where a weight is negative.
    """
    if is_lazy(weights):
        return
    with np.errstate(invalid="ignore"):
        if np.any(weights < 0):
            raise ValueError("weights must not be negative")


def _axes(axis: object, ndim: int) -> tuple[int, ...]:
    """``axis`` (None, an int or a tuple of ints) as sorted non-negative batch axes."""
    if axis is None:
        return tuple(range(ndim))
    items = axis if isinstance(axis, tuple) else (axis,)
    if any(isinstance(a, bool | np.bool_) for a in items):
        raise TypeError(f"axis must be None, an int or a tuple of ints; got {axis!r}")
    try:
        indices = [operator.index(a) for a in items]
    except TypeError:
        raise TypeError(f"axis must be None, an int or a tuple of ints; got {axis!r}") from None
    for a in indices:
        if not -ndim <= a < ndim:
            raise ValueError(
                f"axis {a} is out of range for {ndim} batch axes (the quaternion axis "
                "is not one of them)"
            )
    chosen = sorted({a % ndim for a in indices})
    if len(chosen) != len(indices):
        raise ValueError(f"axis must not repeat an axis; got {axis!r}")
    return tuple(chosen)


def gathered(
    name: str, items: ArrayLike, size: int, weights: ArrayLike | None, axis: object, what: str
) -> tuple[Any, Any]:
    """The items (of core shape ``(size,)``) and weights of a mean over ``axis``,
    as the operands of its gufunc ``(n,size),(n)``: the axes averaged over made one
    core dimension ``n``, the others kept in front (shared by :func:`mean` and
    ``quaternio.dual.mean``).

    ``weights`` broadcasts against the batch shape of ``items`` (None: equal
    weights); negative weights, ``axis`` out of range or repeated, and nothing
    to average (``what`` names the items in that message) raise, naming the
    argument.
    """
    array = as_array(name, items)
    check_core(name, array, (size,))
    batch = tuple(array.shape[:-1])
    if weights is None:
        w: Any = _ONE
    else:
        w = as_array("weights", weights)
        try:
            batch = np.broadcast_shapes(batch, tuple(w.shape))
        except ValueError:
            raise ValueError(
                f"{name} and weights do not broadcast together: shapes {tuple(array.shape)}, "
                f"{tuple(w.shape)}"
            ) from None
        _refuse_negative(w)
    axes = _axes(axis, len(batch))
    kept = tuple(a for a in range(len(batch)) if a not in axes)
    count = int(np.prod([batch[a] for a in axes]))
    if count == 0:
        raise ValueError(f"{name} holds no {what} to average along axis {axis!r}")
    order = [*kept, *axes]
    front = tuple(batch[a] for a in kept)
    array = np.broadcast_to(array, (*batch, size))
    array = np.moveaxis(array, order, range(len(batch))).reshape((*front, count, size))
    w = np.broadcast_to(w, batch)
    w = np.moveaxis(w, order, range(len(batch))).reshape((*front, count))
    return array, w


@overload
def mean(
    q: ArrayLike,
    weights: ArrayLike | None = None,
    axis: int | tuple[int, ...] | None = None,
    *,
    out: Out,
) -> Out: ...
@overload
def mean(
    q: UnknownFloat,
    weights: ArrayLike | None = None,
    axis: int | tuple[int, ...] | None = None,
    *,
    out: None = None,
) -> Floats: ...
@overload
def mean(
    q: Float32In,
    weights: Float32In | None = None,
    axis: int | tuple[int, ...] | None = None,
    *,
    out: None = None,
) -> Float32: ...
@overload
def mean(
    q: ArrayLike,
    weights: ArrayLike | None = None,
    axis: int | tuple[int, ...] | None = None,
    *,
    out: None = None,
) -> Float64: ...
@fill(_gufuncs.mean)
def mean(
    q: ArrayLike,
    weights: ArrayLike | None = None,
    axis: int | tuple[int, ...] | None = None,
    *,
    out: FloatArray | None = None,
) -> FloatArray:
    """The chordal L2 mean of rotations: SciPy's ``Rotation.mean``.

    The unit quaternion ``m`` that maximizes ``Σ wᵢ (m · q̂ᵢ)²`` with
    ``q̂ᵢ = qᵢ / ‖qᵢ‖``: the eigenvector of the largest eigenvalue of the 4x4
    matrix ``M = Σ wᵢ q̂ᵢ q̂ᵢᵀ`` (Markley, Cheng, Crassidis and Oshman, J.
    Guidance 30(4), 2007), equivalently the rotation that minimizes the
    weighted sum of squared chordal (Frobenius) distances of rotation
    matrices. It does not depend on the sign of any ``qᵢ``. Each ``qᵢ`` is
    normalized first (a quaternion stands for the rotation ``q / ‖q‖``, as in
    every function here, and as SciPy's ``Rotation`` always is), so the
    weights alone say how much each rotation counts. The eigenvector is found
    by the cyclic Jacobi method in the kernel, to rounding of ``‖M‖`` over the
    gap between the two largest eigenvalues. The result is canonical
    (``w ≥ 0``, see :func:`canonical`).

    ``axis`` chooses the batch axes to average over (an int or a tuple,
    negative counting from the last batch axis; never the quaternion axis);
    None averages over all of them. The other axes stay, as in ``np.mean``.
    The axes averaged over become the core dimension ``n`` of one gufunc
    call ``(n,4),(n)->(4)``, so batches and Dask arrays work alike (a Dask
    array stays lazy; its ``n`` axis is rechunked into one chunk).

    Degenerate cases: no rotations (an axis of length 0) raises
    ``ValueError``; a negative weight raises ``ValueError`` (in a Dask array,
    or in the gufunc called directly, it gives NaN with a
    ``RuntimeWarning``), and so do all weights zero, an infinite weight and a
    zero or infinite ``qᵢ``. Where the two largest eigenvalues of ``M`` are
    equal (two rotations a half-turn apart, say) the mean is not unique and
    one unit vector of their eigenspace is returned.

    Parameters
    ----------
    {q}
    weights : array_like, optional
        Non-negative weights, broadcast against the batch shape of ``q`` (as
        SciPy's: one per rotation); equal weights by default.
    axis : int or tuple of int, optional
        The batch axes to average over (of the batch shape ``q`` and
        ``weights`` broadcast to); all of them by default.
    {out}

    Returns
    -------
    ndarray, shape (..., 4)
        The batch axes not averaged over, then the quaternion.

    Examples
    --------
    >>> q = from_axis_angle([0, 0, 1], [10, 30], degrees=True)
    >>> bool(np.allclose(mean(q), from_axis_angle([0, 0, 1], 20, degrees=True)))
    True
    >>> bool(np.allclose(mean(q * [[1], [-1]]), mean(q)))  # either sign of each
    True
    >>> mean(np.stack([q, q]), axis=0).shape  # over the first batch axis only
    (2, 4)
    """
    array, w = gathered("q", q, 4, weights, axis, "rotations")
    return call(_gufuncs.mean, out, ("q", array), ("weights", w))


@overload
def align_vectors(
    a: ArrayLike,
    b: ArrayLike,
    weights: ArrayLike | None = None,
    return_sensitivity: Literal[False] = False,
    *,
    out: tuple[Out, Out1],
) -> tuple[Out, Out1]: ...
@overload
def align_vectors(
    a: ArrayLike,
    b: ArrayLike,
    weights: ArrayLike | None = None,
    *,
    return_sensitivity: Literal[True],
    out: tuple[Out, Out1, Out2],
) -> tuple[Out, Out1, Out2]: ...
@overload
def align_vectors(
    a: ArrayLike,
    b: ArrayLike,
    weights: ArrayLike | None,
    return_sensitivity: Literal[True],
    *,
    out: tuple[Out, Out1, Out2],
) -> tuple[Out, Out1, Out2]: ...
@overload
def align_vectors(
    a: UnknownFloat,
    b: UnknownFloat,
    weights: ArrayLike | None = None,
    return_sensitivity: Literal[False] = False,
    *,
    out: None = None,
) -> tuple[Floats, Floats | np.floating[Any]]: ...
@overload
def align_vectors(
    a: UnknownFloat,
    b: UnknownFloat,
    weights: ArrayLike | None = None,
    *,
    return_sensitivity: Literal[True],
    out: None = None,
) -> tuple[Floats, Floats | np.floating[Any], Floats]: ...
@overload
def align_vectors(
    a: UnknownFloat,
    b: UnknownFloat,
    weights: ArrayLike | None,
    return_sensitivity: Literal[True],
    *,
    out: None = None,
) -> tuple[Floats, Floats | np.floating[Any], Floats]: ...
@overload
def align_vectors(
    a: Float32In,
    b: Float32In,
    weights: Float32In | None = None,
    return_sensitivity: Literal[False] = False,
    *,
    out: None = None,
) -> tuple[Float32, Float32 | np.float32]: ...
@overload
def align_vectors(
    a: Float32In,
    b: Float32In,
    weights: Float32In | None = None,
    *,
    return_sensitivity: Literal[True],
    out: None = None,
) -> tuple[Float32, Float32 | np.float32, Float32]: ...
@overload
def align_vectors(
    a: Float32In,
    b: Float32In,
    weights: Float32In | None,
    return_sensitivity: Literal[True],
    *,
    out: None = None,
) -> tuple[Float32, Float32 | np.float32, Float32]: ...
@overload
def align_vectors(
    a: ArrayLike,
    b: ArrayLike,
    weights: ArrayLike | None = None,
    return_sensitivity: Literal[False] = False,
    *,
    out: None = None,
) -> tuple[Float64, Float64 | np.float64]: ...
@overload
def align_vectors(
    a: ArrayLike,
    b: ArrayLike,
    weights: ArrayLike | None = None,
    *,
    return_sensitivity: Literal[True],
    out: None = None,
) -> tuple[Float64, Float64 | np.float64, Float64]: ...
@overload
def align_vectors(
    a: ArrayLike,
    b: ArrayLike,
    weights: ArrayLike | None,
    return_sensitivity: Literal[True],
    *,
    out: None = None,
) -> tuple[Float64, Float64 | np.float64, Float64]: ...
@overload
def align_vectors(
    a: ArrayLike,
    b: ArrayLike,
    weights: ArrayLike | None = None,
    return_sensitivity: bool = False,
    *,
    out: tuple[FloatArray, ...] | None = None,
) -> tuple[FloatArray, ...]: ...
def align_vectors(
    a: ArrayLike,
    b: ArrayLike,
    weights: ArrayLike | None = None,
    return_sensitivity: bool = False,
    *,
    out: tuple[FloatArray, ...] | None = None,
) -> tuple[FloatArray | np.floating[Any], ...]:
    """The rotation that best maps the vectors ``b`` onto ``a``: SciPy's ``Rotation.align_vectors``.

    The unit quaternion ``q`` that minimizes ``Σ wᵢ ‖aᵢ − q bᵢ q⁻¹‖²``
    (Wahba's problem; the Kabsch algorithm of structural biology), returned
    with ``rssd = √(Σ wᵢ ‖aᵢ − q bᵢ q⁻¹‖²)`` as ``(q, rssd)``, or with
    ``return_sensitivity=True`` as ``(q, rssd, sensitivity)``, as SciPy does.
    Batches of problems broadcast over the leading axes ``(..., n, 3)``
    (SciPy takes one problem at a time).

    ``q`` is the eigenvector of the largest eigenvalue of Davenport's 4x4
    matrix ``K`` made from ``B = Σ wᵢ aᵢ bᵢᵀ`` (Horn 1987; Davenport's
    q-method), found by the cyclic Jacobi method in the kernel (the solver of
    :func:`mean`), canonical (``w ≥ 0``). Noise-free data with two or more
    non-parallel pairs is recovered to rounding. ``rssd`` is summed from the
    residuals themselves (SciPy subtracts ``2 Σ sₖ`` from
    ``Σ wᵢ (‖aᵢ‖² + ‖bᵢ‖²)``, which keeps only about half the digits of a
    small ``rssd``). ``sensitivity`` is SciPy's matrix
    ``mean(w) / ζ (κ I + B Bᵀ)`` with ``ζ = (s₁+s₂)(s₂+s₃)(s₃+s₁)`` and
    ``κ = s₁s₂ + s₂s₃ + s₃s₁`` of the (sign-corrected) singular values of
    ``B``, read off the eigenvalues of ``K``: an estimate of the covariance
    of the rotation vector of ``q`` (times the noise variance).

    One pair (``n = 1``), or one infinite weight, is SciPy's special case:
    that pair is aligned exactly by the shortest arc (:func:`from_two_vectors`
    of ``b`` to ``a``), then turned about ``a`` to best align the others;
    infinite weights add nothing to ``rssd``. There ``sensitivity`` is not
    defined: ``ValueError`` with one pair, NaN with a ``RuntimeWarning`` with
    an infinite weight (SciPy raises there too).

    Degenerate cases: ``n = 0`` and negative weights raise ``ValueError``
    (in a Dask array, or in the gufunc called directly, a negative weight
    gives NaN with a ``RuntimeWarning``); more than one infinite weight
    (SciPy raises), ``B = 0`` (all weights zero: every rotation is equally
    good) and a zero primary vector give NaN with a ``RuntimeWarning``. When
    all vectors are parallel the rotation about them is not determined: one
    of the optimal rotations is returned.

    Parameters
    ----------
    a : array_like, shape (..., n, 3)
        The target vectors; one vector of shape (3,) is one pair.
    b : array_like, shape (..., n, 3)
        The vectors to rotate onto ``a``; leading axes broadcast with ``a``'s.
    weights : array_like, shape (..., n), optional
        Non-negative weights of the pairs; equal weights by default.
    return_sensitivity : bool, optional
        Also return the sensitivity matrix (default ``False``).
    out : tuple of ndarrays, optional
        Where to write the results, one array for each, as a ufunc with several
        outputs takes them: ``(q, rssd)``, or ``(q, rssd, sensitivity)`` with
        ``return_sensitivity=True``, writeable float32 or float64 arrays of shapes
        ``(..., 4)``, ``(...)`` and ``(..., 3, 3)`` for the problems' broadcast
        batch shape. Returned, as a tuple of the same arrays.

    Returns
    -------
    q : ndarray, shape (..., 4)
    rssd : ndarray, shape (...)
    sensitivity : ndarray, shape (..., 3, 3)
        Only with ``return_sensitivity=True``.

    Examples
    --------
    >>> q = from_axis_angle([1, 2, 3], 0.7)
    >>> b = np.eye(3)
    >>> a = rotate(q, b)
    >>> found, rssd = align_vectors(a, b)
    >>> bool(angle_between(found, q) < 1e-15), bool(rssd < 1e-15)
    (True, True)
    >>> align_vectors([0, 1, 0], [1, 0, 0])[0].round(12)  # one pair: the shortest arc
    array([0.70710678, 0.        , 0.        , 0.70710678])
    """
    first, second = as_array("a", a), as_array("b", b)
    if first.ndim == 1 and second.ndim == 1:  # one pair, as SciPy takes it
        first, second = first[np.newaxis], second[np.newaxis]
    check_core("a", first, ("n", 3))
    check_core("b", second, ("n", 3))
    if weights is None:
        w: Any = np.broadcast_to(_ONE, first.shape[-2:-1])
    else:
        w = as_array("weights", weights)
        check_core("weights", w, ("n",))
        _refuse_negative(w)
    n = first.shape[-2]
    if isinstance(n, int) and n == 0 and second.shape[-2] == 0:
        raise ValueError("a and b hold no vector pairs to align")
    if return_sensitivity:
        if isinstance(n, int) and n == 1 and second.shape[-2] == 1:
            raise ValueError(
                "return_sensitivity=True needs two or more vector pairs: with one pair "
                "the sensitivity is not defined"
            )
        ufunc = _gufuncs.align_vectors_sensitivity
    else:
        ufunc = _gufuncs.align_vectors
    result: tuple[FloatArray, ...] = call(  # type: ignore[assignment]
        ufunc, out, ("a", first), ("b", second), ("weights", w)
    )
    return result
