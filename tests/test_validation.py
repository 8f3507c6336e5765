"""Bad input: a clear ValueError or TypeError naming the argument, before any kernel runs.

For every public function, the bad operands, bad ``out=`` and batches that do not
broadcast are generated from its row in the test registry (``tests/registry.py``).
``BAD_INPUT`` is the catalogue of the rest: what only some functions or inputs have,
``Quaternion(...)`` arguments and text. Each must raise the exact exception type with
a message naming the argument. Non-finite axes and angles are not bad input (values
are never inspected) and are tested apart: they give NaN.
"""

from __future__ import annotations

import math
import re
import warnings
from decimal import Decimal
from typing import Any

import numpy as np
import pytest
from registry import NAMES, ROWS, as_tuple, bad_operands, bad_outs

import quaternio as qn
from quaternio import Quaternion

Q = np.array([1.0, 0.0, 0.0, 0.0])
V = np.array([1.0, 0.0, 0.0])


def _rotation(angles: object = 0.3) -> Any:
    """A SciPy Rotation about z (a stack of them for a list of angles)."""
    from scipy.spatial.transform import Rotation

    return Rotation.from_euler("z", angles)


TEXT = "cannot read a quaternion from "  # how every message about bad text starts

# (call, exception type, message pattern); the messages are read off the library's code.
# The bad operands, out= and batches of every function are generated from the registry
# (below); these are the cases it cannot derive.
BAD_INPUT = [
    # a scalar operand shaped like the batch beside it plus an axis of length 1: an
    # outer product nobody asked for, refused on every path (lists, float arrays that
    # go straight to the gufunc, degrees=, Dask)
    (
        lambda: qn.from_axis_angle(np.ones((5, 3)), np.ones((5, 1))),
        ValueError,
        r"^angle has shape \(5, 1\), the batch shape \(5,\) of axis plus an axis of length 1: "
        r"it would broadcast as an outer product, every angle with every item of axis; pass "
        r"angle\[\.\.\., 0\] for one angle per item, or axis\[None\] for a deliberate "
        r"outer product$",
    ),
    (
        lambda: qn.from_axis_angle(np.ones((5, 3)).tolist(), np.ones((5, 1)).tolist()),
        ValueError,
        r"^angle has shape \(5, 1\), the batch shape \(5,\) of axis plus an axis of length 1",
    ),
    (
        lambda: qn.from_axis_angle(np.ones((5, 3)), np.ones((5, 1)), degrees=True),
        ValueError,
        r"^angle has shape \(5, 1\), the batch shape \(5,\) of axis plus an axis of length 1",
    ),
    (
        lambda: qn.from_axis_angle(np.ones((5, 3), np.float32), np.ones((5, 1), np.float32)),
        ValueError,
        r"^angle has shape \(5, 1\), the batch shape \(5,\) of axis",
    ),
    (
        lambda: qn.from_axis_angle(np.ones((2, 5, 3)), np.ones((2, 5, 1))),
        ValueError,
        r"^angle has shape \(2, 5, 1\), the batch shape \(2, 5\) of axis plus an axis",
    ),
    (
        lambda: qn.slerp(np.ones((5, 4)), np.ones((5, 4)), np.ones((5, 1))),
        ValueError,
        r"^t has shape \(5, 1\), the batch shape \(5,\) of p and q plus an axis of length 1: "
        r"it would broadcast as an outer product, every t with every item; pass t\[\.\.\., 0\] "
        r"for one t per item, or p\[None\] and q\[None\] for a deliberate outer product$",
    ),
    (
        lambda: qn.slerp(Q, np.ones((5, 4)), np.ones((5, 1))),
        ValueError,
        r"^t has shape \(5, 1\), the batch shape \(5,\) of q plus an axis of length 1: .* "
        r"or q\[None\] for a deliberate outer product$",
    ),
    (
        lambda: qn.rodrigues(np.ones((4, 3)), V, np.ones((4, 1))),
        ValueError,
        r"^angle has shape \(4, 1\), the batch shape \(4,\) of v plus an axis of length 1",
    ),
    (
        lambda: qn.power(np.ones((3, 4)), np.ones((3, 1))),
        ValueError,
        r"^t has shape \(3, 1\), the batch shape \(3,\) of q plus an axis of length 1",
    ),
    (
        lambda: Quaternion.from_axis_angle(np.ones((5, 3)), np.ones((5, 1))),
        ValueError,
        r"^angle has shape \(5, 1\), the batch shape \(5,\) of axis",
    ),
    # a SciPy Rotation, lists of them, quaternio objects and other objects in an object
    # array, where numbers are expected
    (
        lambda: qn.rotate(_rotation(), V),
        TypeError,
        r"^q must hold real numbers \(bool, int or float\); got a "
        r"scipy\.spatial\.transform\.Rotation; SciPy's quaternions are scalar-last "
        r"\(x, y, z, w\) and quaternio's scalar-first: pass qn\.from_xyzw\(r\.as_quat\(\)\)$",
    ),
    (
        lambda: qn.mul(Q, _rotation([[0.1], [0.2]])),
        TypeError,
        r"^q must hold real numbers .*; got a scipy\.spatial\.transform\.Rotation; "
        r".*qn\.from_xyzw\(r\.as_quat\(\)\)$",
    ),
    (
        lambda: qn.conj([_rotation(), _rotation()]),
        TypeError,
        r"^q must hold real numbers \(bool, int or float\); got a list of "
        r"scipy\.spatial\.transform\.Rotation objects; SciPy's quaternions are scalar-last "
        r"\(x, y, z, w\) and quaternio's scalar-first: pass qn\.from_xyzw\(r\.as_quat\(\)\) "
        r"for each r, or qn\.from_xyzw\(Rotation\.concatenate\(rotations\)\.as_quat\(\)\) for them all$",
    ),
    (
        lambda: qn.conj(np.array([_rotation(), _rotation()], dtype=object)),
        TypeError,
        r"^q must hold real numbers .*; got dtype object, holding scipy Rotation objects; "
        r".*qn\.from_xyzw\(r\.as_quat\(\)\) for each r$",
    ),
    (
        lambda: qn.conj(np.array([Quaternion(1), Quaternion(2), None], dtype=object)[:2]),
        TypeError,
        r"^q must hold real numbers .*; got dtype object, holding Quaternion objects; pass "
        r"one Quaternion of the batch, or np\.stack\(\[p\.array for p in quaternions\]\)$",
    ),
    (
        lambda: qn.conj([Decimal(1)] * 4),
        TypeError,
        r"^q must hold real numbers \(bool, int or float\); got dtype object, holding "
        r"decimal\.Decimal where a real number was expected \(an array_like of shape "
        r"\(\.\.\., 4\)\)$",
    ),
    (
        lambda: qn.mul(Q, [1, None, 0, 0]),
        TypeError,
        r"^q must hold real numbers .*; got dtype object, holding None where a real number "
        r"was expected \(an array_like of shape \(\.\.\., 4\)\)$",
    ),
    (
        lambda: qn.from_axis_angle(V, np.array(["a"], dtype=object)),
        TypeError,
        r"^angle must hold real numbers .*; got dtype object, holding str where a real "
        r"number was expected \(an array_like of shape \(\.\.\.\)\)$",
    ),
    # shapes that only some functions refuse, or only some inputs produce
    (
        lambda: qn.from_matrix(np.eye(2)),
        ValueError,
        r"m must have shape \(\.\.\., 3, 3\) or \(\.\.\., 4, 4\); got shape \(2, 2\)",
    ),
    (lambda: qn.from_matrix(np.ones(9)), ValueError, r"m must have shape .*got shape \(9,\)"),
    (
        lambda: qn.from_matrix(np.ones((2, 4, 3))),
        ValueError,
        r"m must have shape \(\.\.\., 3, 3\) or \(\.\.\., 4, 4\); got shape \(2, 4, 3\)",
    ),
    (lambda: qn.inv([]), ValueError, r"q must have shape \(\.\.\., 4\); got shape \(0,\)"),
    (
        lambda: qn.from_xyzw([1, 2, 3]),
        ValueError,
        r"a must have shape \(\.\.\., 4\); got shape \(3,\)",
    ),
    # lists of what is not a real number, and Python scalars that are not
    (
        lambda: qn.mul(Q, [1, None, 0, 0]),
        TypeError,
        r"q must hold real numbers \(bool, int or float\); got dtype object",
    ),
    (lambda: qn.conj([Decimal(1)] * 4), TypeError, r"q must hold real numbers .*got dtype object"),
    (lambda: qn.conj([1j, 0, 0, 0]), TypeError, r"q must hold real numbers .*got complex numbers"),
    (
        lambda: qn.from_axis_angle(V, 1j),
        TypeError,
        r"angle must hold real numbers \(bool, int or float\); got complex numbers",
    ),
    # Python ints beyond float64: no OverflowError from deep inside, a named ValueError
    (
        lambda: qn.slerp(Q, Q, -(10**400)),
        ValueError,
        r"t is an integer too large for float64",
    ),
    (
        lambda: qn.Quaternion(2**1100),
        ValueError,
        r"the real operand is an integer too large for float64",
    ),
    (
        lambda: qn.Quaternion(1, 2, 3, 4) * 2**1100,
        ValueError,
        r"the real operand is an integer too large for float64",
    ),
    # shapes that do not broadcast, some of them broadcasting in pairs
    (
        lambda: qn.slerp(np.ones((2, 1, 4)), np.ones((3, 4)), np.ones(2)),
        ValueError,
        r"p, q and t do not broadcast together: shapes \(2, 1, 4\), \(3, 4\), \(2,\)",
    ),
    (
        lambda: Quaternion(np.ones((2, 4))) + Quaternion(np.ones((3, 4))),
        ValueError,
        r"quaternion batches of shapes \(2,\) and \(3,\) do not broadcast",
    ),
    (
        lambda: Quaternion(np.ones((2, 4))) * Quaternion(np.ones((3, 4))),
        ValueError,
        r"p and q do not broadcast together: shapes \(2, 4\), \(3, 4\)",
    ),
    # out= of the other forms of a call
    (
        lambda: qn.to_homogeneous(np.ones((2, 4)), out=np.empty((4, 4))),
        ValueError,
        r"out must have shape \(2, 4, 4\); got shape \(4, 4\)",
    ),
    (
        lambda: qn.from_matrix(np.eye(4), out=np.empty((4, 4))),
        ValueError,
        r"out must have shape \(4,\); got shape \(4, 4\)",
    ),
    # text that is not a quaternion: the message quotes it (shortened), says what is
    # wrong and the column (from 1), on one line; a note (Python 3.11 and later, which
    # pytest's match= reads after a newline) shows the text with a caret under the column
    (lambda: Quaternion(""), ValueError, rf"^{TEXT}'': the text is empty$"),
    (lambda: Quaternion(" \t\n"), ValueError, rf"^{TEXT}' \\t\\n': the text is empty$"),
    (
        lambda: Quaternion("1 + 2i x"),
        ValueError,
        rf"^{TEXT}'1 \+ 2i x': expected '\+' or '-', got 'x' at column 8(?:\n|$)",
    ),
    (
        lambda: Quaternion("1 + 2i 3j"),
        ValueError,
        r"expected '\+' or '-', got '3' at column 8(?:\n|$)",
    ),
    (
        lambda: Quaternion("1i + 2i"),
        ValueError,
        rf"^{TEXT}'1i \+ 2i': the i part is given twice \(first at column 1\) at column 6(?:\n|$)",
    ),
    (
        lambda: Quaternion("2 + 3 * k - k"),
        ValueError,
        r": the k part is given twice \(first at column 5\) at column 13(?:\n|$)",
    ),
    (
        lambda: Quaternion("1 + 2i - 1"),
        ValueError,
        r": the real part is given twice \(first at column 1\) at column 10(?:\n|$)",
    ),
    (
        lambda: Quaternion("\u22121"),
        ValueError,
        rf"^{TEXT}'\u22121': use the ASCII '-' instead of the Unicode minus sign '\u2212' "
        r"at column 1(?:\n|$)",
    ),
    (lambda: Quaternion("1 \u2212 2i"), ValueError, r"instead of the Unicode minus sign"),
    (
        lambda: Quaternion("1" * 10_001),
        ValueError,
        rf"^{TEXT}'{'1' * 57}\.\.\.': longer than 10000 characters$",
    ),
    (lambda: Quaternion("1 + " * 2_501 + "1"), ValueError, r"longer than 10000 characters$"),
    (
        lambda: Quaternion("\u0661"),
        ValueError,
        rf"^{TEXT}'\u0661': expected a number, 'i', 'j' or 'k', got '\u0661' at column 1(?:\n|$)",
    ),
    (
        lambda: Quaternion("1 + \uff12j"),
        ValueError,
        r"'1 \+ \uff12j': expected a number, 'i', 'j' or 'k' after '\+', got '\uff12' at column 5(?:\n|$)",
    ),
    (
        lambda: Quaternion("\u00b9i"),
        ValueError,
        r"got '\u00b9' at column 1(?:\n|$)",
    ),  # superscript 1
    # operands Quaternion's operators refuse: the message says what they take, and
    # what to write instead
    (
        lambda: Quaternion(1, 2, 3, 4) * np.ones(4),
        TypeError,
        r"^unsupported operand types for \*: 'Quaternion' and 'ndarray'\. Quaternion's \* takes "
        r"another Quaternion or a real scalar .*\(q \* Quaternion\(arr\)\)",
    ),
    (
        lambda: np.ones(4) / Quaternion(1, 2, 3, 4),
        TypeError,
        r"^unsupported operand types for /: 'ndarray' and 'Quaternion'\. .*qn\.inv\(q\.array\)",
    ),
    (
        lambda: Quaternion(1, 2, 3, 4) ** Quaternion(1, 2, 3, 4),
        TypeError,
        r"^unsupported operand types for \*\*: .*a quaternion exponent is ambiguous",
    ),
    (
        lambda: (-2) ** Quaternion(1, 2, 3, 4),
        ValueError,
        r"^b \*\* q takes a real base b > 0, as exp\(q ln b\); got b = -2:",
    ),
    # bad Quaternion(...) arguments
    (
        lambda: Quaternion(),
        TypeError,
        r"^Quaternion\(\) takes one value or the four components w, x, y, z; got 0 arguments$",
    ),
    (lambda: Quaternion(1, 2, 3), TypeError, r"takes one value or the four .*; got 3 arguments$"),
    (
        lambda: Quaternion(1, 2, 3, 4, 5),
        TypeError,
        r"takes one value or the four .*; got 5 arguments$",
    ),
    (
        lambda: Quaternion(1, 2, 3, 4, dtype=np.int64),
        TypeError,
        r"^dtype must be float32 or float64; got int64$",
    ),
    (lambda: Quaternion("1 + 2i", dtype=np.float16), TypeError, r"float64; got float16$"),
    (lambda: Quaternion(Q, dtype=complex), TypeError, r"float64; got complex128$"),
    (lambda: Quaternion(1.0, dtype=bool), TypeError, r"float64; got bool$"),
    (lambda: Quaternion(V), ValueError, r"^value must have shape \(\.\.\., 4\); got shape \(3,\)$"),
    (lambda: Quaternion(None), TypeError, r"^value must be array_like of real numbers; got None$"),
    (lambda: Quaternion(1j), TypeError, r"^value must hold real numbers .*got complex numbers$"),
    (lambda: Quaternion(b"1 + 2i"), TypeError, r"^value must hold real numbers .*got dtype \|S6$"),
    (
        lambda: Quaternion(Decimal("1.5")),
        TypeError,
        (
            r"^value must hold .*got dtype object, holding decimal\.Decimal where a real number "
            r"was expected$"
        ),
    ),
    (lambda: Quaternion(np.timedelta64(5, "s")), TypeError, r"got dtype timedelta64\[s\]$"),
    (lambda: Quaternion(1, 2, 3, "4"), TypeError, r"^z must hold real numbers .*got dtype <U1$"),
    (
        lambda: Quaternion(1, None, 3, 4),
        TypeError,
        r"^x must be array_like of real numbers; got None$",
    ),
    (
        lambda: Quaternion(np.ones(2), np.ones(3), 0, 0),
        ValueError,
        r"^w, x, y and z do not broadcast together: shapes \(2,\), \(3,\), \(\), \(\)$",
    ),
    # degrees must be a bool: a truthy string or a number would otherwise mean degrees
    (
        lambda: qn.from_axis_angle(V, 90, degrees="no"),
        TypeError,
        r"^degrees must be a bool \(True or False\); got 'no' of type str$",
    ),
    (
        lambda: qn.from_axis_angle(V, 90, degrees=1),
        TypeError,
        r"^degrees must be a bool \(True or False\); got 1 of type int$",
    ),
    (
        lambda: qn.from_axis_angle(V, 90, degrees=None),
        TypeError,
        r"^degrees must be a bool \(True or False\); got None of type NoneType$",
    ),
    (
        lambda: qn.from_axis_angle(V, 90, degrees=np.array(True)),
        TypeError,
        r"^degrees must be a bool \(True or False\); got array\(True\) of type ndarray$",
    ),
    (
        lambda: qn.to_axis_angle(Q, degrees="yes"),
        TypeError,
        r"^degrees must be a bool \(True or False\); got 'yes' of type str$",
    ),
    (
        lambda: qn.from_rotvec(V, degrees=1.0),
        TypeError,
        r"^degrees must be a bool \(True or False\); got 1.0 of type float$",
    ),
    (
        lambda: qn.to_rotvec(Q, degrees=0),
        TypeError,
        r"^degrees must be a bool \(True or False\); got 0 of type int$",
    ),
    (
        lambda: qn.from_euler("x", 90, degrees="True"),
        TypeError,
        r"^degrees must be a bool \(True or False\); got 'True' of type str$",
    ),
    (
        lambda: qn.to_euler(Q, "xyz", degrees=[True]),
        TypeError,
        r"^degrees must be a bool \(True or False\); got \[True\] of type list$",
    ),
    (
        lambda: qn.from_davenport(np.eye(3), "extrinsic", [1, 2, 3], degrees="no"),
        TypeError,
        r"^degrees must be a bool \(True or False\); got 'no' of type str$",
    ),
    (
        lambda: qn.to_davenport(Q, np.eye(3), "intrinsic", degrees=np.int64(1)),
        TypeError,
        r"^degrees must be a bool \(True or False\); got np\.int64\(1\) of type int64$",
    ),
    (
        lambda: qn.rodrigues(V, V, 90, degrees="no"),
        TypeError,
        r"^degrees must be a bool \(True or False\); got 'no' of type str$",
    ),
    (
        lambda: qn.angle(Q, degrees="no"),
        TypeError,
        r"^degrees must be a bool \(True or False\); got 'no' of type str$",
    ),
    (
        lambda: qn.angle_between(Q, Q, degrees="no"),
        TypeError,
        r"^degrees must be a bool \(True or False\); got 'no' of type str$",
    ),
    (
        lambda: qn.approx_equal(Q, Q, 1, degrees="no"),
        TypeError,
        r"^degrees must be a bool \(True or False\); got 'no' of type str$",
    ),
    (
        lambda: qn.approx_equal(Q, Q, degrees="no"),
        TypeError,
        r"^degrees must be a bool \(True or False\); got 'no' of type str$",
    ),
    (
        lambda: qn.from_axis_angle(V, 90, degrees="x" * 100),
        TypeError,
        r"^degrees must be a bool \(True or False\); got 'x{36}\.\.\. of type str$",
    ),
    (
        lambda: Quaternion.from_axis_angle(V, 90, degrees="no"),
        TypeError,
        r"^degrees must be a bool \(True or False\); got 'no' of type str$",
    ),
    (
        lambda: Quaternion(Q).angle(degrees="no"),
        TypeError,
        r"^degrees must be a bool \(True or False\); got 'no' of type str$",
    ),
]


def test_degrees_takes_numpy_bools():
    axis = np.array([0.0, 0.0, 1.0])
    q = qn.from_axis_angle(axis, 90, degrees=np.True_)
    np.testing.assert_allclose(q, [math.cos(math.pi / 4), 0, 0, math.sin(math.pi / 4)], atol=1e-15)
    assert qn.from_axis_angle(axis, 0.5, degrees=np.False_)[0] == math.cos(0.25)
    assert float(qn.angle(q, degrees=np.True_)) == pytest.approx(90.0, abs=1e-12)
    _, angle = qn.to_axis_angle(q, degrees=np.bool_(True))
    assert float(angle) == pytest.approx(90.0, abs=1e-12)


def test_bad_degrees_leaves_out_untouched():
    out = np.full(4, 7.0)
    with pytest.raises(TypeError, match="degrees must be a bool"):
        qn.from_axis_angle(V, 90, degrees="no", out=out)
    angle_out = np.full((), 7.0)
    with pytest.raises(TypeError, match="degrees must be a bool"):
        qn.angle(Q, degrees="no", out=angle_out)
    assert (out == 7.0).all()
    assert angle_out == 7.0


def _ids() -> list[str]:
    return [
        f"{i}-{re.sub(r'[^a-z]+', '-', pattern[:30].lower()).strip('-')}"
        for i, (_, _, pattern) in enumerate(BAD_INPUT)
    ]


@pytest.mark.parametrize(("call", "error", "pattern"), BAD_INPUT, ids=_ids())
def test_bad_input_gives_a_clear_error(call, error, pattern):
    with pytest.raises(error, match=pattern) as info:
        call()
    assert type(info.value) is error  # not a subclass: the documented type exactly


def problem(call, error: type, pattern: str) -> str | None:
    """What is wrong with how ``call()`` fails, or None if it raises ``error`` matching ``pattern``."""
    try:
        call()
    except Exception as raised:  # any other exception is the failure reported
        if type(raised) is not error:  # not a subclass: the documented type exactly
            return f"{type(raised).__name__}({raised}), not {error.__name__}"
        if not re.search(pattern, str(raised)):
            return f"{raised!r} does not match {pattern!r}"
        return None
    return f"no {error.__name__}"


def check_all(cases) -> None:
    """Each ``(label, call, error, pattern)`` fails as it should; all failures reported."""
    failures = [
        f"{label}: {what}"
        for label, call, error, pattern in cases
        if (what := problem(call, error, pattern)) is not None
    ]
    assert not failures, "\n".join(failures)


# ---------------------------------------------------------------- generated from the registry


@pytest.mark.parametrize(("name", "operand"), [(n, o) for n in NAMES for o in ROWS[n].operands])
def test_bad_operand_is_named(rng, name, operand):
    # Wrong trailing shapes, scalars where an array is needed, None, ragged lists,
    # non-real dtypes, integers beyond float64; the other operands are valid.
    row = ROWS[name]
    args = row.sample(rng, ())
    k = row.operands.index(operand)
    check_all(
        (label, lambda value=value: row.call(*args[:k], value, *args[k + 1 :]), error, pattern)
        for label, value, error, pattern in bad_operands(row, operand, args[k])
    )


@pytest.mark.parametrize("name", NAMES)
def test_bad_out_is_named_and_left_untouched(rng, name):
    # Not an ndarray, not float32 or float64 in native order, the wrong shape, read-only.
    row = ROWS[name]
    args = row.sample(rng, (2,))
    cases = list(bad_outs(row, (2,)))
    # every array given, a tuple's too: none is written when any is refused
    arrays = [
        array
        for _, out, _, _ in cases
        for array in (out if isinstance(out, tuple | list) else (out,))
        if isinstance(array, np.ndarray)
    ]
    for array in arrays:
        if array.flags.writeable:
            array[...] = 7
    before = [array.tobytes() for array in arrays]
    check_all(
        (label, lambda out=out: row.call(*args, out=out), error, pattern)
        for label, out, error, pattern in cases
    )
    assert [array.tobytes() for array in arrays] == before


# Functions whose out= is not one float array: a tuple of one array per result
# (to_axis_angle, dual.to_screw, ...), or one bool array (approx_equal).
OTHER_OUTS = [n for n in NAMES if ROWS[n].accepts_out and not ROWS[n].takes_out]


def test_every_function_with_several_results_takes_a_tuple_out():
    several = {n for n in NAMES if len(ROWS[n].result_cores) > 1}
    assert {"to_axis_angle", "dual.to_rotation_translation", "dual.to_screw"} <= several
    assert several <= set(OTHER_OUTS)


@pytest.mark.parametrize("name", OTHER_OUTS)
@pytest.mark.parametrize("batch", [(), (3,)])
def test_results_written_into_out_are_the_allocating_calls(rng, name, batch):
    row = ROWS[name]
    args = row.sample(rng, batch)
    expected = as_tuple(row.call(*args))
    outs = tuple(np.full(np.shape(e), 7, dtype=np.asarray(e).dtype) for e in expected)
    given = outs if len(outs) > 1 else outs[0]
    got = row.call(*args, out=given)
    if len(outs) > 1:
        assert type(got) is tuple
        assert len(got) == len(outs)
    assert all(g is o for g, o in zip(as_tuple(got), outs, strict=True))  # out itself
    for g, e in zip(as_tuple(got), expected, strict=True):
        np.testing.assert_array_equal(g, e)


def test_out_in_degrees_is_converted_in_place():
    q = qn.from_axis_angle([[0, 0, 1], [1, 0, 0]], [90, 30], degrees=True)
    axis, angle = np.empty((2, 3)), np.empty(2)
    got = qn.to_axis_angle(q, degrees=True, out=(axis, angle))
    assert got[0] is axis
    assert got[1] is angle
    np.testing.assert_allclose(angle, [90, 30], rtol=1e-13)
    np.testing.assert_allclose(axis, [[0, 0, 1], [1, 0, 0]], atol=1e-15)
    out = np.empty(2, dtype=np.float32)  # float32 out of a float64 computation
    assert qn.angle(q, degrees=True, out=out) is out
    np.testing.assert_allclose(out, [90, 30], rtol=1e-6)


def test_tuple_out_is_refused_with_dask():
    da = pytest.importorskip("dask.array")
    q = da.from_array(np.tile(Q, (4, 1)), chunks=2)
    with pytest.raises(TypeError, match=r"^out= is not supported with Dask arrays"):
        qn.to_axis_angle(q, out=(np.empty((4, 3)), np.empty(4)))
    with pytest.raises(TypeError, match=r"^out= is not supported with Dask arrays"):
        qn.approx_equal(q, q, out=np.empty(4, dtype=bool))


@pytest.mark.parametrize("name", [n for n in NAMES if len(ROWS[n].operands) > 1])
def test_batches_that_do_not_broadcast_are_named(rng, name):
    row = ROWS[name]
    args = row.sample(rng, [(5,)] + [(3,)] * (len(row.operands) - 1))
    names = ", ".join(row.operands[:-1]) + " and " + row.operands[-1]
    shapes = re.escape(", ".join(str(a.shape) for a in args))
    pattern = rf"^{names} do not broadcast together: shapes {shapes}$"
    cases = [("no out=", lambda: row.call(*args), ValueError, pattern)]
    if row.takes_out:  # (one result: a function with several takes no out=)
        out = np.full(np.shape(row.call(*[a[:1] for a in args])), 7.0)
        cases.append(("out=", lambda: row.call(*args, out=out), ValueError, pattern))
    check_all(cases)
    if row.takes_out:
        assert (out == 7.0).all()


@pytest.mark.skipif(np.dtype(np.longdouble).itemsize <= 8, reason="long double is double here")
def test_long_double_is_refused_not_truncated():
    with pytest.raises(
        TypeError, match=r"q has dtype float\d+; quaternio computes in float32 or float64"
    ):
        qn.conj(np.ones(4, dtype=np.longdouble))


def test_ndarrays_of_a_computed_dtype_reach_the_gufunc_uncopied():
    from quaternio._validation import prepare

    q = np.ones((5, 4), dtype=np.float32)
    v = np.ones((5, 3), dtype=np.float32)[::-1]  # a view: still no copy
    prepared = prepare(("q", q, (4,)), ("v", v, (3,)))
    assert prepared.arrays[0] is q
    assert prepared.arrays[1] is v
    assert prepared.dtype == np.float32


def test_huge_python_int_is_a_weak_scalar_not_an_object():
    angle = 2**70  # beyond int64: converted to float, as NumPy would compute it anyway
    q = qn.from_axis_angle(np.array([0, 0, 1], dtype=np.float32), angle)
    assert q.dtype == np.float32
    np.testing.assert_allclose(q, qn.from_axis_angle([0, 0, 1], float(angle)), atol=1e-6)


# ---------------------------------------------------------------- non-finite axes and angles

INF, NAN = math.inf, math.nan
X = [1.0, 0.0, 0.0]
ONES = np.ones(4)

# (call, whether an infinity is involved). Values are never inspected, so these are not
# input errors: the result is NaN throughout. An infinity makes the kernel compute inf - inf
# or sin(inf), the IEEE invalid operation, which NumPy reports as a RuntimeWarning (as for
# the zero quaternion in the docstrings); NaN input alone stays silent, as in NumPy.
NON_FINITE = [
    (lambda: qn.from_axis_angle([INF, 0, 0], 1.0), True),
    (lambda: qn.from_axis_angle([-INF, 1, 0], 0.0), True),  # a zero angle does not rescue it
    (lambda: qn.from_axis_angle([INF, INF, INF], 1.0), True),
    (lambda: qn.from_axis_angle(X, INF), True),
    (lambda: qn.from_axis_angle(X, -INF), True),
    (lambda: qn.from_axis_angle([0, 0, 0], INF), True),
    (lambda: qn.from_axis_angle(X, INF, degrees=True), True),
    (lambda: qn.from_axis_angle(np.array([INF, 0, 0], dtype=np.float32), 1.0), True),
    (lambda: qn.from_axis_angle([NAN, 0, 0], 1.0), False),
    (lambda: qn.from_axis_angle(X, NAN), False),
    (lambda: qn.from_axis_angle([0, 0, 0], NAN), False),
    (lambda: qn.from_axis_angle(X, np.float32(NAN), degrees=True), False),
    (lambda: qn.rodrigues([1, 2, 3], [INF, 0, 0], 1.0), True),
    (lambda: qn.rodrigues([1, 2, 3], [0, -INF, 0], 0.0), True),
    (lambda: qn.rodrigues([1, 2, 3], X, INF), True),
    (lambda: qn.rodrigues([1, 2, 3], X, -INF, degrees=True), True),
    (lambda: qn.rodrigues([1, 2, 3], [NAN, 0, 0], 1.0), False),
    (lambda: qn.rodrigues([1, 2, 3], X, NAN), False),
    (lambda: qn.from_rotvec([INF, 0, 0]), True),
    (lambda: qn.from_rotvec([INF, -INF, 0]), True),
    (lambda: qn.from_rotvec([0, 0, -INF], degrees=True), True),
    (lambda: qn.from_rotvec([NAN, 0, 0]), False),
    (lambda: qn.from_rotvec([0, NAN, 1]), False),
    (lambda: qn.slerp(Q, ONES, INF), True),
    (lambda: qn.slerp(Q, ONES, -INF), True),
    (lambda: qn.slerp(Q, ONES, NAN), False),
]


@pytest.mark.parametrize(("call", "infinite"), NON_FINITE)
def test_non_finite_axis_or_angle_gives_nan_not_an_error(call, infinite):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        result = call()
    assert np.isnan(result).all(), result  # never a finite number that looks like an answer
    messages = [str(w.message) for w in caught]
    if infinite:
        assert [w.category for w in caught] == [RuntimeWarning]
        assert "invalid value" in messages[0]
    else:
        assert messages == []


def test_non_finite_rows_leave_the_other_rows_of_a_batch_alone():
    axes = np.array([[0.0, 0.0, 2.0], [INF, 0.0, 0.0], [0.0, 3.0, 0.0], [NAN, 1.0, 0.0]])
    angles = np.array([1.0, 1.0, INF, 0.5])
    with pytest.warns(RuntimeWarning, match="invalid value"):
        q = qn.from_axis_angle(axes, angles)
    # (cos θ/2, sin θ/2 û) written out for the one finite row, û = ẑ
    np.testing.assert_allclose(q[0], [math.cos(0.5), 0.0, 0.0, math.sin(0.5)], rtol=0, atol=1e-15)
    assert np.isnan(q[1:]).all()
