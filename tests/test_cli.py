"""The ``quaternio`` command as a user runs it: help, version, ``explain`` and ``convert``.

Every test runs the installed console script in a subprocess (``clitools.run``).
Values are judged against SciPy's ``Rotation`` and the lecture's closed forms,
not against the library's own functions. ``transform`` and ``render`` have
files of their own (test_cli_transform.py, test_cli_render.py).
"""

from __future__ import annotations

import json
import math
import re
import shlex
import struct
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from clitools import command, error_line, run
from numpy.testing import assert_allclose, assert_array_equal

import quaternio as qn

Rotation = pytest.importorskip("scipy.spatial.transform").Rotation


def _wxyz(xyzw: np.ndarray) -> np.ndarray:
    """SciPy's scalar-last quaternions, scalar first (SciPy 1.13 has no scalar_first=)."""
    return np.asarray(xyzw)[..., [3, 0, 1, 2]]


def _rotation(wxyz: np.ndarray) -> Any:
    """SciPy's Rotation of scalar-first quaternions."""
    return Rotation.from_quat(np.asarray(wxyz)[..., [1, 2, 3, 0]])


SUBCOMMANDS = ["explain", "convert", "transform", "render", "demo"]


# ---------------------------------------------------------------- the command itself


def test_version_is_the_package_version() -> None:
    result = run("--version")
    assert result.returncode == 0
    assert result.stdout.strip() == f"quaternio {qn.__version__}"


def test_python_dash_m_runs_the_same_command() -> None:
    result = subprocess.run(
        [sys.executable, "-m", "quaternio", "explain", "--json"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert result.returncode == 0, result.stderr
    assert (
        json.loads(result.stdout)["sandwich"]
        == json.loads(run("explain", "--json").stdout)["sandwich"]
    )


def test_help_lists_every_subcommand_with_an_example() -> None:
    result = run("--help")
    assert result.returncode == 0
    for name in SUBCOMMANDS:
        assert re.search(rf"^\s+{name}\s", result.stdout, flags=re.MULTILINE), name
    assert "examples:" in result.stdout


@pytest.mark.parametrize("name", SUBCOMMANDS)
def test_every_subcommand_has_help_with_a_worked_example(name: str) -> None:
    result = run(name, "--help")
    assert result.returncode == 0
    assert result.stderr == ""
    examples = result.stdout.split("examples:", 1)[1]
    assert f"quaternio {name}" in examples


def _examples(name: str) -> list[list[str]]:
    """The example command lines of a subcommand's help, as argument lists."""
    text = run(name, "--help").stdout.split("examples:", 1)[1]
    lines = [line.split("#")[0].strip() for line in text.splitlines()]
    return [line.split()[1:] for line in lines if line.startswith("quaternio ")]


@pytest.mark.parametrize("name", ["explain", "convert"])
def test_the_help_examples_that_need_no_file_run(name: str) -> None:
    examples = [e for e in _examples(name) if not {"<", "|", ">"} & set(e)]
    assert examples
    for example in examples:
        result = run(*example)
        assert result.returncode == 0, (example, result.stderr)
        assert result.stdout.strip()


def test_no_subcommand_prints_the_help_and_fails() -> None:
    result = run()
    assert result.returncode == 2
    assert "COMMAND" in result.stdout


@pytest.mark.parametrize(
    "args",
    [
        ["frobnicate"],
        ["explain", "--no-such-option"],
        ["explain", "--axis", "1", "2"],
        ["explain", "--angle", "ninety"],
        ["convert", "--to", "quat", "1", "0", "0", "0"],
        ["transform", "in.npy"],
        ["render", "-o", "x.png"],
    ],
    ids=lambda args: " ".join(args),
)
def test_a_bad_command_line_is_one_line_and_status_2(args: list[str]) -> None:
    result = run(*args)
    assert result.returncode == 2
    assert result.stdout == ""
    error_line(result)


def test_debug_shows_the_traceback() -> None:
    plain = run("explain", "--axis", "0", "0", "0")
    assert plain.returncode == 2
    assert "zero vector" in error_line(plain)
    debugged = run("--debug", "explain", "--axis", "0", "0", "0")
    assert debugged.returncode != 0
    assert "Traceback" in debugged.stderr
    assert "UsageError" in debugged.stderr


def test_the_command_does_not_import_the_optional_extras_to_start() -> None:
    code = (
        "import sys; from quaternio import _cli; "
        "print(sorted({'trimesh', 'matplotlib', 'tqdm'} & set(sys.modules)))"
    )
    result = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    )
    assert result.stdout.strip() == "[]"
    assert command()  # the console script exists beside the interpreter or on PATH


# ---------------------------------------------------------------- explain


def _explained(*args: str) -> dict[str, object]:
    result = run("explain", "--json", *args)
    assert result.returncode == 0, result.stderr
    data = json.loads(result.stdout)
    assert isinstance(data, dict)
    return data


def test_explain_with_no_options_is_the_lectures_example() -> None:
    # x̂ rotated 90° about ẑ gives ŷ, every way (the lecture's worked example).
    data = _explained()
    for key in ["composite", "rodrigues", "sandwich", "homogeneous"]:
        assert_allclose(data[key], [0, 1, 0], atol=1e-15, err_msg=key)
    h = math.sqrt(0.5)
    assert_allclose(data["q"], [h, 0, 0, h], rtol=1e-15)
    assert data["max_disagreement"] < 1e-15


def test_explain_prints_the_lectures_quantities() -> None:
    result = run("explain")
    assert result.returncode == 0
    text = result.stdout
    assert "M = Rx(α)⁻¹ Ry(β)⁻¹ Rz(θ) Ry(β) Rx(α)" in text
    assert "v' = cos θ v + (1 − cos θ)(v·û)û + sin θ (û × v)" in text
    assert "q   = cos(θ/2) + sin(θ/2)û = 0.707107 + 0i + 0j + 0.707107k" in text
    assert "q̄   = 0.707107 + 0i + 0j - 0.707107k" in text
    assert "‖q‖ = 1" in text
    assert "q⁻¹ = q̄ / ‖q‖² = 0.707107 + 0i + 0j - 0.707107k" in text
    # The four results, each the lecture's ŷ.
    assert text.count("= [0, 1, 0]") == 4
    assert re.search(r"largest disagreement is \d", text)


AXES_ANGLES = [
    ([1.0, 1.0, 1.0], 120.0, [1.0, 0.0, 0.0]),
    ([0.3, -2.0, 0.7], -37.5, [1.5, -2.5, 0.25]),
    ([1.0, 0.0, 0.0], 45.0, [0.0, 1.0, 0.0]),  # the x axis: α = 0, β = −90°
    ([0.0, 0.0, -1.0], 200.0, [1.0, 2.0, 3.0]),  # −z: α = 180°
]


@pytest.mark.parametrize(("axis", "degrees", "vector"), AXES_ANGLES)
def test_explain_agrees_with_scipy(axis: list[float], degrees: float, vector: list[float]) -> None:
    args = ["--axis", *map(str, axis), "--angle", str(degrees), "--degrees"]
    data = _explained(*args, "--vector", *map(str, vector))
    u = np.array(axis) / np.linalg.norm(axis)
    theta = math.radians(degrees)
    expected = Rotation.from_rotvec(theta * u).apply(vector)
    scale = np.linalg.norm(vector)
    for key in ["composite", "rodrigues", "sandwich", "homogeneous"]:
        assert_allclose(data[key], expected, atol=4e-16 * scale * 8, err_msg=key)
    # q = cos(θ/2) + sin(θ/2)û, its conjugate, norm and inverse, from the lecture's formulas.
    q = np.r_[math.cos(theta / 2), math.sin(theta / 2) * u]
    assert_allclose(data["q"], q, atol=2e-16)
    assert_allclose(data["q_conj"], q * [1, -1, -1, -1], atol=2e-16)
    assert_allclose(data["q_inv"], q * [1, -1, -1, -1], atol=4e-16)
    assert data["norm"] == pytest.approx(1.0, abs=4e-16)
    assert_allclose(
        data["homogeneous_matrix"],
        np.block(
            [[Rotation.from_rotvec(theta * u).as_matrix(), np.zeros((3, 1))], [np.zeros((1, 3)), 1]]
        ),
        atol=8e-16,
    )
    # The alignment angles: Rx(α) puts û in the xz-plane, Ry(β) then onto +z.
    in_plane = Rotation.from_euler("x", data["alpha"]).apply(u)
    assert abs(in_plane[1]) < 1e-15
    assert_allclose(Rotation.from_euler("y", data["beta"]).apply(in_plane), [0, 0, 1], atol=1e-15)
    # The reported disagreement is the spread of the four results.
    results = np.array([data[k] for k in ["composite", "rodrigues", "sandwich", "homogeneous"]])
    assert data["max_disagreement"] == pytest.approx(float(np.ptp(results, axis=0).max()))
    assert data["max_disagreement"] < 1e-14 * scale


def test_explain_angles_are_radians_unless_degrees() -> None:
    by_radians = _explained("--axis", "1", "2", "3", "--angle", repr(math.pi / 3))
    by_degrees = _explained("--axis", "1", "2", "3", "--angle", "60", "--degrees")
    assert_allclose(by_radians["sandwich"], by_degrees["sandwich"], atol=1e-15)
    assert by_degrees["angle"] == pytest.approx(math.pi / 3)


def test_explain_of_a_long_axis_uses_its_direction() -> None:
    short = _explained("--axis", "0", "0", "1")
    long = _explained("--axis", "0", "0", "1e6")
    assert_allclose(long["sandwich"], short["sandwich"], atol=1e-16)
    assert long["axis"] == [0, 0, 1e6]
    assert long["unit_axis"] == [0, 0, 1]


@pytest.mark.parametrize(
    ("args", "words"),
    [
        (["--axis", "0", "0", "0"], "--axis: the zero vector has no direction"),
        (["--axis", "nan", "0", "1"], "--axis: expected three finite numbers"),
        (["--angle", "inf"], "--angle: expected a finite number"),
        (["--vector", "1", "inf", "0"], "--vector: expected three finite numbers"),
    ],
)
def test_explain_refuses_what_has_no_rotation(args: list[str], words: str) -> None:
    result = run("explain", *args)
    assert result.returncode == 2
    assert words in error_line(result)


# ---------------------------------------------------------------- convert


def _convert(*args: str, stdin: str | None = None) -> list[list[float]]:
    result = run("convert", *args, stdin=stdin)
    assert result.returncode == 0, result.stderr
    return [[float(x) for x in line.split()] for line in result.stdout.splitlines()]


@pytest.fixture(scope="module")
def rotations() -> np.ndarray:
    """Random unit quaternions, scalar first, w ≥ 0 (as SciPy's canonical form)."""
    q = _wxyz(Rotation.random(40, random_state=7).as_quat(canonical=True))
    return np.asarray(q, dtype=np.float64)


def _lines(rows: np.ndarray) -> str:
    return "".join(" ".join(repr(float(v)) for v in row) + "\n" for row in rows)


def test_quaternion_orders_only_reorder_bit_for_bit() -> None:
    # Not unit, signed zeros, tiny and huge: nothing normalizes, every bit comes back.
    q = np.array([[2.0, -0.0, 3e-300, -7.5e300], [0.1, 0.2, 0.3, 0.4], [-1.0, 0.0, 0.0, 0.0]])
    xyzw = np.array(_convert("--from", "quat", "--to", "xyzw", stdin=_lines(q)))
    assert_array_equal(xyzw, q[:, [1, 2, 3, 0]])
    assert np.signbit(xyzw[0, 0])
    back = np.array(_convert("--from", "xyzw", "--to", "quat", stdin=_lines(xyzw)))
    assert back.tobytes() == q.tobytes()
    text = run("convert", "--from", "quat", "--to", "text", stdin=_lines(q))
    assert text.stdout.splitlines()[2] == "-1 + 0i + 0j + 0k"
    again = np.array(_convert("--from", "text", "--to", "quat", stdin=text.stdout))
    assert again.tobytes() == q.tobytes()


def test_values_on_the_command_line_are_one_row() -> None:
    assert _convert("--from", "quat", "--to", "xyzw", "-0.5", "0.5", "0.5", "0.5") == [
        [0.5, 0.5, 0.5, -0.5]
    ]
    assert _convert("--from", "text", "--to", "quat", "1", "+", "2i", "-", "3j") == [
        [1.0, 2.0, -3.0, 0.0]
    ]


def test_stdin_rows_may_be_comma_or_space_separated_with_blank_lines() -> None:
    stdin = "0.5, 0.5, 0.5, 0.5\n\n  1 0 0 0  \n0,0\t1,0\n"
    rows = _convert("--from", "quat", "--to", "quat", stdin=stdin)
    assert rows == [[0.5] * 4, [1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]]


def test_many_rows_stream_in_order() -> None:
    # More rows than one batch of the command's reader.
    q = _wxyz(Rotation.random(10_000, random_state=3).as_quat())
    rows = np.array(_convert("--from", "quat", "--to", "matrix", stdin=_lines(q)))
    assert rows.shape == (10_000, 9)
    assert_allclose(rows.reshape(-1, 3, 3), _rotation(q).as_matrix(), atol=1e-15)


def test_to_other_representations_agrees_with_scipy(rotations: np.ndarray) -> None:
    r = _rotation(rotations)
    stdin = _lines(rotations)
    cases = {
        "rotvec": r.as_rotvec(),
        "mrp": r.as_mrp(),
        "matrix": r.as_matrix().reshape(-1, 9),
        "euler:ZYX": r.as_euler("ZYX"),
        "euler:xyz": r.as_euler("xyz"),
        "euler:XZX": r.as_euler("XZX"),
    }
    for target, expected in cases.items():
        got = np.array(_convert("--from", "quat", "--to", target, stdin=stdin))
        assert_allclose(got, expected, atol=5e-15, err_msg=target)
    degrees = np.array(_convert("--from", "quat", "--to", "rotvec", "--degrees", stdin=stdin))
    assert_allclose(degrees, np.degrees(r.as_rotvec()), atol=1e-12)
    axis_angle = np.array(_convert("--from", "quat", "--to", "axis-angle", stdin=stdin))
    assert_allclose(axis_angle[:, :3] * axis_angle[:, 3:], r.as_rotvec(), atol=5e-15)
    assert_allclose(np.linalg.norm(axis_angle[:, :3], axis=1), 1, atol=4e-16)
    h = np.array(_convert("--from", "quat", "--to", "homogeneous", stdin=stdin)).reshape(-1, 4, 4)
    assert_allclose(h[:, :3, :3], r.as_matrix(), atol=5e-15)
    assert_array_equal(h[:, 3], np.tile([0.0, 0.0, 0.0, 1.0], (len(h), 1)))
    assert_array_equal(h[:, :3, 3], 0.0)


def _same_rotation(a: np.ndarray, b: np.ndarray, atol: float = 5e-15) -> None:
    """Scalar-first quaternions a and b as rotations (q and −q are the same)."""
    sign = np.where(np.sum(a * b, axis=-1, keepdims=True) < 0, -1.0, 1.0)
    assert_allclose(a * sign, b, atol=atol)


def test_from_other_representations_agrees_with_scipy(rotations: np.ndarray) -> None:
    r = _rotation(rotations)
    sources = {
        "rotvec": r.as_rotvec(),
        "mrp": r.as_mrp(),
        "matrix": r.as_matrix().reshape(-1, 9),
        "homogeneous": np.array(
            [np.block([[m, np.zeros((3, 1))], [np.zeros((1, 3)), 1]]) for m in r.as_matrix()]
        ).reshape(-1, 16),
        "euler:ZYX": r.as_euler("ZYX"),
        "euler:xyz": r.as_euler("xyz"),
        "axis-angle": np.c_[r.as_rotvec() / r.magnitude()[:, None], r.magnitude()],
        "xyzw": r.as_quat(),
    }
    for source, rows in sources.items():
        got = np.array(_convert("--from", source, "--to", "quat", stdin=_lines(rows)))
        _same_rotation(got, rotations)
    in_degrees = np.degrees(r.as_euler("ZYX"))
    got = np.array(
        _convert("--from", "euler:ZYX", "--to", "quat", "--degrees", stdin=_lines(in_degrees))
    )
    _same_rotation(got, rotations)


def test_a_one_axis_euler_sequence_takes_one_angle() -> None:
    got = _convert("--from", "euler:z", "--to", "quat", "--degrees", "90")
    _same_rotation(np.array(got), _wxyz(Rotation.from_euler("z", 90, degrees=True).as_quat())[None])


def test_gimbal_lock_is_a_one_line_warning_and_the_result() -> None:
    result = run(
        "convert", "--from", "euler:ZYX", "--to", "euler:ZYX", "--degrees", "30", "90", "10"
    )
    assert result.returncode == 0
    assert result.stderr.startswith("quaternio: warning: gimbal lock")
    assert len(result.stderr.splitlines()) == 1
    yaw, pitch, roll = map(float, result.stdout.split())
    assert pitch == pytest.approx(90)
    assert roll == 0
    # Only yaw − roll is determined at +90° pitch (ZYX): 30 − 10.
    assert yaw == pytest.approx(20)


@pytest.mark.parametrize(
    ("args", "stdin", "status", "words"),
    [
        (["--from", "quat", "--to", "euler:ZZY"], "", 2, "--to: seq must be"),
        (["--from", "euler:ab", "--to", "quat"], "", 2, "--from: seq must be"),
        (["--from", "quaternion", "--to", "quat"], "", 2, "--from: expected one of quat, xyzw"),
        (
            ["--from", "quat", "--to", "xyzw"],
            "1 0 0 0\n1 0 0\n",
            1,
            "standard input, line 2: quat takes 4 numbers, got 3",
        ),
        (
            ["--from", "quat", "--to", "xyzw"],
            "1 0 0 0\n\n1 0 zero 0\n",
            1,
            "standard input, line 3: expected a number, got 'zero'",
        ),
        (
            ["--from", "quat", "--to", "xyzw"],
            "1 0 0 0\n0.5 nan 0.5 0.5\n",
            1,
            "standard input, line 2: expected finite numbers, got '0.5 nan 0.5 0.5'",
        ),
        (
            ["--from", "euler:ZYX", "--to", "quat", "--degrees", "90", "1e999", "0"],
            "",
            1,
            "the arguments: expected finite numbers",
        ),
        (
            ["--from", "quat", "--to", "xyzw", "1", "2"],
            "",
            1,
            "the arguments: quat takes 4 numbers, got 2",
        ),
        (
            ["--from", "text", "--to", "quat"],
            "1 + 2i\n1 + 2 i + 3q\n",
            1,
            "standard input, line 2: cannot read a quaternion",
        ),
        (
            ["--from", "matrix", "--to", "quat"],
            "1 0 0 0 1 0 0 0 -1\n",
            1,
            "line 1: not a rotation matrix (its determinant is ≤ 0)",
        ),
        (
            ["--from", "matrix", "--to", "quat"],
            "2 0 0 0 2 0 0 0 2\n",
            1,
            "line 1: not a rotation matrix (MᵀM differs from the identity",
        ),
        (
            ["--from", "homogeneous", "--to", "quat"],
            "1 0 0 5 0 1 0 0 0 0 1 0 0 0 0 1\n",
            1,
            "line 1: a homogeneous transform with a",
        ),
    ],
)
def test_convert_errors_name_the_row(args: list[str], stdin: str, status: int, words: str) -> None:
    result = run("convert", *args, stdin=stdin)
    assert result.returncode == status
    assert words in error_line(result)


# ---------------------------------------------------------------- docs/cli.md

DOCS = Path(__file__).resolve().parent.parent / "docs" / "cli.md"
_NUMBER = re.compile(r"-?\d+(?:\.\d+)?(?:e[-+]?\d+)?")


def _console_examples() -> list[tuple[list[str], str]]:
    """The ``$ quaternio explain|convert ...`` commands of docs/cli.md and the output shown."""
    examples = []
    for block in re.findall(r"```console\n(.*?)```", DOCS.read_text(encoding="utf-8"), re.DOTALL):
        for command_line, shown in re.findall(r"^\$ (.*)\n((?:(?!\$ ).*\n)*)", block, re.M):
            args = shlex.split(command_line)
            if args[0] == "quaternio" and args[1] in {"explain", "convert"}:
                examples.append((args[1:], shown))
    return examples


def test_the_docs_page_shows_what_explain_and_convert_print() -> None:
    examples = _console_examples()
    assert len(examples) >= 4
    for args, shown in examples:
        result = run(*args)
        assert result.returncode == 0, (args, result.stderr)
        # The words exactly; the numbers to rounding (another libm may differ in a last digit).
        assert _NUMBER.sub("#", result.stdout) == _NUMBER.sub("#", shown), args
        got = [float(x) for x in _NUMBER.findall(result.stdout)]
        expected = [float(x) for x in _NUMBER.findall(shown)]
        assert_allclose(got, expected, rtol=1e-14, atol=1e-15, err_msg=" ".join(args))


def test_the_docs_pictures_are_there_as_their_commands_say() -> None:
    # Each picture of docs/cli.md follows the render command that made it, at its size.
    text = DOCS.read_text(encoding="utf-8")
    pairs = re.findall(r"```bash\n(quaternio render .*)\n```\n\n!\[[^\]]+\]\(([^)]+)\)", text)
    assert len(pairs) >= 3
    shown = set()
    for command_line, picture in pairs:
        args = shlex.split(command_line)
        assert args[args.index("-o") + 1] == f"docs/{picture}"
        width, height = map(int, args[args.index("--size") + 1 : args.index("--size") + 3])
        png = (DOCS.parent / picture).read_bytes()
        assert png[:8] == b"\x89PNG\r\n\x1a\n"
        assert struct.unpack(">II", png[16:24]) == (width, height)  # the IHDR chunk
        shown.add(picture)
    assert shown == {f"images/{p.name}" for p in (DOCS.parent / "images").glob("*.png")}
