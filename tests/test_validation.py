"""Bad input: a clear ValueError or TypeError naming the argument, before any kernel runs."""

from __future__ import annotations

import re

import numpy as np
import pytest

import quaternio as qn

Q = np.array([1.0, 0.0, 0.0, 0.0])
V = np.array([1.0, 0.0, 0.0])

# (call, exception type, message pattern)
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
]


def _ids() -> list[str]:
    return [
        f"{i}-{re.sub(r'[^a-z]+', '-', pattern[:30].lower()).strip('-')}"
        for i, (_, _, pattern) in enumerate(BAD_INPUT)
    ]


@pytest.mark.parametrize(("call", "error", "pattern"), BAD_INPUT, ids=_ids())
def test_bad_input_gives_a_clear_error(call, error, pattern):
    with pytest.raises(error, match=pattern):
        call()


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


def test_non_finite_values_are_not_an_input_error():
    # Values are never inspected: NaN and inf are floating-point trouble, not bad
    # arguments, and give NaN results under np.errstate's rules.
    with np.errstate(invalid="ignore"):
        assert np.isnan(qn.from_axis_angle([np.inf, 0, 0], 1.0)).all()
        assert np.isnan(qn.from_axis_angle([0, 0, 1], np.inf)).all()
