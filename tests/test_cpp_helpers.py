"""The C++ unit tests of the kernels' bit-level helpers (tests/cpp/test_bits.cpp).

Compiled here with the C++ compiler that builds the package (``$CXX``, else
``c++``), with the build's floating-point flags, and run; the program checks
classification, order keys, rescaling factors, the reciprocal of a norm and
the condition channel against the C library, binade by binade.
"""

from __future__ import annotations

import os
import shlex
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
CORE = ROOT / "src" / "quaternio" / "_core"
SOURCE = Path(__file__).resolve().parent / "cpp" / "test_bits.cpp"


def test_bit_level_helpers(tmp_path: Path) -> None:
    compiler = shlex.split(os.environ.get("CXX", "c++"))
    if shutil.which(compiler[0]) is None:
        pytest.skip(f"no C++ compiler {compiler[0]!r} to build the helpers' tests")
    binary = tmp_path / "test_bits"
    flags = [
        "-std=c++17",
        "-O2",
        "-Wall",
        "-Wextra",
        "-Werror",
        "-fno-math-errno",
        "-ffp-contract=off",
    ]
    build = subprocess.run(
        [*compiler, *flags, f"-I{CORE}", str(SOURCE), "-o", str(binary)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert build.returncode == 0, build.stderr
    run = subprocess.run([str(binary)], capture_output=True, text=True, check=False, timeout=120)
    assert run.returncode == 0, run.stdout + run.stderr
    assert run.stdout.strip().endswith("0 failed")
