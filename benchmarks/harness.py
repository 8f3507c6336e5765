"""Timing and checking for any op and any peer, and the tables that show them.

The harness knows neither the ops (``ops/``) nor the peers (``peers.py``): it is
given :class:`Op` and :class:`Peer` declarations and inputs that carry each op's
arguments as attributes.

How it measures:

* **Agreement first.** Each peer call is run once, untimed, and its result compared
  with quaternio's (quaternions up to q/−q, converted to scalar-first): a cell that
  disagrees is reported and not timed, and the command exits with status 1.
* **Round-robin.** Within an operation every cell, the floor included, runs once per
  round, the first of the round rotating, so machine drift hits all alike; each cell
  gets one untimed warm-up call first (which also JIT-compiles quaternionic's numba
  code) and the table reports the median of ``--repeat`` rounds. The garbage
  collector is paused while timing; a result is freed outside the timed region.
* **The floor** of a throughput row is what the op must stream through memory: N ×
  (values read + values written per item) × the dtype's size. It is timed, in the
  same round-robin, as ``np.add(a, b, out=c)`` on three arrays whose total size is
  those bytes (two thirds read, one third written, as in a typical op), so × floor is
  time ÷ that time and the bandwidth shown is bytes ÷ that time. A library needs
  time for arithmetic too; on large N a well-vectorized op comes within a small
  factor of the floor.
* **× quaternio** is a row's time ÷ quaternio's time for the same op and dtype: above
  1, quaternio is that many times faster.
* **Latency** rows are per-call times in ``timeit`` loops, with ``math.hypot(1.0, 2.0)``
  as the floor; the harness's own call overhead is timed in the same rounds and
  taken off every row.
"""

from __future__ import annotations

import contextlib
import functools
import gc
import importlib
import math
import statistics
import time
import timeit
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field, replace
from types import SimpleNamespace
from typing import Any, Protocol

import numpy as np
import numpy.typing as npt

Array = npt.NDArray[np.floating[Any]]


def optional(name: str) -> Any:
    """The module ``name``, or None where it is not installed: every peer is optional."""
    try:
        return importlib.import_module(name)
    except ImportError:
        return None


threadpoolctl = optional("threadpoolctl")

# Agreement required with quaternio, unless an op says otherwise: the inputs are
# unit-sized, so float64 libraries agree to ~1e-15. float32 leaves ~1e-7; peers
# given float32 compute in float64.
TOLERANCE: Mapping[np.dtype[Any], tuple[float, float]] = {
    np.dtype(np.float64): (1e-9, 1e-12),
    np.dtype(np.float32): (1e-4, 1e-5),
}


# ---------------------------------------------------------------- declarations


class Inputs(Protocol):
    """The inputs of one dtype: each op's arguments are attributes, by the names in
    :attr:`Op.args`; ``n`` is the number of items (1 for single-item inputs)."""

    @property
    def n(self) -> int: ...

    @property
    def dtype(self) -> np.dtype[Any]: ...


@dataclass(frozen=True)
class Op:
    """One operation: quaternio's public function, its inputs, the bytes it moves."""

    name: str
    # the public quaternio function timed, with out=; a functools.partial of one
    # where it takes arguments that are not inputs (to_euler's seq)
    function: Callable[..., Any]
    args: tuple[str, ...]  # its arguments, as attributes of the inputs
    reads: int  # values read per item (an operand broadcast to all items counts 0)
    writes: int  # values written per item
    quaternion_result: bool  # compared up to sign, after the peer's as_wxyz
    latency: bool = False  # also in the single-item latency table
    # (rtol, atol) by dtype for the agreement check
    tolerance: Mapping[np.dtype[Any], tuple[float, float]] = field(
        default_factory=lambda: TOLERANCE
    )
    takes_out: bool = True  # False: the function allocates its result (random)
    same_values: bool = True  # False: random draws, compared with quaternio's by shape only
    # How quaternio's call reads where it is not a call of one function on the
    # arguments (a class built and called, a tuple result taken apart).
    text: str = ""


@dataclass(frozen=True)
class Call:
    """A peer's way of doing an op, as a function of its held inputs."""

    label: str  # the call as its user writes it
    fn: Callable[[Any], Any]
    slow: bool = False  # orders of magnitude slower: timed only with --slow (or --quick)


@dataclass(frozen=True)
class Peer:
    """A library timed next to quaternio: how it holds the inputs (built untimed), reads
    back a quaternion result, and does each op it has."""

    name: str
    distribution: str  # the package name, for its version
    module: Any  # None where it is not installed
    hold: Callable[[Any], Any]  # the inputs -> the same inputs in its own types
    as_wxyz: Callable[[Any], Array]  # one of its quaternion results -> (..., 4) scalar first
    calls: Mapping[str, tuple[Call, ...]]  # op name -> its calls of that op
    lacks: Mapping[str, str] = field(default_factory=dict)  # op name -> why it has no call

    @property
    def available(self) -> bool:
        return self.module is not None


# ---------------------------------------------------------------- cells and rows


@dataclass(frozen=True)
class Cell:
    """One timed call: a library's way of doing an op, ready to run."""

    library: str
    label: str
    thunk: Callable[[], Any]
    note: str = ""


@dataclass(frozen=True)
class Row:
    """One line of a table. ``seconds`` is None for a cell that was not timed."""

    op: str
    dtype: str
    library: str
    call: str
    seconds: float | None  # median time of one call
    items: int
    floor: float | None = None  # the op's floor (throughput) or math.hypot (latency)
    reference: float | None = None  # quaternio's median for the same op and dtype
    note: str = ""  # why a cell is "—", or what differs about it
    problem: str = ""  # how its result disagrees with quaternio's: not timed


def reference_result(op: Op, data: Inputs) -> Array:
    """quaternio's result, allocating: what every peer's result is compared with."""
    result: Array = op.function(*(getattr(data, name) for name in op.args))
    return result


def quaternio_cell(op: Op, data: Inputs, out: Array | None) -> Cell:
    """quaternio's call of ``op``, going through a lambda as the peers' calls do."""
    out = out if op.takes_out else None
    keywords = {} if out is None else {"out": out}
    held = SimpleNamespace(args=tuple(getattr(data, name) for name in op.args), keywords=keywords)
    function = op.function
    return Cell(
        "quaternio",
        call_text(op, out),
        functools.partial(lambda h: function(*h.args, **h.keywords), held),
    )


def call_text(op: Op, out: Array | None) -> str:
    """How quaternio's call reads: ``qn.to_euler(q, seq='ZYX', out=)``."""
    if op.text:
        return op.text
    function: Callable[..., Any] = op.function
    fixed: tuple[Any, ...] = ()
    named: Mapping[str, Any] = {}
    if isinstance(op.function, functools.partial):
        function, fixed, named = op.function.func, op.function.args, op.function.keywords
    arguments = [*map(repr, fixed), *op.args, *(f"{k}={v!r}" for k, v in named.items())]
    # quaternio.dual's functions are spelled as their users call them: qn.dual.mul.
    namespace = "dual." if function.__module__ == "quaternio.dual" else ""
    return f"qn.{namespace}{function.__name__}({', '.join(arguments)}{', out=' if out is not None else ''})"


def disagreement(op: Op, peer: Peer, result: Any, reference: Array) -> tuple[str, str]:
    """``(problem, note)``: how ``result`` differs from quaternio's (empty: it agrees)."""
    theirs = peer.as_wxyz(result) if op.quaternion_result else np.asarray(result)
    note = "" if theirs.dtype == reference.dtype else f"{theirs.dtype} result"
    ours = np.asarray(reference, dtype=np.float64)
    theirs = np.asarray(theirs, dtype=np.float64)
    if theirs.shape != ours.shape:
        return f"result shape {theirs.shape}, quaternio's {ours.shape}", note
    if not op.same_values:
        return "", note
    if op.quaternion_result:  # q and −q are one rotation: flip theirs into our hemisphere
        theirs = np.where(np.sum(ours * theirs, axis=-1, keepdims=True) < 0, -theirs, theirs)
    rtol, atol = op.tolerance[reference.dtype]
    if not np.allclose(ours, theirs, rtol=rtol, atol=atol):
        worst = float(np.nanmax(np.abs(ours - theirs)))
        return f"disagrees with quaternio: max |difference| {worst:.2g}", note
    return "", note


def hold_all(peers: Iterable[Peer], data: Inputs) -> dict[str, Any]:
    """Every installed peer's own form of ``data``: built before any timing."""
    return {peer.name: peer.hold(data) for peer in peers if peer.available}


def peer_entries(
    op: Op,
    peers: Iterable[Peer],
    held: Mapping[str, Any],
    reference: Array,
    row: Callable[..., Row],
    slow: bool,
) -> list[Cell | Row]:
    """Each installed peer's calls of ``op``, in ``peers`` order: a cell to time where
    its result agrees with ``reference``, otherwise a row saying why it is not timed."""
    entries: list[Cell | Row] = []
    for peer in peers:
        if not peer.available:
            continue
        calls = peer.calls.get(op.name, ())
        if not calls:
            entries.append(row(peer.name, "—", None, note=peer.lacks.get(op.name, "no call")))
        for call in calls:
            if call.slow and not slow:
                entries.append(row(peer.name, call.label, None, note="slow: --slow times it"))
                continue
            thunk = functools.partial(call.fn, held[peer.name])
            problem, note = disagreement(op, peer, thunk(), reference)
            if problem:
                entries.append(row(peer.name, call.label, None, note=note, problem=problem))
            else:
                entries.append(Cell(peer.name, call.label, thunk, note))
    return entries


# ---------------------------------------------------------------- timing


@contextlib.contextmanager
def _gc_paused() -> Iterator[None]:
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was_enabled:
            gc.enable()


def single_threaded() -> contextlib.AbstractContextManager[Any]:
    """BLAS and OpenMP pools limited to one thread (threadpoolctl), where it is installed."""
    if threadpoolctl is None:
        return contextlib.nullcontext()
    limits: contextlib.AbstractContextManager[Any] = threadpoolctl.threadpool_limits(limits=1)
    return limits


def round_robin(
    samplers: Sequence[Callable[[], float]], repeat: int, warm_up: bool = True
) -> list[float]:
    """The median of ``repeat`` samples of each sampler, taking turns round by round."""
    if warm_up:
        for sample in samplers:
            sample()
    samples: list[list[float]] = [[] for _ in samplers]
    with _gc_paused():
        for r in range(repeat):
            for k in range(len(samplers)):
                i = (r + k) % len(samplers)  # who goes first rotates
                samples[i].append(samplers[i]())
    return [statistics.median(s) for s in samples]


def time_once(thunk: Callable[[], Any]) -> float:
    """The time of one call of ``thunk``; its result is freed outside the timed region."""
    start = time.perf_counter()
    result = thunk()
    elapsed = time.perf_counter() - start
    del result  # freed outside the timed region
    return elapsed


def once(thunk: Callable[[], Any]) -> Callable[[], float]:
    """A sampler of the time of one call of ``thunk``."""
    return functools.partial(time_once, thunk)


def per_call(thunk: Callable[[], Any], target_s: float) -> Callable[[], float]:
    """A sampler of the time per call of ``thunk``, in timeit loops of about ``target_s``."""
    timer = timeit.Timer(thunk)
    number = 1
    while (elapsed := timer.timeit(number)) < target_s / 10:
        number *= 10
    number = max(1, round(number * target_s / elapsed))
    return lambda: timer.timeit(number) / number


def measure(
    floor: Cell,
    entries: Sequence[Cell | Row],
    sampler: Callable[[Callable[[], Any]], Callable[[], float]],
    repeat: int,
    row: Callable[..., Row],
    warm_up: bool = True,
) -> list[Row]:
    """Time the floor and the cells among ``entries`` round-robin; quaternio's comes first."""
    cells = [e for e in entries if isinstance(e, Cell)]
    floor_s, *medians = round_robin([sampler(c.thunk) for c in (floor, *cells)], repeat, warm_up)
    timed = iter(medians)
    rows = [row(floor.library, floor.label, floor_s, floor=floor_s, note=floor.note)]
    for entry in entries:
        if isinstance(entry, Row):
            rows.append(entry)
        else:
            seconds = next(timed)
            rows.append(
                row(
                    entry.library,
                    entry.label,
                    seconds,
                    floor=floor_s,
                    reference=medians[0],
                    note=entry.note,
                )
            )
    return rows


def throughput(
    op: Op,
    data: Inputs,
    peers: Sequence[Peer],
    held: Mapping[str, Any],
    repeat: int,
    slow: bool,
) -> list[Row]:
    """The rows of ``op`` on ``data``: its floor, quaternio, then each peer's calls."""
    n, dtype = data.n, data.dtype
    row = functools.partial(Row, op.name, dtype.name, items=n)
    reference = reference_result(op, data)
    entries = [
        quaternio_cell(op, data, np.empty_like(reference)),
        *peer_entries(op, peers, held, reference, row, slow),
    ]
    # The floor: np.add streaming the op's bytes (see the module docstring).
    size = -(-n * (op.reads + op.writes) // 3)
    a, b, c = (np.ones(size, dtype=dtype) for _ in range(3))
    floor = Cell("floor", "np.add(a, b, out=c)", lambda: np.add(a, b, out=c))
    rows = measure(floor, entries, once, repeat, row)
    bandwidth = 3 * size * dtype.itemsize / rows[0].seconds if rows[0].seconds else math.inf
    rows[0] = replace(rows[0], note=f"{bandwidth / 1e9:.1f} GB/s")
    return rows


def latency(
    op: Op,
    single: Inputs,
    peers: Sequence[Peer],
    held: Mapping[str, Any],
    repeat: int,
    target_s: float,
) -> list[Row]:
    """Per-call times of ``op`` on one item, with math.hypot through the same harness."""
    row = functools.partial(Row, op.name, single.dtype.name, items=1)
    reference = reference_result(op, single)
    entries = [
        quaternio_cell(op, single, None),
        *peer_entries(op, peers, held, reference, row, True),
    ]
    # Called as every cell is (a partial of a lambda), so it carries the same overhead.
    hypot = functools.partial(lambda _: math.hypot(1.0, 2.0), None)
    floor = Cell("floor", "math.hypot(1.0, 2.0)", hypot)
    # That overhead, timed in the same rounds and then taken off every row, so that
    # the times are those of the calls themselves.
    empty = Cell("harness", "", functools.partial(lambda _: None, None))
    sampler = functools.partial(per_call, target_s=target_s)
    rows = measure(floor, [*entries, empty], sampler, repeat, row, warm_up=False)
    overhead = rows.pop().seconds or 0.0
    return [_net_of(r, overhead) for r in rows]


def _net_of(r: Row, overhead: float) -> Row:
    """``r`` with the harness's own call overhead taken off its times."""

    def net(seconds: float | None) -> float | None:
        return None if seconds is None else max(seconds - overhead, 0.0)

    note = f"net of {overhead * 1e9:.0f} ns of harness overhead" if r.library == "floor" else r.note
    return replace(
        r, seconds=net(r.seconds), floor=net(r.floor), reference=net(r.reference), note=note
    )


# ---------------------------------------------------------------- tables

# A table column: its header, whether it is right-aligned (numbers), and its text.
Column = tuple[str, bool, Callable[[Row], str]]


def _ratio(value: float | None, base: float | None) -> str:
    return "—" if value is None or not base else f"{value / base:.2f}"


def _time(scale: float, digits: int) -> Callable[[Row], str]:
    return lambda r: "—" if r.seconds is None else f"{r.seconds * scale:.{digits}f}"


def _note(r: Row) -> str:
    return "; ".join(text for text in (r.problem, r.note) if text)


THROUGHPUT_COLUMNS: tuple[Column, ...] = (
    ("op", False, lambda r: r.op),
    ("dtype", False, lambda r: r.dtype),
    ("library", False, lambda r: r.library),
    ("call", False, lambda r: r.call),
    ("median ms", True, _time(1e3, 3)),
    ("M items/s", True, lambda r: "—" if not r.seconds else f"{r.items / r.seconds / 1e6:.3g}"),
    ("× floor", True, lambda r: _ratio(r.seconds, r.floor)),
    ("× quaternio", True, lambda r: _ratio(r.seconds, r.reference)),
    ("note", False, _note),
)
LATENCY_COLUMNS: tuple[Column, ...] = (
    ("op", False, lambda r: r.op),
    ("library", False, lambda r: r.library),
    ("call", False, lambda r: r.call),
    ("median ns", True, _time(1e9, 0)),
    ("× hypot", True, lambda r: _ratio(r.seconds, r.floor)),
    ("× quaternio", True, lambda r: _ratio(r.seconds, r.reference)),
    ("note", False, _note),
)


def render(columns: Sequence[Column], rows: Sequence[Row], markdown: bool) -> list[str]:
    """``rows`` as lines of text: aligned columns, or a Markdown table."""
    headers = [header for header, _, _ in columns]
    right = [is_right for _, is_right, _ in columns]
    cells = [[text(r) for _, _, text in columns] for r in rows]
    if markdown:
        rule = "|" + "|".join("---:" if r else "---" for r in right) + "|"
        return [
            "| " + " | ".join(headers) + " |",
            rule,
            *("| " + " | ".join(c) + " |" for c in cells),
        ]
    widths = [max(len(line[i]) for line in (headers, *cells)) for i in range(len(columns))]

    def line(texts: Sequence[str]) -> str:
        padded = (
            text.rjust(width) if is_right else text.ljust(width)
            for text, width, is_right in zip(texts, widths, right, strict=True)
        )
        return "  ".join(padded).rstrip()

    return [line(headers), "  ".join("-" * w for w in widths), *(line(c) for c in cells)]


class Report:
    """Prints the run: headings, bulleted lines and tables, as text or as Markdown."""

    def __init__(self, markdown: bool) -> None:
        self.markdown = markdown

    def heading(self, text: str) -> None:
        print()
        print(f"## {text}" if self.markdown else text)
        print()

    def lines(self, lines: Iterable[str]) -> None:
        """Each line, as a list item in Markdown."""
        for line in lines:
            print(f"- {line}" if self.markdown else line)

    def table(self, columns: Sequence[Column], rows: Sequence[Row]) -> None:
        print("\n".join(render(columns, rows, self.markdown)))
