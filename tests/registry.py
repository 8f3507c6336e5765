"""The test registry: one row per public function, and what the generic tests derive from it.

Every generic test (layouts, dtypes, Dask, the single-item fast path, the fuzz
against the twins, leaks, threads, bad input) iterates over ``ROWS``. A row
names the function, its gufunc and its twin (the plain-NumPy statement of its
specification in ``twins.py``) and adds only what cannot be read off them:

* ``bound``: the rounding the fuzz allows against the twin, as the size that
  rounding errors scale with (default: the largest component of each result
  item); None where the mathematics fixes every bit (copies, sign changes);
* ``domain``: how to sample an operand where normal random numbers are wrong;
* ``also``: another core shape an operand accepts;
* ``fixed``: the arguments that are not arrays (a sequence, an order), with the
  value the generic tests pass, by keyword;
* ``constants``: gufunc inputs the function makes itself instead of taking them
  (the axes ``from_euler`` makes of its ``seq``), by name, with ``inputs``
  naming all the gufunc's inputs in order, and ``dimensions`` the named core
  dimensions that the fixed arguments fix (``n = len(seq)``);
* ``sizes``: the sizes of named core dimensions worth trying, where the
  function does not take them all;
* ``accepts``: the core shape an operand has for the function where it is not
  the gufunc's (``mean`` takes ``q`` of shape ``(..., 4)`` and makes the axes it
  averages over the gufunc's ``n``; its weights broadcast, a scalar too): the
  shape its messages name and the bad values it is tested with;
* ``refuses``: for values the function refuses although their shapes are
  right (negative weights), the pattern of its ValueError; the tests that
  draw values where it may happen then expect that error.

Everything else is derived: the operand names from the function's positional
parameters, which of them may be left out (a default of None), whether it takes
``out=`` and ``degrees=``, and the core shapes of operands and results from the
gufunc's signature, with named (variable-length) dimensions as strings.

Adding a public function adds one row here; ``test_layout`` fails until it has one.
"""

from __future__ import annotations

import inspect
import itertools
import re
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any, NamedTuple

import numpy as np
import numpy.typing as npt
import twins

import quaternio as qn
from quaternio import _gufuncs

Array = npt.NDArray[Any]
Core = tuple[int | str, ...]  # a core shape: fixed sizes, and names of variable ones
Form = tuple[tuple[str, Core], ...]  # the operands of one way of calling, with their cores
# (operands in float64 by name, and "degrees" where degrees=True was passed; results
# in float64 with each item's core flattened
# into one last axis) -> the size rounding errors scale with, broadcastable to each result
Bound = Callable[[Mapping[str, Array], Sequence[Array]], Sequence[Any]]

# The public names that are not module functions; every other name in __all__ needs a row.
NOT_FUNCTIONS = frozenset({"Quaternion", "i", "j", "k", "__version__", "dual"}) | {
    # The rigid-motion object, tested in tests/test_dual_quaternion.py.
    "DualQuaternion",
    # The keyframe interpolators are classes, tested in tests/test_keyframes.py.
    "RotationSpline",
    "Slerp",
    # The build's report, tested in tests/test_dispatch.py.
    "show_config",
}

# The size of a named core dimension where a test does not choose one.
SIZE = 2


# ---------------------------------------------------------------- signatures

_DIMENSION = re.compile(r"\d+|[A-Za-z_]\w*")


def parse_signature(signature: str) -> tuple[tuple[Core, ...], tuple[Core, ...]]:
    """The core shapes of a gufunc's inputs and of its results.

    ``"(4),(3)->(3)"`` gives ``(((4,), (3,)), ((3,),))``; a named dimension stays
    a name: ``"(n,4),(n)->(4)"`` gives ``((("n", 4), ("n",)), ((4,),))``.
    """

    def cores(side: str) -> tuple[Core, ...]:
        groups = [[d for d in group.split(",") if d] for group in re.findall(r"\(([^()]*)\)", side)]
        for d in itertools.chain.from_iterable(groups):
            if not _DIMENSION.fullmatch(d):
                raise ValueError(f"unsupported core dimension {d!r} in {signature!r}")
        return tuple(tuple(int(d) if d.isdigit() else d for d in group) for group in groups)

    inputs, results = signature.replace(" ", "").split("->")
    return cores(inputs), cores(results)


def concrete(core: Core, sizes: Mapping[str, int]) -> tuple[int, ...]:
    """``core`` with its named dimensions given their sizes."""
    return tuple(d if isinstance(d, int) else sizes[d] for d in core)


def shape_text(core: Core) -> str:
    """A core shape as the library's messages write it: ``(..., 3, 3)``."""
    return "(" + ", ".join(["...", *map(str, core)]) + ")"


class Domain(NamedTuple):
    """Where an operand's sample values lie: ``make`` maps values of core shape
    ``source``, drawn as plain numbers, to values for the operand's core shape."""

    source: tuple[int, ...]
    make: Callable[[Array, tuple[int, ...]], Array]


def _rotations(q: Array, core: tuple[int, ...]) -> Array:
    """The rotation matrix of q, or its homogeneous transform."""
    return twins.to_matrix(q) if core == (3, 3) else twins.to_homogeneous(q)


ROTATION_MATRICES = Domain((4,), _rotations)
# n perpendicular unit axes (the first rows of a rotation matrix), for Davenport angles.
FRAMES = Domain((4,), lambda q, core: twins.to_matrix(q)[..., : core[0], :])


# ---------------------------------------------------------------- the fuzz's bounds


def largest(a: Any) -> Any:
    """max |a_i| over the last axis, ignoring NaN and infinities, as a column."""
    a = np.abs(np.asarray(a, dtype=np.float64))
    return np.where(np.isfinite(a), a, 0.0).max(axis=-1, initial=0.0, keepdims=True)


def largest_component(args: Mapping[str, Array], results: Sequence[Array]) -> list[Any]:
    return [largest(r) for r in results]


def _mul_bound(args: Mapping[str, Array], results: Sequence[Array]) -> list[Any]:
    # Component i of p q sums the four products p_j q_(i xor j), which may cancel.
    p, q = np.abs(args["p"]), np.abs(args["q"])
    terms = [sum(p[..., j] * q[..., i ^ j] for j in range(4)) for i in range(4)]
    return [np.stack(np.broadcast_arrays(*terms), axis=-1)]


def _slerp_bound(args: Mapping[str, Array], results: Sequence[Array]) -> list[Any]:
    # The weights, and the terms of t Ω and (1 − t) Ω whose rounding sin amplifies.
    t = args["t"]
    _, _, ka, kb = twins.slerp_weights(args["p"], args["q"], t)
    size = (np.abs(ka) + np.abs(kb) + np.abs(t) + np.abs(1 - t) + 1)[..., None]
    # From |t| = 2^52 on, 1 − t rounds to −t, and (1 − t) p + t q of p = q may
    # cancel to exactly 0 (NaN once normalized) or not, by rounding alone.
    return [np.where(np.abs(t[..., None]) >= 2.0**52, np.inf, size)]


def _from_rotvec_bound(args: Mapping[str, Array], results: Sequence[Array]) -> list[Any]:
    # A unit quaternion of sin and cos of θ/2, θ = ‖r‖ ≤ √3 max |r_i| known to rounding.
    return [1 + 2 * largest(args["rotvec"])]


def _to_homogeneous_bound(args: Mapping[str, Array], results: Sequence[Array]) -> list[Any]:
    block = np.zeros((4, 4))
    block[:3, :3] = 1  # a rotation; the translation and the last row are copied exactly
    return [block.reshape(16)]


def _from_matrix_bound(args: Mapping[str, Array], results: Sequence[Array]) -> list[Any]:
    # Read as it is (within the tolerance of a rotation): each of Shepperd's
    # components adds up to four entries (and 1) before it is divided by the
    # length of the vector they make. Where finite entries sum past the
    # overflow limit the largest divisor is undefined, and so is the result (an
    # infinite bound: anything goes); an infinite or NaN entry must give all
    # NaN (the bound is then immaterial: the NaN pattern is checked).
    m = args["m"][..., :3, :3]
    size = 1 + np.sum(np.abs(m), axis=(-2, -1))
    with np.errstate(invalid="ignore"):
        scale = np.where(np.isinf(size), np.inf, size / twins.norm(twins.shepperd_vector(m)))
    # Replaced by the nearest rotation: the polar factor's condition number
    # s1 / (s2 + s3) (singular values, largest first), as for any algorithm.
    # Where det m is within rounding of 0 (s3 near s1's rounding; the dtype is
    # not known here, float32's covers both) its sign, so NaN or a rotation, is
    # rounding's; and near the tolerance either reading will do: anything goes.
    deviation = twins.rotation_deviation(m)
    _, s, _ = twins.nearest_rotation(m)
    with np.errstate(divide="ignore", invalid="ignore"):
        conditioning = 4 * s[..., 0] / (s[..., 1] + s[..., 2])
    undetermined = np.abs(s[..., 2]) <= 64 * np.finfo(np.float32).eps * s[..., 0]
    tolerances = twins.ROTATION_TOLERANCE.values()
    near_threshold = np.any([(deviation > t / 4) & (deviation < 4 * t) for t in tolerances], axis=0)
    nearest = np.where(undetermined | near_threshold, np.inf, scale + conditioning)
    scale = np.where(deviation <= min(tolerances), scale, nearest)
    scale = np.where(np.isfinite(m).all(axis=(-2, -1)), scale, 1.0)
    return [scale[..., None]]


def _from_davenport_bound(args: Mapping[str, Array], results: Sequence[Array]) -> list[Any]:
    # A product of versors of sin and cos of θ/2, θ known to rounding.
    return [1 + np.sum(np.abs(args["angles"]), axis=-1, keepdims=True)]


def _to_davenport_bound(order: str, seq: str | None = None) -> Bound:
    """atan2(b, a) and atan2(d, c) are as accurate as (a, b) and (c, d) are large
    beside the whole, ‖(a, b, c, d)‖; π for λ and the reduction to [−π, π). The
    axes are the operand, or those of ``seq``."""

    def bound(args: Mapping[str, Array], results: Sequence[Array]) -> list[Any]:
        axes = args["axes"] if seq is None else twins._basis_axes(seq, np.float64)
        (a, b, c, d), _, _ = twins.davenport_parts(args["q"], axes, order)
        whole = np.sqrt(a * a + b * b + c * c + d * d)
        with np.errstate(divide="ignore", invalid="ignore"):
            size = np.pi + whole / np.hypot(a, b) + whole / np.hypot(c, d)
        unit = 180 / np.pi if "degrees" in args else 1.0
        # An angle within rounding of ±π may come out as either end of [−π, π): within
        # a few float32 roundings of π (the dtype is not known here; float32's covers both).
        cut = 8 * np.finfo(np.float32).eps * np.pi * unit
        near_cut = np.any(np.abs(np.abs(results[0]) - np.pi * unit) < cut, axis=-1)
        size = np.where(np.isnan(size) | near_cut, np.inf, size)
        return [unit * size[..., None]]

    return bound


def _vector_bound(operand: str) -> Bound:
    """Three terms the size of ``operand`` (the vector being rotated) add up."""
    return lambda args, results: [3 * largest(args[operand])]


def _exp_bound(args: Mapping[str, Array], results: Sequence[Array]) -> list[Any]:
    # e^w times cos a and sin(a)/a u, a = ‖u‖: the rounding of a (a few ε of a)
    # moves each by up to a ε, and e^w's own rounding is relative.
    q = args["q"]
    with np.errstate(over="ignore"):
        size = np.exp(q[..., 0]) * (1 + 2 * np.linalg.norm(q[..., 1:], axis=-1))
    return [size[..., None]]


def _log_bound(args: Mapping[str, Array], results: Sequence[Array]) -> list[Any]:
    # ln ‖q‖ to a few ε absolute (its argument's relative rounding); θ n to a
    # few ε of θ, which the largest vector component is at least θ/√3 of.
    theta = np.linalg.norm(results[0][..., 1:], axis=-1, keepdims=True)
    return [np.concatenate([np.ones_like(theta), np.repeat(theta, 3, axis=-1)], axis=-1)]


def _power_bound(args: Mapping[str, Array], results: Sequence[Array]) -> list[Any]:
    # ‖q‖ᵗ (cos tθ, sin tθ n): ‖q‖² rounds by a few ε, which pow raises to the
    # t/2 (|t| ε relative), and the angle tθ rounds by a few ε of itself.
    # At t = 2 the result is the product q q, with the product's bound.
    q, t = args["q"], args["t"]
    with np.errstate(all="ignore"):
        length = twins.norm(q)
        theta = np.arctan2(np.linalg.norm(q[..., 1:], axis=-1), q[..., 0])
        size = (np.power(length, t) * (1 + np.abs(t) + np.abs(t * theta)))[..., None]
        square = _mul_bound({"p": q, "q": q}, results)[0]
    return [np.where((t == 2)[..., None], square, size)]


def _squad_bound(args: Mapping[str, Array], results: Sequence[Array]) -> list[Any]:
    # The inner slerps' errors, carried by the outer one's weights, and the
    # outer slerp's own (its t' = 2t(1 − t) is rounded too).
    t = args["t"]
    inner = [
        _slerp_bound({"p": args[a], "q": args[b], "t": t}, results)[0]
        for a, b in (("q0", "q1"), ("s0", "s1"))
    ]
    outer_t = 2 * t * (1 - t)
    p, q = twins.slerp(args["q0"], args["q1"], t), twins.slerp(args["s0"], args["s1"], t)
    _, _, ka, kb = twins.slerp_weights(p, q, outer_t)
    weights = (np.abs(ka) + np.abs(kb) + np.abs(outer_t) + np.abs(1 - outer_t) + 1)[..., None]
    size = (1 + np.maximum(*inner)) * weights * (1 + np.abs(t[..., None]))
    # Beyond |t| = 2^26, 2t(1 − t) is past 2^53 and 1 − t is rounded to −t: the
    # outer slerp's parameter, and so the result (NaN, where the inner slerps of
    # parallel keyframes round to zero, or a unit quaternion), is rounding's alone.
    return [np.where(np.abs(t[..., None]) > 2.0**26, np.inf, size)]


def _squad_control_points_bound(args: Mapping[str, Array], results: Sequence[Array]) -> list[Any]:
    # Products of unit quaternions, a logarithm and an exponential: each a few ε.
    return [np.full(results[0].shape, 4.0)]


def _integrate_bound(args: Mapping[str, Array], results: Sequence[Array]) -> list[Any]:
    # The product of q with the versor of ω dt (from_rotvec's bound), four terms each.
    step = 1 + 2 * largest(args["omega"] * args["dt"][..., None])
    return [4 * largest(args["q"]) * step]


def _angular_velocity_bound(args: Mapping[str, Array], results: Sequence[Array]) -> list[Any]:
    # A rotation vector of length at most π, known to a few ε absolute, over dt.
    return [np.broadcast_to(4 / np.abs(args["dt"][..., None]), results[0].shape)]


# ---------------------------------------------------------------- the row


def qualified_name(function: Callable[..., Any]) -> str:
    """``function``'s public name (``mul``, ``dual.mul``)."""
    return (
        f"dual.{function.__name__}"
        if function.__module__ == qn.dual.__name__
        else function.__name__
    )


@dataclass(frozen=True)
class Row:
    """One public function: what is declared, and what is derived from it (properties)."""

    function: Callable[..., Any]
    gufunc: np.ufunc  # the compiled gufunc it calls
    twin: Callable[..., Any]  # its specification in plain NumPy (twins.py)
    # The size rounding errors scale with, for the fuzz; None: every bit is fixed.
    bound: Bound | None = largest_component
    domain: Mapping[str, Domain] = field(default_factory=dict)  # where normal numbers are wrong
    also: Mapping[str, Core] = field(default_factory=dict)  # other core shapes an operand takes
    fixed: Mapping[str, Any] = field(default_factory=dict)  # non-array arguments, by keyword
    constants: Mapping[str, Any] = field(default_factory=dict)  # inputs not taken as operands
    inputs: tuple[str, ...] = ()  # the gufunc's inputs by name, where constants are among them
    dimensions: Mapping[str, int] = field(default_factory=dict)  # named dimensions fixed
    sizes: tuple[int, ...] = (3, 1, 0)  # the sizes of named dimensions worth trying
    accepts: Mapping[str, Core] = field(default_factory=dict)  # the function's own core shapes
    # operands by name (float64) -> the pattern of the ValueError for refused values, or None
    refuses: Callable[[Mapping[str, Array]], str | None] | None = None

    @property
    def name(self) -> str:
        """The public name: ``mul``, or ``dual.mul`` for a function of ``quaternio.dual``."""
        return qualified_name(self.function)

    def call(self, *operands: Any, **kwargs: Any) -> Any:
        """The function on these operands (positional, in order) and the fixed arguments."""
        return self._bound(self.function, operands, kwargs)

    def call_twin(self, *operands: Any, **kwargs: Any) -> Any:
        """The twin on these operands and the fixed arguments."""
        return self._bound(self.twin, operands, kwargs)

    def _bound(self, f: Callable[..., Any], operands: Sequence[Any], kwargs: Any) -> Any:
        if not self.fixed:
            return f(*operands, **kwargs)
        return f(**dict(zip(self.operands, operands, strict=False)), **self.fixed, **kwargs)

    @property
    def input_names(self) -> tuple[str, ...]:
        """The gufunc's inputs, by name."""
        return self.inputs or self.operands

    def gufunc_inputs(self, operands: Sequence[Any]) -> tuple[Any, ...]:
        """The gufunc's inputs for these operands: the constants put in their places."""
        values = iter(operands)
        return tuple(
            self.constants[n] if n in self.constants else next(values) for n in self.input_names
        )

    def call_gufunc(self, *operands: Any, **kwargs: Any) -> Any:
        """The gufunc called directly, on these operands and the constants."""
        return self.gufunc(*self.gufunc_inputs(operands), **kwargs)

    @cached_property
    def _parameters(self) -> Mapping[str, inspect.Parameter]:
        return inspect.signature(self.function).parameters

    @cached_property
    def operands(self) -> tuple[str, ...]:
        """The positional parameters, in order: the gufunc's inputs."""
        positional = (inspect.Parameter.POSITIONAL_ONLY, inspect.Parameter.POSITIONAL_OR_KEYWORD)
        return tuple(
            n for n, p in self._parameters.items() if p.kind in positional and n not in self.fixed
        )

    @cached_property
    def optional(self) -> frozenset[str]:
        """Operands that may be left out (their default is None)."""
        return frozenset(n for n in self.operands if self._parameters[n].default is None)

    @property
    def takes_out(self) -> bool:
        """Whether ``out=`` is one float array: one float result (the generic tests' case)."""
        return self.accepts_out and len(self.result_cores) == 1 and self.float_result

    @property
    def accepts_out(self) -> bool:
        """Whether the function takes ``out=`` at all (every one does): one array, or a
        tuple of one array per result for a function with several."""
        return "out" in self._parameters

    @property
    def float_result(self) -> bool:
        return self.result_dtypes(np.float64)[0] == np.dtype(np.float64)

    @property
    def takes_degrees(self) -> bool:
        return "degrees" in self._parameters

    @cached_property
    def _signature(self) -> tuple[tuple[Core, ...], tuple[Core, ...]]:
        inputs, results = parse_signature(self.gufunc.signature)

        def fix(core: Core) -> Core:
            return tuple(self.dimensions.get(d, d) if isinstance(d, str) else d for d in core)

        return tuple(map(fix, inputs)), tuple(map(fix, results))

    @property
    def cores(self) -> tuple[Core, ...]:
        """The operands' core shapes (those of the gufunc's inputs that are operands)."""
        inputs = zip(self.input_names, self._signature[0], strict=True)
        return tuple(core for name, core in inputs if name not in self.constants)

    @property
    def result_cores(self) -> tuple[Core, ...]:
        return self._signature[1]

    @property
    def out_core(self) -> Core | None:
        """The core shape of ``out=``, None if the function takes no ``out=``."""
        return self.result_cores[0] if self.takes_out else None

    @cached_property
    def form(self) -> Form:
        return tuple(zip(self.operands, self.cores, strict=True))

    @cached_property
    def forms(self) -> tuple[Form, ...]:
        """Every way of calling: the plain form, each other core, optional operands left out."""
        forms = [self.form]
        for operand, core in self.also.items():
            forms.append(tuple((n, core if n == operand else c) for n, c in self.form))
        if self.optional:
            forms.append(tuple((n, c) for n, c in self.form if n not in self.optional))
        return tuple(forms)

    def label(self, form: Form) -> str:
        """How ``form`` differs from the plain form, in words ("" for the plain form)."""
        cores = dict(form)
        words = [f"without {n}" for n in self.operands if n not in cores]
        words += [f"{n} {cores[n]}" for n, c in self.form if n in cores and cores[n] != c]
        return ", ".join(words)

    @cached_property
    def dimension_names(self) -> tuple[str, ...]:
        cores = self.cores + self.result_cores
        return tuple(dict.fromkeys(d for core in cores for d in core if isinstance(d, str)))

    def size_choices(self) -> list[dict[str, int]]:
        """Sizes of the named dimensions worth trying (several, 1 and 0), or one empty choice."""
        if not self.dimension_names:
            return [{}]
        return [{name: size for name in self.dimension_names} for size in self.sizes]

    def sample(
        self,
        rng: np.random.Generator,
        batch: tuple[int, ...] | list[tuple[int, ...]] = (),
        *,
        form: Form | None = None,
        sizes: Mapping[str, int] | None = None,
    ) -> list[Array]:
        """float64 operands for one call, of shape batch + core each.

        ``batch`` is one batch shape for all operands or a list, one per operand;
        named core dimensions take ``sizes`` (``SIZE`` where not given).
        """
        form = self.form if form is None else form
        sizes = {name: SIZE for name in self.dimension_names} | dict(sizes or {})
        batches = batch if isinstance(batch, list) else [batch] * len(form)
        values = []
        for (name, core), b in zip(form, batches, strict=True):
            shape = concrete(core, sizes)
            domain = self.domain.get(name)
            if domain is None:
                values.append(rng.normal(size=(*b, *shape)))
            else:
                values.append(domain.make(rng.normal(size=(*b, *domain.source)), shape))
        return values

    def result_dtypes(self, dtype: Any) -> tuple[np.dtype[Any], ...]:
        """Each result's dtype when the call computes in ``dtype``: that dtype, but
        bool for a result the gufunc's loops declare bool (``approx_equal``)."""
        char = np.dtype(dtype).char
        loop = next(t for t in self.gufunc.types if char in t.split("->")[0])
        return tuple(np.dtype(dtype if c in "fd" else c) for c in loop.split("->")[1])

    def accepted_shapes(self, operand: str) -> str:
        """How the library's messages name the shapes ``operand`` may have."""
        own = self.accepts.get(operand, dict(self.form)[operand])
        cores = [own, *([self.also[operand]] if operand in self.also else [])]
        return " or ".join(shape_text(c) for c in cores)


# ---------------------------------------------------------------- rotations from vectors, angles


def _unit_result_bound(args: Mapping[str, Array], results: Sequence[Array]) -> list[Any]:
    # A unit quaternion from accurately computed parts: rounding of 1 in each component.
    return [np.ones_like(largest(r)) * 2 for r in results]


def _sine_of_angle(a: Array, b: Array) -> Any:
    """|â × b̂| in float64, 0 where either has no direction."""
    with np.errstate(all="ignore"):
        u = a / np.linalg.norm(a, axis=-1, keepdims=True)
        v = b / np.linalg.norm(b, axis=-1, keepdims=True)
        return np.nan_to_num(np.linalg.norm(np.cross(u, v), axis=-1), nan=0.0)


def _look_at_bound(args: Mapping[str, Array], results: Sequence[Array]) -> list[Any]:
    # The roll is as well determined as up is from forward: rounding of the unit
    # vectors (a few eps) turns the side by that over sin∠(forward, up), and the same
    # for the body's axes; where up is parallel to forward it is undefined (anything
    # goes). Near a half-turn (w within rounding of 0) w >= 0 does not fix the sign
    # of the result, which may be either of ±q: anything goes there too.
    forward_axis = args.get("forward_axis", np.array([0.0, 0.0, -1.0]))
    up_axis = args.get("up_axis", np.array([0.0, 1.0, 0.0]))
    with np.errstate(divide="ignore", invalid="ignore"):
        sines = _sine_of_angle(args["forward"], args["up"]), _sine_of_angle(forward_axis, up_axis)
        scale = 4 + 4 / sines[0] + 4 / sines[1]
    # Parallel to within float32's rounding of the unit vectors (the bound does not
    # know the dtype): the kernel may find them parallel (NaN) or not.
    scale = np.where(np.minimum(*sines) < 1e-5, np.inf, scale)
    half_turn = np.abs(results[0][..., 0]) < 1e-4
    scale = np.where(half_turn, np.inf, np.nan_to_num(scale, nan=np.inf, posinf=np.inf))
    return [scale[..., None]]


def _angle_bound(args: Mapping[str, Array], results: Sequence[Array]) -> list[Any]:
    # An angle in [0, π] whose rounding is absolute (of ‖p‖‖q‖ in the product the twin
    # forms): relative accuracy of small angles is the accuracy tests' (mpmath) to judge.
    return [np.full((*np.shape(r)[:-1], 1), 2 * np.pi) for r in results]


def _approx_equal_bound(args: Mapping[str, Array], results: Sequence[Array]) -> list[Any]:
    # A comparison is exact, but the angle compared is rounded (in float32 up to a few
    # 1e-7, relative near 0 and absolute up to π): where the angle lies that close to
    # atol either answer is right, so anything goes. The bound does not know whether
    # atol is in degrees: within reach of either reading counts.
    with np.errstate(all="ignore"):
        theta = twins.angle_between(args["p"], args["q"])
        atol = np.asarray(args.get("atol", 1e-8), dtype=np.float64)
        near = np.zeros(np.broadcast_shapes(theta.shape, atol.shape), dtype=bool)
        for limit in (atol, np.deg2rad(atol)):
            near |= np.abs(theta - limit) <= 1e-5 * np.abs(theta) + 1e-6
    return [np.where(near, np.inf, 0.0)[..., None]]


def _reduce_bound(args: Mapping[str, Array], results: Sequence[Array]) -> list[Any]:
    # A unit product of normalized quaternions, to a few roundings of 1. Which pair
    # wins is decided by |w| in the computation's dtype: where the two largest
    # |w| lie within float32's rounding of each other (1e-5 covers both dtypes:
    # the bound does not know which) either is right, and near w = 0 so is
    # either sign: anything goes there.
    one = np.array([[1.0, 0.0, 0.0, 0.0]])
    q = args["q"]
    left, right = args.get("left", one), args.get("right", one)
    with np.errstate(all="ignore"):
        products = twins.mul(
            twins.mul(
                twins.normalize(left)[..., :, None, :], twins.normalize(q)[..., None, None, :]
            ),
            twins.normalize(right)[..., None, :, :],
        )
        key = np.abs(products[..., 0])
        key = key.reshape((*key.shape[:-2], key.shape[-2] * key.shape[-1]))
        top = np.sort(np.nan_to_num(key, nan=-1.0), axis=-1)
        gap = top[..., -1] - (top[..., -2] if top.shape[-1] > 1 else -np.inf)
        undecided = (gap < 1e-5) | (top[..., -1] < 1e-5)
    size = np.where(undecided & ~np.isnan(key).any(axis=-1), np.inf, 8.0)
    return [np.broadcast_to(size[..., None], results[0].shape)]


_TOLERANCES = Domain((), lambda a, core: np.abs(a) * 2)  # a mix of True and False

GEOMETRY_ROWS = [
    Row(
        qn.from_two_vectors,
        _gufuncs.from_two_vectors,
        twins.from_two_vectors,
        bound=_unit_result_bound,
    ),
    Row(qn.look_at, _gufuncs.look_at, twins.look_at, bound=_look_at_bound),
    Row(qn.angle, _gufuncs.angle, twins.angle, bound=_angle_bound),
    Row(qn.angle_between, _gufuncs.angle_between, twins.angle_between, bound=_angle_bound),
    Row(
        qn.approx_equal,
        _gufuncs.approx_equal,
        twins.approx_equal,
        bound=_approx_equal_bound,
        domain={"atol": _TOLERANCES},
    ),
]

# ---------------------------------------------------------------- estimation


# Non-negative weights (the first n of eight draws: n is at most 3 here).
WEIGHTS = Domain((8,), lambda w, core: np.abs(w[..., : core[0]]))


def _negative_weights(args: Mapping[str, Array]) -> str | None:
    weights = args.get("weights")
    with np.errstate(invalid="ignore"):
        negative = weights is not None and bool(np.any(np.asarray(weights) < 0))
    return r"^weights must not be negative$" if negative else None


def _near_sign_change(q: Array, size: Any) -> Any:
    # Canonical (w >= 0): where w is within the rounding the result may have (as
    # large as float32's), either sign is right, so anything goes.
    return np.abs(q[..., :1]) <= 1e-5 * size


def _mean_bound(args: Mapping[str, Array], results: Sequence[Array]) -> list[Any]:
    # The eigenvector of the largest eigenvalue, to rounding of ‖M‖ over the gap
    # to the next one (M from unit quaternions and non-negative weights).
    q, w = args["q"], args.get("weights")
    if w is None:
        w = np.ones(q.shape[:-1])
    shape = np.broadcast_shapes(q.shape[:-1], w.shape)
    with np.errstate(all="ignore"):
        u = twins.normalize(np.broadcast_to(q, (*shape, 4)))
        w = np.broadcast_to(w, shape)
        m = np.einsum("...n,...ni,...nj->...ij", w / np.max(np.abs(w), -1, keepdims=True), u, u)
        values = np.linalg.eigvalsh(np.where(np.isfinite(m), m, 0))
        size = 4 + 8 * values[..., -1] / (values[..., -1] - values[..., -2])
    size = np.nan_to_num(size, nan=np.inf, posinf=np.inf)[..., None]
    return [np.where(_near_sign_change(results[0], size), np.inf, size)]


def _align_bound(args: Mapping[str, Array], results: Sequence[Array]) -> list[Any]:
    # The eigenvector to rounding of B (Σ w |a||b|) over the gap of Davenport's
    # matrix, 2 (s2 + s3); with one pair or an infinite weight (the shortest arc,
    # then a turn) to the sums' rounding over the length of (sines, cosines),
    # roughly: both as the product's size over its gap. rssd: the rounding of the
    # residuals, Σ w (|a| + |b|)², over 2 rssd, or that square root where rssd is
    # small, times the rotation's condition.
    a, b, w = args["a"], args["b"], args.get("weights")
    if w is None:
        w = np.ones(a.shape[-2:-1])
    shape = np.broadcast_shapes(a.shape[:-1], b.shape[:-1], w.shape)
    a, b, w = (
        np.broadcast_to(a, (*shape, 3)),
        np.broadcast_to(b, (*shape, 3)),
        np.broadcast_to(w, shape),
    )
    infinite = np.isinf(w).any(axis=-1)

    def largest_of(x: Array, axes: tuple[int, ...]) -> Array:
        m = np.max(np.where(np.isfinite(x), np.abs(x), 0), axis=axes, keepdims=True, initial=0)
        return np.where(m > 0, m, 1)

    with np.errstate(all="ignore"):
        # Each problem scaled to its largest a, b and weight: the condition does
        # not depend on the scale, and nothing underflows or overflows (a at
        # 1e-200 squared would be 0).
        w = np.where(np.isinf(w), 0, w)
        kw, ka, kb = largest_of(w, (-1,)), largest_of(a, (-2, -1)), largest_of(b, (-2, -1))
        km = np.maximum(ka, kb)
        w, a, b = w / kw, a / ka, b / kb
        # (hypot: a component of 1e-300 beside 1 has a length, not an underflow)
        la = np.hypot(np.hypot(a[..., 0], a[..., 1]), a[..., 2])
        lb = np.hypot(np.hypot(b[..., 0], b[..., 1]), b[..., 2])
        size = np.sum(w * la * lb, axis=-1)
        big = np.einsum("...n,...ni,...nj->...ij", w, a, b)
        s = np.linalg.svd(np.where(np.isfinite(big), big, 0), compute_uv=False)
        d = np.sign(np.linalg.det(np.where(np.isfinite(big), big, 0)))
        gap = s[..., 1] + d * s[..., 2]
        condition = 4 + 8 * size / gap
        condition = np.where(shape[-1] == 1, 4.0, condition)
        # An infinite weight: the turn about the primary vector, whose condition
        # this does not know; anything goes there (test_estimation.py checks it).
        condition = np.where(infinite, np.inf, condition)
        condition = np.nan_to_num(condition, nan=np.inf, posinf=np.inf)
        lengths = la * (ka[..., 0] / km[..., 0]) + lb * (kb[..., 0] / km[..., 0])
        residuals = np.sqrt(np.sum(w * lengths**2, axis=-1) * kw[..., 0]) * km[..., 0, 0]
    q_size = condition[..., None]
    q_size = np.where(_near_sign_change(results[0], q_size), np.inf, q_size)
    rssd_size = np.nan_to_num(residuals * condition, nan=np.inf)  # 0 × inf: unknown
    return [q_size, rssd_size[..., None]]


ESTIMATION_ROWS = [
    Row(
        qn.mean,
        _gufuncs.mean,
        twins.mean,
        bound=_mean_bound,
        domain={"weights": WEIGHTS},
        fixed={"axis": -1},
        sizes=(3, 1),
        accepts={"q": (4,), "weights": ()},
        refuses=_negative_weights,
    ),
    Row(
        qn.align_vectors,
        _gufuncs.align_vectors,
        twins.align_vectors,
        bound=_align_bound,
        domain={"weights": WEIGHTS},
        fixed={"return_sensitivity": False},
        sizes=(3, 1),
        refuses=_negative_weights,
    ),
]

ROWS: dict[str, Row] = {
    row.name: row
    for row in [
        Row(qn.mul, _gufuncs.mul, twins.mul, bound=_mul_bound),
        Row(qn.conj, _gufuncs.conj, twins.conj, bound=None),
        Row(qn.canonical, _gufuncs.canonical, twins.canonical, bound=None),
        Row(qn.norm, _gufuncs.norm, twins.norm),
        Row(qn.normalize, _gufuncs.normalize, twins.normalize),
        Row(qn.inv, _gufuncs.inv, twins.inv),
        Row(qn.rotate, _gufuncs.rotate, twins.rotate, bound=_vector_bound("v")),
        Row(qn.rodrigues, _gufuncs.rodrigues, twins.rodrigues, bound=_vector_bound("v")),
        Row(qn.slerp, _gufuncs.slerp, twins.slerp, bound=_slerp_bound),
        Row(qn.from_axis_angle, _gufuncs.from_axis_angle, twins.from_axis_angle),
        Row(qn.to_axis_angle, _gufuncs.to_axis_angle, twins.to_axis_angle),
        Row(qn.from_rotvec, _gufuncs.from_rotvec, twins.from_rotvec, bound=_from_rotvec_bound),
        Row(qn.to_rotvec, _gufuncs.to_rotvec, twins.to_rotvec),
        Row(qn.to_matrix, _gufuncs.to_matrix, twins.to_matrix),
        Row(
            qn.to_homogeneous,
            _gufuncs.to_homogeneous,
            twins.to_homogeneous,
            bound=_to_homogeneous_bound,
        ),
        Row(
            qn.from_matrix,
            _gufuncs.from_matrix,
            twins.from_matrix,
            bound=_from_matrix_bound,
            domain={"m": ROTATION_MATRICES},
            also={"m": (4, 4)},
        ),
        Row(
            qn.from_davenport,
            _gufuncs.from_davenport_extrinsic,
            twins.from_davenport,
            bound=_from_davenport_bound,
            domain={"axes": FRAMES},
            fixed={"order": "extrinsic"},
            sizes=(3, 1),
        ),
        Row(
            qn.to_davenport,
            _gufuncs.to_davenport_extrinsic,
            twins.to_davenport,
            bound=_to_davenport_bound("extrinsic"),
            domain={"axes": FRAMES},
            fixed={"order": "extrinsic"},
        ),
        Row(
            qn.from_euler,
            _gufuncs.from_davenport_intrinsic,
            twins.from_euler,
            bound=_from_davenport_bound,
            fixed={"seq": "ZYX"},
            constants={"axes": twins._basis_axes("ZYX", np.float32)},
            inputs=("axes", "angles"),
            dimensions={"n": 3},
        ),
        Row(
            qn.to_euler,
            _gufuncs.to_davenport_intrinsic,
            twins.to_euler,
            bound=_to_davenport_bound("intrinsic", "ZXZ"),
            fixed={"seq": "ZXZ"},
            constants={"axes": twins._basis_axes("ZXZ", np.float32)},
            inputs=("q", "axes"),
        ),
        Row(qn.from_xyzw, _gufuncs.from_xyzw, twins.from_xyzw, bound=None),
        Row(qn.to_xyzw, _gufuncs.to_xyzw, twins.to_xyzw, bound=None),
        # exp, log, power of general quaternions; modified Rodrigues parameters
        Row(qn.exp, _gufuncs.exp, twins.exp, bound=_exp_bound),
        Row(qn.log, _gufuncs.log, twins.log, bound=_log_bound),
        Row(qn.power, _gufuncs.power, twins.power, bound=_power_bound),
        Row(qn.from_mrp, _gufuncs.from_mrp, twins.from_mrp),
        Row(qn.to_mrp, _gufuncs.to_mrp, twins.to_mrp),
        # interpolation beyond slerp; kinematics
        Row(qn.nlerp, _gufuncs.nlerp, twins.nlerp, bound=_slerp_bound),
        Row(qn.squad, _gufuncs.squad, twins.squad, bound=_squad_bound),
        Row(
            qn.squad_control_points,
            _gufuncs.squad_control_points,
            twins.squad_control_points,
            bound=_squad_control_points_bound,
        ),
        Row(
            qn.integrate,
            _gufuncs.integrate_body,
            twins.integrate,
            bound=_integrate_bound,
            fixed={"frame": "body"},
        ),
        Row(
            qn.angular_velocity,
            _gufuncs.angular_velocity_body,
            twins.angular_velocity,
            bound=_angular_velocity_bound,
            fixed={"frame": "body"},
        ),
        *GEOMETRY_ROWS,
        *ESTIMATION_ROWS,
    ]
}
ROWS |= {
    row.name: row
    for row in [
        Row(
            qn.reduce,
            _gufuncs.reduce,
            twins.reduce,
            bound=_reduce_bound,
            fixed={"return_indices": False},
            sizes=(3, 1),  # an empty group is refused
        ),
    ]
}


# ---------------------------------------------------------------- dual: rigid motions


def _translation_size(dq: Array) -> Array:
    """‖d‖ / ‖r‖ (as a column), what the translation 2 vec(d r̄) / ‖r‖² and d / ‖r‖
    are rounded relative to; 1 where r is zero or not finite, so that the NaN
    pattern is checked there (an infinite size would let anything go)."""
    with np.errstate(all="ignore"):
        n = twins.norm(dq[..., :4])[..., None]
        usable = np.isfinite(n) & (n > 0)
        return np.where(usable, 4 * largest(dq[..., 4:]) / np.where(usable, n, 1), 1.0)


def _dual_mul_bound(args: Mapping[str, Array], results: Sequence[Array]) -> list[Any]:
    # The product's terms: a_r b_r in the real part, a_r b_d + a_d b_r in the dual part.
    a, b = args["a"], args["b"]

    def terms(p: Array, q: Array) -> Any:
        return _mul_bound({"p": p, "q": q}, results)[0]

    real = terms(a[..., :4], b[..., :4])
    dual = terms(a[..., :4], b[..., 4:]) + terms(a[..., 4:], b[..., :4])
    return [np.concatenate(np.broadcast_arrays(real, 2 * dual), axis=-1)]


def _dual_inv_bound(args: Mapping[str, Array], results: Sequence[Array]) -> list[Any]:
    # r⁻¹ to rounding of ‖r⁻¹‖, and the terms of r⁻¹ (d r⁻¹), times r⁻¹'s own error.
    dq = args["dq"]
    with np.errstate(all="ignore"):
        ri = np.abs(twins.inv(dq[..., :4]))
        inner = _mul_bound({"p": np.abs(dq[..., 4:]), "q": ri}, results)[0]
        dual = 4 * _mul_bound({"p": ri, "q": inner}, results)[0]
        real = np.broadcast_to(largest(ri), ri.shape)
    return [np.concatenate(np.broadcast_arrays(real, dual), axis=-1)]


def _dual_real_dual_bound(real: float) -> Bound:
    """``real`` for the (unit) real part, the translation's size for the dual part."""

    def bound(args: Mapping[str, Array], results: Sequence[Array]) -> list[Any]:
        size = _translation_size(args["dq"])
        shape = (*size.shape[:-1], 4)
        return [np.concatenate([np.full(shape, real), np.broadcast_to(size, shape)], axis=-1)]

    return bound


def _dual_to_rotation_translation_bound(
    args: Mapping[str, Array], results: Sequence[Array]
) -> list[Any]:
    return [np.full(results[0].shape, 2.0), 2 * _translation_size(args["dq"])]


def _dual_transform_bound(args: Mapping[str, Array], results: Sequence[Array]) -> list[Any]:
    # R p (three terms the size of p) plus t.
    return [3 * largest(args["points"]) + 2 * _translation_size(args["dq"])]


def _dual_to_homogeneous_bound(args: Mapping[str, Array], results: Sequence[Array]) -> list[Any]:
    # The rotation block to rounding of 1, the translation column to its size,
    # the last row exact.
    size = 2 * _translation_size(args["dq"])[..., 0]
    block = np.zeros((*size.shape, 4, 4))
    block[..., :3, :3] = 1
    block[..., :3, 3] = size[..., None]
    return [block.reshape(*size.shape, 16)]


def _dual_from_homogeneous_bound(args: Mapping[str, Array], results: Sequence[Array]) -> list[Any]:
    # The rotation as from_matrix's bound; the dual part ½ t r carries r's error
    # times |t|, and its own products' rounding.
    h = args["h"]
    rotation = _from_matrix_bound({"m": h}, results)[0]
    with np.errstate(all="ignore"):
        dual = (rotation + 2) * 2 * largest(h[..., :3, 3])
    shape = (*np.broadcast_shapes(rotation.shape, dual.shape)[:-1], 4)
    return [np.concatenate([np.broadcast_to(rotation, shape), np.broadcast_to(dual, shape)], -1)]


def _rigid_motions(a: Array, core: tuple[int, ...]) -> Array:
    """The homogeneous transform of the rotation of a[:4] and the translation a[4:]."""
    return twins.to_homogeneous(a[..., :4], a[..., 4:])


RIGID_MOTIONS = Domain((7,), _rigid_motions)

ROWS |= {
    row.name: row
    for row in [
        Row(
            qn.dual.from_rotation_translation,
            _gufuncs.dual_from_rotation_translation,
            twins.dual_from_rotation_translation,
        ),
        Row(
            qn.dual.to_rotation_translation,
            _gufuncs.dual_to_rotation_translation,
            twins.dual_to_rotation_translation,
            bound=_dual_to_rotation_translation_bound,
        ),
        Row(qn.dual.mul, _gufuncs.dual_mul, twins.dual_mul, bound=_dual_mul_bound),
        Row(qn.dual.conj, _gufuncs.dual_conj, twins.dual_conj, bound=None),
        Row(qn.dual.inv, _gufuncs.dual_inv, twins.dual_inv, bound=_dual_inv_bound),
        Row(
            qn.dual.normalize,
            _gufuncs.dual_normalize,
            twins.dual_normalize,
            bound=_dual_real_dual_bound(2.0),
        ),
        Row(
            qn.dual.transform,
            _gufuncs.dual_transform,
            twins.dual_transform,
            bound=_dual_transform_bound,
        ),
        Row(
            qn.dual.to_homogeneous,
            _gufuncs.dual_to_homogeneous,
            twins.dual_to_homogeneous,
            bound=_dual_to_homogeneous_bound,
        ),
        Row(
            qn.dual.from_homogeneous,
            _gufuncs.dual_from_homogeneous,
            twins.dual_from_homogeneous,
            bound=_dual_from_homogeneous_bound,
            domain={"h": RIGID_MOTIONS},
        ),
    ]
}


# ---------------------------------------------------------------- dual: blend and mean


def _dual_blend_bound(args: Mapping[str, Array], results: Sequence[Array]) -> list[Any]:
    # normalize(Σ c dq) with c = ±w, the motions as given: rounding of each term,
    # Σ |c| (‖r‖ + ‖d‖), over the length of the sum's real part, which
    # cancellation shrinks; the dual part also carries the real part's error
    # times its own size. Where a sign r₀ · rᵢ is within rounding of 0 (either
    # sign is right) anything goes.
    dqs, w = args["dqs"], args["weights"]
    shape = np.broadcast_shapes(dqs.shape[:-1], w.shape)
    dqs, w = np.broadcast_to(dqs, (*shape, 8)), np.broadcast_to(w, shape)
    with np.errstate(all="ignore"):
        r, d = dqs[..., :4], dqs[..., 4:]
        length = np.linalg.norm(r, axis=-1)
        w = w / np.max(np.where(np.isfinite(w), np.abs(w), 0), axis=-1, keepdims=True, initial=0)
        dot = np.einsum("...i,...ki->...k", r[..., 0, :], r)
        c = np.where(dot < 0, -w, w)
        real = np.linalg.norm(np.einsum("...k,...ki->...i", c, r), axis=-1)
        terms = np.sum(np.abs(c) * (length + np.linalg.norm(d, axis=-1)), axis=-1)
        condition = 4 + 4 * terms / real
        dual = largest(results[0][..., 4:])[..., 0]
        size = np.stack([condition, condition * (1 + dual)], axis=-1)
        undecided = np.any(np.abs(dot) < 1e-5 * length[..., :1] * length, axis=-1)[..., None]
        # Inputs so large that the weighted sum may overflow (the weights are
        # scaled to [1, 4)): where, depends on the dtype, which is not known
        # here; float32's limit covers both.
        limit = np.finfo(np.float32).max / (8 * max(shape[-1], 1))
        huge = (
            np.abs(np.nan_to_num(dqs, posinf=0, neginf=0)).max(axis=(-2, -1), initial=0) > limit
        )[..., None]
    size = np.nan_to_num(size, nan=np.inf, posinf=np.inf)
    return [np.repeat(np.where(undecided | huge, np.inf, size), 4, axis=-1)]


def _dual_mean_bound(args: Mapping[str, Array], results: Sequence[Array]) -> list[Any]:
    # The rotation as mean's; the dual part ½ t r carries the rotation's error
    # times |t| and the translations' rounding, the size of the largest one.
    dq, w = args["dq"], args.get("weights")
    rotation = _mean_bound({"q": dq[..., :4], **({} if w is None else {"weights": w})}, results)
    with np.errstate(all="ignore"):
        t = np.stack(twins._blend_translation(dq), axis=-1)
        size = np.max(np.where(np.isfinite(t), np.abs(t), 0), axis=(-2, -1), initial=0)
        # (hypot: nothing under- or overflows in the sizes themselves)
        near_overflow = size > np.finfo(np.float32).max / 64
    size = rotation[0] * (1 + 4 * size[..., None])
    # Translations that reach float32's overflow (the bound does not know the dtype)
    # may overflow in one order of the sums and not another: anything goes there.
    size = np.where(near_overflow[..., None], np.inf, np.nan_to_num(size, nan=np.inf))
    # An infinite translation (no NaN anywhere): which components of ½ (0, t) m
    # come out inf and which NaN (inf − inf) depends on the order of the sums.
    with np.errstate(invalid="ignore"):
        quiet = ~np.isnan(dq).any(axis=(-2, -1)) & ~np.isnan(np.ones(1) if w is None else w).any(
            axis=-1
        )
        infinite = ~np.isfinite(t).all(axis=(-2, -1)) & quiet
    size = np.where(infinite[..., None], np.inf, size)
    parts = np.broadcast_arrays(rotation[0], size)
    return [np.concatenate([np.repeat(p, 4, axis=-1) for p in parts], axis=-1)]


ROWS |= {
    row.name: row
    for row in [
        Row(
            qn.dual.blend,
            _gufuncs.dual_blend,
            twins.dual_blend,
            bound=_dual_blend_bound,
            sizes=(3, 1),  # no motions (k = 0) are refused
        ),
        Row(
            qn.dual.mean,
            _gufuncs.dual_mean,
            twins.dual_mean,
            bound=_dual_mean_bound,
            domain={"weights": WEIGHTS},
            fixed={"axis": -1},
            sizes=(3, 1),
            accepts={"dq": (8,), "weights": ()},
            refuses=_negative_weights,
        ),
    ]
}


# ---------------------------------------------------------------- dual: screws, exponential coordinates


def _anything_where_not_finite(size: Any, *vectors: Array, scalars: Sequence[Array] = ()) -> Any:
    """``size``, infinite (anything goes) for items with a non-finite operand component
    (``vectors`` with a core axis, ``scalars`` of core shape ()): which components then
    come out NaN depends on the order of the arithmetic."""
    bad = np.zeros(np.shape(size)[:-1], dtype=bool)
    for v in vectors:
        bad = bad | ~np.isfinite(v).all(axis=-1)
    for a in scalars:
        bad = bad | ~np.isfinite(a)
    return np.where(bad[..., None], np.inf, size)


def _anything_where_the_twin_is_not_finite(sizes: list[Any], results: Sequence[Array]) -> list[Any]:
    """``sizes``, infinite for items where a result of the twin is not finite although
    the operands are: their magnitudes (near the overflow and underflow limits)
    overflow an intermediate of one order of the arithmetic and not of another."""
    bad = np.zeros(np.shape(results[0])[:-1], dtype=bool)
    for r in results:
        bad = bad | ~np.isfinite(r).all(axis=-1)
    return [np.where(bad[..., None], np.inf, s) for s in sizes]


def _motion_translation(dq: Array) -> Array:
    """The size of the translation t = 2 vec(d r̄) / ‖r‖² as rounding sees it: ‖t‖ and
    ‖d‖ / ‖r‖ (t's rounding; d along r gives t = 0 of rounded terms), as a column;
    infinite where d's components reach float32's overflow range or r is below
    float32's normal range, where the products of vec(d r̄) or the rescaled
    reciprocal of ‖r‖² may overflow in one order of the arithmetic and not in another."""
    with np.errstate(all="ignore"):
        r, d = dq[..., :4], dq[..., 4:]
        t = largest(twins._twist_motion(dq)[1])
        size = t + 4 * largest(d) / largest(r)
        extreme = (largest(d) > 1e36) | (largest(r) < 1e-36)
        return np.where(extreme, np.inf, size)


def _to_exp_coords_bound(args: Mapping[str, Array], results: Sequence[Array]) -> list[Any]:
    # φ as to_rotvec's (relative to its largest component); ρ = V⁻¹ t, three terms
    # of the size of t (‖V⁻¹‖ ≤ 1 + π/2 + 1), t itself from d and r to rounding.
    dq = args["dq"]
    t = _motion_translation(dq)
    rotvec = largest(results[0][..., :3])
    size = np.concatenate(np.broadcast_arrays(*[rotvec] * 3, *[16 * t] * 3), axis=-1)
    return _anything_where_the_twin_is_not_finite([_anything_where_not_finite(size, dq)], results)


def _from_exp_coords_bound(args: Mapping[str, Array], results: Sequence[Array]) -> list[Any]:
    # r as from_rotvec's; t = V ρ: three terms of ‖ρ‖ whose coefficients carry the
    # rounding of θ (θ ε), and d = t r / 2 of it.
    xi = args["xi"]
    with np.errstate(all="ignore"):
        theta = np.linalg.norm(xi[..., :3], axis=-1, keepdims=True)
        r = 1 + 2 * theta
        d = 8 * (1 + theta) ** 2 * largest(xi[..., 3:])
        size = np.concatenate(np.broadcast_arrays(*[r] * 4, *[d] * 4), axis=-1)
        size = np.where(theta > 1e4, np.inf, size)  # (θ − sin θ)/θ³ of huge θ: rounding's
    return [_anything_where_not_finite(size, xi)]


def _to_screw_bound(args: Mapping[str, Array], results: Sequence[Array]) -> list[Any]:
    # The axis and angle as to_axis_angle's; the pitch t·l to rounding of ‖t‖; the
    # moment to rounding of ‖t‖ (1 + |cot(θ/2)|), cot(θ/2) known to its relative rounding.
    dq = args["dq"]
    t = _motion_translation(dq)
    with np.errstate(all="ignore"):
        half = results[1] / 2
        cot = np.abs(np.cos(half) / np.sin(half))
        cot = np.where(results[1] == 0, 0.0, cot)
    sizes = [
        np.full_like(t, 2.0),
        np.abs(results[1]),
        4 * t,
        # (and where t is subnormal its absolute rounding, float32's the larger, times cot)
        np.broadcast_to((4 * t + 2e-37) * (1 + cot), results[3].shape),
    ]
    return _anything_where_the_twin_is_not_finite(
        [_anything_where_not_finite(s, dq) for s in sizes], results
    )


def _from_screw_bound(args: Mapping[str, Array], results: Sequence[Array]) -> list[Any]:
    # r of sin and cos of angle/2 (its rounding: |angle| ε); d: the moment's
    # perpendicular part and the pitch, turned by R.
    axis, angle, pitch, moment = (args[n] for n in ("axis", "angle", "pitch", "moment"))
    a = np.abs(angle)[..., None]
    r = 2 + a
    d = 8 * (1 + a) * (np.abs(pitch)[..., None] + largest(moment))
    size = np.concatenate(np.broadcast_arrays(*[r] * 4, *[d] * 4), axis=-1)
    return [_anything_where_not_finite(size, axis, moment, scalars=(angle, pitch))]


def _sclerp_bound(args: Mapping[str, Array], results: Sequence[Array]) -> list[Any]:
    # t log(a⁻¹ b) has the rounding of the relative motion times |t|, and the step's
    # rotation and translation are taken back through a: (1 + |t|)² of the
    # translations' size. A half-turn apart (relative w within rounding of 0) the
    # shorter path is not determined: anything goes there.
    a, b, t = args["a"], args["b"], args["t"]
    with np.errstate(all="ignore"):
        ra, _ = twins._twist_motion(a)
        rb, _ = twins._twist_motion(b)
        w = np.abs(np.sum(ra * rb, axis=-1))[..., None]
        k = (1 + np.abs(t)[..., None]) ** 2
        size = 8 * k * (1 + _motion_translation(a) + _motion_translation(b))
        size = np.where(w < 1e-3, np.inf, size)
        size = np.broadcast_to(size, (*size.shape[:-1], 8))
    size = _anything_where_not_finite(size, a, b, scalars=(t,))
    return _anything_where_the_twin_is_not_finite([size], results)


ROWS |= {
    row.name: row
    for row in [
        Row(
            qn.dual.to_exp_coords,
            _gufuncs.dual_to_exp_coords,
            twins.dual_to_exp_coords,
            bound=_to_exp_coords_bound,
        ),
        Row(
            qn.dual.from_exp_coords,
            _gufuncs.dual_from_exp_coords,
            twins.dual_from_exp_coords,
            bound=_from_exp_coords_bound,
        ),
        Row(qn.dual.to_screw, _gufuncs.dual_to_screw, twins.dual_to_screw, bound=_to_screw_bound),
        Row(
            qn.dual.from_screw,
            _gufuncs.dual_from_screw,
            twins.dual_from_screw,
            bound=_from_screw_bound,
        ),
        Row(qn.dual.sclerp, _gufuncs.dual_sclerp, twins.dual_sclerp, bound=_sclerp_bound),
    ]
}


NAMES = sorted(ROWS)
# A row of each gufunc: one whose operands are its inputs where there is one (not
# one that makes some of them itself).
BY_GUFUNC = {row.gufunc: row for row in ROWS.values() if row.constants}
BY_GUFUNC |= {row.gufunc: row for row in ROWS.values() if not row.constants}


# Public functions that are constructors, not element-wise gufuncs (they take a
# shape, not operands): no row; tests/test_rotation.py tests them on their own.
NOT_ELEMENTWISE = frozenset({"random", "identity", "rotation_group"})


def public_functions() -> set[str]:
    """The public functions' names, those of ``quaternio.dual`` as ``dual.mul``."""
    return (set(qn.__all__) - NOT_FUNCTIONS - NOT_ELEMENTWISE) | {
        f"dual.{name}" for name in qn.dual.__all__
    }


def public(name: str) -> Any:
    """The public object of a name of ``public_functions()``: ``dual.mul`` is ``qn.dual.mul``."""
    namespace, _, name = name.rpartition(".")
    return getattr(getattr(qn, namespace) if namespace else qn, name)


# ---------------------------------------------------------------- the single-item path


def single_path(ufunc: np.ufunc, values: Any) -> Any:
    """The gufunc's single-item fast path (``_gufuncs.single[ufunc]``) on these input values.

    The path takes the call's ``(name, value)`` pairs, as ``_validation.call``
    receives them; every test calls it through here.
    """
    return _gufuncs.single[ufunc](_as_pairs(ufunc, values))


def _as_pairs(ufunc: np.ufunc, values: Any) -> Any:
    """A tuple of values as the path's ``(name, value)`` pairs; anything else as
    it is, to see it refused."""
    if not isinstance(values, tuple):
        return values
    names = [*BY_GUFUNC[ufunc].input_names, *["extra"] * len(values)]
    return tuple(zip(names, values, strict=False))


# ---------------------------------------------------------------- results and operands


def as_tuple(result: Any) -> tuple[Any, ...]:
    """The results of one call, as a tuple (one item for single-result functions)."""
    return result if isinstance(result, tuple) else (result,)


class Sub(np.ndarray):
    """A user's subclass of ndarray that adds nothing."""


# A scalar of every kind: an operand of core shape () takes each; any other operand
# refuses each with a ValueError naming it.
SCALARS: dict[str, Any] = {
    "np.float64": np.float64(0.375),
    "np.float32": np.float32(0.375),
    "np.int64": np.int64(3),
    "0-d array": np.array(0.375),
    "float": 0.375,
    "int": 3,
}


def bad_operands(row: Row, operand: str, value: Array) -> Iterator[tuple[str, Any, type, str]]:
    """``(label, bad value, exception type, message pattern)`` for the slot ``operand``.

    ``value`` is a valid value for it (one item); each bad value is to be passed
    in its place, the other operands valid.
    """
    core = row.accepts.get(operand, dict(row.form)[operand])
    must = rf"^{operand} must"
    if core and isinstance(core[-1], int):
        wrong = np.ones((2, *value.shape[:-1], core[-1] + 1))
        shapes, shape = re.escape(row.accepted_shapes(operand)), re.escape(str(wrong.shape))
        pattern = rf"{must} have shape {shapes}; got shape {shape}$"
        yield "wrong last axis", wrong, ValueError, pattern
    if core:
        for label, scalar in SCALARS.items():
            pattern = rf"{must} have shape .*; got shape \(\)$"
            yield label, scalar, ValueError, pattern
    else:
        pattern = rf"^{operand} is an integer too large for float64 \(about 332 digits\)$"
        yield "huge int", 2**1100, ValueError, pattern
    if operand not in row.optional:  # None leaves an optional operand out
        yield "None", None, TypeError, rf"{must} be array_like of real numbers; got None$"
    ragged = [np.zeros(value.shape).tolist(), [0.0]]
    yield "ragged", ragged, ValueError, rf"{must} be array_like of real numbers; could not convert"
    real = rf"{must} hold real numbers \(bool, int or float\); got"
    yield "complex", value.astype(complex), TypeError, rf"{real} complex numbers$"
    for dtype, text in [
        (object, "object"),
        (str, r"<U\d+"),
        ("S1", r"\|S1"),
        ("datetime64[s]", r"datetime64\[s\]"),
        ("timedelta64[s]", r"timedelta64\[s\]"),
    ]:
        wrong = np.zeros(value.shape, dtype=dtype)
        yield f"dtype {text}", wrong, TypeError, rf"{real} dtype {text}$"


def bad_outs(row: Row, batch: tuple[int, ...]) -> Iterator[tuple[str, Any, type, str]]:
    """``(label, bad out=, exception type, message pattern)`` for a call of result batch ``batch``.

    For a function with several results, ``out`` is a tuple of one array per
    result: what is not such a tuple, and each bad array in each place (the others
    good), named ``out[k]``.
    """
    if not row.accepts_out:
        pattern = rf"^{row.function.__name__}\(\) got an unexpected keyword argument 'out'$"
        yield "no out=", np.empty((*batch, 4)), TypeError, pattern
        return
    sizes = {n: SIZE for n in row.dimension_names}
    shapes = [(*batch, *concrete(core, sizes)) for core in row.result_cores]
    dtypes = row.result_dtypes(np.float64)
    if len(shapes) == 1:
        yield from _bad_out(shapes[0], len(batch), dtypes[0], "out")
        return
    count = len(shapes)
    good = [np.empty(shape, dtype=dtype) for shape, dtype in zip(shapes, dtypes, strict=True)]
    tuple_of = rf"^out must be a tuple of {count} arrays, one for each result; got"
    yield "out one array", good[0], TypeError, rf"{tuple_of} ndarray$"
    yield "out list", list(good), TypeError, rf"{tuple_of} list$"
    yield "out too short", tuple(good[:-1]), ValueError, rf"{tuple_of} a tuple of {count - 1}$"
    yield "out too long", (*good, good[0]), ValueError, rf"{tuple_of} a tuple of {count + 1}$"
    for k, (shape, dtype) in enumerate(zip(shapes, dtypes, strict=True)):
        for label, bad, error, pattern in _bad_out(shape, len(batch), dtype, f"out[{k}]"):
            outs = [np.empty(s, dtype=d) for s, d in zip(shapes, dtypes, strict=True)]
            outs[k] = bad
            yield label, tuple(outs), error, pattern


def _bad_out(
    shape: tuple[int, ...], batch_ndim: int, dtype: np.dtype[Any], name: str
) -> Iterator[tuple[str, Any, type, str]]:
    """Bad arrays (and non-arrays) for one result of shape ``shape``, called ``name``."""
    escaped = re.escape(name)
    for other in (np.zeros(shape).tolist(), 0.0, qn.Quaternion(np.zeros(4))):
        kind = type(other).__name__
        yield (
            f"{name} {kind}",
            other,
            TypeError,
            rf"^{escaped} must be a numpy.ndarray; got {kind}$",
        )
    wanted = "float32 or float64" if dtype.kind == "f" else str(dtype)
    wrong_dtypes = (
        np.int64,
        np.float16,
        np.complex128,
        np.bool_ if dtype.kind == "f" else np.float64,
    )
    for wrong in wrong_dtypes:
        text = np.dtype(wrong).name
        pattern = rf"^{escaped} must have dtype {wanted}; got {text}$"
        yield f"{name} {text}", np.empty(shape, dtype=wrong), TypeError, pattern
    if dtype.kind == "f":
        swapped = np.empty(shape, dtype=np.dtype(np.float64).newbyteorder())
        pattern = (
            rf"^{escaped} must have dtype float32 or float64 in native byte order; got [<>]f8$"
        )
        yield f"{name} byte-swapped", swapped, TypeError, pattern
    wrong_shapes = [shape[batch_ndim:], (*shape, 1)]
    if shape:
        wrong_shapes.append((*shape[:-1], shape[-1] + 1))
    for wrong_shape in wrong_shapes:
        text = rf"^{escaped} must have shape {re.escape(str(shape))}; got shape {re.escape(str(wrong_shape))}$"
        yield f"{name} shape {wrong_shape}", np.empty(wrong_shape, dtype=dtype), ValueError, text
    read_only = np.zeros(shape, dtype=dtype)
    read_only.flags.writeable = False
    yield f"{name} read-only", read_only, ValueError, rf"^{escaped} is read-only$"
    broadcast = np.broadcast_to(np.zeros(shape[batch_ndim:], dtype=dtype), shape)
    yield f"{name} broadcast", broadcast, ValueError, rf"^{escaped} is read-only$"
