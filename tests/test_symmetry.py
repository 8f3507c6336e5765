"""The symmetry family: rotation_group against SciPy's create_group (same elements,
same order), closure and closed forms checked with mpmath; reduce against SciPy's
Rotation.reduce and by brute force over every pair, equivalence, ties, batches,
degenerate and bad input.

The generic tests (tests/registry.py) cover reduce's layouts, dtypes, Dask, fuzz
against its twin, leaks and threads; here is its mathematics.
"""

from __future__ import annotations

import itertools

import mpmath
import numpy as np
import pytest

import quaternio as qn
from quaternio import _symmetry

Rotation = pytest.importorskip("scipy.spatial.transform").Rotation

NAMES = [f"C{n}" for n in (1, 2, 3, 4, 5, 6, 12)] + [f"D{n}" for n in (1, 2, 3, 4, 5, 6, 12)]
NAMES += ["T", "O", "I"]
ORDERS = {"T": 12, "O": 24, "I": 60}


def scipy_group(name: str, axis: str = "Z") -> np.ndarray:
    return qn.from_xyzw(Rotation.create_group(name, axis).as_quat())


def scipy_rotation(q: np.ndarray) -> object:
    return Rotation.from_quat(qn.to_xyzw(q))


def all_products(q: np.ndarray, left: np.ndarray, right: np.ndarray) -> np.ndarray:
    """l q r for every pair, by our mul: shape (len(q), m, k, 4)."""
    return qn.mul(qn.mul(left[None, :, None], qn.normalize(q)[:, None, None]), right[None, None])


def same_rotation(a: np.ndarray, b: np.ndarray, atol: float) -> np.ndarray:
    return np.minimum(np.abs(a - b).max(axis=-1), np.abs(a + b).max(axis=-1)) <= atol


# ---------------------------------------------------------------- rotation_group


@pytest.mark.parametrize("axis", ["x", "y", "z", "X", "Z"])
@pytest.mark.parametrize("name", NAMES)
def test_rotation_group_is_scipys_in_its_order(name, axis):
    ours, theirs = qn.rotation_group(name, axis), scipy_group(name, axis)
    assert ours.dtype == np.float64
    assert ours.shape == theirs.shape
    # The same elements in the same order and with the same sign (SciPy's half-turns
    # have w = cos(π/2) = 6e-17 where ours have 0).
    np.testing.assert_allclose(ours, theirs, rtol=0, atol=5e-16)


@pytest.mark.parametrize("name", NAMES)
def test_rotation_group_is_a_group_of_distinct_unit_rotations(name):
    g = qn.rotation_group(name, "y")
    n = int(name[1:]) if name[0] in "CD" else 0
    assert len(g) == {"C": n, "D": 2 * n}.get(name[0], ORDERS.get(name))
    np.testing.assert_allclose(qn.norm(g), 1, rtol=0, atol=2e-16)
    # The identity first; SciPy's T, O and I begin with the half-turns about x, y, z.
    assert np.array_equal(g[3 if name in ORDERS else 0], [1, 0, 0, 0])
    # Closed under products, and no rotation twice (up to sign).
    products = qn.mul(g[:, None], g[None, :]).reshape(-1, 4)
    found = same_rotation(products[:, None], g[None], 1e-15)
    assert found.sum(axis=1).tolist() == [1] * len(products)
    assert same_rotation(g[:, None], g[None], 1e-12).sum() == len(g)


def test_rotation_group_cyclic_values_are_the_closed_forms():
    with mpmath.workdps(40):
        for n in (1, 2, 3, 4, 6, 7, 8, 12, 60, 97):
            for axis, main in (("x", 1), ("y", 2), ("z", 3)):
                g = qn.rotation_group(f"C{n}", axis)
                for k in range(n):
                    w, s = mpmath.cos(mpmath.pi * k / n), mpmath.sin(mpmath.pi * k / n)
                    expected = [w, 0, 0, 0]
                    expected[main] = s
                    for got, want in zip(g[k], expected, strict=True):
                        # within one ulp of 1 (the components are at most 1)
                        assert abs(mpmath.mpf(float(got)) - want) <= 2.0**-53
    # The multiples of a half-turn and the quarter turns' axes are exact.
    assert np.array_equal(qn.rotation_group("C2")[1], [0, 0, 0, 1])
    assert np.array_equal(qn.rotation_group("C4", "x")[2], [0, 1, 0, 0])
    d2 = qn.rotation_group("D2")
    assert np.array_equal(np.abs(d2), np.abs(np.eye(4)[[0, 3, 1, 2]]))


def test_rotation_group_polyhedral_values_are_correctly_rounded():
    with mpmath.workdps(40):
        exact = {
            "H": mpmath.mpf(1) / 2,
            "S": mpmath.sqrt(2) / 2,
            "A": (1 + mpmath.sqrt(5)) / 4,
            "B": (mpmath.sqrt(5) - 1) / 4,
        }
        for letter, value in exact.items():
            got = _symmetry._VALUES[letter]
            assert got == float(value)  # mpmath rounds to nearest
            assert _symmetry._VALUES[letter.lower()] == -got
    # φ/2 and 1/(2φ) differ by exactly 1/2, as the rounded values do too.
    assert _symmetry._VALUES["A"] - _symmetry._VALUES["B"] == 0.5


def test_rotation_group_float32():
    for name in ("C5", "D3", "I"):
        g = qn.rotation_group(name, dtype=np.float32)
        assert g.dtype == np.float32
        np.testing.assert_array_equal(g, qn.rotation_group(name).astype(np.float32))


def test_rotation_group_quaternion_classmethod():
    g = qn.Quaternion.rotation_group("D4", "x", dtype=np.float32)
    assert g.shape == (8,)
    np.testing.assert_array_equal(g.array, qn.rotation_group("D4", "x", np.float32))


@pytest.mark.parametrize(
    "name", ["C0", "D0", "C-1", "C+2", "C", "D", "Q", "c2", "t", "o", "i", "C2.0", "C 2", "", "TT"]
)
def test_rotation_group_bad_names(name):
    with pytest.raises(ValueError, match=r"^name "):
        qn.rotation_group(name)
    with pytest.raises(ValueError, match=r"(?i)group"):  # SciPy refuses them too
        Rotation.create_group(name)


def test_rotation_group_bad_arguments():
    with pytest.raises(ValueError, match=r"^name .*: the group's order must be at least 1"):
        qn.rotation_group("C00")
    with pytest.raises(ValueError, match=r"^name must be"):
        qn.rotation_group("C\u0663")  # a digit, but not an ASCII one
    for name in (3, None, b"C3", ["C3"]):
        with pytest.raises(TypeError, match=r"^name must be a str; got "):
            qn.rotation_group(name)  # type: ignore[arg-type]
    for axis in ("w", "xy", "", 2, None, "-z"):
        with pytest.raises(ValueError, match=r"^axis must be one of 'x', 'y', 'z'"):
            qn.rotation_group("C3", axis)  # type: ignore[arg-type]
    for dtype in (np.int64, np.float16, np.complex128, "float128", object):
        with pytest.raises(ValueError, match=r"^dtype must be float32 or float64"):
            qn.rotation_group("C3", dtype=dtype)
    assert len(qn.rotation_group("C01")) == 1  # "01" is a decimal 1, as SciPy reads it


# ---------------------------------------------------------------- reduce against SciPy

GROUPS = [("C4", "z"), ("D3", "x"), ("D6", "y"), ("T", "z"), ("O", "z"), ("I", "z")]


@pytest.mark.parametrize(("name", "axis"), GROUPS)
def test_reduce_agrees_with_scipy(name, axis):
    rng = np.random.default_rng(11)
    q = qn.random(1000, rng=rng) * rng.uniform(0.5, 2, (1000, 1))  # not unit: read as rotations
    g = qn.rotation_group(name, axis)
    s, sg = scipy_rotation(q), scipy_rotation(g)
    identity = np.array([[1.0, 0, 0, 0]])
    for left, right in [(g, None), (None, g), (g, g)]:
        p, i, j = qn.reduce(q, left, right, return_indices=True)
        kw = {k: sg for k, v in (("left", left), ("right", right)) if v is not None}
        theirs, ti, tj = s.reduce(**kw, return_indices=True)
        theirs = qn.from_xyzw(theirs.as_quat())
        # The same smallest angle, always.
        np.testing.assert_allclose(qn.angle(p), qn.angle(theirs), rtol=0, atol=1e-13)
        assert (i is None) == (left is None)
        assert (j is None) == (right is None)
        assert (p[:, 0] >= 0).all()
        if left is None or right is None:
            # One group: no two pairs tie (for random q), so the same pair and the
            # same rotation up to its sign (SciPy leaves w < 0 as it comes out),
            # except where the two best pairs are within rounding of each other.
            groups = [identity if x is None else x for x in (left, right)]
            key = np.abs(all_products(q, *groups)[..., 0]).reshape(len(q), -1)
            key.sort(axis=-1)
            clear = key[:, -1] - key[:, -2] > 1e-12
            assert clear.mean() > 0.99
            ours, mine = (i, ti) if right is None else (j, tj)
            assert np.array_equal(ours[clear], np.asarray(mine)[clear])
            np.testing.assert_allclose(p[clear], qn.canonical(theirs)[clear], rtol=0, atol=1e-15)


def test_reduce_of_a_single_rotation_agrees_with_scipy():
    q = qn.from_axis_angle([1, 2, 3], 2.5)
    g = qn.rotation_group("O")
    p, i, j = qn.reduce(q, g, return_indices=True)
    theirs, ti, tj = scipy_rotation(q).reduce(scipy_rotation(g), return_indices=True)
    assert p.shape == (4,)
    assert i.shape == ()
    assert j is None
    # SciPy 1.17 gives None for the missing group's index too; earlier ones 0.
    assert tj is None or np.all(np.asarray(tj) == 0)
    assert int(i) == int(np.asarray(ti).reshape(-1)[0])  # SciPy gives shape (1,)
    assert same_rotation(p, qn.from_xyzw(theirs.as_quat()), 1e-15)


# ---------------------------------------------------------------- reduce's properties


@pytest.mark.parametrize(("name", "axis"), GROUPS)
def test_reduce_is_the_smallest_equivalent_rotation(name, axis):
    rng = np.random.default_rng(5)
    q = qn.random(500, rng=rng)
    left = qn.rotation_group(name, axis)
    right = qn.rotation_group("D2" if name != "D6" else "C3", "x")
    p, i, j = qn.reduce(q, left, right, return_indices=True)
    products = all_products(q, left, right)
    angles = qn.angle(products)
    # No pair gives a smaller angle (beyond rounding) ...
    assert (qn.angle(p) <= angles.min(axis=(1, 2)) + 1e-13).all()
    # ... and p is l q r for the pair returned, made canonical, ...
    np.testing.assert_allclose(p, qn.canonical(products[np.arange(len(q)), i, j]), rtol=0, atol=0)
    assert (p[:, 0] >= 0).all()
    # ... so l⁻¹ p r⁻¹ = ±q.
    back = qn.mul(qn.mul(qn.inv(left[i]), p), qn.inv(right[j]))
    assert same_rotation(back, q, 5e-15).all()
    # The pair is the first (left major) within rounding of the largest |w|: with
    # both groups given many pairs tie exactly (|w| of l q r depends on r l alone).
    key = np.abs(products[..., 0]).reshape(len(q), -1)
    first = np.argmax(key >= key.max(axis=1, keepdims=True) - 1e-13, axis=1)
    assert np.array_equal(i * len(right) + j, first)


def test_reduce_ties_go_to_the_first_pair():
    # 45° about z: the identity and the quarter turn back (−45°) are equally good.
    q = qn.from_axis_angle([0, 0, 1], np.pi / 4)
    c4 = qn.rotation_group("C4")
    p, i, j = qn.reduce(q, c4, return_indices=True)
    assert (int(i), j) == (0, None)
    np.testing.assert_allclose(p, q, rtol=0, atol=1e-16)
    p, i, j = qn.reduce(q, right=c4[::-1], return_indices=True)
    assert (i, int(j)) == (None, 0)  # the first of the two is now the quarter turn back
    np.testing.assert_allclose(qn.angle(p), np.pi / 4, rtol=1e-15)
    # The identity under both groups: every pair (l, l⁻¹) gives it; the first is (0, 0).
    _, i, j = qn.reduce([1, 0, 0, 0], qn.rotation_group("O"), qn.rotation_group("O"), True)
    assert (int(i), int(j)) == (0, 0)  # O[0] is the half-turn about x, its own inverse


def test_reduce_without_groups_is_the_rotation_itself():
    q = np.array([[-2.0, 0, 0, 0], [0, -1, 1, 0], [3, 4, 0, 0]])
    expected = qn.canonical(qn.normalize(q))
    np.testing.assert_array_equal(qn.reduce(q), expected)
    p, i, j = qn.reduce(q, return_indices=True)
    assert i is None
    assert j is None
    np.testing.assert_array_equal(p, expected)
    # The identity as an explicit group is the same, with index 0.
    p, i, j = qn.reduce(q, [[1, 0, 0, 0]], [[2, 0, 0, 0]], return_indices=True)
    np.testing.assert_array_equal(p, expected)
    assert i.tolist() == j.tolist() == [0, 0, 0]
    assert i.dtype == j.dtype == np.int64


def test_reduce_batches_and_broadcasts_groups():
    rng = np.random.default_rng(2)
    q = qn.random((4, 3), rng=rng)
    groups = np.stack([qn.rotation_group(n) for n in ("C12", "D6", "T")])[:, None, None]
    right = qn.rotation_group("C3", "x")
    p, i, j = qn.reduce(q, groups, right, return_indices=True)
    assert p.shape == (3, 4, 3, 4)
    assert i.shape == j.shape == (3, 4, 3)
    for a, b, c in itertools.product(range(3), range(4), range(3)):
        one = qn.reduce(q[b, c], groups[a, 0, 0], right, return_indices=True)
        np.testing.assert_array_equal(p[a, b, c], one[0])
        assert (i[a, b, c], j[a, b, c]) == (one[1], one[2])


def test_reduce_float32():
    q = qn.random(100, rng=4, dtype=np.float32)
    g = qn.rotation_group("O", dtype=np.float32)
    p, i, _j = qn.reduce(q, g, return_indices=True)
    assert p.dtype == np.float32
    assert i.dtype == np.int64
    p64 = qn.reduce(q.astype(np.float64), g.astype(np.float64))
    np.testing.assert_allclose(p, p64, rtol=0, atol=1e-6)
    assert qn.reduce(q, qn.rotation_group("O")).dtype == np.float64  # a float64 group


def test_reduce_out():
    q = qn.random(10, rng=1)
    g = qn.rotation_group("T")
    expected = qn.reduce(q, g)
    for return_indices in (False, True):
        out = np.full((10, 4), np.nan)
        result = qn.reduce(q, g, return_indices=return_indices, out=out)
        p = result[0] if return_indices else result
        assert p is out
        np.testing.assert_array_equal(out, expected)
    with pytest.raises(ValueError, match=r"^out must have shape \(10, 4\); got shape \(4,\)$"):
        qn.reduce(q, g, return_indices=True, out=np.zeros(4))
    with pytest.raises(TypeError, match=r"^out must be a numpy.ndarray; got list$"):
        qn.reduce(q, g, return_indices=True, out=[0.0] * 4)


def test_reduce_quaternion_method():
    q = qn.Quaternion.random(7, rng=3)
    g = qn.Quaternion.rotation_group("I")
    np.testing.assert_array_equal(q.reduce(g).array, qn.reduce(q.array, g.array))
    p, i, j = q.reduce(right=g.array, return_indices=True)
    expected = qn.reduce(q.array, None, g.array, return_indices=True)
    np.testing.assert_array_equal(p.array, expected[0])
    assert i is None
    assert np.array_equal(j, expected[2])


# ---------------------------------------------------------------- degenerate and bad input


def test_reduce_degenerate_input():
    g = qn.rotation_group("C3")
    with pytest.warns(RuntimeWarning, match="invalid"):
        assert np.isnan(qn.reduce([0.0, 0, 0, 0], g)).all()
    with pytest.warns(RuntimeWarning, match="invalid"):
        assert np.isnan(qn.reduce([np.inf, 0, 0, 0], g)).all()
    bad = g.copy()
    bad[1] = 0
    with pytest.warns(RuntimeWarning, match="invalid"):
        assert np.isnan(qn.reduce([1.0, 0, 0, 0], bad)).all()
    with np.errstate(all="raise"):  # NaN is quiet
        p, i, j = qn.reduce([np.nan, 0, 0, 0], g, g, return_indices=True)
        assert np.isnan(p).all()
        assert (int(i), int(j)) == (0, 0)
        bad[1] = np.nan
        p, i, _ = qn.reduce([1.0, 0, 0, 0], bad, return_indices=True)
        assert np.isnan(p).all()
        assert int(i) == 1
        # Only the item with the NaN group is NaN.
        p = qn.reduce([1.0, 0, 0, 0], np.stack([g, bad]))
        assert not np.isnan(p[0]).any()
        assert np.isnan(p[1]).all()


def test_reduce_of_an_empty_group_is_refused():
    for kw, label in (
        ({"left": np.zeros((0, 4))}, "left"),
        ({"right": np.zeros((3, 0, 4))}, "right"),
    ):
        with pytest.raises(
            ValueError, match=rf"^{label} must hold at least one rotation; got shape"
        ):
            qn.reduce([1.0, 0, 0, 0], **kw)
    # The kernel itself, reached directly, gives NaN with the invalid flag and -1.
    with pytest.warns(RuntimeWarning, match="invalid"):
        p, i, j = qn._gufuncs.reduce_with_indices(
            np.array([1.0, 0, 0, 0]), np.zeros((0, 4)), np.eye(4)
        )
    assert np.isnan(p).all()
    assert (int(i), int(j)) == (-1, -1)


def test_reduce_bad_groups():
    q = qn.random(3, rng=0)
    for label in ("left", "right"):
        for bad, error, pattern in [
            (
                np.zeros((3, 3)),
                ValueError,
                r"must have shape \(\.\.\., (m|k), 4\); got shape \(3, 3\)$",
            ),
            (np.zeros(4), ValueError, r"must have shape \(\.\.\., (m|k), 4\); got shape \(4,\)$"),
            (
                np.ones((2, 4), dtype=complex),
                TypeError,
                r"must hold real numbers .* complex numbers$",
            ),
            (np.ones((2, 4), dtype=object), TypeError, r"must hold real numbers .* dtype object$"),
            ([[1, 0, 0, 0], [1, 0]], ValueError, r"must be array_like of real numbers; could not"),
            (np.ones((2, 2, 4)), ValueError, r"do not broadcast together"),
        ]:
            with pytest.raises(error, match=rf"^(q, left and right|{label}) {pattern}"):
                qn.reduce(q, **{label: bad})
    with pytest.raises(ValueError, match=r"^q must have shape \(\.\.\., 4\); got shape \(3,\)$"):
        qn.reduce([1.0, 0, 0], qn.rotation_group("C2"))


def test_reduce_with_indices_stays_lazy_on_dask():
    da = pytest.importorskip("dask.array")
    q = qn.random(100, rng=6)
    g = qn.rotation_group("O")
    p, i, j = qn.reduce(da.from_array(q, chunks=30), g, g, return_indices=True)
    assert isinstance(p, da.Array)
    assert i.dtype == j.dtype == np.int64
    expected = qn.reduce(q, g, g, return_indices=True)
    for lazy, eager in zip((p, i, j), expected, strict=True):
        np.testing.assert_array_equal(lazy.compute(), eager)
    with pytest.raises(TypeError, match=r"^out= is not supported with Dask arrays"):
        qn.reduce(da.from_array(q), g, return_indices=True, out=np.zeros((100, 4)))


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_rotation_group_writes_into_out(dtype):
    out = np.full((24, 4), 7, dtype=dtype)
    assert qn.rotation_group("O", "x", out=out) is out
    np.testing.assert_array_equal(out, qn.rotation_group("O", "x", dtype))
    with pytest.raises(ValueError, match=r"^out must have shape \(24, 4\); got shape \(12, 4\)$"):
        qn.rotation_group("O", out=np.empty((12, 4)))
    with pytest.raises(TypeError, match=r"^out must have dtype float32 or float64; got int64$"):
        qn.rotation_group("O", out=np.empty((24, 4), dtype=np.int64))
