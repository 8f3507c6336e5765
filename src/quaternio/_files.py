"""Files for the ``quaternio`` command: writing atomically, and the point and mesh formats.

Nothing is lost: every output is written to a temporary file in the target's
folder and renamed over the target only when complete (``replacing``), so a
failure or Ctrl-C half way leaves an earlier file at that path as it was, and no
temporary file behind.

The formats, by extension (any case), one function family each:

- ``.npy``: an ``(n, 3)`` array of float16, float32 or float64, either byte
  order, C or Fortran order, all kept. Streamed in chunks with plain reads;
  float16 computes in float32. Refused: integers, complex numbers, objects
  (never unpickled), structured arrays, long double (convert it to float64
  first: the core computes in float32 and float64), other shapes, a size that
  disagrees with the header.
- ``.csv``: three numbers a row, separated by commas, tabs or spaces; one header
  line (the first, if it is not all numbers) kept byte for byte; the delimiter
  (one space for any run of blanks) and the line ending kept; blank lines
  dropped; numbers written in the shortest form that reads back bit for bit.
  Streamed in chunks of lines.
- ``.ply`` to ``.ply``: streamed in chunks of vertices, every byte kept but the
  moved x, y, z and turned nx, ny, nz, each written back in its own type (float
  or double; in ASCII as the shortest text that reads back as that value, one
  space between the values of a vertex line): the header and its comments,
  colours and other properties, faces and other elements, the byte order. No
  extra is needed. (A PLY whose vertices this cannot find in place, such as one
  with list properties ahead of them in a binary file or integer coordinates,
  goes through trimesh like the other meshes.)
- the other meshes, through trimesh (the ``mesh`` extra), read whole with
  ``process=False`` (and ``maintain_order`` for OBJ), so vertices keep their
  order and faces their indices; vertex normals read from the file are turned,
  face normals follow the triangles. What is kept is what trimesh reads and
  writes: ``.obj`` (normals and UVs, 17 decimals; the material library is not
  rewritten, several objects become one), ``.stl`` (ASCII or binary as read;
  binary is float32 by the format; facet normals recomputed), ``.off`` (17
  decimals; no colours), ``.glb`` / ``.gltf`` (float32 by the format; normals,
  UVs, materials and the scene's nodes kept; a mesh a node places is moved in
  the scene's frame; a ``.gltf`` is written with its buffers embedded), a PLY
  written through trimesh (float32 coordinates, vertex colours and normals).
  A mesh may be written in another mesh format.

Every header is checked against the file's size before anything is allocated
from its counts (a ``.npy`` shape, PLY element counts, OFF counts, a binary
STL's triangle count, a GLB's length).
"""

from __future__ import annotations

import contextlib
import dataclasses
import importlib
import io
import itertools
import json
import os
import shutil
import struct
import sys
import tempfile
import warnings
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from ._errors import CommandError, DataError, MissingExtraError, UsageError

FloatArray = npt.NDArray[np.floating[Any]]
IntArray = npt.NDArray[np.integer[Any]]
Motion = Callable[[FloatArray], FloatArray]  # points (or directions) in, moved ones out


def _same_file(a: Path, b: Path) -> bool:
    try:
        return os.path.samefile(a, b)
    except OSError:
        return False


@contextlib.contextmanager
def replacing(target: Path, *, force: bool, source: Path | None = None) -> Iterator[Path]:
    """Yield a temporary path beside ``target``; rename it to ``target`` once the block ends.

    An existing ``target`` (or one that is ``source``) needs ``force``. If the
    block raises (or is interrupted), the temporary file is removed and
    ``target`` is untouched. The new file gets the mode the old one had, or
    the one the umask gives a new file.
    """
    target = Path(target)
    if source is not None and _same_file(source, target) and not force:
        raise UsageError(f"{target}: is the input file; pass --force to write over it")
    if target.is_dir():
        raise UsageError(f"{target}: is a folder, not a file")
    if target.exists() and not force:
        raise CommandError(f"{target}: already exists; pass --force to replace it")
    folder = target.parent
    if not folder.is_dir():
        raise UsageError(f"{target}: the folder {str(folder)!r} does not exist")
    if target.exists():
        mode = target.stat().st_mode & 0o7777
    else:
        umask = os.umask(0)
        os.umask(umask)
        mode = 0o666 & ~umask
    handle, name = tempfile.mkstemp(dir=folder, prefix=f".{target.name}.", suffix=".tmp")
    os.close(handle)
    temporary = Path(name)
    try:
        yield temporary
        os.chmod(temporary, mode)
        with open(temporary, "rb+") as written:
            os.fsync(written.fileno())  # the bytes are on disk before the name is
        os.replace(temporary, target)
    except BaseException:
        temporary.unlink(missing_ok=True)
        raise


# Points read, transformed and written at a time: 6 MiB of float64 coordinates.
CHUNK_POINTS = 1 << 18

# ---------------------------------------------------------------- the formats


@dataclasses.dataclass(frozen=True)
class _Job:
    """One ``transform_file`` call: the files, their extensions and the motion."""

    source: Path
    target: Path
    kind: str  # the input's extension, lower case
    written: str  # the output's
    size: int  # the input's, in bytes
    points: Motion
    directions: Motion
    force: bool
    chunk_points: int


@dataclasses.dataclass(frozen=True)
class _Family:
    """The formats one pair of functions reads and writes; a file becomes another of its family."""

    name: str
    transform: Callable[[_Job], int]  # write job.target; the number of points
    read: Callable[[Path, str, int], tuple[FloatArray, IntArray | None]]  # (path, kind, size)


def _extension(path: Path, role: str) -> str:
    """The lower-case extension of ``path``, refusing one no format has."""
    extension = path.suffix.lower()
    if extension not in FORMATS:
        known = ", ".join(FORMATS)
        got = f"{extension!r}" if extension else "none"
        raise UsageError(f"{path}: unsupported {role} extension {got}; expected one of {known}")
    return extension


def _check_readable(source: Path) -> int:
    """The size of ``source``, refusing a missing, unreadable or empty file."""
    if not source.exists():
        raise CommandError(f"{source}: no such file")
    if source.is_dir():
        raise CommandError(f"{source}: is a folder, not a file")
    if not os.access(source, os.R_OK):
        raise CommandError(f"{source}: cannot be read (permission denied)")
    size = source.stat().st_size
    if size == 0:
        raise DataError(f"{source}: is empty")
    return size


@contextlib.contextmanager
def _progress(total: int, unit: str) -> Iterator[Callable[[int], None]]:
    """A progress bar on a terminal's standard error (tqdm, if installed) for long runs.

    Nothing is shown when standard error is not a terminal or tqdm is missing,
    and nothing for a run that ends within a second (tqdm's ``delay``).
    """
    bar: Any = None
    if sys.stderr.isatty():
        try:
            tqdm: Any = importlib.import_module("tqdm")
        except ImportError:
            pass
        else:
            bar = tqdm.tqdm(
                total=total, unit=unit, unit_scale=True, delay=1.0, leave=False, file=sys.stderr
            )
    try:
        yield (lambda done: None) if bar is None else bar.update
    finally:
        if bar is not None:
            bar.close()


def transform_file(
    source: Path,
    target: Path,
    points: Motion,
    directions: Motion,
    *,
    force: bool,
    chunk_points: int = CHUNK_POINTS,
) -> int:
    """Write ``target``: ``source`` with every point ``p`` replaced by ``points(p)``.

    Normals and other directions go through ``directions``; everything else in the
    file (faces, colours, other properties, a CSV header) is kept. The format is
    that of each file's extension (case-insensitive): ``.npy``, ``.csv``, or a mesh
    (``.ply``, ``.obj``, ``.stl``, ``.off``, ``.glb``, ``.gltf``, through trimesh).
    A ``.npy``, ``.csv`` or PLY to PLY is streamed ``chunk_points`` points at a
    time, so memory stays bounded by the chunk, not the file; other meshes are
    read whole. A mesh may be
    written in another mesh format (what the target format cannot hold is lost);
    a point file only in its own format. Nothing is written if anything is wrong:
    ``target`` is replaced atomically (``replacing``). Returns the number of points.

    Raises UsageError for an unsupported extension or a change of family,
    CommandError for a missing or unreadable input or an existing output without
    ``force``, DataError for a file whose content is not what its format says,
    MissingExtraError where a mesh format needs trimesh.
    """
    source, target = Path(source), Path(target)
    kind = _extension(source, "input")
    written = _extension(target, "output")
    family = FORMATS[kind]
    if family.name != FORMATS[written].name:
        raise UsageError(
            f"{target}: cannot write a {written} file from a {kind} file; the output's"
            " format must be the input's"
            + (" (any mesh format to any other)" if family.name == "mesh" else "")
        )
    size = _check_readable(source)
    job = _Job(source, target, kind, written, size, points, directions, force, chunk_points)
    return family.transform(job)


def read_model(source: Path) -> tuple[FloatArray, IntArray | None]:
    """The points of a ``.npy``, ``.csv`` or mesh file, shape ``(n, 3)`` float64, and its faces.

    The faces are an ``(m, 3)`` array of indices into the points for a mesh
    (a glTF scene's meshes placed where its nodes put them, one set of points),
    and None for a point file or a mesh of points only. The checks and the
    errors are those of ``transform_file``.
    """
    source = Path(source)
    kind = _extension(source, "input")
    return FORMATS[kind].read(source, kind, _check_readable(source))


# ---------------------------------------------------------------- .npy


@dataclasses.dataclass(frozen=True)
class _NpyLayout:
    """Where a ``.npy`` file's ``(count, 3)`` array lies: its dtype, order and first byte."""

    dtype: np.dtype[Any]
    count: int
    fortran: bool
    offset: int

    @property
    def compute(self) -> type[np.floating[Any]]:
        # float16 has no loops of its own: it computes in float32 and is rounded back.
        return np.float32 if self.dtype.itemsize <= 4 else np.float64


def _npy_layout(source: Path, size: int) -> _NpyLayout:
    """Read and check a ``.npy`` header (never the data, never a pickle)."""
    fmt = np.lib.format
    with open(source, "rb") as file:
        try:
            version = fmt.read_magic(file)
            if version == (1, 0):
                shape, fortran, dtype = fmt.read_array_header_1_0(file)
            elif version == (2, 0):
                shape, fortran, dtype = fmt.read_array_header_2_0(file)
            else:
                raise ValueError(f"format version {version[0]}.{version[1]} is not supported")
        except (ValueError, SyntaxError, TypeError, OSError) as error:
            raise DataError(f"{source}: not a .npy file ({_one_line(error)})") from None
        offset = file.tell()
    holds = f"{source}: holds an array of {dtype}"
    if dtype.hasobject:
        raise DataError(f"{source}: holds Python objects (pickled); expected (n, 3) floats")
    if dtype.names is not None or dtype.subdtype is not None:
        raise DataError(f"{holds} (structured); expected an (n, 3) array of floats")
    if dtype.kind != "f":
        what = {"i": "integers", "u": "integers", "b": "booleans", "c": "complex numbers"}
        raise DataError(
            f"{holds} ({what.get(dtype.kind, 'not numbers')}); expected an (n, 3) array of"
            " floats (float16, float32 or float64)"
        )
    if dtype.itemsize > 8:
        raise DataError(
            f"{holds} (long double); quaternio computes in float32 and float64:"
            " convert it first, e.g. with a.astype(np.float64)"
        )
    if len(shape) != 2 or shape[1] != 3:
        raise DataError(f"{source}: holds an array of shape {shape}; expected (n, 3)")
    count = int(shape[0])
    need = count * 3 * dtype.itemsize
    if size - offset < need:
        raise DataError(
            f"{source}: is truncated: its header says {count} points ({need} bytes of data),"
            f" the file holds {size - offset} bytes"
        )
    if size - offset > need:
        raise DataError(
            f"{source}: has {size - offset - need} bytes after the {count} points its header"
            " describes"
        )
    return _NpyLayout(dtype, count, bool(fortran), offset)


def _read_exactly(file: io.BufferedReader, into: npt.NDArray[np.uint8], source: object) -> None:
    view = into.data
    done = 0
    while done < len(view):
        got = file.readinto(view[done:])
        if not got:
            raise DataError(f"{source}: ended early (was it changed while being read?)")
        done += got


def _npy_rows(file: io.BufferedReader, layout: _NpyLayout, start: int, count: int) -> FloatArray:
    """Rows ``start`` to ``start + count`` of the array, in its own dtype, by plain reads."""
    item = layout.dtype.itemsize
    raw = np.empty(count * 3 * item, dtype=np.uint8)
    if layout.fortran:  # x, y, z each a column of `count` items, one after the other
        block = raw.view(layout.dtype).reshape(3, count)
        for column in range(3):
            file.seek(layout.offset + (column * layout.count + start) * item)
            _read_exactly(file, block[column].view(np.uint8), file.name)
        rows: FloatArray = block.T
        return rows
    file.seek(layout.offset + start * 3 * item)
    _read_exactly(file, raw, file.name)
    return raw.view(layout.dtype).reshape(count, 3)


def _write_rows(file: io.BufferedWriter, layout: _NpyLayout, start: int, rows: FloatArray) -> None:
    item = layout.dtype.itemsize
    if layout.fortran:
        for column in range(3):
            file.seek(layout.offset + (column * layout.count + start) * item)
            file.write(np.ascontiguousarray(rows[:, column]).view(np.uint8).data)
    else:
        file.write(np.ascontiguousarray(rows).reshape(-1).view(np.uint8).data)


def _npy_transform(job: _Job) -> int:
    """Check the header, then stream the array into the target (``_npy_stream``)."""
    layout = _npy_layout(job.source, job.size)
    with replacing(job.target, force=job.force, source=job.source) as temporary:
        _npy_stream(job.source, temporary, layout, job.points, job.chunk_points)
    return layout.count


def _npy_read(source: Path, kind: str, size: int) -> tuple[FloatArray, IntArray | None]:
    layout = _npy_layout(source, size)
    with open(source, "rb") as file:
        return _npy_rows(file, layout, 0, layout.count).astype(np.float64), None


def _npy_stream(
    source: Path, temporary: Path, layout: _NpyLayout, points: Motion, chunk_points: int
) -> None:
    """Stream the ``(n, 3)`` array of ``source`` through ``points`` into ``temporary``.

    The output has the input's dtype (byte order included) and memory order. The
    points are read with plain reads, ``chunk_points`` rows at a time (no memory
    map, whose pages would count as the process's memory), and each chunk is
    written before the next is read.
    """
    header = {
        "descr": np.lib.format.dtype_to_descr(layout.dtype),
        "fortran_order": layout.fortran,
        "shape": (layout.count, 3),
    }
    with open(source, "rb") as reading, open(temporary, "wb") as writing:
        np.lib.format.write_array_header_1_0(writing, header)
        out = dataclasses.replace(layout, offset=writing.tell())
        with _progress(layout.count, "pt") as advance:
            for start in range(0, layout.count, chunk_points):
                count = min(chunk_points, layout.count - start)
                rows = _npy_rows(reading, layout, start, count)
                moved = points(np.asarray(rows, dtype=layout.compute))
                _write_rows(writing, out, start, np.asarray(moved).astype(layout.dtype, copy=False))
                advance(count)


# ---------------------------------------------------------------- .csv

_DELIMITER_NAMES = {",": "commas", "\t": "tabs", " ": "spaces"}
# Lines of text (CSV rows, ASCII PLY vertices) read at a time, at most: their
# text, split or in NumPy's reader (four bytes a character), takes ten times the
# memory of their numbers.
TEXT_LINES = 1 << 15


@dataclasses.dataclass
class _CsvLayout:
    """What the first lines of a CSV file say: its header, delimiter and line ending."""

    header: bytes = b""
    delimiter: str | None = None  # None until the first row is seen
    newline: str = "\n"


def _fields(line: str, delimiter: str) -> list[str]:
    return line.split(",") if delimiter == "," else line.split()


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def _csv_error(source: Path, lines: list[str], first: int, delimiter: str) -> DataError:
    """The error of the first bad line in ``lines`` (numbered from ``first``)."""
    name = _DELIMITER_NAMES[delimiter]
    for number, line in enumerate(lines, start=first):
        if not line.strip():
            continue
        fields = _fields(line, delimiter)
        if len(fields) != 3:
            return DataError(
                f"{source}, line {number}: expected 3 numbers separated by {name},"
                f" got {len(fields)} field{'s' * (len(fields) != 1)}"
            )
        for field in fields:
            if not _is_number(field):
                return DataError(f"{source}, line {number}: expected a number, got {field!r}")
    last = first + len(lines) - 1
    return DataError(f"{source}, lines {first} to {last}: not three numbers on each line")


def _decode(source: Path, data: bytes, first: int) -> str:
    """The text of a chunk of lines numbered from ``first``; bytes not UTF-8 are a DataError."""
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as error:
        number = first + data.count(b"\n", 0, error.start)
        raise DataError(f"{source}, line {number}: not text (bytes that are not UTF-8)") from None


def _csv_blocks(
    source: Path, chunk_points: int
) -> tuple[_CsvLayout, Iterator[tuple[FloatArray, int]]]:
    """The layout of a CSV file and its rows, ``(values (k, 3), bytes read)`` a chunk at a time.

    The first non-blank line is a header if one of its fields is not a number;
    the delimiter is that of the first row: a comma, else a tab, else spaces.
    Blank lines are skipped. The layout is complete once the first block is out.
    A chunk is held as one string and parsed by NumPy's ``loadtxt`` (its C
    reader); only a chunk that fails is read again line by line, to name the line.
    """
    layout = _CsvLayout()

    def blocks() -> Iterator[tuple[FloatArray, int]]:
        with open(source, "rb") as file:
            first = 1
            while data := b"".join(itertools.islice(file, min(chunk_points, TEXT_LINES))):
                lines = data.count(b"\n") + (not data.endswith(b"\n"))
                text = _decode(source, data, first)
                size, data = len(data), b""
                number = first
                if layout.delimiter is None:
                    text, number = _csv_start(layout, text, first)
                values: FloatArray = np.empty((0, 3))
                if layout.delimiter is not None and text and not text.isspace():
                    values = _csv_values(
                        source, text.replace("\r\n", "\n"), number, layout.delimiter
                    )
                yield values, size
                first += lines

    return layout, blocks()


def _csv_values(source: Path, text: str, first: int, delimiter: str) -> FloatArray:
    """The ``(k, 3)`` numbers of a chunk of CSV lines, the first numbered ``first``."""
    try:
        with warnings.catch_warnings():  # a chunk of blank lines says so
            warnings.simplefilter("ignore")
            values = np.loadtxt(
                io.StringIO(text),
                delimiter="," if delimiter == "," else None,  # or any run of blanks
                comments=None,
                dtype=np.float64,
                ndmin=2,
                quotechar=None,
            )
    except ValueError:
        raise _csv_error(source, text.split("\n"), first, delimiter) from None
    if not len(values):
        return np.empty((0, 3))
    if values.shape[1] != 3:
        raise _csv_error(source, text.split("\n"), first, delimiter)
    return values


def _csv_start(layout: _CsvLayout, text: str, first: int) -> tuple[str, int]:
    """Find the header, delimiter and line ending in the first chunk (``text``, from line
    ``first``); the text from the first row on, and that row's number."""
    lines = text.split("\n")
    for index, line in enumerate(lines):
        if not line.strip():
            continue
        ended = index < len(lines) - 1
        if line.endswith("\r") and ended:
            layout.newline = "\r\n"
        if layout.header or all(map(_is_number, line.replace(",", " ").split())):
            layout.delimiter = "," if "," in line else "\t" if "\t" in line else " "
            return "\n".join(lines[index:]), first + index
        layout.header = (line + "\n" * ended).encode()  # kept byte for byte
    return "", first + len(lines)


def _csv_transform(job: _Job) -> int:
    with replacing(job.target, force=job.force, source=job.source) as temporary:
        return _csv_stream(job.source, temporary, job.size, job.points, job.chunk_points)


def _csv_read(source: Path, kind: str, size: int) -> tuple[FloatArray, IntArray | None]:
    blocks = [values for values, _ in _csv_blocks(source, CHUNK_POINTS)[1]]
    return np.concatenate([np.empty((0, 3)), *blocks]), None


def _csv_stream(source: Path, temporary: Path, size: int, points: Motion, chunk_points: int) -> int:
    """Stream the rows of a CSV file through ``points`` into ``temporary``.

    The header line is written as it was; each row as three numbers in Python's
    shortest round-trip form (they read back bit for bit), joined by the input's
    delimiter (a comma, a tab or one space), ending as the input's first row ends.
    """
    layout, blocks = _csv_blocks(source, chunk_points)
    count, header = 0, False
    with open(temporary, "wb") as writing, _progress(size, "B") as advance:
        for values, read in blocks:
            if layout.header and not header:
                header = True
                writing.write(layout.header)
                if not layout.header.endswith(b"\n"):  # the last line, without an end
                    writing.write(layout.newline.encode())
            if len(values):
                assert layout.delimiter is not None
                moved = np.asarray(points(values), dtype=np.float64)
                row = layout.delimiter.join(["{!r}"] * 3) + layout.newline
                for start in range(0, len(moved), 1 << 14):  # a few MB of text at a time
                    rows = moved[start : start + (1 << 14)].tolist()
                    writing.write("".join(row.format(*xyz) for xyz in rows).encode())
            count += len(values)
            advance(read)
    if not header and not count:
        raise DataError(f"{source}: holds no rows (blank lines only)")
    return count


# ---------------------------------------------------------------- meshes

_MESH_NAMES = {
    ".ply": "PLY",
    ".obj": "OBJ",
    ".stl": "STL",
    ".off": "OFF",
    ".glb": "glTF binary (.glb)",
    ".gltf": "glTF",
}
_HEADER_LIMIT = 1 << 16  # a PLY or OFF header longer than this is not one


@dataclasses.dataclass
class _Model:
    """A loaded mesh file: trimesh's object and what its writer needs to know."""

    geometry: Any  # trimesh.Trimesh, trimesh.PointCloud or trimesh.Scene
    encoding: str = "binary"  # of a PLY or STL input: "ascii" or "binary"


def _trimesh(kind: str) -> Any:
    try:
        import trimesh
    except ImportError:
        raise MissingExtraError(f"reading {kind} files", "trimesh", "mesh") from None
    return trimesh


def _one_line(error: BaseException) -> str:
    text = " ".join(str(error).split()) or type(error).__name__
    return text if len(text) <= 200 else text[:197] + "..."


def _mesh_transform(job: _Job) -> int:
    """Load the mesh (``_load_mesh``), move it, write it in the target's format."""
    model = _load_mesh(job.source, job.kind, job.size)
    with replacing(job.target, force=job.force, source=job.source) as temporary:
        count = _move_model(model, job.points, job.directions)
        _save_mesh(model, temporary, job.target, job.written)
    return count


def _mesh_read(source: Path, kind: str, size: int) -> tuple[FloatArray, IntArray | None]:
    return _flatten(_load_mesh(source, kind, size))


def _load_mesh(source: Path, kind: str, size: int) -> _Model:
    """Check the header of a mesh file against its size, then load it with trimesh.

    trimesh is handed the file only once the counts its header claims fit in
    the file, so that a forged count allocates nothing. It loads with
    ``process=False`` (and ``maintain_order`` for OBJ), keeping the vertices in
    their order and the faces as they are.
    """
    trimesh = _trimesh(kind)
    encoding = _CHECKS[kind](source, size)
    options: dict[str, Any] = {"process": False}
    if kind == ".obj":
        options["maintain_order"] = True
    name = _MESH_NAMES[kind]
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            geometry = trimesh.load(str(source), file_type=kind[1:], **options)
    except Exception as error:  # trimesh's readers raise anything on bad input
        raise DataError(f"{source}: not a readable {name} file ({_one_line(error)})") from None
    if isinstance(geometry, list):
        raise DataError(f"{source}: holds several models; expected one")
    parts = _parts(geometry)
    if not parts or not any(len(part.vertices) for part, _ in parts):
        raise DataError(f"{source}: holds no vertices; not a {name} model")
    for part, _ in parts:
        vertices = np.asarray(part.vertices)
        faces = getattr(part, "faces", None)
        if faces is not None and len(faces) and (faces.min() < 0 or faces.max() >= len(vertices)):
            raise DataError(f"{source}: a face refers to a vertex that does not exist")
    return _Model(geometry, encoding)


def _parts(geometry: Any) -> list[tuple[Any, FloatArray | None]]:
    """The meshes of a loaded file, each with the 4x4 transform that places it (None: identity).

    A Trimesh or PointCloud is one part; a Scene gives one part per geometry,
    placed by the one node that refers to it (a geometry drawn by several nodes
    is refused: moving it for one would move it for all).
    """
    graph = getattr(geometry, "graph", None)
    if graph is None:
        return [(geometry, None)]
    placed: dict[str, list[FloatArray]] = {}
    for node in graph.nodes_geometry:
        matrix, name = graph[node]
        placed.setdefault(name, []).append(np.asarray(matrix, dtype=np.float64))
    parts: list[tuple[Any, FloatArray | None]] = []
    for name, matrices in placed.items():
        if len(matrices) > 1:
            raise DataError(
                f"the mesh {name!r} is drawn {len(matrices)} times (instanced); not supported"
            )
        matrix = matrices[0]
        parts.append((geometry.geometry[name], None if _is_identity(matrix) else matrix))
    return parts


def _is_identity(matrix: FloatArray) -> bool:
    return bool(np.array_equal(matrix, np.eye(4)))


def _move_model(model: _Model, points: Motion, directions: Motion) -> int:
    """Move every vertex of ``model`` by ``points`` and turn its normals by ``directions``.

    Vertex normals read from the file are kept, turned; face normals follow
    from the moved triangles. A scene's mesh placed by a node transform ``T``
    is moved in the scene's frame: ``T⁻¹ ∘ points ∘ T``, and its normals by the
    inverse transpose of T's linear part around ``directions``.
    """
    trimesh = _trimesh(".ply")
    count = 0
    for part, matrix in _parts(model.geometry):
        vertices = np.asarray(part.vertices, dtype=np.float64)
        normals = None
        # Normals the file gave are in trimesh's cache; asking for them otherwise
        # would make them up from the faces (and add them to the output).
        if hasattr(part, "faces") and "vertex_normals" in part._cache:
            normals = np.array(part.vertex_normals, dtype=np.float64)
        if matrix is None:
            moved = points(vertices)
        else:
            world = trimesh.transform_points(vertices, matrix)
            moved = trimesh.transform_points(points(world), np.linalg.inv(matrix))
        part.vertices = np.asarray(moved, dtype=np.float64)
        if normals is not None:
            if matrix is not None:
                linear = matrix[:3, :3]
                turned: FloatArray = directions(normals @ np.linalg.inv(linear)) @ linear
                length = np.linalg.norm(turned, axis=1, keepdims=True)
                turned = np.divide(turned, length, out=np.zeros_like(turned), where=length > 0)
            else:
                turned = directions(normals)
            part.vertex_normals = np.asarray(turned, dtype=np.float64)
        count += len(vertices)
    return count


def _flatten(model: _Model) -> tuple[FloatArray, IntArray | None]:
    """All points of a model in its own frame, and its triangles (None if it has none)."""
    trimesh = _trimesh(".ply")
    points, faces, offset = [], [], 0
    for part, matrix in _parts(model.geometry):
        vertices: FloatArray = np.asarray(part.vertices, dtype=np.float64)
        if matrix is not None:
            vertices = trimesh.transform_points(vertices, matrix)
        points.append(vertices)
        triangles = getattr(part, "faces", None)
        if triangles is not None and len(triangles):
            faces.append(np.asarray(triangles, dtype=np.int64) + offset)
        offset += len(vertices)
    return np.concatenate(points), (np.concatenate(faces) if faces else None)


def _save_mesh(model: _Model, temporary: Path, target: Path, kind: str) -> None:
    """Write ``model`` in the format of ``kind`` with trimesh's exporter.

    A PLY or STL is written in the input's encoding (ASCII or binary) where the
    input had that format, binary otherwise; numbers in text formats get 17
    digits; a ``.gltf`` has its buffers embedded, so that it is one file.
    """
    options: dict[str, Any] = {"file_type": kind[1:]}
    if kind == ".ply":
        options["encoding"] = "ascii" if model.encoding == "ascii" else "binary"
    elif kind == ".stl" and model.encoding == "ascii":
        options["file_type"] = "stl_ascii"
    elif kind in (".obj", ".off"):
        options["digits"] = 17
    elif kind == ".gltf":
        options["embed_buffers"] = True
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            data = model.geometry.export(**options)
    except Exception as error:  # what trimesh's writers raise is theirs to choose
        name = _MESH_NAMES[kind]
        raise DataError(f"{target}: cannot be written as {name}: {_one_line(error)}") from None
    if isinstance(data, dict):  # a glTF with its buffers apart: the one named .gltf
        data = next(v for k, v in data.items() if k.endswith(".gltf"))
    with open(temporary, "wb") as file:
        file.write(data.encode() if isinstance(data, str) else data)


# ---------------------------------------------------------------- .ply, exactly

_XYZ, _NORMALS = ("x", "y", "z"), ("nx", "ny", "nz")


@dataclasses.dataclass(frozen=True)
class _PlyPlan:
    """How to stream a PLY file: where its vertices are and which of their columns move."""

    header: _PlyHeader
    before: list[_PlyElement]  # the elements ahead of the vertices, copied as they are
    vertex: _PlyElement
    normals: bool  # whether nx, ny, nz are turned too


def _ply_plan(header: _PlyHeader) -> _PlyPlan | None:
    """The plan for a PLY file whose vertices can be moved in place, or None.

    That is: a ``vertex`` element of scalar properties with floating-point
    x, y, z (and, if present, nx, ny, nz), and in a binary file no list
    property among the elements ahead of it (their size must be known).
    """
    names = [element.name for element in header.elements]
    if names.count("vertex") != 1:
        return None
    index = names.index("vertex")
    vertex, before = header.elements[index], header.elements[:index]
    kinds = {name: (kind, counted) for name, kind, counted in vertex.properties}
    if len(kinds) != len(vertex.properties) or any(c is not None for _, c in kinds.values()):
        return None

    def floats(columns: tuple[str, ...]) -> bool:
        return all(kinds.get(c, ("", None))[0] in ("float", "float32", "double", "float64")
                   for c in columns)  # fmt: skip

    if not floats(_XYZ):
        return None
    order = ">" if header.format == "binary_big_endian" else "<"
    if header.format != "ascii" and any(e.dtype(order) is None for e in before):
        return None
    return _PlyPlan(header, before, vertex, floats(_NORMALS))


def _ply_transform(job: _Job) -> int:
    """A PLY to PLY keeps every byte but the moved coordinates and turned normals.

    The header, comments, other properties (colours, quality, ...) and other
    elements (faces, edges, anything) are copied as they are, and the vertices
    are streamed a chunk at a time, each coordinate written back in its own
    type (float or double; in an ASCII file as the shortest text that reads
    back as that value). A PLY this cannot handle (see ``_ply_plan``), or one
    written as another format, goes through trimesh.
    """
    plan = _ply_plan(_ply_header(job.source, job.size)) if job.written == ".ply" else None
    if plan is None:
        return _mesh_transform(job)
    stream = _ply_ascii if plan.header.format == "ascii" else _ply_binary
    with (
        replacing(job.target, force=job.force, source=job.source) as temporary,
        open(job.source, "rb") as reading,
        open(temporary, "wb") as writing,
        _progress(plan.vertex.count, "pt") as advance,
    ):
        writing.write(reading.read(len(plan.header.raw)))
        stream(job, plan, reading, writing, advance)
        shutil.copyfileobj(reading, writing, 1 << 20)  # the elements after the vertices
    return plan.vertex.count


def _move_columns(records: Any, job: _Job, plan: _PlyPlan) -> None:
    """Move x, y, z (and turn nx, ny, nz) of a chunk of vertex records, in place."""
    xyz = np.stack([np.asarray(records[c], dtype=np.float64) for c in _XYZ], axis=1)
    moved = np.asarray(job.points(xyz))
    for i, c in enumerate(_XYZ):
        records[c] = moved[:, i]
    if plan.normals:
        normals = np.stack([np.asarray(records[c], dtype=np.float64) for c in _NORMALS], axis=1)
        turned = np.asarray(job.directions(normals))
        for i, c in enumerate(_NORMALS):
            records[c] = turned[:, i]


def _ply_binary(
    job: _Job,
    plan: _PlyPlan,
    reading: io.BufferedReader,
    writing: io.BufferedWriter,
    advance: Callable[[int], None],
) -> None:
    order = ">" if plan.header.format == "binary_big_endian" else "<"
    ahead = 0
    for element in plan.before:
        dtype = element.dtype(order)
        assert dtype is not None
        ahead += element.count * dtype.itemsize
    _copy(reading, writing, ahead, job.source)
    dtype = plan.vertex.dtype(order)
    assert dtype is not None
    for start in range(0, plan.vertex.count, job.chunk_points):
        count = min(job.chunk_points, plan.vertex.count - start)
        raw = np.empty(count * dtype.itemsize, dtype=np.uint8)
        _read_exactly(reading, raw, job.source)
        _move_columns(raw.view(dtype), job, plan)
        writing.write(raw.data)
        advance(count)


def _copy(reading: io.BufferedReader, writing: io.BufferedWriter, size: int, source: Path) -> None:
    """Copy the next ``size`` bytes; a file that ends first is a DataError."""
    while size:
        data = reading.read(min(size, 1 << 20))
        if not data:
            raise DataError(f"{source}: ended early (its header claims more)")
        writing.write(data)
        size -= len(data)


def _ply_ascii(
    job: _Job,
    plan: _PlyPlan,
    reading: io.BufferedReader,
    writing: io.BufferedWriter,
    advance: Callable[[int], None],
) -> None:
    number = plan.header.raw.count(b"\n") + 1  # the line after end_header
    for element in plan.before:  # one line each
        for start in range(0, element.count, job.chunk_points):
            lines = list(itertools.islice(reading, min(job.chunk_points, element.count - start)))
            if len(lines) < min(job.chunk_points, element.count - start):
                raise DataError(f"{job.source}: ends within its {element.name} elements")
            writing.writelines(lines)
            number += len(lines)
    names = [name for name, _, _ in plan.vertex.properties]
    columns = [names.index(c) for c in _XYZ + (_NORMALS if plan.normals else ())]
    singles = {
        i for i, (_, kind, _) in enumerate(plan.vertex.properties) if kind in ("float", "float32")
    }
    width, chunk = len(names), min(job.chunk_points, TEXT_LINES)
    for start in range(0, plan.vertex.count, chunk):
        count = min(chunk, plan.vertex.count - start)
        raw = list(itertools.islice(reading, count))
        try:
            rows = [line.decode("ascii").split() for line in raw]
        except UnicodeDecodeError:
            rows = []
        if len(raw) < count or len(rows) < count or any(len(r) != width for r in rows):
            bad = next((i for i, r in enumerate(rows) if len(r) != width), len(rows))
            got = f"{len(rows[bad])} values" if bad < len(rows) else "the end of the file"
            raise DataError(
                f"{job.source}, line {number + bad}: expected a vertex of {width} values, got {got}"
            )
        try:
            records = np.array([[r[i] for i in columns] for r in rows], dtype=np.float64)
        except ValueError:
            for i, r in enumerate(rows):
                for c in columns:
                    if not _is_number(r[c]):
                        raise DataError(
                            f"{job.source}, line {number + i}: expected a number, got {r[c]!r}"
                        ) from None
            raise
        table = np.zeros(count, dtype=[(n, "f8") for n in (_XYZ + _NORMALS)[: len(columns)]])
        for k, name in enumerate(table.dtype.names or ()):
            table[name] = records[:, k]
        _move_columns(table, job, plan)
        newline = b"\r\n" if raw and raw[0].endswith(b"\r\n") else b"\n"
        for k, c in enumerate(columns):
            values = table[table.dtype.names[k]]  # type: ignore[index]
            texts = (
                map(str, values.astype(np.float32)) if c in singles else map(repr, values.tolist())
            )
            for r, text in zip(rows, texts, strict=True):
                r[c] = text
        writing.write(b"".join(" ".join(r).encode() + newline for r in rows))
        number += count
        advance(count)


# -------- the header checks, run before trimesh sees a file: each returns the encoding

_PLY_NUMPY = {
    "char": "i1", "uchar": "u1", "int8": "i1", "uint8": "u1",
    "short": "i2", "ushort": "u2", "int16": "i2", "uint16": "u2",
    "int": "i4", "uint": "u4", "int32": "i4", "uint32": "u4",
    "float": "f4", "float32": "f4", "double": "f8", "float64": "f8",
}  # fmt: skip


def _head(source: Path, limit: int = _HEADER_LIMIT) -> bytes:
    with open(source, "rb") as file:
        return file.read(limit)


@dataclasses.dataclass(frozen=True)
class _PlyElement:
    """One ``element`` of a PLY header: its name, count and ``(name, type, list count type)``s."""

    name: str
    count: int
    properties: list[tuple[str, str, str | None]]

    def dtype(self, order: str) -> np.dtype[Any] | None:
        """The record of one element in a binary file, or None if it has a list property."""
        if any(counted is not None for _, _, counted in self.properties):
            return None
        try:
            return np.dtype([(name, order + _PLY_NUMPY[kind]) for name, kind, _ in self.properties])
        except ValueError:  # two properties of one name
            return None


@dataclasses.dataclass(frozen=True)
class _PlyHeader:
    """A PLY file's header: its bytes (up to the data), format and elements."""

    raw: bytes
    format: str  # ascii, binary_little_endian or binary_big_endian
    elements: list[_PlyElement]


def _ply_header(source: Path, size: int) -> _PlyHeader:
    """Read a PLY header, checking that the least each element takes fits in the file."""
    head = _head(source)
    end = head.find(b"end_header")
    newline = head.find(b"\n", end)
    if not head.startswith(b"ply") or end < 0 or newline < 0:
        raise DataError(f"{source}: not a PLY file (no 'ply ... end_header' header)")
    body = size - (newline + 1)
    try:
        lines = head[:end].decode("ascii").splitlines()
    except UnicodeDecodeError:
        raise DataError(f"{source}: not a PLY file (its header is not text)") from None
    form = None
    elements: list[_PlyElement] = []
    for number, line in enumerate(lines[1:], start=2):
        words = line.split()
        if not words or words[0] in ("comment", "obj_info"):
            continue
        where = f"{source}, header line {number}"
        if words[0] == "format" and len(words) == 3:
            if words[1] not in ("ascii", "binary_little_endian", "binary_big_endian"):
                raise DataError(f"{where}: unknown PLY format {words[1]!r}")
            form = words[1]
        elif words[0] == "element" and len(words) == 3:
            if not words[2].isdigit():
                raise DataError(f"{where}: expected an element count, got {words[2]!r}")
            elements.append(_PlyElement(words[1], int(words[2]), []))
        elif words[0] == "property" and elements:
            if len(words) == 5 and words[1] == "list" and {*words[2:4]} <= {*_PLY_NUMPY}:
                elements[-1].properties.append((words[4], words[3], words[2]))
            elif len(words) == 3 and words[1] in _PLY_NUMPY:
                elements[-1].properties.append((words[2], words[1], None))
            else:
                raise DataError(f"{where}: malformed property {line.strip()!r}")
        else:
            raise DataError(f"{where}: unexpected {line.strip()!r}")
    if form is None:
        raise DataError(f"{source}: not a PLY file (no format line)")
    least = 0
    for element in elements:
        if form == "ascii":  # a digit and a blank a value, at least
            one = 2 * len(element.properties)
        else:  # each value, or a list's count
            one = sum(np.dtype(_PLY_NUMPY[counted or kind]).itemsize
                      for _, kind, counted in element.properties)  # fmt: skip
        least += element.count * one
        if least > body:
            raise DataError(
                f"{source}: its header claims {element.count} {element.name} elements, more"
                f" than the {body} bytes after it can hold"
            )
    return _PlyHeader(head[: newline + 1], form, elements)


def _check_ply(source: Path, size: int) -> str:
    return "ascii" if _ply_header(source, size).format == "ascii" else "binary"


def _check_off(source: Path, size: int) -> str:
    """Check an OFF header: the vertex and face counts must fit in the file."""
    head = _head(source)
    try:
        text = head.decode("ascii")
    except UnicodeDecodeError:
        raise DataError(f"{source}: not an OFF file (not text)") from None
    words = [w for line in text.splitlines() for w in line.split("#")[0].split()][:4]
    if not words or not words[0].endswith("OFF"):
        raise DataError(f"{source}: not an OFF file (it does not begin with 'OFF')")
    counts = words[1:4]
    if len(counts) < 3 or not all(c.isdigit() for c in counts):
        raise DataError(f"{source}: malformed OFF header: expected three counts after 'OFF'")
    vertices, faces = int(counts[0]), int(counts[1])
    least = vertices * 6 + faces * 8  # "x y z\n" and "3 a b c\n" at their shortest
    if least > size:
        raise DataError(
            f"{source}: its header claims {vertices} vertices and {faces} faces, more than"
            f" its {size} bytes can hold"
        )
    return "ascii"


def _check_stl(source: Path, size: int) -> str:
    """Tell binary from ASCII STL; a binary one's triangle count must match its size."""
    head = _head(source, 1024)
    if size >= 84:
        (count,) = struct.unpack("<I", head[80:84])
        if size == 84 + 50 * count:
            return "binary"
    if head.lstrip().startswith(b"solid") and b"\x00" not in head:
        return "ascii"
    if size < 84:
        raise DataError(f"{source}: not an STL file (too short for a binary STL's header)")
    raise DataError(
        f"{source}: not an STL file: as a binary STL its header claims {count} triangles"
        f" ({84 + 50 * count} bytes), the file has {size} bytes"
    )


def _check_obj(source: Path, size: int) -> str:
    """An OBJ is text: refuse binary data before trimesh reads it."""
    head = _head(source)
    if b"\x00" in head:
        raise DataError(f"{source}: not an OBJ file (binary data, not text)")
    try:
        head.decode("utf-8")
    except UnicodeDecodeError as error:
        if error.start < len(head) - 4:  # not a character cut at the end of what was read
            raise DataError(f"{source}: not an OBJ file (not UTF-8 text)") from None
    return "ascii"


def _check_glb(source: Path, size: int) -> str:
    """A GLB's header: magic, version 2, a length equal to the file's, chunks inside it."""
    head = _head(source, 20)
    if len(head) < 20 or head[:4] != b"glTF":
        raise DataError(f"{source}: not a glTF binary file (no 'glTF' header)")
    version, length, chunk = struct.unpack("<III", head[4:16])
    if version != 2:
        raise DataError(f"{source}: glTF binary version {version}; expected 2")
    if length != size or 20 + chunk > size:
        raise DataError(
            f"{source}: its header claims {max(length, 20 + chunk)} bytes, the file has {size}"
        )
    return "binary"


def _check_gltf(source: Path, size: int) -> str:
    """A .gltf is a JSON object with an 'asset'."""
    try:
        with open(source, "rb") as file:
            document = json.load(file)
    except (ValueError, UnicodeDecodeError) as error:
        raise DataError(f"{source}: not a glTF file (not JSON: {_one_line(error)})") from None
    if not isinstance(document, dict) or "asset" not in document:
        raise DataError(f"{source}: not a glTF file (no 'asset' in its JSON)")
    return "ascii"


_CHECKS: dict[str, Callable[[Path, int], str]] = {
    ".ply": _check_ply,
    ".off": _check_off,
    ".stl": _check_stl,
    ".obj": _check_obj,
    ".glb": _check_glb,
    ".gltf": _check_gltf,
}


# ---------------------------------------------------------------- the table

_NPY = _Family("npy", _npy_transform, _npy_read)
_CSV = _Family("csv", _csv_transform, _csv_read)
_MESH = _Family("mesh", _mesh_transform, _mesh_read)
_PLY = dataclasses.replace(_MESH, transform=_ply_transform)  # a mesh format, read exactly
FORMATS = {
    ".npy": _NPY,
    ".csv": _CSV,
    ".ply": _PLY,
    ".obj": _MESH,
    ".stl": _MESH,
    ".off": _MESH,
    ".glb": _MESH,
    ".gltf": _MESH,
}
