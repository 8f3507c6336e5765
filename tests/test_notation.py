"""Tests of the written form ``1 + 2i - 3j + 0.5k``: parsing, formatting, round trips.

Exercised directly (``quaternio._notation.parse_quaternion`` and
``format_quaternion``) and through the object layer (``Quaternion(text)``, ``repr``,
``str``). Expected values are written by hand or come from Python's own ``float``,
never from quaternio's output.
"""

from __future__ import annotations

import math
import string
import sys

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import quaternio as qn
from quaternio import Quaternion
from quaternio._notation import format_quaternion, parse_quaternion

MINUS = "\u2212"  # the Unicode minus sign, which the parser refuses


def bits(array):
    """The bit patterns of a float array, to compare floats exactly (signed zeros too)."""
    array = np.asarray(array)
    return array.view(np.uint64 if array.dtype == np.float64 else np.uint32).tolist()


def same_floats(a, b):
    """Equal bit for bit, except that any NaN matches any NaN (the text of a NaN
    has no sign: NaN's sign bit means nothing)."""
    a = np.asarray(a, dtype=np.float64)
    b = np.asarray(b, dtype=np.float64)
    if a.shape != b.shape:
        return False
    nan_a, nan_b = np.isnan(a), np.isnan(b)
    if not np.array_equal(nan_a, nan_b):
        return False
    if not np.array_equal(np.signbit(a) & ~nan_a, np.signbit(b) & ~nan_b):
        return False
    return bits(np.where(nan_a, 0.0, a)) == bits(np.where(nan_b, 0.0, b))


# ---------------------------------------------------------------- format_quaternion


@pytest.mark.parametrize(
    ("components", "text"),
    [
        ([1.0, 2.0, -3.0, 0.5], "1 + 2i - 3j + 0.5k"),
        ([0.0, 0.0, 0.0, 0.0], "0 + 0i + 0j + 0k"),
        ([-0.0, -0.0, -0.0, -0.0], "-0 - 0i - 0j - 0k"),
        ([-1.0, 0.0, -0.0, 1.0], "-1 + 0i - 0j + 1k"),
        ([1.5, -2.25, 100.0, -1000.0], "1.5 - 2.25i + 100j - 1000k"),
        ([0.1, 0.2, 0.3, 1 / 3], "0.1 + 0.2i + 0.3j + 0.3333333333333333k"),
        ([1e300, 1e-300, 5e-324, 1.7976931348623157e308],
         "1e+300 + 1e-300i + 5e-324j + 1.7976931348623157e+308k"),
        ([-2.5e-8, 6.02214076e23, -1e16, 123456789012345.0],
         "-2.5e-08 + 6.02214076e+23i - 1e+16j + 123456789012345k"),
        ([np.inf, -np.inf, np.nan, 2.0], "inf - inf*i + nan*j + 2k"),
        ([-np.inf, np.inf, -np.inf, np.inf], "-inf + inf*i - inf*j + inf*k"),
        ([np.nan, np.nan, np.nan, np.nan], "nan + nan*i + nan*j + nan*k"),
    ],
)  # fmt: skip
def test_format(components, text):
    assert format_quaternion(np.array(components, dtype=np.float64)) == text


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_format_negative_nan_without_its_sign(dtype):
    negative_nan = -np.abs(dtype(np.nan))
    assert np.signbit(negative_nan)
    array = np.array([negative_nan, 0.0, negative_nan, -np.inf], dtype=dtype)
    assert format_quaternion(array) == "nan + 0i + nan*j - inf*k"
    assert format_quaternion(array, 6) == "nan + 0i + nan*j - inf*k"


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_nan_of_an_inverse_prints_with_one_sign(dtype):
    # 0⁻¹ = 0̄ / ‖0‖² is 0/0 in every component; the division's NaNs carry the
    # sign bit of the conjugate's -0, which the text must not show.
    with np.errstate(all="ignore"):
        q = Quaternion(0, dtype=dtype).inverse()
    assert np.isnan(q.array).all()
    assert str(q) == "nan + nan*i + nan*j + nan*k"
    suffix = "" if dtype == np.float64 else ", dtype=float32"
    assert repr(q) == f"Quaternion(nan + nan*i + nan*j + nan*k{suffix})"
    batch = Quaternion(np.stack([q.array, -q.array]))
    assert repr(batch) == (
        f"Quaternion(shape=(2,), [nan + nan*i + nan*j + nan*k, nan + nan*i + nan*j + nan*k]{suffix})"
    )
    again = Quaternion(str(q), dtype=dtype)
    assert again.array.dtype == dtype
    assert np.isnan(again.array).all()


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_infinities_and_zeros_keep_their_signs(dtype):
    q = Quaternion(np.array([-np.inf, np.inf, -np.inf, -0.0], dtype=dtype))
    assert str(q) == "-inf + inf*i - inf*j - 0k"
    again = Quaternion(str(q), dtype=dtype)
    assert bits(again.array) == bits(q.array)


def test_dual_quaternion_text_of_nan_has_one_sign():
    nan = -np.abs(np.float64(np.nan))
    dq = qn.DualQuaternion(np.array([nan, 0, 0, 0, 0, 0, 0, nan]))
    assert str(dq) == "(nan + 0i + 0j + 0k) + ε(0 + 0i + 0j + nan*k)"
    assert repr(dq) == (
        "DualQuaternion([float('nan'), 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, float('nan')])"
    )


def test_format_float32_uses_the_shortest_float32_text():
    q = np.array([0.1, 1 / 3, 4096.0, -3.4028235e38], dtype=np.float32)
    assert format_quaternion(q) == "0.1 + 0.33333334i + 4096j - 3.4028235e+38k"


@pytest.mark.parametrize(
    ("components", "digits", "text"),
    [
        ([1 / 3, 2 / 3, -1e-7, 123456789.0], 6, "0.333333 + 0.666667i - 1e-07j + 1.23457e+08k"),
        ([1 / 3, 2 / 3, -1e-7, 123456789.0], 3, "0.333 + 0.667i - 1e-07j + 1.23e+08k"),
        ([1.0, 2.0, -3.0, 0.5], 6, "1 + 2i - 3j + 0.5k"),
        ([np.inf, np.nan, -0.0, 0.0], 6, "inf + nan*i - 0j + 0k"),
    ],
)
def test_format_with_digits(components, digits, text):
    assert format_quaternion(np.array(components), digits) == text


# ---------------------------------------------------------------- parse_quaternion: valid


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("1 + 2i - 3j + 0.5k", (1.0, 2.0, -3.0, 0.5)),
        ("1+2i-3j+0.5k", (1.0, 2.0, -3.0, 0.5)),
        ("  1 +  2i -   3j + 0.5k  ", (1.0, 2.0, -3.0, 0.5)),
        ("\t1\n+ 2i\r\n- 3j", (1.0, 2.0, -3.0, 0.0)),
        ("0.5k - 3j + 2i + 1", (1.0, 2.0, -3.0, 0.5)),
        ("k + j + i + 1", (1.0, 1.0, 1.0, 1.0)),
        ("3", (3.0, 0.0, 0.0, 0.0)),
        ("+3", (3.0, 0.0, 0.0, 0.0)),
        ("- 3", (-3.0, 0.0, 0.0, 0.0)),
        ("i", (0.0, 1.0, 0.0, 0.0)),
        ("-j", (0.0, 0.0, -1.0, 0.0)),
        ("+ k", (0.0, 0.0, 0.0, 1.0)),
        ("2i", (0.0, 2.0, 0.0, 0.0)),
        ("2*j", (0.0, 0.0, 2.0, 0.0)),
        ("2 * k", (0.0, 0.0, 0.0, 2.0)),
        ("2 *i", (0.0, 2.0, 0.0, 0.0)),
        ("1 - i", (1.0, -1.0, 0.0, 0.0)),
        (".5", (0.5, 0.0, 0.0, 0.0)),
        ("5.", (5.0, 0.0, 0.0, 0.0)),
        ("5.i", (0.0, 5.0, 0.0, 0.0)),
        ("007", (7.0, 0.0, 0.0, 0.0)),
        ("1e3j", (0.0, 0.0, 1000.0, 0.0)),
        ("1E-3k", (0.0, 0.0, 0.0, 0.001)),
        ("2.5e+2 - 1.5E2i", (250.0, -150.0, 0.0, 0.0)),
        (".25e1", (2.5, 0.0, 0.0, 0.0)),
        ("1e+300 + 1e-300i + 5e-324j", (1e300, 1e-300, 5e-324, 0.0)),
        ("1.7976931348623157e+308k", (0.0, 0.0, 0.0, 1.7976931348623157e308)),
        ("1e400", (math.inf, 0.0, 0.0, 0.0)),  # overflows as float() does
        ("1e-400", (0.0, 0.0, 0.0, 0.0)),
        ("inf", (math.inf, 0.0, 0.0, 0.0)),
        ("-inf", (-math.inf, 0.0, 0.0, 0.0)),
        ("Infinity - INF*i + inf * j - infinity*k", (math.inf, -math.inf, math.inf, -math.inf)),
        ("infi", (0.0, math.inf, 0.0, 0.0)),
        ("1 + infk", (1.0, 0.0, 0.0, math.inf)),
        ("0.1 + 0.2i", (0.1, 0.2, 0.0, 0.0)),
        ("123456789012345678901234567890", (1.2345678901234568e29, 0.0, 0.0, 0.0)),
    ],
)
def test_parse(text, expected):
    parsed = parse_quaternion(text)
    assert isinstance(parsed, tuple)
    assert len(parsed) == 4
    assert all(type(value) is float for value in parsed)
    assert parsed == expected
    assert Quaternion(text).array.tolist() == list(expected)


@pytest.mark.parametrize(
    ("text", "nan_slots"),
    [
        ("nan", [0]),
        ("NaN*i", [1]),
        ("1 + nanj", [2]),
        ("nan + NAN*i + nan*j + nan*k", [0, 1, 2, 3]),
    ],
)
def test_parse_nan(text, nan_slots):
    parsed = parse_quaternion(text)
    assert [i for i, v in enumerate(parsed) if math.isnan(v)] == nan_slots


@pytest.mark.parametrize(
    ("text", "negative_slots"),
    [
        ("0 + 0i + 0j + 0k", []),
        ("-0", [0]),
        ("-0 - 0i - 0j - 0k", [0, 1, 2, 3]),
        ("- 0i", [1]),
        ("1 - 0.0j", [2]),
        ("-0e5k", [3]),
        ("-nan", [0]),
        ("-nan*i", [1]),
    ],
)
def test_parse_keeps_the_sign_of_zeros_and_nans(text, negative_slots):
    parsed = parse_quaternion(text)
    assert [i for i, v in enumerate(parsed) if math.copysign(1.0, v) < 0] == negative_slots
    q = Quaternion(text)
    assert np.signbit(q.array).nonzero()[0].tolist() == negative_slots


def test_parse_missing_parts_are_positive_zeros():
    w, x, y, z = parse_quaternion("2j")
    assert (w, x, y, z) == (0.0, 0.0, 2.0, 0.0)
    assert math.copysign(1.0, w) == 1.0
    assert math.copysign(1.0, x) == 1.0
    assert math.copysign(1.0, z) == 1.0


def test_parse_longest_allowed_text():
    text = "1" + " " * 9_999
    assert len(text) == 10_000
    assert parse_quaternion(text) == (1.0, 0.0, 0.0, 0.0)
    digits = "1" * 10_000  # a single huge number, exactly at the limit
    assert parse_quaternion(digits) == (float(digits), 0.0, 0.0, 0.0)


# ---------------------------------------------------------------- parse_quaternion: errors

SIGN = r"expected '\+' or '-'"
TERM = r"expected a number, 'i', 'j' or 'k'"
BAD_TEXT = [
    ("", "the text is empty"),
    ("   ", "the text is empty"),
    ("\t\n ", "the text is empty"),
    ("1 + 2i x", rf"{SIGN}, got 'x' at column 8"),
    ("1i + 2i", r"the i part is given twice \(first at column 1\) at column 6"),
    ("j - 3j", r"the j part is given twice \(first at column 1\) at column 5"),
    ("2k + k", r"the k part is given twice \(first at column 1\) at column 6"),
    ("1 + 2", r"the real part is given twice \(first at column 1\) at column 5"),
    ("1 + 2i - 3", r"the real part is given twice \(first at column 1\) at column 10"),
    ("1 2i", rf"{SIGN}, got '2' at column 3"),
    ("1 +", rf"{TERM} after '\+', got the end of the text at column 4"),
    ("1 + 2i -", rf"{TERM} after '-', got the end of the text at column 9"),
    ("+", rf"{TERM} after '\+', got the end of the text at column 2"),
    ("-", rf"{TERM} after '-', got the end of the text at column 2"),
    (f"1 {MINUS} 2i", "Unicode minus sign .* at column 3"),
    (f"{MINUS}1", "Unicode minus sign .* at column 1"),
    ("x", rf"{TERM}, got 'x' at column 1"),
    ("*i", rf"{TERM}, got '\*' at column 1"),
    ("I", rf"{TERM}, got 'I' \(the units are lower case: i, j, k\) at column 1"),
    ("2I", rf"{SIGN}, got 'I' \(the units are lower case: i, j, k\) at column 2"),
    ("1 + -2i", rf"{TERM} after '\+', got '-': a second sign at column 5"),
    ("1 ++ 2i", rf"{TERM} after '\+', got '\+': a second sign at column 4"),
    ("--1", rf"{TERM} after '-', got '-': a second sign at column 2"),
    ("i2", rf"{SIGN}, got '2' \(a number comes before its unit, as in 2i or 2\*i\) at column 2"),
    ("i*2", rf"{SIGN}, got '\*' \(a number comes before its unit, as in 2i or 2\*i\) at column 2"),
    ("2 * 3", r"expected 'i', 'j' or 'k' after '\*', got '3' at column 5"),
    ("2 *", r"expected 'i', 'j' or 'k' after '\*', got the end of the text at column 4"),
    ("1..5", rf"{SIGN}, got '\.' at column 3"),
    ("1e", rf"{SIGN}, got 'e' \(an exponent needs digits, as in 1e3\) at column 2"),
    ("1e+", rf"{SIGN}, got 'e' \(an exponent needs digits, as in 1e3\) at column 2"),
    (".", rf"{TERM}, got '\.' at column 1"),
    ("e5", rf"{TERM}, got 'e' at column 1"),
    ("0x10", rf"{SIGN}, got 'x' at column 2"),
    ("1_000", rf"{SIGN}, got '_' at column 2"),
    ("1,5", rf"{SIGN}, got ',' at column 2"),
    ("(1 + 2i)", rf"{TERM}, got '\(' at column 1"),
    ("Quaternion(1 + 2i)", rf"{TERM}, got 'Q' at column 1"),
    ("1 + 2i + 3j + 4k + 5", r"the real part is given twice \(first at column 1\) at column 20"),
    ("in", rf"{SIGN}, got 'n' at column 2"),
    ("nan nan", rf"{SIGN}, got 'n' at column 5"),
    ("2l", rf"{SIGN}, got 'l' at column 2"),
    ("1 \u2013 2i", rf"{SIGN}, got '\u2013' at column 3"),  # en dash
    ("1 + 2i\x00", rf"{SIGN}, got '\\x00' at column 7"),
    ("1" * 10_001, "longer than 10000 characters"),
    ("1 + " * 3_000, "longer than 10000 characters"),
    (" " * 10_001, "longer than 10000 characters"),
]


@pytest.mark.parametrize(("text", "message"), BAD_TEXT, ids=lambda v: repr(v)[:30])
def test_parse_errors(text, message):
    with pytest.raises(ValueError, match=message):
        parse_quaternion(text)


@pytest.mark.parametrize(("text", "message"), BAD_TEXT, ids=lambda v: repr(v)[:30])
def test_constructor_errors(text, message):
    with pytest.raises(ValueError, match=message):
        Quaternion(text)


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_constructor_error_does_not_depend_on_dtype(dtype):
    with pytest.raises(ValueError, match="the i part is given twice"):
        Quaternion("1i + 2i", dtype=dtype)


def test_bad_dtype_with_text():
    with pytest.raises(TypeError, match="dtype must be float32 or float64"):
        Quaternion("1", dtype=np.int32)


def test_error_names_the_text():
    with pytest.raises(ValueError, match=r"cannot read a quaternion from '1 2i'"):
        parse_quaternion("1 2i")


def test_error_message_of_long_text_is_short():
    text = "1 + " * 3_000
    with pytest.raises(ValueError, match="longer than") as info:
        parse_quaternion(text)
    assert len(str(info.value)) < 200
    with pytest.raises(ValueError, match="twice") as info:
        parse_quaternion("1 + " * 2_000 + "1")
    assert "\n" not in str(info.value)
    assert len(str(info.value)) < 200
    for line in getattr(info.value, "__notes__", [""])[0].split("\n"):
        assert len(line) < 100


# Whole messages, written out: the reason and the column (from 1) on one line, then
# the note of Python 3.11 and later: the text on one line (unprintable characters
# as spaces) and a caret under the column.
EXACT_ERRORS = [
    (
        "1 + 2q",
        "cannot read a quaternion from '1 + 2q': expected '+' or '-', got 'q' at column 6\n"
        "    1 + 2q\n"
        "         ^",
    ),
    (
        "1 + 2 i + 3i",
        "cannot read a quaternion from '1 + 2 i + 3i': the i part is given twice "
        "(first at column 5) at column 11\n"
        "    1 + 2 i + 3i\n"
        "              ^",
    ),
    (
        "1 + 2",
        "cannot read a quaternion from '1 + 2': the real part is given twice "
        "(first at column 1) at column 5\n"
        "    1 + 2\n"
        "        ^",
    ),
    (
        "\t1 +",
        "cannot read a quaternion from '\\t1 +': expected a number, 'i', 'j' or 'k' after '+', "
        "got the end of the text at column 5\n"
        "     1 +\n"
        "        ^",
    ),
    (
        "2 * j * k",
        "cannot read a quaternion from '2 * j * k': expected '+' or '-', got '*' at column 7\n"
        "    2 * j * k\n"
        "          ^",
    ),
    (
        "3 ** i",
        "cannot read a quaternion from '3 ** i': expected 'i', 'j' or 'k' after '*', "
        "got '*' at column 4\n"
        "    3 ** i\n"
        "       ^",
    ),
    (
        "1 - 2J",
        "cannot read a quaternion from '1 - 2J': expected '+' or '-', got 'J' "
        "(the units are lower case: i, j, k) at column 6\n"
        "    1 - 2J\n"
        "         ^",
    ),
    (
        f"1 {MINUS} i",
        f"cannot read a quaternion from '1 {MINUS} i': use the ASCII '-' instead of the "
        f"Unicode minus sign '{MINUS}' at column 3\n"
        f"    1 {MINUS} i\n"
        "      ^",
    ),
    (
        "1 + 2i + ",
        "cannot read a quaternion from '1 + 2i + ': expected a number, 'i', 'j' or 'k' "
        "after '+', got the end of the text at column 10\n"
        "    1 + 2i + \n"
        "             ^",
    ),
    (
        "+ " * 30 + "x",
        "cannot read a quaternion from '" + ("+ " * 30)[:57] + "...': expected a number, "
        "'i', 'j' or 'k' after '+', got '+': a second sign at column 3\n"
        "    " + ("+ " * 30)[:60] + "...\n"
        "      ^",
    ),
    (
        "1" + " + 1" * 30,
        "cannot read a quaternion from '" + ("1" + " + 1" * 30)[:57] + "...': the real part "
        "is given twice (first at column 1) at column 5\n"
        "    " + ("1" + " + 1" * 30)[:60] + "...\n"
        "        ^",
    ),
    (
        "0.5" + " " * 70 + "x",
        "cannot read a quaternion from '" + ("0.5" + " " * 70)[:57] + "...': expected '+' "
        "or '-', got 'x' at column 74\n"
        "    ..." + " " * 59 + "x\n"
        "       " + " " * 59 + "^",
    ),
]


@pytest.mark.parametrize(("text", "message"), EXACT_ERRORS, ids=lambda v: repr(v)[:30])
def test_exact_error_messages(text, message):
    first, _, note = message.partition("\n")
    for read in (parse_quaternion, Quaternion):
        with pytest.raises(ValueError, match=r"^cannot read a quaternion from") as info:
            read(text)
        assert str(info.value) == first
        if sys.version_info >= (3, 11):
            assert info.value.__notes__ == [note]


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("1 + 2 i", (1.0, 2.0, 0.0, 0.0)),
        ("2 i", (0.0, 2.0, 0.0, 0.0)),
        ("1 - 2 j + 0.5 k", (1.0, 0.0, -2.0, 0.5)),
        ("3\ti - 1", (-1.0, 3.0, 0.0, 0.0)),
        ("1e3 k", (0.0, 0.0, 0.0, 1000.0)),
        ("inf i", (0.0, math.inf, 0.0, 0.0)),
        ("2 * i + 3 j", (0.0, 2.0, 3.0, 0.0)),
    ],
)
def test_space_between_a_number_and_its_unit(text, expected):
    # Hand-written text often has it; it reads as the unit's coefficient.
    assert parse_quaternion(text) == expected
    assert Quaternion(text) == Quaternion(*expected)


def test_repr_text_of_the_object_is_not_notation():
    # repr adds "Quaternion(...)", which is not part of the notation
    with pytest.raises(ValueError, match=rf"{TERM}, got 'Q' at column 1"):
        Quaternion(repr(Quaternion(1, 2, 3, 4)))
    with pytest.raises(ValueError, match="cannot read a quaternion"):
        Quaternion(str(Quaternion(np.zeros((2, 4)))))


# ---------------------------------------------------------------- arbitrary text

GRAMMAR_ALPHABET = string.digits + ".eE+-* ijkIJKnaftyNAFTY\t" + MINUS


def outcome(function, text):
    """``(result, None)`` or ``(None, error)`` for a ValueError; other exceptions propagate."""
    try:
        return function(text), None
    except ValueError as error:
        return None, error


def check_parse_outcome(text):
    parsed, error = outcome(parse_quaternion, text)
    if error is not None:
        assert str(error).startswith("cannot read a quaternion from")
        return None
    assert isinstance(parsed, tuple)
    assert len(parsed) == 4
    assert all(type(value) is float for value in parsed)
    return parsed


@given(st.text(max_size=40))
def test_arbitrary_text_parses_or_raises_value_error(text):
    check_parse_outcome(text)


@given(st.text(alphabet=GRAMMAR_ALPHABET, max_size=40))
def test_near_grammar_text_parses_or_raises_value_error(text):
    parsed = check_parse_outcome(text)
    q, error = outcome(Quaternion, text)
    # the object layer accepts exactly what the parser accepts, with the same values
    assert (error is None) == (parsed is not None)
    if parsed is not None:
        assert q.shape == ()
        assert q.array.dtype == np.float64
        assert same_floats(q.array, parsed)


# ---------------------------------------------------------------- generated valid text

digit_runs = st.text(alphabet=string.digits, min_size=1, max_size=6)


@st.composite
def number_texts(draw):
    """Number text in the grammar: digits with optional fraction and exponent, or inf/nan."""
    kind = draw(st.sampled_from(["int", "frac", "lead-dot", "trail-dot", "special"]))
    if kind == "special":
        word = draw(st.sampled_from(["inf", "infinity", "nan"]))
        return "".join(c.upper() if draw(st.booleans()) else c for c in word)
    if kind == "int":
        text = draw(digit_runs)
    elif kind == "frac":
        text = draw(digit_runs) + "." + draw(digit_runs)
    elif kind == "lead-dot":
        text = "." + draw(digit_runs)
    else:
        text = draw(digit_runs) + "."
    if draw(st.booleans()):
        exponent = draw(st.integers(0, 400))
        text += draw(st.sampled_from("eE")) + draw(st.sampled_from(["", "+", "-"])) + str(exponent)
    return text


@st.composite
def quaternion_texts(draw):
    """(text, expected (w, x, y, z)) built from random terms in random order."""
    slots = draw(st.permutations(range(4)))
    count = draw(st.integers(1, 4))
    expected = [0.0, 0.0, 0.0, 0.0]
    pieces = []
    space = st.sampled_from(["", " ", "  ", "\t"])
    for position, slot in enumerate(slots[:count]):
        sign = draw(st.sampled_from(["+", "-"] if position else ["", "+", "-"]))
        unit = " ijk"[slot].strip()
        bare = unit and draw(st.booleans())
        if bare:
            number, value = "", 1.0
        else:
            number = draw(number_texts())
            value = float(number)
        if unit and not bare:
            unit = draw(st.sampled_from(["", "*", " * ", "* "])) + unit
        expected[slot] = -value if sign == "-" else value
        pieces.append(draw(space) + sign + draw(space) + number + unit + draw(space))
    return "".join(pieces), tuple(expected)


@given(quaternion_texts())
def test_generated_text_parses_to_its_values(case):
    text, expected = case
    parsed = parse_quaternion(text)
    assert same_floats(parsed, expected), (text, parsed, expected)
    assert same_floats(Quaternion(text).array, expected)


# ---------------------------------------------------------------- any text: an error or a round trip

# Pieces of the grammar, whole words among them ("inf" rarely comes up letter by letter),
# and things next to it: the Unicode minus, huge and tiny exponents, long digit runs.
PIECES = [
    *"0123456789",
    *"+-*.eEijkIJK \t",
    *["12", "3.25", "1e308", "1e400", "5e-324", "e-", "E+", "inf", "Inf", "infinity"],
    *["nan", "NaN", "-nan", "*i", " * k", MINUS, "\u00a0", "\u0661", "\uff11"],
]
pieces_text = st.lists(
    st.one_of(
        st.sampled_from(PIECES),
        st.text(max_size=1),  # any character
        st.text(alphabet=string.digits, min_size=1, max_size=25),
    ),
    max_size=20,
).map("".join)
any_text = st.one_of(
    pieces_text, st.text(max_size=40), quaternion_texts().map(lambda case: case[0])
)


@settings(max_examples=5 * settings.default.max_examples)  # the parser is cheap: more text
@given(any_text)
def test_any_text_raises_value_error_or_round_trips_through_repr(text):
    q, error = outcome(Quaternion, text)  # any exception but ValueError fails the test
    if error is not None:
        assert str(error).startswith("cannot read a quaternion from")
        return
    shown = repr(q)
    assert shown.startswith("Quaternion(")
    assert shown.endswith(")")
    inner = shown[len("Quaternion(") : -1]
    assert inner == str(q)
    again = Quaternion(inner)
    assert again.array.dtype == q.array.dtype == np.float64
    assert same_floats(again.array, q.array), (text, inner)


# ---------------------------------------------------------------- round trips


ROUND_TRIP_CASES = [
    (1.0, 2.0, -3.0, 0.5),
    (0.0, 0.0, 0.0, 0.0),
    (-0.0, -0.0, -0.0, -0.0),
    (-0.0, 0.0, -0.0, 0.0),
    (0.1, 0.2, 0.3, 1 / 3),
    (1e300, -1e-300, 5e-324, -1.7976931348623157e308),
    (2.2250738585072014e-308, 2.225073858507201e-308, 1e16, 1e15),
    (123456789012345678.0, 1e22, 1e23, 9007199254740993.0),
    (math.inf, -math.inf, 1.0, -2.0),
    (math.nan, 0.0, -math.nan, math.inf),
    (-math.nan, -math.nan, -math.nan, -math.nan),
]


@pytest.mark.parametrize("components", ROUND_TRIP_CASES)
def test_str_round_trip_cases(components):
    q = Quaternion(np.array(components))
    again = Quaternion(str(q))
    assert same_floats(again.array, q.array)
    assert same_floats(parse_quaternion(format_quaternion(q.array)), q.array)


finite = st.floats(allow_nan=False, allow_infinity=False)
any_float = st.floats(allow_nan=True, allow_infinity=True)


@given(finite, finite, finite, finite)
def test_str_round_trip_finite_float64_bit_for_bit(w, x, y, z):
    q = Quaternion(w, x, y, z)
    again = Quaternion(str(q))
    assert again.array.dtype == np.float64
    assert bits(again.array) == bits(q.array)
    assert again == q


@given(any_float, any_float, any_float, any_float)
def test_str_round_trip_any_float64(w, x, y, z):
    q = Quaternion(w, x, y, z)
    assert same_floats(Quaternion(str(q)).array, q.array)
    assert repr(q) == f"Quaternion({q})"


@given(st.lists(st.floats(width=32, allow_nan=False), min_size=4, max_size=4))
def test_str_round_trip_float32_bit_for_bit(components):
    q = Quaternion(np.array(components, dtype=np.float32))
    assert q.array.dtype == np.float32
    again = Quaternion(str(q), dtype=np.float32)
    assert bits(again.array) == bits(q.array)


@given(st.integers(0, 2**64 - 1))
def test_round_trip_of_arbitrary_bit_patterns(pattern):
    value = np.array([pattern], dtype=np.uint64).view(np.float64)[0]
    array = np.array([value, -value, 1.0, value])
    assert same_floats(parse_quaternion(format_quaternion(array)), array)


@given(st.lists(st.floats(-1e6, 1e6), min_size=4, max_size=4), st.integers(1, 17))
def test_format_with_digits_is_close(components, digits):
    parsed = parse_quaternion(format_quaternion(np.array(components), digits))
    np.testing.assert_allclose(parsed, components, rtol=10.0 ** (1 - digits), atol=0)


# ---------------------------------------------------------------- repr and str


def test_repr_and_str():
    q = Quaternion(1, 2, -3, 0.5)
    assert repr(q) == "Quaternion(1 + 2i - 3j + 0.5k)"
    assert str(q) == "1 + 2i - 3j + 0.5k"
    assert repr(Quaternion(1, 2, -3, 0.5, dtype=np.float32)) == (
        "Quaternion(1 + 2i - 3j + 0.5k, dtype=float32)"
    )
    assert str(Quaternion(1, 2, -3, 0.5, dtype=np.float32)) == "1 + 2i - 3j + 0.5k"
    assert repr(Quaternion(-0.0, np.inf, -np.inf, np.nan)) == (
        "Quaternion(-0 + inf*i - inf*j + nan*k)"
    )
    assert repr(qn.i) == "Quaternion(0 + 1i + 0j + 0k)"


@pytest.mark.parametrize(
    ("text", "canonical"),
    [
        ("k + 2i", "0 + 2i + 0j + 1k"),
        ("-j", "0 + 0i - 1j + 0k"),
        ("1e3 - .5i", "1000 - 0.5i + 0j + 0k"),
        ("-0", "-0 + 0i + 0j + 0k"),
        ("infj", "0 + 0i + inf*j + 0k"),
    ],
)
def test_str_is_canonical(text, canonical):
    assert str(Quaternion(text)) == canonical
    assert repr(Quaternion(text)) == f"Quaternion({canonical})"


@given(st.lists(st.floats(), min_size=4, max_size=4))
def test_repr_wraps_str(components):
    q = Quaternion(components)
    assert repr(q) == f"Quaternion({q})"


@given(st.lists(st.floats(width=32), min_size=4, max_size=4))
def test_repr_wraps_str_float32(components):
    q32 = Quaternion(np.array(components, dtype=np.float32))
    assert repr(q32) == f"Quaternion({q32}, dtype=float32)"


def test_batch_repr_small():
    q = Quaternion([[1.0, 2.0, -3.0, 0.5], [0.0, 1.0, 0.0, 0.0]])
    text = repr(q)
    assert text.startswith("Quaternion(")
    assert "shape=(2,)" in text
    assert "1 + 2i - 3j + 0.5k" in text
    assert "0 + 1i + 0j + 0k" in text
    assert "dtype" not in text
    assert text.index("1 + 2i") < text.index("0 + 1i")


def test_batch_repr_two_dimensional_and_float32():
    q = Quaternion(np.zeros((2, 3, 4), dtype=np.float32))
    text = repr(q)
    assert "shape=(2, 3)" in text
    assert "dtype=float32" in text
    assert "0 + 0i + 0j + 0k" in text


def test_batch_repr_large_shows_a_few_elements():
    data = np.zeros((100_000, 4))
    data[:, 0] = np.arange(100_000)
    data[:, 3] = -1.0
    text = repr(Quaternion(data))
    assert "shape=(100000,)" in text
    assert "0 + 0i + 0j - 1k" in text  # the first
    assert "99999 + 0i + 0j - 1k" in text  # the last
    assert "..." in text
    assert "50000 + " not in text  # not the middle
    assert len(text) < 1_000


def test_batch_repr_empty():
    text = repr(Quaternion(np.zeros((0, 4))))
    assert "shape=(0,)" in text


def test_batch_str_is_not_single_notation():
    q = Quaternion(np.zeros((2, 4)))
    assert "shape=(2,)" in str(q)


@pytest.mark.parametrize("text", ["\u0661 + \u0662i", "1 + \uff12j", "\u0968k"])
def test_only_ascii_digits_are_numbers(text):
    with pytest.raises(ValueError, match="cannot read a quaternion"):
        parse_quaternion(text)
