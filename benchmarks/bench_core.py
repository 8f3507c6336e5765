"""Benchmark quaternio's core operations against SciPy's ``Rotation``.

Measures, on N float64 items (default 10**6; fixed-seed random unit quaternions,
unit axes, random vectors), the wall time of one batched call of each of:

    mul              quaternio.mul(p, q)              vs  r1 * r2
    rotate           quaternio.rotate(q, v)           vs  r.apply(v)
    to_matrix        quaternio.to_matrix(q)           vs  r.as_matrix()
    from_matrix      quaternio.from_matrix(m)         vs  Rotation.from_matrix(m)
                                                          (and assume_valid=True, if supported)
    from_axis_angle  quaternio.from_axis_angle(a, t)  vs  Rotation.from_rotvec(a * t[:, None])

Both sides allocate their result; Rotation objects that are inputs are built
outside the timed region. Every pair is first checked to give the same numbers
(quaternions up to sign); a mismatch exits with status 1 and no timings. Then
each operation gets one warm-up call per library and ``--repeat`` timed calls
(time.perf_counter), the libraries taking turns round-robin, and the table
reports medians and the ratio scipy/quaternio (above 1: quaternio is faster).

Run from the repository root::

    python benchmarks/bench_core.py                # N = 10**6, 7 repeats
    python benchmarks/bench_core.py --n 100000 --repeat 11
    python benchmarks/bench_core.py --quick        # smoke run: N = 10_000, 3 repeats
"""

from __future__ import annotations

import argparse
import gc
import importlib
import inspect
import os
import platform
import statistics
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt
import scipy  # type: ignore[import-untyped]
from scipy.spatial.transform import Rotation  # type: ignore[import-untyped]

import quaternio as qn

Array = npt.NDArray[np.floating[Any]]

SEED = 20240601
DEFAULT_N = 10**6
DEFAULT_REPEAT = 7
QUICK_N = 10_000
QUICK_REPEAT = 3

# Agreement required between the two libraries: the data are unit-sized, so both
# should agree to ~1e-15; this leaves room for rounding, not for a wrong formula.
RTOL = 1e-9
ATOL = 1e-12


@dataclass(frozen=True)
class Peer:
    """One SciPy call to time against the quaternio call of its benchmark."""

    label: str  # the row's name in the table
    call: Callable[[], Any]


@dataclass(frozen=True)
class Benchmark:
    """A quaternio call, its SciPy peers, and how to compare their results."""

    op: str
    quaternio: Callable[[], Array]
    peers: tuple[Peer, ...]
    as_quaternio: Callable[[Any], Array]  # SciPy result -> quaternio's layout
    up_to_sign: bool  # the results are quaternions: q and -q are the same rotation


@dataclass(frozen=True)
class Row:
    label: str
    quaternio_s: float
    scipy_s: float
    n: int


def _unit(rng: np.random.Generator, n: int, dim: int) -> Array:
    a = rng.standard_normal((n, dim))
    unit: Array = a / np.linalg.norm(a, axis=-1, keepdims=True)
    return unit


def _wxyz(r: Any) -> Array:
    """The scalar-first quaternions of a SciPy Rotation."""
    return qn.from_xyzw(r.as_quat())


def _identity(a: Any) -> Array:
    result: Array = np.asarray(a)
    return result


def has_assume_valid() -> bool:
    """Whether the installed SciPy's Rotation.from_matrix takes ``assume_valid``."""
    return "assume_valid" in inspect.signature(Rotation.from_matrix).parameters


def make_benchmarks(n: int, seed: int = SEED) -> list[Benchmark]:
    """The benchmarks on ``n`` random items; all inputs are built here, untimed."""
    rng = np.random.default_rng(seed)
    p = _unit(rng, n, 4)
    q = _unit(rng, n, 4)
    v = rng.standard_normal((n, 3))
    axis = _unit(rng, n, 3)
    angle = rng.uniform(-np.pi, np.pi, n)

    rp = Rotation.from_quat(qn.to_xyzw(p))
    rq = Rotation.from_quat(qn.to_xyzw(q))
    # Matrices from SciPy, so that from_matrix's input does not come from quaternio.
    m: Array = np.ascontiguousarray(rq.as_matrix())

    from_matrix_peers = [Peer("from_matrix", lambda: Rotation.from_matrix(m))]
    if has_assume_valid():
        from_matrix_peers.append(
            Peer(
                "from_matrix (assume_valid)",
                lambda: Rotation.from_matrix(m, assume_valid=True),
            )
        )

    return [
        Benchmark("mul", lambda: qn.mul(p, q), (Peer("mul", lambda: rp * rq),), _wxyz, True),
        Benchmark(
            "rotate",
            lambda: qn.rotate(q, v),
            (Peer("rotate", lambda: rq.apply(v)),),
            _identity,
            False,
        ),
        Benchmark(
            "to_matrix",
            lambda: qn.to_matrix(q),
            (Peer("to_matrix", lambda: rq.as_matrix()),),
            _identity,
            False,
        ),
        Benchmark("from_matrix", lambda: qn.from_matrix(m), tuple(from_matrix_peers), _wxyz, True),
        Benchmark(
            "from_axis_angle",
            lambda: qn.from_axis_angle(axis, angle),
            (Peer("from_axis_angle", lambda: Rotation.from_rotvec(axis * angle[:, None])),),
            _wxyz,
            True,
        ),
    ]


def mismatch(bench: Benchmark) -> list[str]:
    """Messages for each peer whose result differs from quaternio's (empty: all agree)."""
    ours = np.asarray(bench.quaternio())
    problems = []
    for peer in bench.peers:
        theirs = bench.as_quaternio(peer.call())
        if theirs.shape != ours.shape:
            problems.append(
                f"{peer.label}: shapes differ, quaternio {ours.shape} vs scipy {theirs.shape}"
            )
            continue
        if bench.up_to_sign:  # flip SciPy's quaternions into quaternio's hemisphere
            sign = np.where(np.sum(ours * theirs, axis=-1, keepdims=True) < 0, -1.0, 1.0)
            theirs = theirs * sign
        if not np.allclose(ours, theirs, rtol=RTOL, atol=ATOL):
            worst = float(np.nanmax(np.abs(ours - theirs)))
            problems.append(
                f"{peer.label}: quaternio and scipy disagree (max abs difference {worst:.3g}, "
                f"rtol={RTOL:g}, atol={ATOL:g})"
            )
    return problems


def _time_call(call: Callable[[], Any]) -> float:
    start = time.perf_counter()
    result = call()
    elapsed = time.perf_counter() - start
    del result  # freed outside the timed region
    return elapsed


def time_benchmark(bench: Benchmark, repeat: int, n: int) -> list[Row]:
    """Median times of quaternio and each peer; the callers take turns every repeat."""
    calls: list[Callable[[], Any]] = [bench.quaternio, *(peer.call for peer in bench.peers)]
    times: list[list[float]] = [[] for _ in calls]
    for call in calls:  # warm-up
        call()
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        for r in range(repeat):
            # Round-robin: rotate who goes first, so drift and cache state hit all alike.
            for k in range(len(calls)):
                i = (r + k) % len(calls)
                times[i].append(_time_call(calls[i]))
    finally:
        if was_enabled:
            gc.enable()
    ours = statistics.median(times[0])
    return [
        Row(peer.label, ours, statistics.median(t), n)
        for peer, t in zip(bench.peers, times[1:], strict=True)
    ]


def environment() -> list[str]:
    """Versions and thread settings, as lines to print."""
    lines = [
        f"quaternio {qn.__version__}, NumPy {np.__version__}, SciPy {scipy.__version__}, "
        f"Python {platform.python_version()} ({platform.python_implementation()})",
        f"platform: {platform.platform()}, {os.cpu_count()} logical CPUs",
    ]
    variables = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")
    set_vars = [f"{name}={os.environ[name]}" for name in variables if name in os.environ]
    if set_vars:
        lines.append("environment: " + " ".join(set_vars))
    try:  # a SciPy dependency, but not a declared one of this benchmark
        threadpoolctl = importlib.import_module("threadpoolctl")
    except ImportError:
        lines.append("threads: threadpoolctl not importable, thread pools not reported")
    else:
        pools = threadpoolctl.threadpool_info()
        if not pools:
            lines.append("threads: threadpoolctl finds no native thread pools")
        for pool in pools:
            lines.append(
                f"threads: {pool.get('internal_api')} ({pool.get('user_api')}) "
                f"{pool.get('version')}: num_threads={pool.get('num_threads')}"
            )
    return lines


def format_table(rows: Sequence[Row]) -> list[str]:
    header = (
        f"{'op':<28} {'quaternio (ms)':>14} {'scipy (ms)':>12} "
        f"{'scipy/quaternio':>16} {'quaternio M items/s':>20}"
    )
    lines = [header, "-" * len(header)]
    for row in rows:
        ratio = row.scipy_s / row.quaternio_s if row.quaternio_s > 0 else float("inf")
        rate = row.n / row.quaternio_s / 1e6 if row.quaternio_s > 0 else float("inf")
        lines.append(
            f"{row.label:<28} {row.quaternio_s * 1e3:>14.3f} {row.scipy_s * 1e3:>12.3f} "
            f"{ratio:>15.1f}x {rate:>20.1f}"
        )
    return lines


def parse_args(argv: Sequence[str] | None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(
        description="Time quaternio's core operations next to scipy.spatial.transform.Rotation."
    )
    parser.add_argument("--n", type=int, help=f"items per call (default {DEFAULT_N:_})")
    parser.add_argument(
        "--repeat", type=int, help=f"timed calls per operation (default {DEFAULT_REPEAT})"
    )
    parser.add_argument(
        "--quick",
        action="store_true",
        help=f"smoke run: N={QUICK_N:_}, repeat={QUICK_REPEAT} (--n/--repeat still override)",
    )
    args = parser.parse_args(argv)
    if args.n is None:
        args.n = QUICK_N if args.quick else DEFAULT_N
    if args.repeat is None:
        args.repeat = QUICK_REPEAT if args.quick else DEFAULT_REPEAT
    if args.n < 1:
        parser.error("--n must be at least 1")
    if args.repeat < 1:
        parser.error("--repeat must be at least 1")
    return args


def main(argv: list[str] | None = None) -> int:
    args = parse_args(argv)
    n: int = args.n
    repeat: int = args.repeat

    for line in environment():
        print(line)
    print(
        f"N = {n:_} float64 items, seed {SEED}; median of {repeat} round-robin runs "
        "after one warm-up call, time.perf_counter"
    )
    if not has_assume_valid():
        print("note: this SciPy's Rotation.from_matrix has no assume_valid; that row is left out")

    benchmarks = make_benchmarks(n)
    problems = [f"{b.op} / {p}" for b in benchmarks for p in mismatch(b)]
    if problems:
        print("error: the libraries compute different results; not timing them:", file=sys.stderr)
        for problem in problems:
            print(f"  {problem}", file=sys.stderr)
        return 1
    print("check: every pair agrees (np.allclose, quaternions up to sign)")
    print()

    rows = [row for bench in benchmarks for row in time_benchmark(bench, repeat, n)]
    for line in format_table(rows):
        print(line)
    print()
    print("scipy/quaternio > 1 means quaternio is that many times faster.")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
