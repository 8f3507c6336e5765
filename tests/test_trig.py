"""The kernels' own sine, cosine and atan2 (``_core/kernels/trig.hpp``) against mpmath.

``sin_cos`` is what every kernel with an angle uses (``from_axis_angle``,
``from_rotvec``, ``exp``, ``slerp``, the Euler kernels, ...); the test-only
gufunc ``quaternio._gufuncs._testing.sine_cosine`` returns it as it is, one item
at a time on strided input and in SIMD lanes on packed input. Each result is
judged against mpmath's sine and cosine at 60 digits, in ULPs of the exact
result itself (relative accuracy: sin of a float near a multiple of π is tiny,
and must still be right to its last digits). The bounds: 1 ULP for float64,
whose measured worst is 0.75, and 0.51 for float32 (computed in double and
rounded once: within an ULP's thousandth of correct rounding) over the whole
float range; beyond 2^20 the C library's sin and cos take the argument.

``atan2`` (``arc_tangent``, what ``to_axis_angle`` and ``to_rotvec`` use) is
held to the same bounds (float64's
measured worst is 0.85), over pairs of every sign and ratio, the ends of the
reduction's intervals (ratios 7/16, 11/16, 1), tiny ratios and the magnitudes
up to 2^±500 where it is the kernels' own; beyond, and for zeros, infinities
and NaN, it is the C library's, whose signed zeros and multiples of π it must
give.
"""

from __future__ import annotations

import os
import subprocess
import sys
from typing import Any

import mpmath
import numpy as np
import pytest
from numpy.testing import assert_array_equal
from oracle import DPS, ulp_error

from quaternio import _cpu, _gufuncs

sine_cosine = _gufuncs._testing.sine_cosine
arc_tangent = _gufuncs._testing.arc_tangent

F64, F32 = np.dtype(np.float64), np.dtype(np.float32)
BOUND = {F64: 1.0, F32: 0.51}


def exact_sin_cos(x: np.ndarray[Any, Any]) -> tuple[list[Any], list[Any]]:
    with mpmath.workdps(DPS):
        values = [mpmath.mpf(float(v)) for v in x.ravel()]
        return [mpmath.sin(v) for v in values], [mpmath.cos(v) for v in values]


def worst_ulps(x: np.ndarray[Any, Any]) -> tuple[float, float]:
    """The largest error of sin and of cos over x, each in ULPs of its exact value."""
    s, c = sine_cosine(x)
    es, ec = exact_sin_cos(x)
    return ulp_error(s, es, x.dtype, each=True), ulp_error(c, ec, x.dtype, each=True)


def multiples_of_half_pi(dtype: np.dtype[Any], largest: float) -> np.ndarray[Any, Any]:
    """The floats nearest to k π/2 up to ``largest``, and their neighbours: the
    arguments whose reduction cancels the most digits."""
    with mpmath.workdps(40):
        k = np.unique(np.geomspace(1, largest / 1.5708, 300).astype(np.int64))
        centres = np.array([float(mpmath.mpf(int(j)) * mpmath.pi / 2) for j in k]).astype(dtype)
    values = [
        centres,
        np.nextafter(centres, dtype.type(0)),
        np.nextafter(centres, dtype.type(np.inf)),
    ]
    both = np.concatenate(values)
    return np.concatenate([both, -both])


def ranges(rng: np.random.Generator, dtype: np.dtype[Any]) -> dict[str, np.ndarray[Any, Any]]:
    n = 1500
    return {
        # Half-angles and angles of rotations, and what slerp and exp pass.
        "[-2π, 2π]": rng.uniform(-2 * np.pi, 2 * np.pi, n),
        "[-1e3, 1e3]": rng.uniform(-1e3, 1e3, n // 3),
        # Up to the end of the polynomial path, and beyond it.
        "[2^19, 2^21]": rng.uniform(2.0**19, 2.0**21, n // 3) * rng.choice([-1, 1], n // 3),
        "near k π/2": multiples_of_half_pi(dtype, 2.0**21),
        # Tiny arguments, across the 2^-100 end of the polynomial path.
        "tiny": rng.choice([-1, 1], n // 3) * 2.0 ** rng.uniform(-120, -1, n // 3),
        # The C library's: huge arguments, its exact reduction.
        "huge": rng.choice([-1, 1], n // 5)
        * 10.0 ** rng.uniform(7, 300 if dtype == F64 else 38, n // 5),
    }


@pytest.mark.parametrize("dtype", [F64, F32])
def test_sin_and_cos_are_within_their_ulp_bounds(rng, dtype):
    for name, values in ranges(rng, dtype).items():
        x = np.asarray(values).astype(dtype)
        x = x[np.isfinite(x)]
        # Packed (lanes where the build has them) and strided (one item at a time).
        for layout in (x, np.repeat(x, 2)[::2]):
            es, ec = worst_ulps(layout)
            assert es <= BOUND[dtype], f"sin on {name}: {es:.3f} ULPs"
            assert ec <= BOUND[dtype], f"cos on {name}: {ec:.3f} ULPs"


def test_the_reduction_keeps_the_digits_of_sin_near_multiples_of_pi():
    # sin of the double nearest 2^20 π is about 1e-11: its digits all come from
    # pi's bits beyond the double's, which the reduction must carry.
    with mpmath.workdps(40):
        x = np.array([float(mpmath.mpf(2**19) * mpmath.pi), float(mpmath.mpf(355))], dtype=F64)
    s, _ = sine_cosine(x)
    with mpmath.workdps(DPS):
        exact = [mpmath.sin(mpmath.mpf(float(v))) for v in x]
    assert abs(float(exact[0])) < 1e-9
    assert ulp_error(s, exact, F64, each=True) <= 1.0


@pytest.mark.parametrize("dtype", [F64, F32])
def test_zeros_keep_their_sign_and_tiny_arguments_are_exact(dtype):
    info = np.finfo(dtype)
    x = np.array(
        [0.0, -0.0, info.smallest_subnormal, -info.tiny, 2.0**-60, -(2.0**-30)], dtype=dtype
    )
    s, c = sine_cosine(x)
    # sin x = x and cos x = 1 once x^2 is below half an ULP of 1.
    assert_array_equal(s, x)
    assert_array_equal(np.signbit(s), np.signbit(x))
    assert_array_equal(c, np.ones_like(x))


@pytest.mark.parametrize("dtype", [F64, F32])
def test_finite_arguments_raise_no_flag(rng, dtype):
    x = np.concatenate(
        [rng.uniform(-10, 10, 64), 2.0 ** rng.uniform(-100, 20, 64), [1e30, -3e38, 2.0**-100, 0.0]]
    ).astype(dtype)
    with np.errstate(all="raise"):
        s, c = sine_cosine(x)
    assert np.isfinite(s).all()
    assert np.isfinite(c).all()


@pytest.mark.parametrize("dtype", [F64, F32])
def test_infinity_is_invalid_and_nan_is_quiet(dtype):
    for value in (np.inf, -np.inf):
        with np.errstate(invalid="raise"), pytest.raises(FloatingPointError):
            sine_cosine(np.full(9, value, dtype=dtype))
        with np.errstate(invalid="ignore"):
            s, c = sine_cosine(np.array([value], dtype=dtype))
        assert np.isnan(s).all()
        assert np.isnan(c).all()
    with np.errstate(all="raise"):
        s, c = sine_cosine(np.full(9, np.nan, dtype=dtype))
    assert np.isnan(s).all()
    assert np.isnan(c).all()


def special_values(dtype: np.dtype[Any]) -> np.ndarray[Any, Any]:
    info = np.finfo(dtype)
    return np.array(
        [0.0, -0.0, 2.0**-100, np.nextafter(2.0**-100, 0), 2.0**20, np.nextafter(2.0**20, 0), 1e30,
         info.tiny, info.smallest_subnormal, info.max, np.inf, -np.inf, np.nan, np.pi / 4, 3 * np.pi / 4],
        dtype=dtype,
    )  # fmt: skip


@pytest.mark.parametrize("dtype", [F64, F32])
def test_lanes_give_the_bits_of_single_items(rng, dtype):
    # Blocks holding a value off the polynomial path go through the one-item
    # function lane by lane; the others are computed in lanes. Every length up
    # to a few blocks of the widest lanes, so that every tail occurs.
    specials = special_values(dtype)
    for n in [1, 3, 4, 5, 8, 9, 16, 17, 33, 65]:
        x = rng.uniform(-10, 10, n).astype(dtype)
        x[rng.integers(n, size=2)] = rng.choice(specials, size=2)
        with np.errstate(all="ignore"):
            batch = sine_cosine(x)
            items = [np.array([sine_cosine(v)[k] for v in x], dtype=dtype) for k in range(2)]
        for got, expected in zip(batch, items, strict=True):
            assert_array_equal(got.view(f"u{dtype.itemsize}"), expected.view(f"u{dtype.itemsize}"))


_ON_EACH_TARGET = """
import numpy as np
from quaternio import _gufuncs
rng = np.random.default_rng(7)
x = np.concatenate([rng.uniform(-7, 7, 200), rng.uniform(-2.0**21, 2.0**21, 200), 2.0 ** rng.uniform(-110, 0, 50)])
with np.errstate(all="ignore"):
    for dtype in (np.float64, np.float32):
        for r in _gufuncs._testing.sine_cosine(x.astype(dtype)):
            print(r.tobytes().hex())
        y = x[::-1] * 10.0 ** rng.uniform(-30, 30, x.size)
        print(_gufuncs._testing.arc_tangent(y.astype(dtype), x.astype(dtype)).tobytes().hex())
"""


@pytest.mark.skipif(len(_cpu.supported_targets()) < 2, reason="this CPU runs only the baseline")
def test_every_target_gives_the_same_bits():
    # The same IEEE operations in the same order on every target (no fused
    # multiply-add): the vector builds' sines and arc tangents are the
    # baseline's, bit for bit.
    outputs = []
    for target in _cpu.supported_targets():
        done = subprocess.run(
            [sys.executable, "-c", _ON_EACH_TARGET],
            env={**os.environ, "QUATERNIO_CPU_TARGET": target},
            capture_output=True,
            text=True,
            check=False,
        )
        assert done.returncode == 0, done.stderr
        outputs.append(done.stdout)
    assert all(out == outputs[0] for out in outputs[1:])


# ---------------------------------------------------------------- atan2


def atan2_pairs(rng: np.random.Generator, dtype: np.dtype[Any]) -> dict[str, tuple[Any, Any]]:
    n = 1200
    sign = lambda k: rng.choice([-1.0, 1.0], k)  # noqa: E731
    ones = np.ones(n // 3)

    def near(ratio: float, k: int) -> Any:
        return ratio * (1 + rng.uniform(-1e-3, 1e-3, k))

    top = 120 if dtype == F64 else 30  # within the kernels' own range, and float32's
    return {
        "normal pairs": (rng.normal(size=n), rng.normal(size=n)),
        "ratio near 7/16": (near(7 / 16, n // 3) * sign(n // 3), ones * sign(n // 3)),
        "ratio near 11/16": (near(11 / 16, n // 3) * sign(n // 3), ones * sign(n // 3)),
        "ratio near 1": (near(1.0, n // 3) * sign(n // 3), ones * sign(n // 3)),
        "tiny ratios": (
            rng.normal(size=n // 3) * 10.0 ** rng.uniform(-35, -5, n // 3),
            ones * sign(n // 3),
        ),
        "magnitudes": (
            rng.normal(size=n // 2) * 10.0 ** rng.uniform(-top, top, n // 2),
            rng.normal(size=n // 2) * 10.0 ** rng.uniform(-top, top, n // 2),
        ),
    }


@pytest.mark.parametrize("dtype", [F64, F32])
def test_atan2_is_within_its_ulp_bound(rng, dtype):
    for name, (y, x) in atan2_pairs(rng, dtype).items():
        y, x = np.asarray(y).astype(dtype), np.asarray(x).astype(dtype)
        with mpmath.workdps(DPS):
            exact = [
                mpmath.atan2(mpmath.mpf(float(a)), mpmath.mpf(float(b)))
                for a, b in zip(y, x, strict=True)
            ]
        # Packed (lanes where the build has them) and strided (one item at a time).
        for yl, xl in ((y, x), (np.repeat(y, 2)[::2], np.repeat(x, 2)[::2])):
            error = ulp_error(arc_tangent(yl, xl), exact, dtype, each=True)
            assert error <= BOUND[dtype], f"atan2 on {name}: {error:.3f} ULPs"


@pytest.mark.parametrize("dtype", [F64, F32])
def test_atan2_of_zeros_and_infinities(dtype):
    pi, half = dtype.type(np.pi), dtype.type(np.pi / 2)
    inf = dtype.type(np.inf)
    cases = [
        ((0.0, 1.0), 0.0), ((-0.0, 1.0), -0.0), ((0.0, -1.0), pi), ((-0.0, -1.0), -pi),
        ((0.0, 0.0), 0.0), ((-0.0, 0.0), -0.0), ((0.0, -0.0), pi), ((-0.0, -0.0), -pi),
        ((1.0, 0.0), half), ((1.0, -0.0), half), ((-1.0, 0.0), -half),
        ((1.0, inf), 0.0), ((1.0, -inf), pi), ((inf, 1.0), half), ((-inf, -1.0), -half),
        ((inf, inf), dtype.type(np.pi / 4)), ((inf, -inf), dtype.type(3 * np.pi / 4)),
    ]  # fmt: skip
    y = np.array([c[0][0] for c in cases], dtype=dtype)
    x = np.array([c[0][1] for c in cases], dtype=dtype)
    expected = np.array([c[1] for c in cases], dtype=dtype)
    with np.errstate(all="raise"):
        got = arc_tangent(y, x)
    assert_array_equal(got, expected)
    assert_array_equal(np.signbit(got), np.signbit(expected))
    with np.errstate(all="raise"):
        assert np.isnan(
            arc_tangent(np.array([np.nan, 1.0], dtype), np.array([1.0, np.nan], dtype))
        ).all()


@pytest.mark.parametrize("dtype", [F64, F32])
def test_atan2_lanes_give_the_bits_of_single_items(rng, dtype):
    specials = special_values(dtype)
    for n in [1, 4, 5, 8, 9, 16, 17, 33]:
        y = rng.normal(size=n).astype(dtype)
        x = rng.normal(size=n).astype(dtype)
        y[rng.integers(n)] = rng.choice(specials)
        x[rng.integers(n)] = rng.choice(specials)
        with np.errstate(all="ignore"):
            batch = arc_tangent(y, x)
            items = np.array([arc_tangent(a, b) for a, b in zip(y, x, strict=True)], dtype=dtype)
        assert_array_equal(batch.view(f"u{dtype.itemsize}"), items.view(f"u{dtype.itemsize}"))


@pytest.mark.parametrize("dtype", [F64, F32])
def test_finite_atan2_raises_no_flag(rng, dtype):
    # Ratios whose atan2 is a normal number (below, underflow is the result's).
    top = 140 if dtype == F64 else 15
    y = rng.normal(size=200) * 10.0 ** rng.uniform(-top, top, 200)
    x = rng.normal(size=200) * 10.0 ** rng.uniform(-top, top, 200)
    with np.errstate(all="raise"):
        got = arc_tangent(y.astype(dtype), x.astype(dtype))
    assert np.isfinite(got).all()
