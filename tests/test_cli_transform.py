"""``quaternio transform``, run as a user runs it: the installed command, on files made here.

Every result is judged against SciPy's ``Rotation`` applied to the points, with
the center and the translation added by hand in NumPy; a rotation followed by
its inverse gives the points back to the precision of their dtype (or of what
the format stores); big ``.npy`` files stream with bounded memory; and every
bad file or command line leaves the output as it was, with no temporary file.
"""

from __future__ import annotations

import json
import os
import signal
import struct
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from clitools import command, error_line, run
from numpy.testing import assert_allclose, assert_array_equal
from scipy.spatial.transform import Rotation

from quaternio import _files
from quaternio._errors import DataError

trimesh = pytest.importorskip("trimesh")

AXIS, ANGLE = (1.0, 2.0, 3.0), 0.7
CENTER, TRANSLATION = (0.5, -1.0, 2.0), (10.0, 0.0, -3.0)
ROTATION = ["--axis", *map(str, AXIS), "--angle", str(ANGLE)]
INVERSE = ["--axis", *map(str, AXIS), "--angle", str(-ANGLE)]
MOTION = [*ROTATION, "--center", *map(str, CENTER), "--translation", *map(str, TRANSLATION)]


def reference(p: np.ndarray, *, moved: bool = True) -> np.ndarray:
    """SciPy's rotation about CENTER, then TRANSLATION (or the rotation alone)."""
    axis = np.array(AXIS) / np.linalg.norm(AXIS)
    rotation = Rotation.from_rotvec(axis * ANGLE)
    p = np.array(p, dtype=np.float64)  # a writable copy (trimesh's arrays are read-only)
    if not moved:
        return rotation.apply(p)
    c = np.array(CENTER)
    return rotation.apply(p - c) + c + np.array(TRANSLATION)


def transform(source: Path, target: Path, *options: str) -> Any:
    return run("transform", str(source), str(target), *options)


def succeeded(result: Any) -> None:
    assert result.returncode == 0, result.stderr
    assert result.stderr == ""  # no progress bar, no warning, when stderr is not a terminal


def temporaries(folder: Path) -> list[Path]:
    return sorted(folder.glob(".*.tmp"))


def refused(result: Any, status: int, *words: str) -> str:
    """Assert a one-line error with ``status`` that names ``words``; return the line."""
    assert result.returncode == status, (result.returncode, result.stderr)
    line = error_line(result)
    for word in words:
        assert word.lower() in line.lower(), (word, line)
    return line


def untouched(target: Path, before: bytes | None) -> None:
    """``target`` is as it was (absent, or these bytes), and no temporary file is left."""
    if before is None:
        assert not target.exists()
    else:
        assert target.read_bytes() == before
    assert temporaries(target.parent) == []


def scale(p: np.ndarray) -> float:
    return float(np.abs(p).max() + np.abs(CENTER).max() + np.abs(TRANSLATION).max())


# ---------------------------------------------------------------- .npy


NPY_KINDS = {
    "float64": (np.float64, False),
    "float32": (np.float32, False),
    "float16": (np.float16, False),
    "big-endian float64": (np.dtype(">f8"), False),
    "fortran float32": (np.float32, True),
}


@pytest.mark.parametrize("kind", NPY_KINDS)
def test_npy_against_scipy_and_back(tmp_path: Path, rng: np.random.Generator, kind: str) -> None:
    dtype, fortran = NPY_KINDS[kind]
    p = rng.normal(size=(1001, 3)).astype(dtype)
    if fortran:
        p = np.asfortranarray(p)
    source, moved, back = tmp_path / "in.npy", tmp_path / "moved.NPY", tmp_path / "back.npy"
    np.save(source, p)
    succeeded(transform(source, moved, *MOTION, "--chunk-size", "300"))
    out = np.load(moved)
    assert out.dtype == np.dtype(dtype)  # byte order included
    assert out.flags.f_contiguous == fortran
    assert out.shape == p.shape
    eps = float(np.finfo(np.dtype(dtype)).eps)
    assert_allclose(out, reference(p), rtol=0, atol=4 * eps * scale(p))

    # the inverse motion: −t, then the inverse rotation about the same center
    inverse = [*INVERSE, "--center", *map(str, CENTER)]
    shifted = tmp_path / "shifted.npy"
    np.save(shifted, (out.astype(np.float64) - np.array(TRANSLATION)).astype(dtype))
    succeeded(transform(shifted, back, *inverse))
    assert_allclose(np.load(back), p, rtol=0, atol=8 * eps * scale(p))


def test_npy_rotation_round_trip_is_float_precise(tmp_path: Path, rng: np.random.Generator) -> None:
    p = rng.normal(size=(500, 3)) * 1e3
    source, moved, back = tmp_path / "in.npy", tmp_path / "moved.npy", tmp_path / "back.npy"
    np.save(source, p)
    succeeded(transform(source, moved, *ROTATION))
    succeeded(transform(moved, back, *INVERSE))
    assert_allclose(np.load(back), p, rtol=0, atol=8 * np.finfo(float).eps * 1e3 * 5)


@pytest.mark.parametrize("fortran", [False, True], ids=["C order", "Fortran order"])
def test_npy_chunks_give_the_same_bits_as_one_chunk(
    tmp_path: Path, rng: np.random.Generator, fortran: bool
) -> None:
    p = rng.normal(size=(1000, 3))
    np.save(tmp_path / "in.npy", np.asfortranarray(p) if fortran else p)
    # 1000 = 15 x 64 + 40: fifteen whole chunks and a tail
    succeeded(
        transform(tmp_path / "in.npy", tmp_path / "chunks.npy", *MOTION, "--chunk-size", "64")
    )
    succeeded(transform(tmp_path / "in.npy", tmp_path / "one.npy", *MOTION))
    assert (tmp_path / "chunks.npy").read_bytes() == (tmp_path / "one.npy").read_bytes()
    assert_allclose(np.load(tmp_path / "one.npy"), reference(p), rtol=0, atol=1e-13)


def test_npy_over_itself_with_force(tmp_path: Path, rng: np.random.Generator) -> None:
    p = rng.normal(size=(777, 3))
    path, elsewhere = tmp_path / "cloud.npy", tmp_path / "elsewhere.npy"
    np.save(path, p)
    succeeded(transform(path, elsewhere, *MOTION))
    result = transform(path, path, *MOTION)
    refused(result, 2, str(path), "input", "--force")
    assert_array_equal(np.load(path), p)
    succeeded(transform(path, path, *MOTION, "--force", "--chunk-size", "100"))
    assert path.read_bytes() == elsewhere.read_bytes()
    assert temporaries(tmp_path) == []


def test_npy_empty_array_and_special_values(tmp_path: Path) -> None:
    np.save(tmp_path / "none.npy", np.empty((0, 3)))
    succeeded(transform(tmp_path / "none.npy", tmp_path / "none-out.npy", *MOTION))
    assert np.load(tmp_path / "none-out.npy").shape == (0, 3)
    p = np.array([[np.nan, 0, 0], [np.inf, 1, 2], [1e300, -1e-300, 0]])
    np.save(tmp_path / "odd.npy", p)
    succeeded(transform(tmp_path / "odd.npy", tmp_path / "odd-out.npy", *ROTATION))
    out = np.load(tmp_path / "odd-out.npy")
    assert not np.isfinite(out[:2]).any()  # NaN and ∞ spread through their rows
    assert_allclose(out[2], reference(p[2:], moved=False)[0], rtol=1e-15)


def _npy_bytes(descr: str, shape: tuple[int, ...], data: bytes) -> bytes:
    header = repr({"descr": descr, "fortran_order": False, "shape": shape}).encode()
    header += b" " * (-(len(header) + 11) % 64) + b"\n"
    return b"\x93NUMPY\x01\x00" + struct.pack("<H", len(header)) + header + data


NPY_BAD = {
    "integers": (np.arange(9).reshape(3, 3), ["int64", "integers"]),
    "complex": (np.ones((2, 3), dtype=complex), ["complex"]),
    "objects": (np.array([[1, "a", None]], dtype=object), ["objects", "pickle"]),
    "structured": (np.zeros(3, dtype=[("x", "f8"), ("y", "f8"), ("z", "f8")]), ["structured"]),
    "long double": (np.ones((2, 3), dtype=np.longdouble), ["long double", "float64"]),
    "two columns": (np.ones((4, 2)), ["shape (4, 2)", "(n, 3)"]),
    "one dimension": (np.ones(3), ["shape (3,)", "(n, 3)"]),
    "three dimensions": (np.ones((2, 3, 1)), ["shape (2, 3, 1)"]),
}


@pytest.mark.parametrize("name", [*NPY_BAD, "truncated", "trailing", "garbage", "empty", "forged"])
def test_npy_refused(tmp_path: Path, name: str) -> None:
    source, target = tmp_path / "in.npy", tmp_path / "out.npy"
    if name in NPY_BAD:
        array, words = NPY_BAD[name]
        if name == "long double" and np.dtype(np.longdouble).itemsize == 8:
            pytest.skip("long double is double here")
        np.save(source, array, allow_pickle=True)
    elif name in ("truncated", "trailing"):
        np.save(source, np.ones((100, 3)))
        data = source.read_bytes()
        source.write_bytes(data[:-8] if name == "truncated" else data + b"\0" * 8)
        words = ["truncated", "100 points"] if name == "truncated" else ["8 bytes after"]
    elif name == "garbage":
        source.write_bytes(np.random.default_rng(1).bytes(4000))
        words = ["not a .npy"]
    elif name == "forged":  # a header that claims 10¹² points in a few bytes
        source.write_bytes(_npy_bytes("<f8", (10**12, 3), b"\0" * 48))
        words = ["truncated", str(10**12)]
    else:
        source.write_bytes(b"")
        words = ["empty"]
    refused(transform(source, target, *ROTATION), 1, str(source), *words)
    untouched(target, None)


# ---------------------------------------------------------------- memory


def _write_big_npy(path: Path, count: int) -> None:
    """An (n, 3) float64 .npy written a block at a time (the test needs no 240 MB either)."""
    rng = np.random.default_rng(7)
    with open(path, "wb") as file:
        header = {"descr": "<f8", "fortran_order": False, "shape": (count, 3)}
        np.lib.format.write_array_header_1_0(file, header)
        for start in range(0, count, 1 << 20):
            rng.normal(size=(min(1 << 20, count - start), 3)).tofile(file)


# A small interpreter that runs a command and prints its peak resident memory
# (KiB on Linux) and exit status. The command is started from it, not from the
# test process: a child's ru_maxrss counts the pages it shares with its parent
# between fork and exec, which here would be all of pytest's.
PEAK = """
import os, subprocess, sys
child = subprocess.Popen(sys.argv[1:], stdout=subprocess.DEVNULL)
_, status, usage = os.wait4(child.pid, 0)
print(usage.ru_maxrss, os.waitstatus_to_exitcode(status))
"""


def peak_mib(*args: str) -> float:
    """The peak resident memory of ``quaternio ARGS...``, in MiB; asserting that it succeeded."""
    result = subprocess.run(
        [sys.executable, "-c", PEAK, *command(), *args],
        capture_output=True,
        text=True,
        check=True,
    )
    kib, status = map(int, result.stdout.split())
    assert status == 0, result.stderr
    assert result.stderr == ""
    return kib / 1024


@pytest.mark.skipif(bool(os.environ.get("QUATERNIO_SANITIZED")), reason="ASan inflates memory")
@pytest.mark.skipif(
    not hasattr(os, "wait4") or not Path("/proc/self/status").exists(),
    reason="needs os.wait4 and /proc",
)
def test_a_240_mb_point_cloud_streams_in_bounded_memory(tmp_path: Path) -> None:
    count = 10_000_000  # 240 MB of float64 coordinates
    source, target = tmp_path / "big.npy", tmp_path / "big-out.npy"
    try:
        _write_big_npy(source, count)
        assert source.stat().st_size > 240_000_000
        start = peak_mib("--version")
        peak = peak_mib("transform", str(source), str(target), *MOTION)
        print(f"peak RSS: {peak:.1f} MiB transforming {count} points, {start:.1f} MiB to start")
        assert peak < 100, f"peak RSS {peak:.1f} MiB"
        p = np.load(source, mmap_mode="r")
        out = np.load(target, mmap_mode="r")
        assert out.shape == (count, 3)
        rows = np.r_[0:1000, count // 2 : count // 2 + 1000, count - 1000 : count]
        assert_allclose(out[rows], reference(p[rows]), rtol=0, atol=1e-13)
        del p, out
    finally:  # pytest keeps the last runs' folders: not 480 MB of them
        source.unlink(missing_ok=True)
        target.unlink(missing_ok=True)


# ---------------------------------------------------------------- atomic writes


def test_a_bad_line_in_the_third_chunk_leaves_the_earlier_output(tmp_path: Path) -> None:
    source, target = tmp_path / "in.csv", tmp_path / "out.csv"
    lines = [f"{i},{i + 1},{i + 2}" for i in range(50)]
    lines[24] = "1,2,three"  # line 25 (no header): the third chunk of 10
    source.write_text("\n".join(lines) + "\n")
    target.write_bytes(b"an earlier result\n")
    result = transform(source, target, *ROTATION, "--force", "--chunk-size", "10")
    refused(result, 1, f"{source}, line 25", "'three'")
    untouched(target, b"an earlier result\n")


def _big_slow_run(tmp_path: Path) -> tuple[subprocess.Popen[bytes], Path, bytes]:
    """A transform that takes seconds (small chunks) over an existing output."""
    source, target = tmp_path / "in.npy", tmp_path / "out.npy"
    _write_big_npy(source, 1_000_000)
    before = b"an earlier result\n"
    target.write_bytes(before)
    process = subprocess.Popen(
        [
            *command(),
            "transform",
            str(source),
            str(target),
            *ROTATION,
            "--force",
            "--chunk-size",
            "10",
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
    )
    deadline = time.monotonic() + 60
    while not temporaries(tmp_path) or temporaries(tmp_path)[0].stat().st_size < 1 << 20:
        assert process.poll() is None, process.communicate()
        assert time.monotonic() < deadline
        time.sleep(0.02)
    return process, target, before


@pytest.mark.parametrize(
    ("sent", "status"), [(signal.SIGTERM, 128 + 15), (signal.SIGINT, 130)], ids=["TERM", "INT"]
)
def test_a_signal_half_way_leaves_the_earlier_output(
    tmp_path: Path, sent: signal.Signals, status: int
) -> None:
    process, target, before = _big_slow_run(tmp_path)
    process.send_signal(sent)
    _, stderr = process.communicate(timeout=60)
    assert process.returncode == status, stderr
    assert b"Traceback" not in stderr
    untouched(target, before)


# ---------------------------------------------------------------- .csv


def _csv_text(p: np.ndarray, delimiter: str, newline: str = "\n", header: str = "") -> str:
    rows = [delimiter.join(repr(v) for v in row) for row in p.tolist()]
    return "".join(line + newline for line in ([header] if header else []) + rows)


@pytest.mark.parametrize(
    ("delimiter", "newline", "header"),
    [(",", "\n", "x,y,z"), ("\t", "\n", ""), (" ", "\r\n", "# x y z (metres)")],
    ids=["comma and header", "tab", "space, CRLF, header"],
)
def test_csv_against_scipy_bit_for_bit_and_back(
    tmp_path: Path, rng: np.random.Generator, delimiter: str, newline: str, header: str
) -> None:
    p = rng.normal(size=(25, 3)) * 100
    source, moved, back = tmp_path / "in.csv", tmp_path / "moved.csv", tmp_path / "back.csv"
    source.write_bytes(_csv_text(p, delimiter, newline, header).encode())
    succeeded(transform(source, moved, *ROTATION, "--chunk-size", "7"))
    text = moved.read_bytes().decode()
    lines = text.split(newline)
    assert lines[-1] == ""  # each line ends as the input's did
    if header:
        assert lines[0] == header
    rows = lines[1 if header else 0 : -1]
    assert all(len(row.split(delimiter)) == 3 for row in rows)
    values = np.array([[float(v) for v in row.split(delimiter)] for row in rows])
    assert_allclose(values, reference(p, moved=False), rtol=0, atol=1e-15 * scale(p))
    # the numbers read back bit for bit: they are those of the same transform of a .npy
    np.save(tmp_path / "p.npy", p)
    succeeded(transform(tmp_path / "p.npy", tmp_path / "p-out.npy", *ROTATION))
    assert_array_equal(values, np.load(tmp_path / "p-out.npy"))
    succeeded(transform(moved, back, *INVERSE))
    again = np.loadtxt(
        back, delimiter=None if delimiter != "," else ",", skiprows=int(bool(header))
    )
    assert_allclose(again, p, rtol=0, atol=8 * np.finfo(float).eps * scale(p))


CSV_BAD = {
    "two numbers": ("1,2,3\n4,5\n", ["line 2", "3 numbers", "commas", "2 fields"]),
    "four numbers": ("x y z\n1 2 3\n1 2 3 4\n", ["line 3", "3 numbers", "spaces", "4 fields"]),
    "a word": ("1,2,3\n\n4,5,six\n", ["line 3", "'six'"]),
    "first row short": ("1,2\n", ["line 1", "2 fields"]),
    "a second header": ("x,y,z\nu,v,w\n", ["line 2", "'u'"]),
    "binary garbage": (None, ["not text"]),
    "empty": ("", ["empty"]),
    "blank lines": ("\n  \n\n", ["no rows"]),
}


@pytest.mark.parametrize("name", CSV_BAD)
def test_csv_refused(tmp_path: Path, name: str) -> None:
    text, words = CSV_BAD[name]
    source, target = tmp_path / "in.csv", tmp_path / "out.csv"
    if text is None:
        source.write_bytes(b"1,2,3\n" + np.random.default_rng(2).bytes(3000))
    else:
        source.write_text(text)
    # a line at a time, so that the line numbers are counted across chunks
    refused(transform(source, target, *ROTATION, "--chunk-size", "1"), 1, str(source), *words)
    untouched(target, None)


# ---------------------------------------------------------------- meshes

# How trimesh writes each format, and so what a transform keeps: the precision
# of the coordinates, and which of vertex normals, colours (per vertex) and UVs.
F32, F64 = float(np.finfo(np.float32).eps), float(np.finfo(np.float64).eps)
MESHES = {
    # name: (extension, trimesh's file type, export options, coordinates' eps, kept)
    "ply binary": (".ply", "ply", {}, F32, {"normals", "colours"}),
    "ply ascii": (".ply", "ply", {"encoding": "ascii"}, F32, {"normals", "colours"}),
    "obj": (".obj", "obj", {"digits": 17}, F64, {"normals", "uv"}),
    "stl binary": (".stl", "stl", {}, F32, set()),
    "stl ascii": (".stl", "stl_ascii", {}, F64, set()),
    "off": (".off", "off", {"digits": 17}, F64, set()),
    "glb": (".glb", "glb", {}, F32, {"normals", "uv"}),
    "gltf": (".gltf", "gltf", {"embed_buffers": True}, F32, {"normals", "uv"}),
}


def _mesh(rng: np.random.Generator, extras: set[str]) -> Any:
    sphere = trimesh.creation.icosphere(subdivisions=2)
    vertices = np.array(sphere.vertices) * 2 + [1, 2, 3]
    normals = np.array(sphere.vertex_normals)
    if "uv" in extras:
        from PIL import Image

        visual = trimesh.visual.TextureVisuals(
            uv=rng.random((len(vertices), 2)), image=Image.new("RGB", (4, 4), (200, 10, 10))
        )
    elif "colours" in extras:
        colours = rng.integers(0, 256, (len(vertices), 4), dtype=np.uint8)
        visual = trimesh.visual.ColorVisuals(vertex_colors=colours)
    else:
        visual = None
    return trimesh.Trimesh(
        vertices, sphere.faces, vertex_normals=normals, visual=visual, process=False
    )


def _export(mesh: Any, path: Path, file_type: str, options: dict[str, Any]) -> None:
    data = mesh.export(file_type=file_type, **options)
    if isinstance(data, dict):
        data = data["model.gltf"]
    path.write_bytes(data.encode() if isinstance(data, str) else data)


def _load(path: Path) -> Any:
    loaded = trimesh.load(str(path), process=False, maintain_order=True)
    if isinstance(loaded, trimesh.Scene):
        (loaded,) = loaded.geometry.values()
    return loaded


@pytest.mark.parametrize("name", MESHES)
def test_mesh_against_scipy_and_back_keeping_the_rest(
    tmp_path: Path, rng: np.random.Generator, name: str
) -> None:
    extension, file_type, options, eps, kept = MESHES[name]
    source = tmp_path / f"in{extension}"
    moved, back = tmp_path / f"moved{extension.upper()}", tmp_path / f"back{extension}"
    _export(_mesh(rng, kept), source, file_type, options)
    before = _load(source)  # the file as trimesh reads it (STL: three vertices a triangle)
    succeeded(transform(source, moved, *MOTION))
    after = _load(moved)
    tolerance = 4 * eps * scale(np.asarray(before.vertices))
    assert_allclose(after.vertices, reference(before.vertices), rtol=0, atol=tolerance)
    assert_array_equal(after.faces, before.faces)
    assert moved.read_bytes()[:5] == source.read_bytes()[:5]  # binary stays binary, text text
    # the facets' normals follow the triangles (STL stores them; trimesh checks them)
    turned = reference(before.face_normals, moved=False)
    assert_allclose(after.face_normals, turned, rtol=0, atol=1e-5)
    assert ("vertex_normals" in before._cache) == ("normals" in kept)
    if "normals" in kept:
        assert "vertex_normals" in after._cache  # read from the file, not made up
        turned = reference(before.vertex_normals, moved=False)
        assert_allclose(after.vertex_normals, turned, rtol=0, atol=2e-6)
    if "colours" in kept:
        assert_array_equal(after.visual.vertex_colors, before.visual.vertex_colors)
    if "uv" in kept:
        assert_allclose(after.visual.uv, before.visual.uv, rtol=0, atol=1e-7)

    inverse = [*INVERSE, "--center", *map(str, CENTER)]
    shifted = tmp_path / f"shifted{extension}"
    shifted_mesh = after.copy()
    shifted_mesh.vertices = np.asarray(after.vertices) - TRANSLATION
    _export(shifted_mesh, shifted, file_type, options)
    succeeded(transform(shifted, back, *inverse))
    assert_allclose(_load(back).vertices, before.vertices, rtol=0, atol=2 * tolerance)


def test_ply_point_cloud_keeps_its_colours(tmp_path: Path, rng: np.random.Generator) -> None:
    p = rng.normal(size=(200, 3))
    colours = rng.integers(0, 256, (200, 4), dtype=np.uint8)
    source, target = tmp_path / "cloud.ply", tmp_path / "out.ply"
    source.write_bytes(trimesh.PointCloud(p, colors=colours).export(file_type="ply"))
    succeeded(transform(source, target, *MOTION))
    out = trimesh.load(str(target), process=False)
    assert isinstance(out, trimesh.PointCloud)
    assert_allclose(out.vertices, reference(p), rtol=0, atol=4e-7 * scale(p))
    assert_array_equal(out.colors, colours)


# A PLY with what scans carry: comments, doubles, colours, normals, a quality,
# faces and an element of its own after them. A PLY to PLY keeps every byte of
# it but the coordinates and normals.
PLY_VERTEX = [
    ("x", "f8", "double"), ("y", "f8", "double"), ("z", "f8", "double"),
    ("red", "u1", "uchar"), ("nx", "f4", "float"), ("ny", "f4", "float"),
    ("nz", "f4", "float"), ("quality", "f4", "float"), ("label", "i4", "int"),
]  # fmt: skip


def _scan(rng: np.random.Generator, form: str, count: int) -> tuple[bytes, bytes, np.ndarray]:
    """``(header, the rest after the vertices, the vertex records)`` of a PLY file."""
    order = ">" if form == "binary_big_endian" else "<"
    dtype = np.dtype([(name, order + code) for name, code, _ in PLY_VERTEX])
    records = np.zeros(count, dtype=dtype)
    for name in ("x", "y", "z"):
        records[name] = rng.normal(size=count) * 10
    normals = rng.normal(size=(count, 3))
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    for i, name in enumerate(("nx", "ny", "nz")):
        records[name] = normals[:, i]
    records["red"] = rng.integers(0, 256, count)
    records["quality"] = rng.random(count)
    records["label"] = rng.integers(-5, 5, count)
    header = "".join(
        ["ply\n", f"format {form} 1.0\n", "comment made by a scanner\n", "obj_info serial 7\n"]
        + [f"element vertex {count}\n"]
        + [f"property {kind} {name}\n" for name, _, kind in PLY_VERTEX]
        + ["element face 2\n", "property list uchar int vertex_indices\n"]
        + ["element material 1\n", "property uchar shine\n", "end_header\n"]
    ).encode()
    if form == "ascii":
        rest = b"3 0 1 2\n3 2 1 0\n9\n"
    else:
        faces = np.array(
            [(3, (0, 1, 2)), (3, (2, 1, 0))], dtype=[("n", "u1"), ("i", order + "i4", 3)]
        )
        rest = faces.tobytes() + b"\x09"
    return header, rest, records


def _scan_text(records: np.ndarray) -> bytes:
    def text(name: str, value: Any) -> str:
        return str(value) if name not in ("x", "y", "z") else repr(float(value))

    return "".join(
        " ".join(text(name, record[name]) for name, _, _ in PLY_VERTEX) + "\n" for record in records
    ).encode()


def _scan_records(
    data: bytes, header: bytes, rest: bytes, like: np.ndarray, form: str
) -> np.ndarray:
    """The vertex records of a PLY file written by the command, checking the bytes around them."""
    assert data.startswith(header)
    assert data.endswith(rest)
    body = data[len(header) : len(data) - len(rest)]
    if form != "ascii":
        return np.frombuffer(body, dtype=like.dtype)
    lines = body.decode().splitlines()
    records = np.zeros(len(lines), dtype=like.dtype)
    for i, line in enumerate(lines):
        records[i] = tuple(line.split())
    return records


@pytest.mark.parametrize("form", ["ascii", "binary_little_endian", "binary_big_endian"])
def test_ply_keeps_every_byte_but_the_coordinates(
    tmp_path: Path, rng: np.random.Generator, form: str
) -> None:
    header, rest, records = _scan(rng, form, 50)
    body = _scan_text(records) if form == "ascii" else records.tobytes()
    source, moved, chunks = tmp_path / "scan.ply", tmp_path / "moved.ply", tmp_path / "chunks.ply"
    source.write_bytes(header + body + rest)
    succeeded(transform(source, moved, *MOTION))
    succeeded(transform(source, chunks, *MOTION, "--chunk-size", "7"))
    assert chunks.read_bytes() == moved.read_bytes()
    out = _scan_records(moved.read_bytes(), header, rest, records, form)
    for name in ("red", "quality", "label"):
        assert_array_equal(out[name], records[name])
    xyz = np.stack([records[c] for c in "xyz"], axis=1).astype(np.float64)
    moved_xyz = np.stack([out[c] for c in "xyz"], axis=1).astype(np.float64)
    assert_allclose(moved_xyz, reference(xyz), rtol=0, atol=4 * F64 * scale(xyz))
    normals = np.stack([records[c] for c in ("nx", "ny", "nz")], axis=1).astype(np.float64)
    turned = np.stack([out[c] for c in ("nx", "ny", "nz")], axis=1).astype(np.float64)
    assert_allclose(turned, reference(normals, moved=False), rtol=0, atol=4 * F32)

    back = tmp_path / "back.ply"
    succeeded(transform(moved, back, *ROTATION))  # and back, about the origin
    restored = records.copy()
    restored_xyz = np.stack([out[c] for c in "xyz"], axis=1).astype(np.float64)
    shifted = tmp_path / "shifted.ply"
    for i, c in enumerate("xyz"):
        restored[c] = restored_xyz[:, i] - TRANSLATION[i]
    for c in ("nx", "ny", "nz"):
        restored[c] = out[c]
    inverse = [*INVERSE, "--center", *map(str, CENTER)]
    shifted.write_bytes(
        header + (_scan_text(restored) if form == "ascii" else restored.tobytes()) + rest
    )
    succeeded(transform(shifted, back, *inverse, "--force"))
    again = _scan_records(back.read_bytes(), header, rest, records, form)
    for c in "xyz":
        assert_allclose(again[c], records[c], rtol=0, atol=8 * F64 * scale(xyz))
    for c in ("nx", "ny", "nz"):
        assert_allclose(again[c], records[c], rtol=0, atol=8 * F32)


def _world(path: Path) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A one-mesh scene's vertices and vertex normals where its node places them; its faces."""
    scene = trimesh.load(str(path), process=False)
    (node,) = scene.graph.nodes_geometry
    matrix, name = scene.graph[node]
    mesh = scene.geometry[name]
    assert "vertex_normals" in mesh._cache
    normals = np.asarray(mesh.vertex_normals) @ np.linalg.inv(matrix[:3, :3])  # (A⁻ᵀ n)ᵀ
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    return trimesh.transform_points(mesh.vertices, matrix), normals, np.asarray(mesh.faces)


def test_glb_scene_with_a_placed_node(tmp_path: Path, rng: np.random.Generator) -> None:
    """A mesh a node places (translated, rotated, scaled) moves in the scene's frame."""
    mesh = _mesh(rng, set())
    place = trimesh.transformations.compose_matrix(
        scale=[2, 2, 2], angles=[0.3, -0.2, 1.0], translate=[5, 0, -1]
    )
    scene = trimesh.Scene()
    scene.add_geometry(mesh, node_name="part", transform=place)
    source, target = tmp_path / "scene.glb", tmp_path / "out.glb"
    source.write_bytes(scene.export(file_type="glb"))
    before, normals, faces = _world(source)
    succeeded(transform(source, target, *MOTION))
    after, after_normals, after_faces = _world(target)
    assert_allclose(after, reference(before), rtol=0, atol=1e-5)
    assert_allclose(after_normals, reference(normals, moved=False), rtol=0, atol=1e-5)
    assert_array_equal(after_faces, faces)
    assert_allclose(_files.read_model(target)[0], after, rtol=0, atol=1e-12)
    assert_array_equal(_files.read_model(target)[1], faces)


def test_mesh_to_another_mesh_format(tmp_path: Path, rng: np.random.Generator) -> None:
    source, target = tmp_path / "in.ply", tmp_path / "out.obj"
    _export(_mesh(rng, {"colours"}), source, "ply", {})
    before = _load(source)
    succeeded(transform(source, target, *ROTATION))
    after = _load(target)
    assert_array_equal(after.faces, before.faces)
    tolerance = 4 * float(np.finfo(np.float32).eps) * scale(np.asarray(before.vertices))
    assert_allclose(after.vertices, reference(before.vertices, moved=False), atol=tolerance)


def _ply(body: bytes, elements: str = "element vertex 3\nproperty float x\n") -> bytes:
    head = "ply\nformat binary_little_endian 1.0\n" + elements + "end_header\n"
    return head.encode() + body


MESH_BAD = {
    # name: (file name, content, key words)
    "ply garbage": ("in.ply", None, ["not a PLY"]),
    "ply huge count": ("in.ply", _ply(b"\0" * 12, "element vertex 4000000000\nproperty float x\n"
                       "property float y\nproperty float z\n"), ["4000000000 vertex", "bytes"]),
    "ply ascii huge count": ("in.ply", b"ply\nformat ascii 1.0\nelement vertex 1000000\n"
                             b"property float x\nproperty float y\nproperty float z\n"
                             b"end_header\n0 0 0\n", ["1000000 vertex"]),
    "ply huge face count": ("in.ply", _ply(b"\0" * 40, "element vertex 3\nproperty float x\n"
                            "element face 99999999\nproperty list uchar int vertex_indices\n"),
                            ["99999999 face"]),
    "ply bad property": ("in.ply", _ply(b"", "element vertex 3\nproperty quaternion x\n"),
                         ["header line 4", "malformed property"]),
    "ply no end": ("in.ply", b"ply\nformat ascii 1.0\nelement vertex 3\n", ["end_header"]),
    "ply short data": ("in.ply", b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                       b"property float y\nproperty float z\nelement face 1\n"
                       b"property list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n"
                       b"0 1 0\n", ["1 face elements"]),
    "ply words": ("in.ply", b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                  b"property float y\nproperty float z\nelement face 1\n"
                  b"property list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n"
                  b"zero one two\n3 0 1 2\n", ["line 12", "'zero'"]),
    "ply short vertex": ("in.ply", b"ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\n"
                         b"property float y\nproperty float z\nend_header\n0.0 0.0 0.0\n1.0 0.0\n",
                         ["line 9", "3 values, got 2"]),
    "obj garbage": ("in.obj", None, ["not an OBJ"]),
    "obj no vertices": ("in.obj", b"# nothing here\ng group\n", ["no vertices"]),
    "obj bad face": ("in.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n", ["not a readable OBJ"]),
    "stl garbage": ("in.stl", None, ["not an STL", "triangles"]),
    "stl huge count": ("in.stl", b"\0" * 80 + struct.pack("<I", 10**9) + b"\0" * 50,
                       ["1000000000 triangles"]),
    "stl short": ("in.stl", b"\0" * 20, ["not an STL", "too short"]),
    "stl ascii malformed": ("in.stl", b"solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0\n"
                            b"endloop\nendfacet\nendsolid x\n", ["STL"]),
    "off garbage": ("in.off", None, ["not an OFF"]),
    "off huge counts": ("in.off", b"OFF\n1000000 2000000 0\n0 0 0\n", ["1000000 vertices"]),
    "off bad counts": ("in.off", b"OFF\n3 x 0\n", ["three counts"]),
    "glb garbage": ("in.glb", None, ["not a glTF"]),
    "glb wrong length": ("in.glb", b"glTF" + struct.pack("<III", 2, 10**9, 40) + b"JSON" + b"{}",
                         ["claims 1000000000 bytes"]),
    "gltf garbage": ("in.gltf", None, ["not a glTF", "JSON"]),
    "gltf no asset": ("in.gltf", json.dumps({"meshes": []}).encode(), ["asset"]),
}  # fmt: skip


@pytest.mark.parametrize("name", MESH_BAD)
def test_mesh_refused(tmp_path: Path, name: str) -> None:
    file_name, content, words = MESH_BAD[name]
    source = tmp_path / file_name
    target = tmp_path / f"out{source.suffix}"
    target.write_bytes(b"earlier")
    source.write_bytes(np.random.default_rng(3).bytes(5000) if content is None else content)
    refused(transform(source, target, *ROTATION, "--force"), 1, str(source), *words)
    untouched(target, b"earlier")


def test_mesh_needs_the_extra_but_ply_to_ply_does_not(
    tmp_path: Path, rng: np.random.Generator
) -> None:
    hidden = tmp_path / "hide"
    (hidden / "trimesh").mkdir(parents=True)
    (hidden / "trimesh" / "__init__.py").write_text("raise ImportError('hidden')\n")
    env = {"PYTHONPATH": str(hidden)}
    mesh = _mesh(rng, set())
    _export(mesh, tmp_path / "in.stl", "stl", {})
    result = run(
        "transform", str(tmp_path / "in.stl"), str(tmp_path / "out.stl"), *ROTATION, env=env
    )
    refused(result, 1, "reading .stl files needs trimesh", "pip install 'quaternio[mesh]'")
    untouched(tmp_path / "out.stl", None)
    _export(mesh, tmp_path / "in.ply", "ply", {})
    result = run(
        "transform", str(tmp_path / "in.ply"), str(tmp_path / "out.ply"), *ROTATION, env=env
    )
    succeeded(result)
    assert_allclose(
        _load(tmp_path / "out.ply").vertices, reference(mesh.vertices, moved=False), atol=1e-5
    )


# ---------------------------------------------------------------- files and names


def test_file_and_name_errors(tmp_path: Path, rng: np.random.Generator) -> None:
    np.save(tmp_path / "in.npy", rng.normal(size=(5, 3)))
    source = tmp_path / "in.npy"
    cases = [
        # (input, output, options, status, key words, the output's earlier bytes)
        (tmp_path / "missing.npy", tmp_path / "o.npy", [], 1, ["missing.npy", "no such file"]),
        (tmp_path, tmp_path / "o.npy", [], 2, ["unsupported input extension"]),
        (tmp_path / "folder.npy", tmp_path / "o.npy", [], 1, ["folder.npy", "is a folder"]),
        (tmp_path / "in.xyz", tmp_path / "o.npy", [], 2, ["in.xyz", "unsupported", "'.xyz'"]),
        (source, tmp_path / "o.txt", [], 2, ["o.txt", "unsupported output", "'.txt'"]),
        (source, tmp_path / "o.csv", [], 2, ["o.csv", "cannot write a .csv file from a .npy"]),
        (source, tmp_path / "o.ply", [], 2, ["cannot write a .ply file from a .npy"]),
        (source, tmp_path / "no" / "o.npy", [], 2, ["o.npy", "folder", "does not exist"]),
        (source, tmp_path / "exists.npy", [], 1, ["exists.npy", "already exists", "--force"]),
        (source, tmp_path / "o.npy", ["--chunk-size", "0"], 2, ["--chunk-size", "positive"]),
    ]
    (tmp_path / "folder.npy").mkdir()
    (tmp_path / "in.xyz").write_text("1 2 3\n")
    (tmp_path / "exists.npy").write_bytes(b"earlier")
    for source_path, target, options, status, words in cases:
        before = target.read_bytes() if target.is_file() else None
        result = transform(source_path, target, *ROTATION, *options)
        refused(result, status, *words)
        untouched(target, before)
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        "exists.npy", "folder.npy", "in.npy", "in.xyz",
    ]  # fmt: skip


@pytest.mark.skipif(not hasattr(os, "geteuid") or os.geteuid() == 0, reason="root reads anything")
def test_an_unreadable_input(tmp_path: Path) -> None:
    source = tmp_path / "in.npy"
    np.save(source, np.ones((3, 3)))
    source.chmod(0)
    refused(transform(source, tmp_path / "o.npy", *ROTATION), 1, str(source), "permission")
    untouched(tmp_path / "o.npy", None)


# ---------------------------------------------------------------- read_model


def test_read_model(tmp_path: Path, rng: np.random.Generator) -> None:
    p = rng.normal(size=(20, 3)).astype(np.float32)
    np.save(tmp_path / "p.npy", np.asfortranarray(p))
    points, faces = _files.read_model(tmp_path / "p.npy")
    assert points.dtype == np.float64
    assert faces is None
    assert_array_equal(points, p)
    (tmp_path / "p.csv").write_text(_csv_text(p.astype(np.float64), ",", header="x,y,z"))
    points, faces = _files.read_model(tmp_path / "p.csv")
    assert faces is None
    assert_array_equal(points, p)
    mesh = _mesh(rng, set())
    _export(mesh, tmp_path / "m.off", "off", {"digits": 17})
    points, faces = _files.read_model(tmp_path / "m.off")
    assert_allclose(points, mesh.vertices, rtol=0, atol=1e-15)
    assert faces is not None
    assert_array_equal(faces, mesh.faces)
    (tmp_path / "bad.ply").write_bytes(_ply(b"\0", "element vertex 99\nproperty float x\n"))
    with pytest.raises(DataError, match="99 vertex"):
        _files.read_model(tmp_path / "bad.ply")


def test_no_progress_bar_off_a_terminal_but_one_on_it(tmp_path: Path) -> None:
    """Standard error is empty when it is a pipe (every test above); a terminal shows a bar."""
    pytest.importorskip("tqdm")
    if sys.platform == "win32":
        pytest.skip("needs a pseudo-terminal")
    import fcntl
    import pty
    import termios

    source = tmp_path / "in.npy"
    _write_big_npy(source, 1_000_000)
    leader, follower = pty.openpty()
    # 24 rows of 80 columns: on a terminal of no size, tqdm draws a bar of no width
    fcntl.ioctl(follower, termios.TIOCSWINSZ, struct.pack("HHHH", 24, 80, 0, 0))
    process = subprocess.Popen(
        [
            *command(),
            "transform",
            str(source),
            str(tmp_path / "o.npy"),
            *ROTATION,
            "--chunk-size",
            "5",
        ],
        stdout=subprocess.DEVNULL,
        stderr=follower,
    )
    os.close(follower)
    shown = b""
    while True:
        try:
            chunk = os.read(leader, 4096)
        except OSError:  # the terminal closed: the command has ended
            break
        if not chunk:
            break
        shown += chunk
    os.close(leader)
    assert process.wait(timeout=120) == 0
    assert b"pt/s]" in shown, shown  # tqdm's points a second
