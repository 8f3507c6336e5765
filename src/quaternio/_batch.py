"""What ``Quaternion`` and ``DualQuaternion`` share as batches over one array.

Each object holds one read-only float array of shape ``(..., N)`` (N = 4 or 8)
in its C base's slot. :class:`Batch` gives both the same batch behaviour,
written once: the batch shape, conversion by ``np.asarray``, ``len``,
indexing and iteration over the batch axes (never the component axis), ``!=``
from ``==``, closeness, and the text of a batch's ``repr``. Each class says what its items
are called and how its array is reached (``_items``), and keeps its own
``_wrap``, ``==`` and text of one item.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from typing import Any, ClassVar, Generic, TypeVar

import numpy as np
from numpy.typing import DTypeLike

from ._validation import FloatArray

Item = TypeVar("Item")  # the public class: what indexing returns

_BATCH_ITEMS_SHOWN = 3  # a batch repr shows this many items at each end
_BATCH_DIGITS = 6  # and rounds them, as NumPy's array repr does


class Batch(Generic[Item]):
    """The batch behaviour of an object over a read-only array of shape ``(..., N)``."""

    __slots__ = ()

    _NAME: ClassVar[str]  # the public class's name: "Quaternion"
    _NOUN: ClassVar[str]  # what one item is called in messages: "quaternion"
    _PARTS: ClassVar[str]  # what a single item offers instead of indexing

    @property
    def _items(self) -> FloatArray:
        """The object's array (its C base's slot)."""
        raise NotImplementedError

    def _result(self, array: FloatArray) -> Item:
        """The public class over a fresh result array (a user's subclass gets it too)."""
        raise NotImplementedError

    @property
    def shape(self) -> tuple[int, ...]:
        """The batch shape: ``()`` for a single item."""
        shape: tuple[int, ...] = self._items.shape[:-1]
        return shape

    def __array__(self, dtype: DTypeLike | None = None, copy: bool | None = None) -> FloatArray:
        items = self._items
        if dtype is None or np.dtype(dtype) == items.dtype:
            return items.copy() if copy else items
        if copy is False:
            raise ValueError(
                f"cannot give a {np.dtype(dtype)} view of a {items.dtype} {self._NAME}"
            )
        result: FloatArray = items.astype(dtype)
        return result

    def __len__(self) -> int:
        if not self.shape:
            raise TypeError(f"len() of a single {self._NOUN}")
        return self.shape[0]

    def __getitem__(self, key: Any) -> Item:
        """Index the batch axes; the component axis is never indexed."""
        if not self.shape:
            raise IndexError(f"a single {self._NOUN} cannot be indexed; use {self._PARTS}")
        key = key if isinstance(key, tuple) else (key,)
        consumed = sum(_indexed_axes(k) for k in key)
        if consumed > len(self.shape):
            raise IndexError(
                f"too many indices for a {self._NOUN} batch of shape {self.shape}: "
                f"{consumed} axes indexed"
            )
        full = key + ((slice(None),) if any(k is Ellipsis for k in key) else (Ellipsis,))
        return self._result(self._items[full].copy())

    def __iter__(self) -> Iterator[Item]:
        count = len(self)  # a single item fails here, at iter(), as a 0-d array does
        return (self[index] for index in range(count))

    def __ne__(self, other: object) -> Any:
        equal = self.__eq__(other)
        if equal is NotImplemented:
            return NotImplemented
        return not equal if isinstance(equal, bool) else ~equal

    def _close(self, other: FloatArray, rtol: float, atol: float, either_sign: bool) -> Any:
        """``numpy.isclose`` over all components of each item (of ``±other`` where
        ``either_sign``): a bool for a single item, a bool array for a batch."""
        close = np.isclose(self._items, other, rtol=rtol, atol=atol).all(axis=-1)
        if either_sign:
            close |= np.isclose(self._items, -other, rtol=rtol, atol=atol).all(axis=-1)
        return bool(close) if close.ndim == 0 else close

    def _batch_repr(self, item_text: Callable[[FloatArray, int], str]) -> str:
        """``Name(shape=(...), [item, item, ..., item])``: the first and last items,
        rounded; the dtype where it is not float64."""
        items = self._items
        suffix = "" if items.dtype == np.float64 else f", dtype={items.dtype}"
        flat = items.reshape(-1, items.shape[-1])
        if len(flat) > 2 * _BATCH_ITEMS_SHOWN:
            shown = [*flat[:_BATCH_ITEMS_SHOWN], None, *flat[-_BATCH_ITEMS_SHOWN:]]
        else:
            shown = list(flat)
        texts = ["..." if item is None else item_text(item, _BATCH_DIGITS) for item in shown]
        return f"{self._NAME}(shape={self.shape}, [{', '.join(texts)}]{suffix})"

    def _broadcast(self, op: np.ufunc, a: FloatArray, b: FloatArray) -> Any:
        """``op(a, b)`` on two arrays of items, with the batch shapes named if they do
        not broadcast."""
        try:
            return op(a, b)
        except ValueError:
            raise ValueError(
                f"{self._NOUN} batches of shapes {a.shape[:-1]} and {b.shape[:-1]} do not broadcast"
            ) from None


def _indexed_axes(key: object) -> int:
    """How many array axes one entry of an index tuple consumes."""
    if key is None or key is Ellipsis or isinstance(key, (bool, np.bool_)):
        return 0  # a scalar bool, like None, adds an axis
    if isinstance(key, np.ndarray) and key.dtype == np.bool_:
        return key.ndim
    return 1
