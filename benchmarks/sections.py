"""The sections of the report, each printed under its heading by one function here.

The throughput and latency tables run every op of ``ops/`` against every peer of
``peers.py`` through the harness; the other sections time quaternio alone (the
arithmetic on items in cache, the single-item statements, threads, the import).
"""

from __future__ import annotations

import datetime
import functools
import importlib.metadata
import math
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import timeit
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from typing import Any

import numpy as np
import peers
from harness import (
    LATENCY_COLUMNS,
    THROUGHPUT_COLUMNS,
    Op,
    Peer,
    Report,
    Row,
    hold_all,
    latency,
    once,
    optional,
    quaternio_cell,
    reference_result,
    round_robin,
    single_threaded,
    threadpoolctl,
    throughput,
    time_once,
)
from ops.inputs import SEED, make_data, unit

import quaternio as qn

dask = optional("dask")
dask_array = optional("dask.array")

DASK_CHUNK = 10**6  # points per Dask chunk, fewer where that would leave under 16 chunks
DASK_MAX_REPEAT = 3  # a full Dask run takes seconds: fewer rounds


# ---------------------------------------------------------------- header


def _cpu_model() -> str:
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as cpuinfo:
            for line in cpuinfo:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def _dispatch(config: dict[str, Any]) -> str:
    """The CPU target in use, of those compiled and those the CPU runs."""
    return (
        f"{config['target in use']} build (compiled: {', '.join(config['compiled targets'])}; "
        f"this CPU runs: {', '.join(config['targets this CPU runs'])})"
    )


def header_lines(libraries: Sequence[Peer]) -> list[str]:
    """Date, machine, versions and native thread pools."""
    usable = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()

    def version(distribution: str, module: Any) -> str:
        if module is None:
            return f"{distribution} not installed"
        return f"{distribution} {importlib.metadata.version(distribution)}"

    numba = optional("numba") if peers.quaternionic is not None else None  # quaternionic's JIT
    others = (("dask", dask), ("threadpoolctl", threadpoolctl), ("numba", numba))
    # quaternio's own object layer has quaternio's version, on the line above
    external = (p for p in libraries if p.distribution != "quaternio")
    lines = [
        f"date: {datetime.datetime.now().astimezone().isoformat(timespec='seconds')}",
        f"machine: {platform.platform()}; {_cpu_model()}; "
        f"{os.cpu_count()} logical CPUs, {usable} usable by this process",
        f"Python {platform.python_version()} ({platform.python_implementation()}), "
        f"NumPy {np.__version__}, quaternio {qn.__version__}",
        "quaternio's core: the "
        + _dispatch(qn.show_config(mode="dicts")["CPU dispatch"])
        + " (QUATERNIO_CPU_TARGET picks another)",
        "peers: " + ", ".join(version(p.distribution, p.module) for p in external),
        "also: " + ", ".join(version(name, module) for name, module in others),
    ]
    if threadpoolctl is None:
        lines.append("thread pools: threadpoolctl not installed, not reported or limited")
    else:
        for pool in threadpoolctl.threadpool_info():
            lines.append(
                f"thread pool: {pool.get('prefix')} ({pool.get('internal_api')}, "
                f"{pool.get('user_api')}) {pool.get('version')}: "
                f"num_threads={pool.get('num_threads')}"
            )
    return lines


def header(report: Report, libraries: Sequence[Peer]) -> None:
    report.lines(header_lines(libraries))


# ---------------------------------------------------------------- throughput and latency


def _dtype_rows(
    ops: Sequence[Op],
    libraries: Sequence[Peer],
    n: int,
    dtype: np.dtype[Any],
    repeat: int,
    slow: bool,
) -> list[Row]:
    """The throughput rows of ``ops`` in one dtype; its inputs are freed on return."""
    data = make_data(n, dtype)
    held = hold_all(libraries, data)
    return [r for op in ops for r in throughput(op, data, libraries, held, repeat, slow)]


def tables(
    report: Report,
    ops: Sequence[Op],
    libraries: Sequence[Peer],
    dtypes: Sequence[np.dtype[Any]],
    n: int,
    repeat: int,
    slow: bool,
    latency_target_s: float,
) -> tuple[list[Row], list[Row]]:
    """The throughput rows (op by op, each dtype in turn) and the latency rows, printed."""
    with single_threaded():
        by_dtype = [_dtype_rows(ops, libraries, n, dtype, repeat, slow) for dtype in dtypes]
        single = make_data(1, np.dtype(np.float64)).first()
        held = hold_all(libraries, single)
        latency_rows = [
            r
            for op in ops
            if op.latency
            for r in latency(op, single, libraries, held, repeat, latency_target_s)
        ]
    order = {op.name: i for i, op in enumerate(ops)}
    # sorted() is stable: within an op, dtypes keep their order
    throughput_rows = sorted((r for rows in by_dtype for r in rows), key=lambda r: order[r.op])
    report.heading(
        f"Throughput: one call on N = {n:_} items, single-threaded, "
        f"median of {repeat} round-robin rounds"
    )
    report.table(THROUGHPUT_COLUMNS, throughput_rows)
    report.heading(
        f"Latency: one call on one float64 item, ns per call (timeit loops), "
        f"median of {repeat} round-robin rounds"
    )
    report.table(LATENCY_COLUMNS, latency_rows)
    return throughput_rows, latency_rows


def disagreements(report: Report, rows: Sequence[Row]) -> None:
    """The cells whose result differs from quaternio's, where there are any."""
    if rows:
        report.heading("Disagreements with quaternio (not timed)")
        report.lines(f"{r.op} {r.dtype} {r.library} {r.call}: {r.problem}" for r in rows)


# ---------------------------------------------------------------- arithmetic alone


def arithmetic_cost(
    ops: Sequence[Op], dtype: np.dtype[Any], n: int, calls: int
) -> list[tuple[str, float]]:
    """ns per item of quaternio's call of each op on ``n`` items that stay in cache.

    The best of ``calls`` back-to-back calls: the cost of the arithmetic alone,
    with no memory traffic to wait for (the throughput table takes turns between
    libraries, so there every call starts with a cold cache).
    """
    data = make_data(n, dtype)
    costs = []
    for op in ops:
        cell = quaternio_cell(op, data, np.empty_like(reference_result(op, data)))
        best = min(time_once(cell.thunk) for _ in range(calls))
        costs.append((op.name, best / n * 1e9))
    return costs


def arithmetic(
    report: Report, ops: Sequence[Op], dtypes: Sequence[np.dtype[Any]], n: int, calls: int = 200
) -> None:
    report.heading(
        f"Arithmetic alone: quaternio on {n:_} items in cache, ns per item, best of {calls} calls"
    )
    for dtype in dtypes:
        costs = arithmetic_cost(ops, dtype, n, calls)
        report.lines([f"{dtype.name}: " + ", ".join(f"{name} {ns:.1f}" for name, ns in costs)])


# ---------------------------------------------------------------- statements


# The single-item latency targets, as a user writes them: timeit statements, so
# the times hold no harness call at all (the latency table goes through lambdas).
STATEMENTS = {
    "math.hypot(1.0, 2.0)": "math.hypot(1.0, 2.0)",
    "qn.mul(p, q)": "qn.mul(p, q)",
    "qn.rotate(p, v)": "qn.rotate(p, v)",
    "qn.to_matrix(p)": "qn.to_matrix(p)",
    "qn.from_axis_angle(v, angle)": "qn.from_axis_angle(v, angle)",
    "Quaternion: P * Q": "P * Q",
    "Quaternion: P.rotate(v)": "P.rotate(v)",
    "numpy-quaternion: a * b": "a * b",
}


def statement_latency(repeat: int, target_s: float) -> list[tuple[str, float]]:
    """Median ns per execution of each of STATEMENTS, taking turns."""
    p, q, v = (
        np.array([1.0, 2.0, 3.0, 4.0]),
        np.array([0.5, 0.1, 0.2, 0.3]),
        np.array([1.0, 2.0, 3.0]),
    )
    names: dict[str, Any] = {
        "math": math,
        "qn": qn,
        "p": p,
        "q": q,
        "v": v,
        "angle": np.float64(0.5),
        "P": qn.Quaternion(p),
        "Q": qn.Quaternion(q),
    }
    statements = dict(STATEMENTS)
    if peers.quaternion is not None:
        names["a"], names["b"] = peers.quaternion.quaternion(*p), peers.quaternion.quaternion(*q)
    else:
        del statements["numpy-quaternion: a * b"]
    samplers = []
    for statement in statements.values():
        timer = timeit.Timer(statement, globals=names)
        number = max(1, round(target_s / max(timer.timeit(1000) / 1000, 1e-9)))
        samplers.append(lambda timer=timer, number=number: timer.timeit(number) / number)
    medians = round_robin(samplers, repeat, warm_up=True)
    return [(label, seconds * 1e9) for label, seconds in zip(statements, medians, strict=True)]


def statements(report: Report, repeat: int, target_s: float) -> None:
    report.heading(f"Latency of the statements themselves: ns, timeit, median of {repeat} rounds")
    with single_threaded():
        measured = statement_latency(repeat, target_s)
    report.lines(f"`{label}`: {ns:.0f} ns" for label, ns in measured)


# ---------------------------------------------------------------- threads


@dataclass(frozen=True)
class Scaling:
    """One thread against two on the same work."""

    label: str
    one_s: float
    two_s: float

    @property
    def speedup(self) -> float:
        return self.one_s / self.two_s


def dask_scaling(points: int, dtype: np.dtype[Any], repeat: int) -> Scaling:
    """``quaternio.rotate`` of ``points`` lazily generated points, 1 Dask worker vs 2.

    The points are drawn chunk by chunk and the rotated ones summed, so memory stays at
    a few chunks per worker; drawing and summing are timed with the rotation.
    """
    chunk = max(1, min(DASK_CHUNK, points // 16))
    rng = np.random.default_rng(SEED)
    v = dask_array.random.default_rng(rng).random((points, 3), dtype=dtype, chunks=(chunk, 3))
    total = qn.rotate(unit(rng, 1, 4)[0].astype(dtype), v).sum(axis=0)

    def compute(workers: int) -> None:
        with dask.config.set(scheduler="threads", num_workers=workers):
            total.compute()

    runs = [once(functools.partial(compute, workers)) for workers in (1, 2)]
    one, two = round_robin(runs, min(repeat, DASK_MAX_REPEAT), warm_up=False)
    label = f"Dask: rotate {points:_} points by one q, chunks of {chunk:_}, threaded scheduler"
    return Scaling(label, one, two)


def thread_scaling(points: int, dtype: np.dtype[Any], repeat: int) -> Scaling:
    """``quaternio.rotate`` of the two halves of a batch: by one thread, by two at once."""
    rng = np.random.default_rng(SEED)
    q = unit(rng, points, 4).astype(dtype)
    v = rng.standard_normal((points, 3)).astype(dtype)
    out = np.empty_like(v)
    halves = (slice(0, points // 2), slice(points // 2, points))

    def rotate(half: slice) -> None:
        qn.rotate(q[half], v[half], out=out[half])

    def one_thread() -> None:
        for half in halves:
            rotate(half)

    with ThreadPoolExecutor(max_workers=2) as pool:  # its threads start in the warm-up

        def two_threads() -> None:
            list(pool.map(rotate, halves))

        one, two = round_robin([once(one_thread), once(two_threads)], repeat)
    label = f"ThreadPoolExecutor: rotate(q, v, out=) of {points:_} items in two halves"
    return Scaling(label, one, two)


def threads(
    report: Report, dtype: np.dtype[Any], dask_n: int, threads_n: int, repeat: int
) -> list[Scaling]:
    """The Dask run (where Dask is installed) and the two plain threads, printed."""
    report.heading("Threads: one against two")
    scaling = [thread_scaling(threads_n, dtype, repeat)]
    if dask is not None:
        scaling.insert(0, dask_scaling(dask_n, dtype, repeat))
    else:
        report.lines(["Dask not installed: no Dask run"])
    report.lines(
        f"{s.label} ({dtype.name}): 1 thread {s.one_s * 1e3:.1f} ms, "
        f"2 threads {s.two_s * 1e3:.1f} ms, speedup {s.speedup:.2f}"
        for s in scaling
    )
    return scaling


# ---------------------------------------------------------------- import


def import_cost(runs: int) -> tuple[float, float]:
    """Medians over fresh interpreters of what ``import numpy`` and then ``import
    quaternio`` take, in seconds, from ``python -X importtime`` (cumulative times
    of the two top-level imports, so interpreter start-up noise is left out)."""
    numpy_s: list[float] = []
    quaternio_s: list[float] = []
    command = [sys.executable, "-X", "importtime", "-c", "import numpy, quaternio"]
    for _ in range(runs):
        report = subprocess.run(command, check=True, capture_output=True, text=True).stderr
        cumulative = {}
        for line in report.splitlines():  # "import time: self [us] | cumulative | name"
            parts = line.split("|")
            if len(parts) == 3 and parts[2].strip() in ("numpy", "quaternio"):
                cumulative[parts[2].strip()] = int(parts[1]) * 1e-6
        numpy_s.append(cumulative["numpy"])
        quaternio_s.append(cumulative["quaternio"])
    return statistics.median(numpy_s), statistics.median(quaternio_s)


def imports(report: Report, runs: int) -> None:
    report.heading("Import")
    numpy_s, quaternio_s = import_cost(runs)
    report.lines(
        [
            f"`python -X importtime`, median of {runs} fresh interpreters: "
            f"`import numpy` {numpy_s * 1e3:.1f} ms, then `import quaternio` adds "
            f"{quaternio_s * 1e3:.1f} ms"
        ]
    )


# ---------------------------------------------------------------- the command on a file

# Each a fresh interpreter reading IN and writing OUT (.npy of (n, 3) float64 points),
# so that start-up and file I/O are in every row alike. The copy is the floor: the
# same bytes read and written, no arithmetic.
AXIS, ANGLE = (1.0, 2.0, 3.0), 0.7
_SCRIPTS = {
    "copy the file (the floor)": "import shutil, sys; shutil.copyfile(sys.argv[1], sys.argv[2])",
    "np.load, qn.rotate, np.save": (
        "import sys, numpy as np, quaternio as qn; "
        f"q = qn.from_axis_angle({AXIS}, {ANGLE}); "
        "np.save(sys.argv[2], qn.rotate(q, np.load(sys.argv[1])))"
    ),
    "np.load, SciPy Rotation.apply, np.save": (
        "import sys, numpy as np; from scipy.spatial.transform import Rotation; "
        f"r = Rotation.from_rotvec(np.multiply({AXIS}, {ANGLE} / np.linalg.norm({AXIS}))); "
        "np.save(sys.argv[2], r.apply(np.load(sys.argv[1])))"
    ),
}


@dataclass(frozen=True)
class FileRun:
    """One way of rotating the points of a file: median wall time and peak RSS."""

    label: str
    seconds: float
    peak_mib: float


# A small interpreter that starts a command and prints its wall time and peak resident
# memory (KiB on Linux): started from here, the child's ru_maxrss would count the pages
# it shares with this process between fork and exec, the benchmark's arrays among them.
_LAUNCHER = """
import os, subprocess, sys, time
start = time.perf_counter()
child = subprocess.Popen(sys.argv[1:], stdout=subprocess.DEVNULL)
_, status, usage = os.wait4(child.pid, 0)
child.returncode = os.waitstatus_to_exitcode(status)
print(time.perf_counter() - start, usage.ru_maxrss, child.returncode)
"""


def _timed_process(command: list[str]) -> tuple[float, float]:
    """Wall seconds and peak resident MiB of one run of ``command``."""
    launched = subprocess.run(
        [sys.executable, "-c", _LAUNCHER, *command], capture_output=True, text=True, check=True
    )
    seconds, kib, status = launched.stdout.split()
    if int(status) != 0:
        raise RuntimeError(f"{command} failed: {launched.stderr}")
    return float(seconds), int(kib) / 1024


def file_transform(points: int, repeat: int, folder: str) -> list[FileRun]:
    """``quaternio transform`` of a ``points``-point .npy file beside the same in a script."""
    rng = np.random.default_rng(SEED)
    source, target = os.path.join(folder, "in.npy"), os.path.join(folder, "out.npy")
    np.save(source, rng.standard_normal((points, 3)))
    command = os.path.join(os.path.dirname(sys.executable), "quaternio")
    axis = [str(a) for a in AXIS]
    commands = {
        "quaternio transform (streamed)": [
            command,
            "transform",
            source,
            target,
            "--axis",
            *axis,
            "--angle",
            str(ANGLE),
            "--force",
        ],
    }
    for label, script in _SCRIPTS.items():
        if "scipy" in script and optional("scipy") is None:
            continue
        commands[label] = [sys.executable, "-c", script, source, target]
    samples: dict[str, list[tuple[float, float]]] = {label: [] for label in commands}
    for _ in range(min(repeat, 7)):  # each round starts four interpreters
        for label, argv in commands.items():
            samples[label].append(_timed_process(argv))
    return [
        FileRun(label, statistics.median(s for s, _ in runs), max(m for _, m in runs))
        for label, runs in samples.items()
    ]


def files(report: Report, points: int, repeat: int) -> list[FileRun]:
    """The file section, printed: each way's time, × the copy, and its peak memory."""
    report.heading(f"The command on a file: rotate {points:_} float64 points of a .npy")
    with tempfile.TemporaryDirectory() as folder:
        runs = file_transform(points, repeat, folder)
    floor = next(r.seconds for r in runs if r.label.startswith("copy"))
    megabytes = points * 24 / 1e6
    report.lines(
        [f"{megabytes:.0f} MB in, {megabytes:.0f} MB out; fresh interpreters, median wall time"]
        + [
            f"{r.label}: {r.seconds * 1e3:.0f} ms, {r.seconds / floor:.2f}× the copy, "
            f"peak RSS {r.peak_mib:.0f} MiB"
            for r in sorted(runs, key=lambda r: not r.label.startswith("copy"))
        ]
    )
    return runs
