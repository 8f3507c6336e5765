"""``quaternio render`` and ``quaternio demo``: pictures judged by their pixels.

Each command runs the installed entry point in a subprocess (about a second
each, so they are few: the pictures are made once per module and looked at by
several tests). A picture is judged by pixel statistics: its size, how many
colours it has, how much of it is not background, and where the "after" blue
and the path's red are; rendering the identity and a quarter turn must give
different "after" regions, and the animation must start at the one and end at
the other. The shipped model is checked as geometry (closed, oriented
outwards, centred, unit size, not symmetric).
"""

from __future__ import annotations

import os
import runpy
import warnings
from collections.abc import Callable
from pathlib import Path

import numpy as np
import numpy.typing as npt
import pytest
from clitools import error_line, run

import quaternio as qn
from quaternio import _render

Image = pytest.importorskip("PIL.Image")  # comes with matplotlib, the 'viz' extra
with warnings.catch_warnings():
    # matplotlib 3.9.0, the oldest supported, calls pyparsing functions that its newer
    # releases deprecate, once, when matplotlib is imported (the tests make warnings errors).
    warnings.simplefilter("ignore", DeprecationWarning)
    pytest.importorskip("matplotlib.figure")
    pytest.importorskip("matplotlib.backends.backend_agg")

Pixels = npt.NDArray[np.uint8]
Mask = npt.NDArray[np.bool_]

SIZE = (333, 257)  # odd on purpose: the picture must be exactly this, not a rounded figure size
QUARTER_TURN = ["--axis", "0", "0", "1", "--angle", "90", "--degrees"]
IDENTITY = ["--quat", "1", "0", "0", "0"]
SOURCE = Path(__file__).resolve().parent.parent / "src" / "quaternio" / "data"


def _read(path: Path) -> Pixels:
    with Image.open(path) as image:
        return np.asarray(image.convert("RGB"))


def _frames(path: Path) -> list[Pixels]:
    with Image.open(path) as image:
        frames = []
        for index in range(image.n_frames):
            image.seek(index)
            frames.append(np.asarray(image.convert("RGB")))
        return frames


def _after(pixels: Pixels) -> Mask:
    """Where the model after the rotation is: the blue of ``_render.AFTER``, shaded."""
    r, g, b = (pixels[..., k].astype(int) for k in range(3))
    return (b - r > 45) & (b > g + 15)


def _path(pixels: Pixels) -> Mask:
    """Where the travelling point's path is: its red."""
    r, g, b = (pixels[..., k].astype(int) for k in range(3))
    return (r - g > 80) & (r - b > 80)


def _model_area(pixels: Pixels) -> Pixels:
    """The part of the picture below the title, where the 3D axes are."""
    height = pixels.shape[0]
    return pixels[int(0.15 * height) : int(0.92 * height)]


def _check_picture(pixels: Pixels, size: tuple[int, int], after: float = 0.01) -> None:
    width, height = size
    assert pixels.shape == (height, width, 3)
    colours = np.unique(pixels.reshape(-1, 3), axis=0)
    assert len(colours) > 50, "a drawing with shading has many colours"
    background = (pixels >= 250).all(axis=-1)
    assert 0.05 < 1 - background.mean() < 0.95
    assert _after(_model_area(pixels)).mean() > after, "the model after the rotation is drawn"


def _draw(tmp: Path, name: str, *args: str) -> Path:
    target = tmp / name
    result = run("render", *args, "-o", str(target), "--size", *map(str, SIZE))
    assert result.returncode == 0, result.stderr
    assert result.stderr == ""
    assert result.stdout.startswith(f"{target}: rotated ")
    return target


@pytest.fixture(scope="module")
def pictures(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """The quarter turn about z and the identity as PNGs, and the quarter turn as a GIF."""
    tmp = tmp_path_factory.mktemp("pictures")
    return {
        "turn": _draw(tmp, "turn.png", *QUARTER_TURN),
        "identity": _draw(tmp, "identity.png", *IDENTITY),
        "gif": _draw(tmp, "turn.gif", *QUARTER_TURN),
    }


def test_png_has_the_requested_size_and_is_a_drawing(pictures: dict[str, Path]) -> None:
    for name in ("turn", "identity"):
        _check_picture(_read(pictures[name]), SIZE)


def test_a_turn_and_the_identity_give_different_pictures(pictures: dict[str, Path]) -> None:
    turn, identity = (_model_area(_read(pictures[name])) for name in ("turn", "identity"))
    moved, still = _after(turn), _after(identity)
    # A quarter turn of an airplane about the vertical puts it somewhere else on screen.
    assert (moved ^ still).sum() > 0.3 * (moved | still).sum()
    # The path the point travels is drawn for a turn, and there is none for the identity.
    assert _path(turn).mean() > 0.0005
    assert not _path(identity).any()


def test_a_turn_changes_only_the_model_the_axis_and_the_path(pictures: dict[str, Path]) -> None:
    # Both pictures have the same view and box, and "before" in the same place; the
    # identity's "after" covers its "before". So below the title they differ only
    # where the model is after either rotation (blue in one of them), on the path
    # (red) and on the axis (dark): nothing else may move.
    turn, identity = (_model_area(_read(pictures[name])) for name in ("turn", "identity"))
    differ = np.abs(turn.astype(int) - identity).max(axis=-1) > 40
    explained = _after(turn) | _after(identity) | _path(turn) | (turn.min(axis=-1) < 80)
    assert differ.mean() > 0.01
    # Anti-aliased edges reach a pixel or two beyond the masks.
    assert (differ & ~_dilated(explained, 3)).mean() < 0.002


def _dilated(mask: Mask, steps: int) -> Mask:
    grown = mask.copy()
    for _ in range(steps):
        shifted = grown.copy()
        shifted[1:] |= grown[:-1]
        shifted[:-1] |= grown[1:]
        shifted[:, 1:] |= grown[:, :-1]
        shifted[:, :-1] |= grown[:, 1:]
        grown = shifted
    return grown


def test_gif_animates_from_the_identity_to_the_turn(pictures: dict[str, Path]) -> None:
    frames = _frames(pictures["gif"])
    assert len(frames) == _render.GIF_FRAMES
    for frame in frames:
        assert frame.shape == (SIZE[1], SIZE[0], 3)
    first, last = (_after(_model_area(f)) for f in (frames[0], frames[-1]))
    moved, still = (_after(_model_area(_read(pictures[n]))) for n in ("turn", "identity"))

    def overlap(a: Mask, b: Mask) -> float:
        return float((a & b).sum() / (a | b).sum())

    # The palette of a GIF shifts the shades a little: nearly the same regions.
    assert overlap(first, still) > 0.9
    assert overlap(last, moved) > 0.9
    assert overlap(first, last) < 0.7
    # In between, the model is somewhere else again.
    middle = _after(_model_area(frames[len(frames) // 2]))
    assert overlap(middle, still) < 0.9
    assert overlap(middle, moved) < 0.9


# Sizes at which int(inches · dpi) would round down without the care _figure takes.
@pytest.mark.parametrize("size", [(16, 16), (24, 17), (28, 1001), (29, 479), (1023, 31)])
def test_the_figure_has_exactly_the_pixels_asked_for(tmp_path: Path, size: tuple[int, int]) -> None:
    # In-process and with nothing drawn: only the figure's size and resolution are tested.
    figure = _render._figure(size)
    figure.savefig(tmp_path / "empty.png", format="png", dpi=figure.dpi)
    assert _read(tmp_path / "empty.png").shape == (size[1], size[0], 3)


def test_an_existing_picture_is_kept_without_force(tmp_path: Path) -> None:
    target = tmp_path / "kept.png"
    target.write_bytes(b"an earlier picture")
    result = run("render", *IDENTITY, "-o", str(target), "--size", "64", "48")
    assert result.returncode == 1
    assert "already exists" in error_line(result)
    assert "--force" in error_line(result)
    assert target.read_bytes() == b"an earlier picture"
    assert os.listdir(tmp_path) == ["kept.png"]
    result = run("render", *IDENTITY, "-o", str(target), "--size", "64", "48", "--force")
    assert result.returncode == 0, result.stderr
    assert _read(target).shape == (48, 64, 3)
    assert os.listdir(tmp_path) == ["kept.png"]


def test_other_extensions_are_refused(tmp_path: Path) -> None:
    result = run("render", *QUARTER_TURN, "-o", str(tmp_path / "turn.jpg"))
    assert result.returncode == 2
    line = error_line(result)
    assert "turn.jpg" in line
    assert ".jpg" in line
    assert ".png" in line
    assert ".gif" in line
    assert os.listdir(tmp_path) == []


@pytest.mark.parametrize(
    ("size", "message"),
    [
        (["0", "100"], "argument --size: expected 16 to 8192 pixels each, got 0 100"),
        (["640", "9000"], "argument --size: expected 16 to 8192 pixels each, got 640 9000"),
        (["640", "4.5"], "argument --size: invalid int value: '4.5'"),
    ],
)
def test_bad_sizes_are_refused(tmp_path: Path, size: list[str], message: str) -> None:
    result = run("render", *QUARTER_TURN, "-o", str(tmp_path / "x.png"), "--size", *size)
    assert result.returncode == 2
    assert message in error_line(result)
    assert os.listdir(tmp_path) == []


def test_without_matplotlib_the_error_names_the_extra(tmp_path: Path) -> None:
    fake = tmp_path / "fake" / "matplotlib"
    fake.mkdir(parents=True)
    (fake / "__init__.py").write_text("raise ImportError('No module named matplotlib')\n")
    path = os.pathsep.join([str(tmp_path / "fake"), os.environ.get("PYTHONPATH", "")])
    result = run("render", *QUARTER_TURN, "-o", str(tmp_path / "x.png"), env={"PYTHONPATH": path})
    assert result.returncode == 1
    assert error_line(result) == (
        "quaternio: error: drawing pictures needs matplotlib, which is not installed:"
        " pip install 'quaternio[viz]'"
    )
    assert sorted(os.listdir(tmp_path)) == ["fake"]


def test_demo_explains_and_draws(tmp_path: Path) -> None:
    result = run("demo", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert result.stderr == ""
    assert "All four agree: the largest disagreement is " in result.stdout
    picture = tmp_path / "quaternio-demo.png"
    assert f"The picture: {picture.resolve()}" in result.stdout
    assert os.listdir(tmp_path) == ["quaternio-demo.png"]
    _check_picture(_read(picture), (960, 720))


def test_a_point_cloud_is_drawn(tmp_path: Path, rng: np.random.Generator) -> None:
    # An L of points: a long bar along x and a short one along y.
    cloud = np.concatenate(
        [
            rng.uniform([0, 0, 0], [2, 0.3, 0.3], (3000, 3)),
            rng.uniform(0, [0.3, 1.2, 0.3], (2000, 3)),
        ]
    )
    np.save(tmp_path / "cloud.npy", cloud)
    target = tmp_path / "cloud.png"
    result = run(
        "render",
        str(tmp_path / "cloud.npy"),
        *QUARTER_TURN,
        "-o",
        str(target),
        "--size",
        "320",
        "240",
    )
    assert result.returncode == 0, result.stderr
    _check_picture(_read(target), (320, 240), after=0.003)  # points cover less than triangles
    assert _path(_read(target)).any()
    # A bad input file leaves an earlier picture as it was, even with --force, and no temporary.
    (tmp_path / "bad.npy").write_bytes(b"not an array")
    before = target.read_bytes()
    result = run("render", str(tmp_path / "bad.npy"), *QUARTER_TURN, "-o", str(target), "--force")
    assert result.returncode == 1
    assert "bad.npy" in error_line(result)
    assert target.read_bytes() == before
    assert sorted(os.listdir(tmp_path)) == ["bad.npy", "cloud.npy", "cloud.png"]


# ---------------------------------------------------------------- the shipped model


def test_the_shipped_model_is_a_small_closed_airplane() -> None:
    vertices, faces = _render.shipped_model()
    assert vertices.dtype == np.float64
    assert vertices.ndim == 2
    assert vertices.shape[1] == 3
    assert np.issubdtype(faces.dtype, np.integer)
    assert faces.ndim == 2
    assert faces.shape[1] == 3
    assert 50 <= len(faces) <= 500
    assert faces.min() == 0
    assert faces.max() == len(vertices) - 1
    # Centred (its bounding box) on the origin, the farthest vertex at 1.
    np.testing.assert_allclose(vertices.min(axis=0) + vertices.max(axis=0), 0, atol=1e-12)
    assert np.linalg.norm(vertices, axis=1).max() == pytest.approx(1)
    # Closed and consistently oriented: each edge is walked once each way.
    edges = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    walked = {tuple(e) for e in edges.tolist()}
    assert len(walked) == len(edges)
    assert walked == {(b, a) for a, b in walked}
    # Oriented outwards: the enclosed volume (divergence theorem) is positive.
    a, b, c = (vertices[faces[:, k]] for k in range(3))
    assert np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6 > 0


def test_only_the_identity_keeps_the_shipped_model_in_place(rng: np.random.Generator) -> None:
    # A rotation that maps the vertex set onto itself would make pictures ambiguous.
    vertices, _ = _render.shipped_model()
    quarter_turns = [
        qn.from_axis_angle(axis, angle, degrees=True)
        for axis in np.eye(3)
        for angle in (90, 180, 270)
    ]
    for q in [*quarter_turns, *qn.random(20, rng=rng)]:
        turned = qn.rotate(q, vertices)
        nearest = np.linalg.norm(turned[:, None] - vertices[None], axis=-1).min(axis=1)
        assert nearest.max() > 0.05


def test_the_shipped_model_is_what_its_script_makes() -> None:
    make: Callable[[], tuple[npt.NDArray[np.float64], npt.NDArray[np.int64]]] = runpy.run_path(
        str(SOURCE / "make_airplane.py")
    )["airplane"]
    vertices, faces = make()
    shipped_vertices, shipped_faces = _render.shipped_model()
    np.testing.assert_array_equal(shipped_vertices, vertices)
    np.testing.assert_array_equal(shipped_faces, faces)
