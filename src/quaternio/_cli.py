"""The ``quaternio`` command (also ``python -m quaternio``).

Subcommands: ``explain`` (a rotation about an arbitrary axis worked the
lecture's ways), ``convert`` (between rotation representations), ``transform``
(rotate and translate every point of a point or mesh file), ``render`` (a
picture of a rotation) and ``demo``. Each parses its arguments here and calls
the library's functions; the file formats are in ``_files.py``, the pictures in
``_render.py``, the explanation in ``_explain.py``.

Errors are one line on standard error, ``quaternio: error: ...``, with exit
status 2 for a bad command line (``UsageError``) and 1 for bad data; a
traceback only with ``--debug``.
"""

from __future__ import annotations

import argparse
import itertools
import json
import math
import os
import signal
import sys
import textwrap
import warnings
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import Any, NoReturn, TextIO

import numpy as np
import numpy.typing as npt

from . import _algebra, _conversions, _euler, _files, dual
from ._errors import CommandError, DataError, UsageError
from ._explain import DEFAULT_AXIS, DEFAULT_VECTOR, as_json, as_text, explain
from ._notation import format_quaternion, parse_quaternion
from ._rotation import rotate
from ._version import __version__

FloatArray = npt.NDArray[np.floating[Any]]

PROG = "quaternio"


class _Parser(argparse.ArgumentParser):
    """argparse, with its usage errors as one line: ``quaternio: error: ...`` (status 2)."""

    def error(self, message: str) -> NoReturn:
        hint = f" (see '{self.prog} --help')"
        self.exit(2, f"{PROG}: error: {message}{hint}\n")


def _examples(text: str) -> str:
    return "examples:\n" + textwrap.indent(textwrap.dedent(text).strip("\n"), "  ")


def _parser(name: str, subparsers: Any, help: str, description: str, examples: str) -> Any:
    return subparsers.add_parser(
        name,
        help=help,
        description=textwrap.fill(description, 79),
        epilog=_examples(examples),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )


# ---------------------------------------------------------------- rotations


def _add_rotation(parser: argparse.ArgumentParser, *, required: bool) -> None:
    group = parser.add_argument_group(
        "the rotation (one of these)",
        "Angles are radians unless --degrees is given.",
    )
    choice = group.add_mutually_exclusive_group(required=required)
    choice.add_argument(
        "--axis",
        nargs=3,
        type=float,
        metavar=("X", "Y", "Z"),
        help="rotate about this axis (any length but zero) by --angle",
    )
    choice.add_argument(
        "--quat",
        nargs=4,
        type=float,
        metavar=("W", "X", "Y", "Z"),
        help="the quaternion w + xi + yj + zk, scalar first (any length but zero)",
    )
    choice.add_argument(
        "--euler",
        nargs="+",
        metavar="VALUE",
        help="Euler angles: a sequence, then one angle per axis, e.g. --euler ZYX 30 10 0"
        " (upper case intrinsic, lower case extrinsic)",
    )
    choice.add_argument(
        "--rotvec",
        nargs=3,
        type=float,
        metavar=("X", "Y", "Z"),
        help="the rotation vector: the axis scaled by the angle",
    )
    choice.add_argument(
        "--matrix",
        nargs=9,
        type=float,
        metavar=tuple(f"M{row}{column}" for row in (1, 2, 3) for column in (1, 2, 3)),
        help="a 3x3 rotation matrix, nine numbers row by row",
    )
    group.add_argument("--angle", type=float, metavar="A", help="the angle about --axis")
    group.add_argument("--degrees", action="store_true", help="angles are in degrees")


def _finite(name: str, values: Sequence[float]) -> FloatArray:
    array = np.array(values, dtype=np.float64)
    if not np.isfinite(array).all():
        raise UsageError(f"argument {name}: expected finite numbers, got {list(values)}")
    return array


def _rotation(args: argparse.Namespace) -> FloatArray | None:
    """The rotation the arguments name, as a unit quaternion, or None if none is named."""
    if args.angle is not None and args.axis is None:
        raise UsageError("argument --angle: goes with --axis X Y Z")
    if args.axis is not None:
        if args.angle is None:
            raise UsageError("argument --axis: needs --angle A too")
        axis = _finite("--axis", args.axis)
        angle = _finite("--angle", [args.angle])[0]
        if not axis.any():
            raise UsageError("argument --axis: the zero vector has no direction")
        return _conversions.from_axis_angle(axis, angle, degrees=args.degrees)
    if args.quat is not None:
        q = _finite("--quat", args.quat)
        if not q.any():
            raise UsageError("argument --quat: the zero quaternion is not a rotation")
        # q v q⁻¹ is the same for every length of q: the rotation is q's direction.
        return _algebra.normalize(q)
    if args.euler is not None:
        seq, *texts = args.euler
        angles = _finite("--euler", [_number("--euler", t) for t in texts])
        if len(angles) != len(seq):
            raise UsageError(
                f"argument --euler: the sequence {seq!r} needs {len(seq)} angles, got {len(angles)}"
            )
        try:
            return _euler.from_euler(seq, angles, degrees=args.degrees)
        except ValueError as error:
            raise UsageError(f"argument --euler: {error}") from None
    if args.rotvec is not None:
        return _conversions.from_rotvec(_finite("--rotvec", args.rotvec), degrees=args.degrees)
    if args.matrix is not None:
        m = _finite("--matrix", args.matrix).reshape(3, 3)
        return _from_rotation_matrix("argument --matrix", m)
    return None


def _from_rotation_matrix(
    name: str, m: FloatArray, error: type[CommandError] = UsageError
) -> FloatArray:
    """The rotation of a 3x3 matrix, refusing (with ``error``) what is not close to one."""
    if not np.isfinite(m).all():
        raise error(f"{name}: expected finite numbers")
    if np.linalg.det(m) <= 0:
        raise error(f"{name}: not a rotation matrix (its determinant is ≤ 0)")
    departure = float(np.abs(m.T @ m - np.eye(3)).max())
    if departure > 1e-3:  # printed matrices round their entries: take the nearest rotation
        raise error(
            f"{name}: not a rotation matrix (MᵀM differs from the identity by {departure:.3g})"
        )
    return _conversions.from_matrix(m)


def _number(name: str, text: str) -> float:
    try:
        return float(text)
    except ValueError:
        raise UsageError(f"argument {name}: expected a number, got {text!r}") from None


def _describe(q: FloatArray) -> str:
    axis, angle = _conversions.to_axis_angle(q, degrees=True)
    shown = ", ".join(f"{v:.6g}" for v in axis + 0.0)
    return f"{float(angle):.6g}° about [{shown}] (q = {format_quaternion(q, digits=6)})"


# ---------------------------------------------------------------- explain


def _explain(args: argparse.Namespace) -> int:
    angle = args.angle
    if angle is None:
        angle = 90.0 if args.degrees else math.pi / 2
    e = explain(args.axis, angle, args.vector, degrees=args.degrees)
    if args.json:
        print(json.dumps(as_json(e), indent=2))
    else:
        print(as_text(e))
    return 0


# ---------------------------------------------------------------- convert

# The representations `convert` reads and writes: how many numbers a row has,
# how to make quaternions of rows, and rows of quaternions.
_SIZES = {
    "quat": 4,
    "xyzw": 4,
    "axis-angle": 4,
    "rotvec": 3,
    "mrp": 3,
    "matrix": 9,
    "homogeneous": 16,
}
REPRESENTATIONS = [
    "quat",
    "xyzw",
    "text",
    "axis-angle",
    "rotvec",
    "euler:SEQ",
    "mrp",
    "matrix",
    "homogeneous",
]


def _representation(name: str, option: str) -> tuple[str, str | None]:
    """``(kind, euler sequence or None)`` of a REP argument."""
    if name.startswith("euler:"):
        seq = name[len("euler:") :]
        try:
            if option == "--to":
                _euler.to_euler(np.array([1.0, 0.0, 0.0, 0.0]), seq)
            else:
                _euler.from_euler(seq, np.zeros(len(seq)))
        except ValueError as error:
            raise UsageError(f"argument {option}: {error}") from None
        return "euler", seq
    if name in _SIZES or name == "text":
        return name, None
    raise UsageError(
        f"argument {option}: expected one of {', '.join(REPRESENTATIONS)}, got {name!r}"
    )


def _row_size(kind: str, seq: str | None) -> int:
    return len(seq) if seq is not None else _SIZES[kind]


def _to_quaternions(
    kind: str, seq: str | None, rows: FloatArray, degrees: bool, where: list[str]
) -> FloatArray:
    if kind == "quat":
        return rows
    if kind == "xyzw":
        return _conversions.from_xyzw(rows)
    if kind == "axis-angle":
        return _conversions.from_axis_angle(rows[:, :3], rows[:, 3], degrees=degrees)
    if kind == "rotvec":
        return _conversions.from_rotvec(rows, degrees=degrees)
    if kind == "mrp":
        return _conversions.from_mrp(rows)
    if kind == "euler":
        assert seq is not None
        return _euler.from_euler(seq, rows[:, 0] if len(seq) == 1 else rows, degrees=degrees)
    if kind == "matrix":
        matrices = rows.reshape(-1, 3, 3)
    else:
        h = rows.reshape(-1, 4, 4)
        for row, place in zip(h, where, strict=True):
            if not np.array_equal(row[3], [0, 0, 0, 1]) or row[:3, 3].any():
                raise DataError(
                    f"{place}: a homogeneous transform with a translation or another last"
                    " row than 0 0 0 1 is not a rotation"
                )
        matrices = h[:, :3, :3]
    return np.array(
        [
            _from_rotation_matrix(place, m, DataError)
            for m, place in zip(matrices, where, strict=True)
        ]
    )


def _from_quaternions(kind: str, seq: str | None, q: FloatArray, degrees: bool) -> FloatArray:
    if kind == "quat":
        return q
    if kind == "xyzw":
        return _conversions.to_xyzw(q)
    if kind == "axis-angle":
        axis, angle = _conversions.to_axis_angle(q, degrees=degrees)
        # q is a batch here (rows of the input): the angle is an array.
        return np.concatenate([axis, np.asarray(angle)[:, None]], axis=1)
    if kind == "rotvec":
        return _conversions.to_rotvec(q, degrees=degrees)
    if kind == "mrp":
        return _conversions.to_mrp(q)
    if kind == "euler":
        assert seq is not None
        return _euler.to_euler(q, seq, degrees=degrees)
    if kind == "matrix":
        return _conversions.to_matrix(q).reshape(-1, 9)
    return _conversions.to_homogeneous(q).reshape(-1, 16)


def _split(line: str) -> list[str]:
    return line.replace(",", " ").split()


def _rows_of(values: list[str], stdin: TextIO, source: str) -> Iterator[tuple[str, str]]:
    """``(where, text)`` of each row: the arguments as one row, or each line of stdin."""
    if values:
        yield "the arguments", " ".join(values)
        return
    for number, line in enumerate(stdin, start=1):
        if line.strip():
            yield f"{source}, line {number}", line.strip()


def _numbers(place: str, text: str, kind: str, size: int) -> list[float]:
    """The numbers of one row, which must be ``size`` finite ones (``kind``: the REP's name)."""
    if kind == "text":
        try:
            numbers = list(parse_quaternion(text))
        except ValueError as error:
            raise DataError(f"{place}: {error}") from None
    else:
        fields = _split(text)
        if len(fields) != size:
            raise DataError(f"{place}: {kind} takes {size} numbers, got {len(fields)}")
        numbers = []
        for field in fields:
            try:
                numbers.append(float(field))
            except ValueError:
                raise DataError(f"{place}: expected a number, got {field!r}") from None
    if not all(map(math.isfinite, numbers)):
        raise DataError(f"{place}: expected finite numbers, got {text!r}")
    return numbers


def _convert(args: argparse.Namespace) -> int:
    source_kind, source_seq = _representation(args.source, "--from")
    target_kind, target_seq = _representation(args.target, "--to")
    size = 4 if source_kind == "text" else _row_size(source_kind, source_seq)
    rows = _rows_of(args.values, sys.stdin, "standard input")
    while True:  # in batches, so that standard input of any length streams
        batch = list(itertools.islice(rows, 4096))
        if not batch:
            return 0
        where = [place for place, _ in batch]
        numbers = np.array([_numbers(place, text, args.source, size) for place, text in batch])
        if source_kind == "text":
            q = numbers
        else:
            q = _to_quaternions(source_kind, source_seq, numbers, args.degrees, where)
        if target_kind == "text":
            lines = [format_quaternion(item) for item in q]
        else:
            converted = _from_quaternions(target_kind, target_seq, q, args.degrees)
            lines = [" ".join(repr(float(v)) for v in item) for item in converted]
        print("\n".join(lines))


# ---------------------------------------------------------------- transform, render, demo


def _vector_option(args: argparse.Namespace, name: str) -> FloatArray:
    value = getattr(args, name)
    return np.zeros(3) if value is None else _finite(f"--{name}", value)


def _transform(args: argparse.Namespace) -> int:
    q = _rotation(args)
    assert q is not None  # the group is required
    center = _vector_option(args, "center")
    translation = _vector_option(args, "translation")
    # p' = R (p − c) + c + t = R p + (c + t − R c): one rigid motion, applied in one pass.
    motion = dual.from_rotation_translation(q, center + translation - rotate(q, center))

    def points(p: FloatArray) -> FloatArray:
        return dual.transform(motion, p)

    def directions(d: FloatArray) -> FloatArray:
        return rotate(q, d)

    if args.chunk_size < 1:
        raise UsageError(
            f"argument --chunk-size: expected a positive number, got {args.chunk_size}"
        )
    count = _files.transform_file(
        Path(args.input),
        Path(args.output),
        points,
        directions,
        force=args.force,
        chunk_points=args.chunk_size,
    )
    print(
        f"{args.output}: {count} points of {args.input} rotated by {_describe(q)}"
        + (f", translated by {translation.tolist()}" if translation.any() else "")
    )
    return 0


def _size(args: argparse.Namespace) -> tuple[int, int]:
    width, height = args.size
    if not (16 <= width <= 8192 and 16 <= height <= 8192):
        raise UsageError(f"argument --size: expected 16 to 8192 pixels each, got {width} {height}")
    return width, height


def _render(args: argparse.Namespace) -> int:
    from . import _render

    q = _rotation(args)
    assert q is not None
    _render.render(
        Path(args.output),
        q,
        source=None if args.input is None else Path(args.input),
        center=_vector_option(args, "center"),
        size=_size(args),
        force=args.force,
    )
    print(f"{args.output}: rotated {_describe(q)}")
    return 0


DEMO_PICTURE = "quaternio-demo.png"
DEMO_AXIS = (1.0, 1.0, 1.0)  # tilted: the hard way needs both alignment angles
DEMO_ANGLE_DEGREES = 120.0


def _demo(args: argparse.Namespace) -> int:
    from . import _render

    e = explain(DEFAULT_AXIS, math.pi / 2, DEFAULT_VECTOR)
    print(as_text(e))
    print()
    q = _conversions.from_axis_angle(DEMO_AXIS, DEMO_ANGLE_DEGREES, degrees=True)
    target = Path(DEMO_PICTURE)
    _render.render(target, q, source=None, center=np.zeros(3), size=(960, 720), force=True)
    print(f"The picture: {target.resolve()}, the shipped model rotated {_describe(q)}.")
    return 0


# ---------------------------------------------------------------- the parser


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog=PROG,
        description="Quaternions and 3D rotations on the command line: explain a rotation the"
        " lecture's ways, convert between representations, rotate point and mesh files, draw"
        " the rotation.",
        epilog=_examples("""
            quaternio demo
            quaternio explain --axis 1 1 1 --angle 120 --degrees
            quaternio convert --from axis-angle --to quat 0 0 1 90 --degrees
            quaternio transform scan.npy turned.npy --euler ZYX 30 0 0 --degrees
            quaternio render --axis 1 1 0 --angle 90 --degrees -o turned.png
            """),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"{PROG} {__version__}")
    parser.add_argument("--debug", action="store_true", help="show a traceback on errors")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)

    p = _parser(
        "explain",
        subparsers,
        "a rotation about an arbitrary axis, the lecture's ways",
        "Rotate a vector about an axis the hard way (elementary rotations that turn the"
        " axis onto z and back), by Rodrigues' formula, by the quaternion sandwich"
        " q v q⁻¹ and by the homogeneous matrix H, and show that they agree. With no"
        " options: the lecture's example, x̂ rotated 90° about ẑ.",
        """
            quaternio explain                      # x̂ rotated 90° about ẑ gives ŷ
            quaternio explain --axis 1 1 1 --angle 120 --degrees --vector 1 0 0
            quaternio explain --json | python -m json.tool
            """,
    )
    p.add_argument(
        "--axis",
        nargs=3,
        type=float,
        default=DEFAULT_AXIS,
        metavar=("X", "Y", "Z"),
        help="the axis (any length but zero; default 0 0 1)",
    )
    p.add_argument(
        "--angle",
        type=float,
        metavar="A",
        help="the angle, radians unless --degrees (default: 90°)",
    )
    p.add_argument("--degrees", action="store_true", help="the angle is in degrees")
    p.add_argument(
        "--vector",
        nargs=3,
        type=float,
        default=DEFAULT_VECTOR,
        metavar=("X", "Y", "Z"),
        help="the vector to rotate (default 1 0 0)",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object, full precision")
    p.set_defaults(run=_explain)

    p = _parser(
        "convert",
        subparsers,
        "convert rotations between representations",
        "Read rotations in one representation and write them in another, one row per"
        " line. REP is one of: quat (w x y z), xyzw, text (1 + 2i - 3j + 0.5k),"
        " axis-angle (x y z angle), rotvec, euler:SEQ (e.g. euler:ZYX intrinsic,"
        " euler:xyz extrinsic), mrp, matrix (9 numbers, row by row), homogeneous (16)."
        " The values are the arguments, or else each line of standard input (numbers"
        " separated by commas or spaces). Numbers are written in full, so they read back"
        " bit for bit. Quaternion to quaternion only reorders: nothing is normalized.",
        """
            quaternio convert --from axis-angle --to quat 0 0 1 90 --degrees
            quaternio convert --from quat --to euler:ZYX --degrees 0.5 0.5 0.5 0.5
            quaternio convert --from xyzw --to matrix < poses.csv
            """,
    )
    p.add_argument(
        "--from", dest="source", required=True, metavar="REP", help="the representation read"
    )
    p.add_argument(
        "--to", dest="target", required=True, metavar="REP", help="the representation written"
    )
    p.add_argument("--degrees", action="store_true", help="angles are in degrees, read and written")
    p.add_argument(
        "values",
        nargs="*",
        metavar="VALUES",
        help="one row of numbers (or the text form); none: read standard input",
    )
    p.set_defaults(run=_convert)

    p = _parser(
        "transform",
        subparsers,
        "rotate and translate every point of a file",
        "Rotate every point of INPUT about --center (default the origin), then translate"
        " it by --translation, and write OUTPUT. Formats by extension: .npy (an (n, 3)"
        " array of any float dtype, kept), .csv (three numeric columns; a header line is"
        " kept), and the meshes .ply, .obj, .stl, .off, .glb, .gltf (with the 'mesh'"
        " extra: pip install 'quaternio[mesh]'); faces, colours and other properties are"
        " kept and normals are rotated. OUTPUT is written to a temporary file and renamed"
        " into place when complete; an existing OUTPUT needs --force.",
        """
            quaternio transform scan.npy turned.npy --axis 0 0 1 --angle 90 --degrees
            quaternio transform part.stl placed.stl --quat 0.7071 0 0 0.7071 --translation 0 0 5
            quaternio transform bunny.ply turned.ply --euler ZYX 30 10 0 --degrees --center 0 0.1 0
            """,
    )
    p.add_argument("input", metavar="INPUT", help="the file read")
    p.add_argument("output", metavar="OUTPUT", help="the file written")
    _add_rotation(p, required=True)
    p.add_argument(
        "--translation",
        nargs=3,
        type=float,
        metavar=("X", "Y", "Z"),
        help="added after the rotation",
    )
    p.add_argument(
        "--center",
        nargs=3,
        type=float,
        metavar=("X", "Y", "Z"),
        help="the point the rotation turns about (default the origin)",
    )
    p.add_argument("--force", action="store_true", help="replace OUTPUT if it exists")
    p.add_argument(
        "--chunk-size",
        type=int,
        default=_files.CHUNK_POINTS,
        metavar="N",
        help=f"points read and written at a time, at most (default {_files.CHUNK_POINTS})",
    )
    p.set_defaults(run=_transform)

    p = _parser(
        "render",
        subparsers,
        "draw a model before and after a rotation",
        "Draw INPUT (a point or mesh file; default a small model shipped with quaternio)"
        " before and after the rotation, with the axis through --center and the arc a"
        " point travels; q and the angle are in the title. A .gif output animates the"
        " rotation along its slerp path. Needs the 'viz' extra: pip install"
        " 'quaternio[viz]'.",
        """
            quaternio render --axis 1 1 0 --angle 90 --degrees -o turned.png
            quaternio render bunny.ply --euler ZYX 45 0 0 --degrees -o bunny.gif --size 480 480
            """,
    )
    p.add_argument("input", nargs="?", metavar="INPUT", help="the model (default: the shipped one)")
    _add_rotation(p, required=True)
    p.add_argument(
        "-o",
        "--output",
        required=True,
        metavar="FILE",
        help="the picture written: .png, or .gif for an animation",
    )
    p.add_argument(
        "--size",
        nargs=2,
        type=int,
        default=(800, 600),
        metavar=("W", "H"),
        help="the picture's size in pixels (default 800 600)",
    )
    p.add_argument(
        "--center",
        nargs=3,
        type=float,
        metavar=("X", "Y", "Z"),
        help="the point the rotation turns about (default the origin)",
    )
    p.add_argument("--force", action="store_true", help="replace the picture if it exists")
    p.set_defaults(run=_render)

    p = _parser(
        "demo",
        subparsers,
        "the lecture's example, explained and drawn",
        f"Explain the lecture's example (x̂ rotated 90° about ẑ) and write {DEMO_PICTURE}"
        " in the current folder (replacing an earlier one): the shipped model rotated about"
        " a tilted axis. Needs the 'viz' extra for the picture.",
        """
            quaternio demo
            """,
    )
    p.set_defaults(run=_demo)
    return parser


# ---------------------------------------------------------------- main


def _show_warning(
    message: Warning | str,
    category: type[Warning],
    filename: str,
    lineno: int,
    file: TextIO | None = None,
    line: str | None = None,
) -> None:
    print(f"{PROG}: warning: {message}", file=sys.stderr)


def _terminate(signum: int, frame: object) -> NoReturn:
    raise SystemExit(128 + signum)  # unwinds: temporary files are removed on the way


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command with ``argv`` (default ``sys.argv[1:]``); return its exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return 2
    warnings.showwarning = _show_warning
    signal.signal(signal.SIGTERM, _terminate)
    run: Callable[[argparse.Namespace], int] = args.run
    try:
        return run(args)
    except CommandError as error:
        if args.debug:
            raise
        print(f"{PROG}: error: {error}", file=sys.stderr)
        return error.status
    except BrokenPipeError:
        # The reader went away (`quaternio convert ... | head`): not an error of ours.
        sys.stdout = open(os.devnull, "w")  # noqa: SIM115 (Python's exit flushes stdout)
        return 1
    except OSError as error:
        if args.debug:
            raise
        where = f"{error.filename}: " if error.filename else ""
        print(f"{PROG}: error: {where}{error.strerror or error}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print(f"{PROG}: interrupted", file=sys.stderr)
        return 130
    except Exception as error:  # a bug of ours: still one line, the traceback on request
        if args.debug:
            raise
        print(
            f"{PROG}: error: internal error ({type(error).__name__}: {error});"
            " rerun with --debug for the traceback",
            file=sys.stderr,
        )
        return 1
