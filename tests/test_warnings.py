"""Warnings from library calls name the user's line, and honour ``np.errstate``.

NumPy's floating-point warnings (``invalid value encountered in inv``) and the
kernels' own ``UserWarning``s (gimbal lock) must point at the line that called
the module function, the ``Quaternion`` method or the operator, not into
quaternio; ``np.errstate``'s ``raise``, ``ignore``, ``call`` and ``log`` act as
NumPy defines them, and warning filters apply as usual. The expected texts are
NumPy's own: what the raw gufunc (or a NumPy ufunc) gives for the same flag.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

import quaternio as qn
from quaternio import Quaternion, _gufuncs

ZERO = np.zeros(4)
X = [1.0, 0.0, 0.0]


def caught(call: Callable[[], object]) -> list[warnings.WarningMessage]:
    with warnings.catch_warnings(record=True) as records:
        warnings.simplefilter("always")
        call()
    return records


def numpy_says(ufunc: Any, *args: object) -> list[str]:
    """The RuntimeWarning texts NumPy itself gives for ``ufunc(*args)``."""
    return [str(w.message) for w in caught(lambda: ufunc(*args))]


def assert_at_line(records: list[warnings.WarningMessage], call: Callable[[], object]) -> None:
    """Every warning names this file and the line of ``call``'s lambda."""
    assert records, "no warning"
    where = {(w.filename, w.lineno) for w in records}
    assert where == {(__file__, call.__code__.co_firstlineno)}, where


# (label, call, the gufunc and arguments that raise the same flags in NumPy's hands)
MODULE_CALLS = [
    ("one item (fast path declines)", lambda: qn.inv(ZERO), (_gufuncs.inv, ZERO)),
    ("a list (validated path)", lambda: qn.inv([0, 0, 0, 0]), (_gufuncs.inv, ZERO)),
    ("a batch", lambda: qn.inv(np.zeros((10, 4))), (_gufuncs.inv, ZERO)),
    ("float32", lambda: qn.normalize(np.zeros(4, np.float32)), (_gufuncs.normalize, ZERO)),
    (
        "degrees=",
        lambda: qn.from_axis_angle(X, np.inf, degrees=True),
        (_gufuncs.from_axis_angle, X, np.inf),
    ),
    (
        "an infinite axis",
        lambda: qn.rotate(qn.from_axis_angle([np.inf, 0, 0], 1.0), X),
        (_gufuncs.from_axis_angle, [np.inf, 0, 0], 1.0),
    ),
    (
        "overflow",
        lambda: qn.mul(np.full(4, 1e300), np.full(4, 1e300)),
        (_gufuncs.mul, np.full(4, 1e300), np.full(4, 1e300)),
    ),
    (
        "divide by zero",
        lambda: qn.power(ZERO, -1.0),
        (_gufuncs.power, ZERO, -1.0),
    ),
]


@pytest.mark.parametrize(("label", "call", "raw"), MODULE_CALLS, ids=[c[0] for c in MODULE_CALLS])
def test_module_functions_warn_at_the_callers_line_with_numpys_text(label, call, raw):
    records = caught(call)
    assert_at_line(records, call)
    assert all(w.category is RuntimeWarning for w in records)
    assert [str(w.message) for w in records] == numpy_says(*raw)


# Quaternion methods and operators call the module functions: the frames of the
# object layer are skipped too.
OBJECT_CALLS = [
    ("inverse", lambda: Quaternion(0).inverse(), "invalid value encountered in inv"),
    ("normalized", lambda: Quaternion(0).normalized(), "invalid value encountered in normalize"),
    ("p / q", lambda: Quaternion(1) / Quaternion(0), "invalid value encountered in inv"),
    (
        "batch p / q",
        lambda: Quaternion(np.ones((3, 4))) / Quaternion(ZERO),
        "invalid value encountered in inv",
    ),
    ("1 / q", lambda: 1 / Quaternion(0), "invalid value encountered in inv"),
    # An integer power is a product of the module's mul, then its inv for n < 0;
    # a real power is the module's power.
    ("q ** -1", lambda: Quaternion(0) ** -1, "invalid value encountered in inv"),
    ("q ** -0.5", lambda: Quaternion(0) ** -0.5, "divide by zero encountered in power"),
    ("log", lambda: Quaternion(0).log(), "divide by zero encountered in log"),
]


@pytest.mark.parametrize(("label", "call", "text"), OBJECT_CALLS, ids=[c[0] for c in OBJECT_CALLS])
def test_quaternion_methods_and_operators_warn_at_the_users_line(label, call, text):
    records = caught(call)
    assert_at_line(records, call)
    assert text in [str(w.message) for w in records]
    assert all(w.category is RuntimeWarning for w in records)


def test_numpy_itself_names_the_same_flags_for_the_object_layer():
    # The texts above are NumPy's: what the raw gufuncs say for the same inputs.
    assert numpy_says(_gufuncs.inv, ZERO) == ["invalid value encountered in inv"]
    assert "divide by zero encountered in power" in numpy_says(_gufuncs.power, ZERO, -1.0)
    assert "divide by zero encountered in log" in numpy_says(_gufuncs.log, ZERO)


def test_kernel_conditions_warn_at_the_users_line_in_the_object_layer():
    call = lambda: Quaternion(1.0).to_euler("zxz")  # noqa: E731 - its line is the point
    records = caught(call)
    assert_at_line(records, call)
    assert [w.category for w in records] == [UserWarning]
    assert str(records[0].message).startswith("gimbal lock: ")


def test_a_nested_call_in_a_users_function_names_the_users_line():
    def user_code() -> object:
        return qn.inv(ZERO)  # the line warned at

    records = caught(user_code)
    assert [(w.filename, w.lineno) for w in records] == [
        (__file__, user_code.__code__.co_firstlineno + 1)
    ]


# ---------------------------------------------------------------- np.errstate and filters


def test_errstate_raise_raises_floating_point_error_with_numpys_text():
    with np.errstate(invalid="raise"), pytest.raises(FloatingPointError) as info:
        qn.inv(ZERO)
    with np.errstate(invalid="raise"), pytest.raises(FloatingPointError) as numpy_info:
        _gufuncs.inv(ZERO)
    assert str(info.value) == str(numpy_info.value) == "invalid value encountered in inv"
    with np.errstate(invalid="raise"), pytest.raises(FloatingPointError):
        Quaternion(0).inverse()


def _raises(error: type[BaseException], run: Callable[..., object], *args: object) -> None:
    with pytest.raises(error):
        run(*args)


BIG = np.full(4, 1e300)  # their product overflows, then inf - inf is invalid


def test_errstate_raise_after_a_warned_flag_warns_it_first_as_numpy_does():
    with np.errstate(over="warn", invalid="raise"):
        expected = caught(lambda: _raises(FloatingPointError, _gufuncs.mul, BIG, BIG))
        raised: list[BaseException] = []

        def call() -> None:
            try:
                qn.mul(BIG, BIG)  # the line warned at
            except FloatingPointError as error:
                raised.append(error)

        records = caught(call)
    assert [str(w.message) for w in expected] == ["overflow encountered in mul"]
    assert [str(w.message) for w in records] == ["overflow encountered in mul"]
    assert [(w.filename, w.lineno) for w in records] == [
        (__file__, call.__code__.co_firstlineno + 2)
    ]
    assert [str(e) for e in raised] == ["invalid value encountered in mul"]


def test_errstate_warn_for_underflow_warns_at_the_users_line():
    tiny = np.full(4, 1e-300)
    with np.errstate(under="warn"):
        call = lambda: qn.mul(tiny, tiny)  # noqa: E731
        records = caught(call)
        expected = numpy_says(_gufuncs.mul, tiny, tiny)
    assert [str(w.message) for w in records] == expected == ["underflow encountered in mul"]
    assert_at_line(records, call)
    assert caught(lambda: qn.mul(tiny, tiny)) == []  # NumPy's default ignores underflow


def test_errstate_ignore_is_silent():
    with np.errstate(all="ignore"):
        assert caught(lambda: qn.inv(ZERO)) == []
        assert caught(lambda: Quaternion(0).inverse()) == []
        assert caught(lambda: qn.inv(np.zeros((10, 4)))) == []
    with np.errstate(invalid="ignore"):
        assert caught(lambda: qn.inv([0, 0, 0, 0])) == []


def test_errstate_call_reaches_the_users_callback_and_warns_nothing():
    seen: list[tuple[str, int]] = []
    with np.errstate(invalid="call", call=lambda flag, status: seen.append((flag, status))):
        records = caught(lambda: qn.inv(ZERO))
    expected: list[tuple[str, int]] = []
    with np.errstate(invalid="call", call=lambda flag, status: expected.append((flag, status))):
        _gufuncs.inv(ZERO)
    assert records == []
    assert seen == expected
    assert [flag for flag, _ in seen] == ["invalid value"]


def test_errstate_call_for_one_flag_and_warn_for_another():
    seen: list[str] = []
    with np.errstate(over="call", invalid="warn", call=lambda flag, _: seen.append(flag)):
        call = lambda: qn.mul(BIG, BIG)  # noqa: E731
        records = caught(call)
    assert seen == ["overflow"]
    assert [str(w.message) for w in records] == ["invalid value encountered in mul"]
    assert_at_line(records, call)


def test_errstate_log_writes_numpys_text_to_the_users_log():
    class Log:
        def __init__(self) -> None:
            self.lines: list[str] = []

        def write(self, text: str) -> None:
            self.lines.append(text)

    ours, numpys = Log(), Log()
    with np.errstate(invalid="log", call=ours):
        records = caught(lambda: qn.inv(ZERO))
    with np.errstate(invalid="log", call=numpys):
        _gufuncs.inv(ZERO)
    assert records == []
    assert ours.lines == numpys.lines
    assert len(ours.lines) == 1


@pytest.mark.parametrize("mode", ["call", "log"])
def test_errstate_call_or_log_without_a_callback_fails_as_numpy_does(mode):
    with np.errstate(invalid=mode, call=None):
        with pytest.raises(NameError, match="specified for invalid value") as numpy_info:
            _gufuncs.inv(ZERO)
        with pytest.raises(NameError, match="specified for invalid value") as info:
            qn.inv(ZERO)
    assert type(info.value) is type(numpy_info.value)
    assert str(info.value) == str(numpy_info.value)


def test_the_users_errstate_is_back_after_the_call():
    with np.errstate(divide="ignore", invalid="warn"):
        before = (np.geterr(), np.geterrcall())
        caught(lambda: qn.inv(ZERO))
        with pytest.raises(FloatingPointError), np.errstate(invalid="raise"):
            qn.inv(ZERO)
        assert (np.geterr(), np.geterrcall()) == before


def test_warning_filters_apply_as_usual():
    # The suite's own filter is "error": the warning raises.
    with pytest.raises(RuntimeWarning, match=r"^invalid value encountered in inv$"):
        Quaternion(0).inverse()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        assert np.isnan(qn.inv(ZERO)).all()


def test_warning_filters_by_module_see_the_users_module():
    with warnings.catch_warnings(record=True) as records:
        warnings.simplefilter("always")
        warnings.filterwarnings("ignore", module="quaternio")  # not where it comes from
        qn.inv(ZERO)
    assert len(records) == 1
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        warnings.filterwarnings("error", module=__name__)
        with pytest.raises(RuntimeWarning):
            Quaternion(0).inverse()


def test_dask_chunks_keep_warning_when_computed():
    da = pytest.importorskip("dask.array")
    lazy = qn.inv(da.zeros((6, 4), chunks=(2, 4)))
    with warnings.catch_warnings(record=True) as records:
        warnings.simplefilter("always")
        result = lazy.compute(scheduler="sync")
    assert np.isnan(result).all()
    assert "invalid value encountered in inv" in {str(w.message) for w in records}
