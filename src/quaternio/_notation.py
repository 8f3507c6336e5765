"""The written form of a quaternion, ``1 + 2i - 3j + 0.5k``: formatting and parsing.

Grammar (whitespace is allowed around signs and terms)::

    quaternion := [sign] term (sign term)*
    term       := number [["*"] unit] | unit
    unit       := "i" | "j" | "k"
    number     := digits ["." digits] [exponent] | "." digits [exponent]
                  | "inf" | "infinity" | "nan"        (any case)

A term without a unit is the real part. Each part may appear at most once, in any
order; parts not given are zero. ``format_quaternion`` writes every part, so
that parsing its output gives the same four numbers back, signed zeros included.
"""

from __future__ import annotations

import re
from typing import Any

import numpy as np
import numpy.typing as npt

MAX_LENGTH = 10_000

_TERM = re.compile(
    r"""
    \s*(?P<sign>[+-])?\s*
    (?:
        (?P<number>(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?|(?i:inf(?:inity)?|nan))
        (?:\s*\*\s*(?P<starred>[ijk])|(?P<unit>[ijk]))?
      | (?P<bare>[ijk])
    )
    \s*
    """,
    re.VERBOSE | re.ASCII,  # the grammar's digits are 0-9, not any Unicode digit
)
_SLOT = {"": 0, "i": 1, "j": 2, "k": 3}


def _error(text: str, reason: str) -> ValueError:
    shown = text if len(text) <= 60 else text[:57] + "..."
    return ValueError(f"cannot read a quaternion from {shown!r}: {reason}")


def parse_quaternion(text: str) -> tuple[float, float, float, float]:
    """``(w, x, y, z)`` from text such as ``"1 + 2i - 3j + 0.5k"``.

    Raises ``ValueError`` naming what is wrong and where.
    """
    if len(text) > MAX_LENGTH:
        raise _error(text, f"longer than {MAX_LENGTH} characters")
    if not text.strip():
        raise _error(text, "the text is empty")
    if "\u2212" in text:
        raise _error(text, "use the ASCII '-' instead of the Unicode minus sign '\u2212'")
    parts: list[float | None] = [None, None, None, None]
    position = 0
    while position < len(text):
        match = _TERM.match(text, position)
        if match is None or (position > 0 and match["sign"] is None):
            what = "a term" if position == 0 else "'+' or '-' and a term"
            raise _error(text, f"expected {what} at position {position}")
        if match["bare"] is not None:
            unit, value = match["bare"], 1.0
        else:
            unit = match["starred"] or match["unit"] or ""
            value = float(match["number"])
        slot = _SLOT[unit]
        if parts[slot] is not None:
            raise _error(text, f"the {unit or 'real'} part is given twice")
        parts[slot] = -value if match["sign"] == "-" else value
        position = match.end()
    w, x, y, z = (0.0 if part is None else part for part in parts)
    return w, x, y, z


def _number(value: np.floating[Any], digits: int | None) -> str:
    if digits is not None:
        return format(float(abs(value)), f".{digits}g")
    # str() of a NumPy scalar is the shortest text that reads back to the same
    # float32 or float64; integral values lose their ".0".
    text = str(abs(value))
    return text[:-2] if text.endswith(".0") else text


def format_quaternion(q: npt.NDArray[np.floating[Any]], digits: int | None = None) -> str:
    """``"w + xi + yj + zk"`` for one quaternion ``q`` of shape (4,).

    With ``digits=None`` every number is written in full (shortest round-trip
    form); otherwise with that many significant digits.
    """
    w, x, y, z = q
    terms = [("-" if np.signbit(w) else "") + _number(w, digits)]
    for value, unit in ((x, "i"), (y, "j"), (z, "k")):
        number = _number(value, digits)
        star = "" if np.isfinite(value) else "*"
        terms.append(f"{'-' if np.signbit(value) else '+'} {number}{star}{unit}")
    return " ".join(terms)
