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
import sysconfig
from pathlib import Path

import numpy as np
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


ROW_OF_KERNEL = """
#include "registry.hpp"
namespace qio {
struct Factor : Parameters { double factor; };
constexpr Factor twice{{}, 2.0};
template <class T> inline void scaled(const Factor& p, const Quat<T>& q, Quat<T>& r) { r = q; }
template <class T> inline void plain(const Quat<T>& q, Quat<T>& r) { r = q; }
static GufuncSpec rows[] = {ROW};
}
"""


@pytest.mark.parametrize(
    ("row", "message"),
    [
        ('QIO_GUFUNC(scaled, "doc")', "this kernel takes Parameters: use QIO_GUFUNC_WITH"),
        ('QIO_GUFUNC_WITH("plain", plain, twice, "doc")', "this kernel takes no Parameters"),
        ('QIO_GUFUNC_WITH("s", scaled, twice, "doc")', None),  # the right macro compiles
    ],
)
def test_a_row_must_match_its_kernels_parameters(tmp_path: Path, row: str, message: str | None):
    # A kernel with Parameters registered without them would read a null pointer.
    compiler = shlex.split(os.environ.get("CXX", "c++"))
    if shutil.which(compiler[0]) is None:
        pytest.skip(f"no C++ compiler {compiler[0]!r}")
    source = tmp_path / "row.cpp"
    source.write_text(ROW_OF_KERNEL.replace("ROW", row))
    includes = [f"-I{CORE}", f"-I{np.get_include()}", f"-I{sysconfig.get_paths()['include']}"]
    result = subprocess.run(
        [*compiler, "-std=c++17", "-fsyntax-only", *includes, str(source)],
        capture_output=True,
        text=True,
        check=False,
    )
    if message is None:
        assert result.returncode == 0, result.stderr
    else:
        assert result.returncode != 0
        assert message in result.stderr
