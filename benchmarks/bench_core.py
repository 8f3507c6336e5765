"""The performance judge: quaternio next to SciPy, numpy-quaternion, quaternionic and rowan.

Run from the repository root (``pip install ".[bench]"`` installs every peer; a peer
that is not installed is skipped)::

    python benchmarks/bench_core.py                 # full run: N = 10**6, float64 and float32
    python benchmarks/bench_core.py --quick         # smoke run, a few seconds (CI)
    python benchmarks/bench_core.py --ops mul,rotate --dtype float32 --markdown

One process prints, in order:

1. **Header**: date, machine, Python, NumPy and each peer's version, and the native
   thread pools that threadpoolctl finds.
2. **Throughput**: one batched call on N items of each operation in ``ops/``, for each
   library and dtype, single-threaded (``threadpool_limits(1)``). quaternio's module
   functions write into a preallocated ``out=``; the peers have no ``out=`` and
   allocate their result. Inputs are held in each library's own types, built before
   timing (a SciPy user holds ``Rotation`` objects, a numpy-quaternion user quaternion
   arrays); what each peer's timed call includes beyond that is noted in ``peers.py``.
   Columns: the median time of one call, M items/s, × floor and × quaternio.
3. **Latency**: the time of one call on a single item (``(4,)`` / ``(3,)`` arrays, one
   ``Quaternion``, one SciPy ``Rotation``, one numpy-quaternion scalar), with
   ``math.hypot(1.0, 2.0)``, a trivial C call from Python, as the floor.
4. **Arithmetic alone**: quaternio's call of each operation on min(N, 10**4) items that
   stay in cache, ns per item, the best of 200 back-to-back calls.
5. **Statements**: quaternio's single-item latency targets as plain ``timeit``
   statements, with no harness call around them.
6. **Threads**: a Dask-chunked ``quaternio.rotate`` of ``--dask-n`` points on Dask's
   threaded scheduler with 1 worker and with 2, and two plain threads each rotating
   half of ``--threads-n`` items against one thread rotating both halves.
7. **Import**: what ``import quaternio`` adds to ``import numpy``, from
   ``python -X importtime`` in fresh interpreters.
8. **The command on a file**: ``quaternio transform`` of a ``--file-n``-point float64
   ``.npy`` (streamed in chunks), beside a script that loads the whole file, rotates
   it with ``qn.rotate`` (and with SciPy's ``Rotation.apply``) and saves it, and a
   plain copy of the file (the floor); fresh interpreters, median wall time and the
   peak resident memory of each.

How it measures (``harness.py`` says each in full):

* **Agreement first.** Each peer call is run once, untimed, and its result compared
  with quaternio's: a cell that disagrees is reported and not timed, and the command
  exits with status 1.
* **Round-robin.** Every cell of an operation, the floor included, runs once per
  round; the table reports the median of ``--repeat`` rounds.
* **The floor** of a throughput row is ``np.add(a, b, out=c)`` streaming the bytes
  the op reads and writes; × floor is time ÷ that time. **× quaternio** is a row's
  time ÷ quaternio's for the same op and dtype: above 1, quaternio is that many
  times faster.
* **Slow calls**: numpy-quaternion's and quaternionic's default ``from_rotation_matrix``
  solve an eigenproblem per matrix, seconds per call at N = 10**6; their rows say so and
  are timed only with ``--slow`` (which ``--quick`` implies).
* **float32**: every peer is given the float32 arrays; SciPy, numpy-quaternion and
  quaternionic (and rowan for some ops) compute and return float64, marked
  "float64 result": that is what a float32 user of them pays.

The pieces: ``harness.py`` (timing, agreement checks, tables), ``ops/`` (the
operations, one file per family, and their inputs), ``peers.py`` (one declaration per
peer library) and ``sections.py`` (each section of the report); this file parses the
options and runs the sections in turn.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from dataclasses import dataclass
from types import SimpleNamespace

import numpy as np
import sections
from harness import Report, Row
from ops import OP_NAMES, OPS
from peers import PEERS

# Full run, and the --quick smoke run (tiny sizes; still every code path).
DEFAULTS = SimpleNamespace(
    n=10**6,
    repeat=7,
    dask_n=10**8,
    threads_n=4 * 10**6,
    latency_target_s=0.02,
    slow=False,
    imports=21,
    file_n=10**7,
)
QUICK = SimpleNamespace(
    n=500,
    repeat=3,
    dask_n=2 * 10**5,
    threads_n=2 * 10**4,
    latency_target_s=2e-4,
    slow=True,
    imports=3,
    file_n=10**4,
)
CACHE_N = 10**4  # items of the arithmetic-alone section, at most


def _op_list(text: str) -> tuple[str, ...]:
    names = tuple(name.strip() for name in text.split(",") if name.strip())
    unknown = sorted(set(names) - set(OP_NAMES))
    if unknown or not names:
        raise argparse.ArgumentTypeError(
            f"unknown op(s) {', '.join(unknown) or '(none given)'}; "
            f"choose from {', '.join(OP_NAMES)}"
        )
    return names


def parse_args(argv: Sequence[str] | None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(
        description="Time quaternio next to SciPy, numpy-quaternion, quaternionic and rowan."
    )
    q, d = QUICK, DEFAULTS
    parser.add_argument("--n", type=int, help=f"items per batched call (default {d.n:_})")
    parser.add_argument("--repeat", type=int, help=f"timed rounds per op (default {d.repeat})")
    parser.add_argument(
        "--quick",
        action="store_true",
        help=f"smoke run: --n {q.n}, --repeat {q.repeat}, --dask-n {q.dask_n:_}, "
        f"--threads-n {q.threads_n:_}, --slow (options given explicitly still apply)",
    )
    parser.add_argument(
        "--dtype", choices=("float64", "float32", "both"), default="both", help="default both"
    )
    parser.add_argument(
        "--ops",
        type=_op_list,
        default=OP_NAMES,
        help=f"comma-separated subset of {','.join(OP_NAMES)}",
    )
    parser.add_argument("--markdown", action="store_true", help="print the tables as Markdown")
    parser.add_argument("--dask-n", type=int, help=f"points in the Dask run (default {d.dask_n:_})")
    parser.add_argument(
        "--threads-n", type=int, help=f"items in the two-thread run (default {d.threads_n:_})"
    )
    parser.add_argument(
        "--file-n",
        type=int,
        help="points of the .npy file that `quaternio transform` rotates "
        f"(default {d.file_n:_}; 0 leaves the section out)",
    )
    parser.add_argument(
        "--slow",
        action="store_true",
        default=None,
        help="also time the peer calls marked slow (numpy-quaternion's and quaternionic's "
        "default from_rotation_matrix: seconds per call at N = 10**6)",
    )
    args = parser.parse_args(argv)
    preset = QUICK if args.quick else DEFAULTS
    for name in ("n", "repeat", "dask_n", "threads_n", "slow", "file_n"):
        if getattr(args, name) is None:
            setattr(args, name, getattr(preset, name))
    args.latency_target_s = preset.latency_target_s
    args.imports = preset.imports
    for name, least in (("n", 1), ("repeat", 1), ("dask_n", 1), ("threads_n", 2), ("file_n", 0)):
        if getattr(args, name) < least:
            parser.error(f"--{name.replace('_', '-')} must be at least {least}")
    args.dtypes = [
        np.dtype(t) for t in (("float64", "float32") if args.dtype == "both" else (args.dtype,))
    ]
    return args


@dataclass(frozen=True)
class Results:
    """What one run measured, as printed."""

    throughput: list[Row]
    latency: list[Row]
    scaling: list[sections.Scaling]
    files: list[sections.FileRun]

    @property
    def disagreements(self) -> list[Row]:
        return [r for r in (*self.throughput, *self.latency) if r.problem]


def main(argv: Sequence[str] | None = None) -> Results:
    """Run the benchmark and print it; the exit status is 1 where a peer disagrees."""
    args = parse_args(argv)
    report = Report(args.markdown)
    ops = [op for op in OPS if op.name in args.ops]
    sections.header(report, PEERS)
    throughput_rows, latency_rows = sections.tables(
        report, ops, PEERS, args.dtypes, args.n, args.repeat, args.slow, args.latency_target_s
    )
    sections.arithmetic(report, ops, args.dtypes, min(args.n, CACHE_N))
    sections.statements(report, args.repeat, args.latency_target_s)
    scaling = sections.threads(report, args.dtypes[0], args.dask_n, args.threads_n, args.repeat)
    sections.imports(report, args.imports)
    file_runs = sections.files(report, args.file_n, args.repeat) if args.file_n else []
    results = Results(throughput_rows, latency_rows, scaling, file_runs)
    sections.disagreements(report, results.disagreements)
    return results


if __name__ == "__main__":
    raise SystemExit(1 if main().disagreements else 0)
