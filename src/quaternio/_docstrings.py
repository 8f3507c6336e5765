"""Docstring fragments for the parameters every function has, filled in once.

A typed function's docstring writes ``{q}``, ``{dq}``, ``{out}`` or ``{degrees}`` alone on
a line where the parameter's entry goes; :func:`fill` replaces each with the
entry below, indented as the placeholder is. The shape in ``out``'s entry comes
from the gufunc's signature, so it cannot disagree with what the call checks.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from typing import TypeVar

import numpy as np

from ._validation import core_shapes, core_text, signature_of

F = TypeVar("F", bound=Callable[..., object])

_Q = """q : array_like, shape (..., 4)
    Quaternions ``(w, x, y, z) = w + xi + yj + zk``, scalar first."""

_DQ = """dq : array_like, shape (..., 8)
    Dual quaternions ``(r, d)``: the real part, then the dual part, each scalar first."""

_OUT = """out : ndarray, shape {shape}, optional
    Where to write the result: a writeable float32 or float64 array of the
    inputs' broadcast batch shape. Returned."""

_OUTS = """out : tuple of {count} ndarrays, optional
    Where to write the results, one array for each, as a ufunc with several
    outputs takes them: writeable float32 or float64 arrays of shapes {shapes}
    for the inputs' broadcast batch shape. Returned, as a tuple of the same arrays."""

_DEGREES = """degrees : bool, optional
    Angles in degrees instead of radians (default ``False``)."""

_PLACEHOLDER = re.compile(r"^([ \t]*)\{(q|dq|out|degrees)\}[ \t]*$", re.MULTILINE)


def _indented(text: str, indent: str) -> str:
    return "\n".join(indent + line if line else line for line in text.splitlines())


def fill(ufunc: np.ufunc) -> Callable[[F], F]:
    """Decorator: fill the placeholders of a function's docstring for ``ufunc``."""
    shapes = [core_text(core) for core in core_shapes(signature_of(ufunc))[1]]
    out = (
        _OUT.format(shape=shapes[0])
        if len(shapes) == 1
        else _OUTS.format(count=len(shapes), shapes=", ".join(shapes))
    )
    fragments = {"q": _Q, "dq": _DQ, "out": out, "degrees": _DEGREES}

    def decorate(function: F) -> F:
        doc = function.__doc__ or ""
        function.__doc__ = _PLACEHOLDER.sub(
            lambda match: _indented(fragments[match.group(2)], match.group(1)), doc
        )
        return function

    return decorate
