"""Bad input: a clear ValueError or TypeError naming the argument, before any kernel runs.

``BAD_INPUT`` is the catalogue: module functions, ``out=``, ``Quaternion(...)`` arguments
and text, each with the exact exception type and its message. Non-finite axes and angles
are not bad input (values are never inspected) and are tested apart: they give NaN.
"""

from __future__ import annotations

import math
import re
import warnings
from decimal import Decimal

import numpy as np
import pytest

import quaternio as qn
from quaternio import Quaternion

Q = np.array([1.0, 0.0, 0.0, 0.0])
V = np.array([1.0, 0.0, 0.0])


def read_only(shape):
    array = np.zeros(shape)
    array.flags.writeable = False
    return array


TEXT = "cannot read a quaternion from "  # how every message about bad text starts

# (call, exception type, message pattern); the messages are read off the library's code
BAD_INPUT = [
    # wrong last-axis length
    (
        lambda: qn.mul(np.ones(3), Q),
        ValueError,
        r"p must have shape \(\.\.\., 4\); got shape \(3,\)",
    ),
    (
        lambda: qn.mul(Q, np.ones((2, 5))),
        ValueError,
        r"q must have shape \(\.\.\., 4\); got shape \(2, 5\)",
    ),
    (lambda: qn.norm(2.0), ValueError, r"q must have shape \(\.\.\., 4\); got shape \(\)"),
    (
        lambda: qn.rotate(Q, np.ones(4)),
        ValueError,
        r"v must have shape \(\.\.\., 3\); got shape \(4,\)",
    ),
    (lambda: qn.rodrigues(V, np.ones(2), 1.0), ValueError, r"axis must have shape \(\.\.\., 3\)"),
    (
        lambda: qn.from_axis_angle(np.ones(4), 1.0),
        ValueError,
        r"axis must have shape \(\.\.\., 3\); got shape \(4,\)",
    ),
    (
        lambda: qn.to_homogeneous(Q, np.ones(4)),
        ValueError,
        r"translation must have shape \(\.\.\., 3\)",
    ),
    (
        lambda: qn.from_matrix(np.eye(2)),
        ValueError,
        r"m must have shape \(\.\.\., 3, 3\) or \(\.\.\., 4, 4\); got shape \(2, 2\)",
    ),
    (
        lambda: qn.from_matrix(np.ones((3, 4))),
        ValueError,
        r"m must have shape .*got shape \(3, 4\)",
    ),
    (lambda: qn.from_matrix(np.ones(9)), ValueError, r"m must have shape .*got shape \(9,\)"),
    (
        lambda: qn.from_rotvec(Q),
        ValueError,
        r"rotvec must have shape \(\.\.\., 3\); got shape \(4,\)",
    ),
    (
        lambda: qn.slerp(np.ones((2, 4)), Q, np.ones(3)),
        ValueError,
        r"p, q and t do not broadcast together",
    ),
    (lambda: qn.slerp(Q, V, 0.5), ValueError, r"q must have shape \(\.\.\., 4\); got shape \(3,\)"),
    (
        lambda: qn.from_xyzw([1, 2, 3]),
        ValueError,
        r"a must have shape \(\.\.\., 4\); got shape \(3,\)",
    ),
    (
        lambda: qn.conj(np.ones((2, 3))),
        ValueError,
        r"q must have shape \(\.\.\., 4\); got shape \(2, 3\)",
    ),
    (
        lambda: qn.normalize(np.ones(5)),
        ValueError,
        r"q must have shape \(\.\.\., 4\); got shape \(5,\)",
    ),
    (lambda: qn.inv([]), ValueError, r"q must have shape \(\.\.\., 4\); got shape \(0,\)"),
    (
        lambda: qn.to_axis_angle(np.ones((4, 3))),
        ValueError,
        r"q must have shape \(\.\.\., 4\); got shape \(4, 3\)",
    ),
    (lambda: qn.to_rotvec(V), ValueError, r"q must have shape \(\.\.\., 4\); got shape \(3,\)"),
    (
        lambda: qn.to_matrix(np.ones((4, 1))),
        ValueError,
        r"q must have shape \(\.\.\., 4\); got shape \(4, 1\)",
    ),
    (
        lambda: qn.to_homogeneous(V),
        ValueError,
        r"q must have shape \(\.\.\., 4\); got shape \(3,\)",
    ),
    (
        lambda: qn.to_xyzw(np.ones(8)),
        ValueError,
        r"q must have shape \(\.\.\., 4\); got shape \(8,\)",
    ),
    (
        lambda: qn.rodrigues(Q, V, 1.0),
        ValueError,
        r"v must have shape \(\.\.\., 3\); got shape \(4,\)",
    ),
    (lambda: qn.rotate(Q, 1.0), ValueError, r"v must have shape \(\.\.\., 3\); got shape \(\)"),
    (
        lambda: qn.slerp(np.ones(5), Q, 0.5),
        ValueError,
        r"p must have shape \(\.\.\., 4\); got shape \(5,\)",
    ),
    (lambda: qn.from_matrix(5.0), ValueError, r"m must have shape .*got shape \(\)$"),
    (
        lambda: qn.from_matrix(np.ones((2, 4, 3))),
        ValueError,
        r"m must have shape \(\.\.\., 3, 3\) or \(\.\.\., 4, 4\); got shape \(2, 4, 3\)",
    ),
    # ragged lists, strings, None, non-numeric dtypes
    (
        lambda: qn.mul([[1, 2, 3, 4], [1, 2]], Q),
        ValueError,
        r"p must be array_like of real numbers; could not convert",
    ),
    (lambda: qn.conj("1 + 2i"), TypeError, r"q must hold real numbers .*got dtype <U6"),
    (lambda: qn.conj(None), TypeError, r"q must be array_like of real numbers; got None"),
    (
        lambda: qn.conj(np.array([1, 2, 3, 4], dtype=object)),
        TypeError,
        r"q must hold real numbers .*got dtype object",
    ),
    (
        lambda: qn.conj(np.ones(4, dtype=complex)),
        TypeError,
        r"q must hold real numbers .*got complex numbers",
    ),
    (lambda: qn.conj([1j, 0, 0, 0]), TypeError, r"q must hold real numbers .*got complex numbers"),
    (
        lambda: qn.conj(np.zeros(4, dtype="datetime64[s]")),
        TypeError,
        r"q must hold real numbers .*got dtype datetime64\[s\]",
    ),
    (
        lambda: qn.conj(np.zeros(4, dtype="timedelta64[s]")),
        TypeError,
        r"q must hold real numbers .*got dtype timedelta64\[s\]",
    ),
    (
        lambda: qn.conj(np.zeros(4, dtype="S1")),
        TypeError,
        r"q must hold real numbers .*got dtype \|S1",
    ),
    (lambda: qn.from_axis_angle(V, "1"), TypeError, r"angle must hold real numbers"),
    (
        lambda: qn.from_axis_angle(V, None),
        TypeError,
        r"angle must be array_like of real numbers; got None",
    ),
    (
        lambda: qn.rotate(Q, [[1, 2, 3], [1, 2]]),
        ValueError,
        r"v must be array_like of real numbers; could not convert",
    ),
    (
        lambda: qn.from_axis_angle(V, [[1.0], [1.0, 2.0]]),
        ValueError,
        r"angle must be array_like of real numbers; could not convert",
    ),
    (lambda: qn.mul(Q, "abcd"), TypeError, r"q must hold real numbers .*got dtype <U4"),
    (lambda: qn.rotate(Q, ["1", "2", "3"]), TypeError, r"v must hold real numbers .*got dtype <U1"),
    (lambda: qn.slerp(Q, Q, "0.5"), TypeError, r"t must hold real numbers .*got dtype <U3"),
    (lambda: qn.from_matrix("eye"), TypeError, r"m must hold real numbers .*got dtype <U3"),
    (lambda: qn.mul(None, Q), TypeError, r"p must be array_like of real numbers; got None"),
    (lambda: qn.rotate(Q, None), TypeError, r"v must be array_like of real numbers; got None"),
    (lambda: qn.slerp(Q, Q, None), TypeError, r"t must be array_like of real numbers; got None"),
    (lambda: qn.from_matrix(None), TypeError, r"m must be array_like of real numbers; got None"),
    (
        lambda: qn.from_rotvec(None),
        TypeError,
        r"rotvec must be array_like of real numbers; got None",
    ),
    (
        lambda: qn.mul(Q, [1, None, 0, 0]),
        TypeError,
        r"q must hold real numbers \(bool, int or float\); got dtype object",
    ),
    (lambda: qn.conj([Decimal(1)] * 4), TypeError, r"q must hold real numbers .*got dtype object"),
    (
        lambda: qn.from_axis_angle(V, 1j),
        TypeError,
        r"angle must hold real numbers \(bool, int or float\); got complex numbers",
    ),
    (
        lambda: qn.from_matrix(np.eye(3, dtype=complex)),
        TypeError,
        r"m must hold real numbers .*got complex numbers",
    ),
    (
        lambda: qn.rodrigues(V, V, np.datetime64("2024-01-01")),
        TypeError,
        r"angle must hold real numbers .*got dtype datetime64\[D\]",
    ),
    (
        lambda: qn.slerp(Q, Q, np.timedelta64(1, "s")),
        TypeError,
        r"t must hold real numbers .*got dtype timedelta64\[s\]",
    ),
    # Python ints beyond float64: no OverflowError from deep inside, a named ValueError
    (
        lambda: qn.from_axis_angle(V, 2**1100),
        ValueError,
        r"angle is an integer too large for float64 \(about 332 digits\)",
    ),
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
    # shapes that do not broadcast
    (
        lambda: qn.mul(np.ones((5, 4)), np.ones((3, 4))),
        ValueError,
        r"p and q do not broadcast together: shapes \(5, 4\), \(3, 4\)",
    ),
    (
        lambda: qn.rotate(np.ones((2, 4)), np.ones((3, 3))),
        ValueError,
        r"q and v do not broadcast together",
    ),
    (
        lambda: qn.rodrigues(np.ones((2, 3)), V, np.ones(3)),
        ValueError,
        r"v, axis and angle do not broadcast together: shapes \(2, 3\), \(3,\), \(3,\)",
    ),
    (
        lambda: qn.from_axis_angle(np.ones((2, 3)), np.ones(3)),
        ValueError,
        r"axis and angle do not broadcast together: shapes \(2, 3\), \(3,\)",
    ),
    (
        lambda: qn.to_homogeneous(np.ones((2, 4)), np.ones((3, 3))),
        ValueError,
        r"q and translation do not broadcast together: shapes \(2, 4\), \(3, 3\)",
    ),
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
    # out=
    (lambda: qn.mul(Q, Q, out=[0, 0, 0, 0]), TypeError, r"out must be a numpy.ndarray; got list"),
    (
        lambda: qn.mul(Q, Q, out=np.empty(4, dtype=np.int64)),
        TypeError,
        r"out must have dtype float32 or float64; got int64",
    ),
    (
        lambda: qn.mul(Q, Q, out=np.empty(3)),
        ValueError,
        r"out must have shape \(4,\); got shape \(3,\)",
    ),
    (
        lambda: qn.mul(np.ones((2, 4)), Q, out=np.empty(4)),
        ValueError,
        r"out must have shape \(2, 4\); got shape \(4,\)",
    ),
    (
        lambda: qn.norm(np.ones((2, 4)), out=np.empty((2, 1))),
        ValueError,
        r"out must have shape \(2,\); got shape \(2, 1\)",
    ),
    (
        lambda: qn.to_matrix(Q, out=np.empty((4, 4))),
        ValueError,
        r"out must have shape \(3, 3\); got shape \(4, 4\)",
    ),
    (lambda: qn.mul(Q, Q, out=np.broadcast_to(np.empty(4), (4,))), ValueError, r"out is read-only"),
    # out= of the other result shapes: read-only, wrong shape, not an ndarray, wrong dtype
    (lambda: qn.norm(Q, out=read_only(())), ValueError, r"^out is read-only$"),
    (lambda: qn.rotate(Q, V, out=read_only(3)), ValueError, r"^out is read-only$"),
    (lambda: qn.to_matrix(Q, out=read_only((3, 3))), ValueError, r"^out is read-only$"),
    (lambda: qn.to_homogeneous(Q, out=read_only((4, 4))), ValueError, r"^out is read-only$"),
    (
        lambda: qn.norm(Q, out=np.empty(1)),
        ValueError,
        r"out must have shape \(\); got shape \(1,\)",
    ),
    (
        lambda: qn.rotate(Q, V, out=np.empty(4)),
        ValueError,
        r"out must have shape \(3,\); got shape \(4,\)",
    ),
    (
        lambda: qn.rodrigues(np.ones((5, 3)), V, 1.0, out=np.empty(3)),
        ValueError,
        r"out must have shape \(5, 3\); got shape \(3,\)",
    ),
    (
        lambda: qn.from_axis_angle(V, np.ones(2), out=np.empty((2, 3))),
        ValueError,
        r"out must have shape \(2, 4\); got shape \(2, 3\)",
    ),
    (
        lambda: qn.to_rotvec(Q, out=np.empty(4)),
        ValueError,
        r"out must have shape \(3,\); got shape \(4,\)",
    ),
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
    (lambda: qn.norm(Q, out=0.0), TypeError, r"out must be a numpy.ndarray; got float"),
    (
        lambda: qn.rotate(Q, V, out=(0.0, 0.0, 0.0)),
        TypeError,
        r"out must be a numpy.ndarray; got tuple",
    ),
    (
        lambda: qn.to_matrix(Q, out=Quaternion(Q)),
        TypeError,
        r"out must be a numpy.ndarray; got Quaternion",
    ),
    (
        lambda: qn.norm(Q, out=np.empty((), dtype=np.float16)),
        TypeError,
        r"out must have dtype float32 or float64; got float16",
    ),
    (
        lambda: qn.to_matrix(Q, out=np.empty((3, 3), dtype=complex)),
        TypeError,
        r"out must have dtype float32 or float64; got complex128",
    ),
    (
        lambda: qn.rotate(Q, V, out=np.empty(3, dtype=bool)),
        TypeError,
        r"out must have dtype float32 or float64; got bool",
    ),
    (
        lambda: qn.conj(Q, out=np.empty(4, dtype=np.dtype(np.float64).newbyteorder())),
        TypeError,
        r"out must have dtype float32 or float64 in native byte order; got [<>]f8",
    ),
    (
        lambda: qn.to_axis_angle(Q, out=np.empty(4)),
        TypeError,
        r"to_axis_angle\(\) got an unexpected keyword argument 'out'",
    ),
    # text that is not a quaternion: the message quotes it (shortened) and says what is wrong
    (lambda: Quaternion(""), ValueError, rf"^{TEXT}'': the text is empty$"),
    (lambda: Quaternion(" \t\n"), ValueError, rf"^{TEXT}' \\t\\n': the text is empty$"),
    (
        lambda: Quaternion("1 + 2i x"),
        ValueError,
        rf"^{TEXT}'1 \+ 2i x': expected '\+' or '-' and a term at position 7$",
    ),
    (
        lambda: Quaternion("1 + 2i 3j"),
        ValueError,
        r"expected '\+' or '-' and a term at position 7$",
    ),
    (lambda: Quaternion("1i + 2i"), ValueError, rf"^{TEXT}'1i \+ 2i': the i part is given twice$"),
    (lambda: Quaternion("2 + 3 * k - k"), ValueError, r": the k part is given twice$"),
    (lambda: Quaternion("1 + 2i - 1"), ValueError, r": the real part is given twice$"),
    (
        lambda: Quaternion("\u22121"),
        ValueError,
        rf"^{TEXT}'\u22121': use the ASCII '-' instead of the Unicode minus sign '\u2212'$",
    ),
    (lambda: Quaternion("1 \u2212 2i"), ValueError, r"instead of the Unicode minus sign"),
    (
        lambda: Quaternion("1" * 10_001),
        ValueError,
        rf"^{TEXT}'{'1' * 57}\.\.\.': longer than 10000 characters$",
    ),
    (lambda: Quaternion("1 + " * 2_501 + "1"), ValueError, r"longer than 10000 characters$"),
    (lambda: Quaternion("\u0661"), ValueError, rf"^{TEXT}'\u0661': expected a term at position 0$"),
    (
        lambda: Quaternion("1 + \uff12j"),
        ValueError,
        r"'1 \+ \uff12j': expected '\+' or '-' and a term at position 2$",
    ),
    (lambda: Quaternion("\u00b9i"), ValueError, r"expected a term at position 0$"),  # superscript 1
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
    (lambda: Quaternion(Decimal("1.5")), TypeError, r"^value must hold .*got dtype object$"),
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
]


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


@pytest.mark.skipif(np.dtype(np.longdouble).itemsize <= 8, reason="long double is double here")
def test_long_double_is_refused_not_truncated():
    with pytest.raises(
        TypeError, match=r"q has dtype float\d+; quaternio computes in float32 or float64"
    ):
        qn.conj(np.ones(4, dtype=np.longdouble))


def test_failed_call_leaves_out_untouched():
    out = np.full(4, 7.0)
    with pytest.raises(ValueError, match="do not broadcast"):
        qn.mul(np.ones((5, 4)), np.ones((3, 4)), out=out)
    assert (out == 7.0).all()


def test_out_shape_mismatch_writes_nothing():
    out = np.full((2, 4), 7.0)
    with pytest.raises(ValueError, match="out must have shape"):
        qn.mul(np.ones((3, 4)), Q, out=out)
    assert (out == 7.0).all()


def test_ndarrays_of_a_computed_dtype_reach_the_gufunc_uncopied():
    from quaternio._validation import QUATERNION, VECTOR, prepare

    q = np.ones((5, 4), dtype=np.float32)
    v = np.ones((5, 3), dtype=np.float32)[::-1]  # a view: still no copy
    prepared = prepare(("q", q, QUATERNION), ("v", v, VECTOR))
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
