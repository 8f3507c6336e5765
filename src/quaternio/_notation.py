"""The written form of a quaternion, ``1 + 2i - 3j + 0.5k``: formatting and parsing.

Grammar (whitespace is allowed around signs and terms, and between a number and
its unit: ``2 i`` is ``2i``, as hand-written text often has it)::

    quaternion := [sign] term (sign term)*
    term       := number [["*"] unit] | unit
    unit       := "i" | "j" | "k"
    number     := digits ["." digits] [exponent] | "." digits [exponent]
                  | "inf" | "infinity" | "nan"        (any case)

A term without a unit is the real part. Each part may appear at most once, in any
order; parts not given are zero. ``format_quaternion`` writes every part, so
that parsing its output gives the same four numbers back, signed zeros included;
a NaN is written ``nan`` whatever its sign bit (NaN has no meaningful sign).

A text that does not follow the grammar raises ``ValueError`` naming the column
(counted from 1) and what was expected there, on one line (a command line prints
it as one); the text with a caret under the column is the exception's note
(``add_note``, Python 3.11 and later), which a traceback shows below it.
"""

from __future__ import annotations

import re
from typing import Any

import numpy as np
import numpy.typing as npt

MAX_LENGTH = 10_000

_SPACE = re.compile(r"\s*")
_NUMBER = re.compile(
    r"(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?|(?i:inf(?:inity)?|nan)",
    re.ASCII,  # the grammar's digits are 0-9, not any Unicode digit
)
_UNIT = re.compile(r"\s*(?:\*\s*)?([ijk])")
_STAR = re.compile(r"\s*\*\s*")
_SLOT = {"": 0, "i": 1, "j": 2, "k": 3}
_PART = {"": "real", "i": "i", "j": "j", "k": "k"}
_SHOWN = 60  # characters of the text an error shows
_TERM = "a number, 'i', 'j' or 'k'"


def _shown(text: str) -> str:
    return text if len(text) <= _SHOWN else text[: _SHOWN - 3] + "..."


def _pointer(text: str, position: int) -> str:
    """The text around ``position`` (0-based) on one line, and a caret under it."""
    start = max(0, min(position - _SHOWN // 2, len(text) - _SHOWN))
    window = text[start : start + _SHOWN]
    # Tabs, newlines and other unprintable characters as one space each, so
    # that the caret stays under its character.
    line = "".join(c if c.isprintable() else " " for c in window)
    lead = "..." if start > 0 else ""
    tail = "..." if start + _SHOWN < len(text) else ""
    return f"    {lead}{line}{tail}\n    {' ' * (len(lead) + position - start)}^"


def _error(text: str, reason: str, position: int | None = None) -> ValueError:
    message = f"cannot read a quaternion from {_shown(text)!r}: {reason}"
    if position is None:
        return ValueError(message)
    error = ValueError(f"{message} at column {position + 1}")
    if hasattr(error, "add_note"):  # Python 3.11 and later
        error.add_note(_pointer(text, position))
    return error


def _got(text: str, position: int, after_unit: bool = False) -> str:
    """What stands at ``position``, for a message, with a hint for common slips."""
    if position >= len(text):
        return "got the end of the text"
    c = text[position]
    got = f"got {c!r}"
    if c in "IJK":
        return f"{got} (the units are lower case: i, j, k)"
    if c in "eE" and position > 0 and text[position - 1] in "0123456789.":
        return f"{got} (an exponent needs digits, as in 1e3)"
    if c in "+-":
        return f"{got}: a second sign"
    if after_unit and (c == "*" or c.isdigit()):
        return f"{got} (a number comes before its unit, as in 2i or 2*i)"
    return got


def _skip_space(text: str, position: int) -> int:
    match = _SPACE.match(text, position)
    assert match is not None  # \s* matches everywhere
    return match.end()


def parse_quaternion(text: str) -> tuple[float, float, float, float]:
    """``(w, x, y, z)`` from text such as ``"1 + 2i - 3j + 0.5k"``.

    Raises ``ValueError`` naming what is wrong and the column where.
    """
    if len(text) > MAX_LENGTH:
        raise _error(text, f"longer than {MAX_LENGTH} characters")
    if not text.strip():
        raise _error(text, "the text is empty")
    if "\u2212" in text:
        raise _error(
            text,
            "use the ASCII '-' instead of the Unicode minus sign '\u2212'",
            text.index("\u2212"),
        )
    parts: list[float | None] = [None, None, None, None]
    columns: list[int] = [0, 0, 0, 0]
    position = _skip_space(text, 0)
    while position < len(text):
        sign = text[position] if text[position] in "+-" else None
        if sign is not None:
            position = _skip_space(text, position + 1)
        expected = f"expected {_TERM}" + (f" after {sign!r}" if sign else "")
        start = position
        number = _NUMBER.match(text, position)
        bare = number is None  # a unit alone ("i"), which a hint may name
        if number is not None:
            value = float(number[0])
            position = number.end()
            unit_match = _UNIT.match(text, position)
            if unit_match is not None:
                unit = unit_match[1]
                position = unit_match.end()
            elif (star := _STAR.match(text, position)) is not None:
                at = star.end()
                raise _error(text, f"expected 'i', 'j' or 'k' after '*', {_got(text, at)}", at)
            else:
                unit = ""
        elif position < len(text) and text[position] in "ijk":
            unit, value = text[position], 1.0
            position += 1
        else:
            raise _error(text, f"{expected}, {_got(text, position)}", position)
        after = _skip_space(text, position)
        if after < len(text) and text[after] not in "+-":
            # What follows a term is wrong before any part can be given twice.
            got = _got(text, after, after_unit=bare)
            raise _error(text, f"expected '+' or '-', {got}", after)
        slot = _SLOT[unit]
        if parts[slot] is not None:
            raise _error(
                text,
                f"the {_PART[unit]} part is given twice (first at column {columns[slot] + 1})",
                start,
            )
        parts[slot] = -value if sign == "-" else value
        columns[slot] = start
        position = after
    w, x, y, z = (0.0 if part is None else part for part in parts)
    return w, x, y, z


def _number(value: np.floating[Any], digits: int | None) -> str:
    if digits is not None:
        return format(float(abs(value)), f".{digits}g")
    # str() of a NumPy scalar is the shortest text that reads back to the same
    # float32 or float64; integral values lose their ".0".
    text = str(abs(value))
    return text[:-2] if text.endswith(".0") else text


def _negative(value: np.floating[Any]) -> bool:
    # A NaN's sign bit means nothing (IEEE 754 leaves it unspecified for most
    # operations), so a NaN is always written "nan", never "-nan".
    return bool(np.signbit(value)) and not np.isnan(value)


def format_quaternion(q: npt.NDArray[np.floating[Any]], digits: int | None = None) -> str:
    """``"w + xi + yj + zk"`` for one quaternion ``q`` of shape (4,).

    With ``digits=None`` every number is written in full (shortest round-trip
    form); otherwise with that many significant digits. A NaN is ``nan``, with
    a ``+``, whatever its sign bit; infinities and zeros keep their signs.
    """
    w, x, y, z = q
    terms = [("-" if _negative(w) else "") + _number(w, digits)]
    for value, unit in ((x, "i"), (y, "j"), (z, "k")):
        number = _number(value, digits)
        star = "" if np.isfinite(value) else "*"
        terms.append(f"{'-' if _negative(value) else '+'} {number}{star}{unit}")
    return " ".join(terms)
