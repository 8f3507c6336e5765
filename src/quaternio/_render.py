"""Pictures of a rotation for ``quaternio render`` and ``quaternio demo``, through matplotlib.

A picture shows the model before the rotation (grey, translucent) and after it
(coloured), the rotation's axis drawn through the centre, and the arc that the
model's point farthest from the axis travels, with ``q`` and the angle in the
title. A ``.gif`` animates the turn along the slerp path from the identity to
``q``. All the geometry is the library's: ``to_axis_angle`` for the axis,
``slerp`` for the path and ``rotate`` for every point.

matplotlib (the ``viz`` extra) is imported only here, inside the functions that
draw, and only its object-oriented API with the Agg canvas is used: no display
and no pyplot state is touched.
"""

from __future__ import annotations

import importlib.resources
import io
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from . import _files
from ._conversions import to_axis_angle
from ._errors import DataError, MissingExtraError, UsageError
from ._notation import format_quaternion
from ._rotation import identity, rotate, slerp

if TYPE_CHECKING:
    from matplotlib.artist import Artist
    from matplotlib.figure import Figure

FloatArray = npt.NDArray[np.floating[Any]]
IntArray = npt.NDArray[np.integer[Any]]

FORMATS = (".png", ".gif")
GIF_FRAMES = 24  # the animation's pictures, from the identity (t = 0) to q (t = 1)
MAX_POINTS = 20_000  # a point cloud with more is drawn from a sample of this many
MAX_TRIANGLES = 30_000  # a mesh with more is drawn as a cloud of its vertices

# Colours: the model before (grey) and after (blue), the axis, the travelling point.
BEFORE = (0.55, 0.55, 0.58)
AFTER = (0.12, 0.42, 0.75)
AXIS = (0.1, 0.1, 0.1)
PATH = (0.84, 0.15, 0.16)

# The layout is designed at 800 x 600 pixels and 100 dpi; other sizes scale it.
DESIGN_SIZE = (800, 600)
ELEVATION, AZIMUTH = 28.0, -58.0  # the usual view, degrees


def shipped_model() -> tuple[FloatArray, IntArray]:
    """The model drawn when none is given: a small airplane, nose +x, fin +z, unit size.

    Its vertices are float64 (n, 3) and its triangles int64 (m, 3), read from
    ``data/airplane.npz`` (made by ``data/make_airplane.py``).
    """
    resource = importlib.resources.files("quaternio") / "data" / "airplane.npz"
    with resource.open("rb") as stream, np.load(stream, allow_pickle=False) as data:
        return np.array(data["vertices"], dtype=np.float64), np.array(data["faces"])


@dataclass(frozen=True)
class _Model:
    """What is drawn: points (n, 3), triangles (m, 3) or None, and a note on what was left out."""

    points: FloatArray
    faces: IntArray | None
    note: str


def _model(source: Path | None) -> _Model:
    """The shipped model, or the file ``source``, reduced to what can be drawn."""
    if source is None:
        vertices, triangles = shipped_model()
        return _Model(vertices, triangles, "")
    from ._files import read_model

    read: tuple[FloatArray, IntArray | None] = read_model(source)
    points = np.asarray(read[0], dtype=np.float64)
    finite: npt.NDArray[np.bool_] = np.asarray(np.isfinite(points).all(axis=1))
    notes = []
    if not finite.all():
        count = np.count_nonzero(~finite)
        notes.append(f"{count:,} point{'' if count == 1 else 's'} with NaN or infinity left out")
    faces = None
    if read[1] is not None:
        # The triangles whose corners are all finite, numbered again over the vertices they use.
        kept = np.asarray(read[1])[finite[read[1]].all(axis=1)]
        used = np.unique(kept)
        if len(kept) > MAX_TRIANGLES:
            notes.append(f"the vertices of {len(kept):,} triangles drawn as points")
            points = points[used]
        elif len(kept) > 0:
            points, faces = points[used], np.searchsorted(used, kept)
    if faces is None:
        points = points[np.isfinite(points).all(axis=1)]
        if len(points) > MAX_POINTS:
            notes.append(f"{MAX_POINTS:,} of {len(points):,} points drawn")
            keep = np.random.default_rng(0).choice(len(points), MAX_POINTS, replace=False)
            points = points[np.sort(keep)]
    if len(points) == 0:
        raise DataError(f"{source}: no points to draw")
    return _Model(points, faces, "; ".join(notes))


def _turned(q: FloatArray, points: FloatArray, center: FloatArray) -> FloatArray:
    """``points`` rotated by ``q`` (one quaternion, or one per leading index) about ``center``."""
    return rotate(q, points - center) + center


@dataclass(frozen=True)
class _Scene:
    """The geometry of a picture, all from the library's functions."""

    model: _Model
    q: FloatArray
    center: FloatArray
    axis: FloatArray  # unit
    angle: float  # degrees, in [0, 180]
    radius: float  # of the sphere about the centre that holds everything drawn
    traveller: FloatArray  # the point whose arc is drawn: the one farthest from the axis

    @property
    def turns(self) -> bool:
        """Whether the rotation moves anything (the identity has no axis to draw)."""
        return self.angle > 0

    def arc(self, t: FloatArray) -> FloatArray:
        """Where the travelling point is at each ``t`` of the slerp path from the identity to q."""
        return _turned(slerp(identity(), self.q, t), self.traveller, self.center)


def _scene(model: _Model, q: FloatArray, center: FloatArray) -> _Scene:
    axis, angle = to_axis_angle(q, degrees=True)
    offsets = model.points - center
    along = offsets @ axis
    away = np.linalg.norm(offsets - along[:, None] * axis, axis=1)
    radius = float(np.linalg.norm(offsets, axis=1).max())
    return _Scene(
        model=model,
        q=q,
        center=center,
        axis=axis,
        angle=float(angle),
        radius=radius if radius > 0 else 1.0,
        traveller=model.points[int(np.argmax(away))],
    )


def _eye(elevation: FloatArray, azimuth: FloatArray) -> FloatArray:
    """The unit vector towards the viewer of matplotlib's view ``(elevation, azimuth)``, degrees."""
    e, a = np.radians(elevation), np.radians(azimuth)
    return np.stack([np.cos(e) * np.cos(a), np.cos(e) * np.sin(a), np.sin(e)], axis=-1)


def _view(scene: _Scene) -> tuple[float, float]:
    """The view nearest the usual one that sees the axis at 37° to 63° from the line of sight.

    Seen along the axis, the axis is a dot; seen square to it, the arc is a
    line. Between the two, both the axis and the turn about it read well.
    """
    if not scene.turns:
        return ELEVATION, AZIMUTH
    elevation, azimuth = np.meshgrid(np.arange(-10.0, 61.0, 2.0), np.arange(-180.0, 180.0, 2.0))
    eyes = _eye(elevation, azimuth)
    facing = np.abs(eyes @ scene.axis)
    nearness = eyes @ _eye(np.array(ELEVATION), np.array(AZIMUTH))
    score = np.where((facing >= 0.45) & (facing <= 0.8), nearness, -np.inf)
    best = np.unravel_index(int(np.argmax(score)), score.shape)
    return float(elevation[best]), float(azimuth[best])


def _numbers(v: FloatArray) -> str:
    return "(" + ", ".join(f"{float(x) + 0.0:.3g}" for x in v) + ")"


def _title(scene: _Scene) -> str:
    q = f"q = {format_quaternion(scene.q, digits=5)}"
    if not scene.turns:
        return f"{q}\nthe identity: 0°, nothing turns"
    through = (
        " through the origin" if not scene.center.any() else f" through {_numbers(scene.center)}"
    )
    return f"{q}\n{scene.angle:.4g}° about {_numbers(scene.axis)}{through}"


def _matplotlib() -> None:
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        raise MissingExtraError("drawing pictures", "matplotlib", "viz") from None


def _figure(size: tuple[int, int]) -> Figure:
    """A figure of exactly ``size`` pixels on an Agg canvas, the layout scaled to its size."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    width, height = size
    dpi = 100 * min(width / DESIGN_SIZE[0], height / DESIGN_SIZE[1])
    # Agg makes int(inches · dpi) pixels: a quarter pixel more keeps that from rounding down.
    figure = Figure(figsize=((width + 0.25) / dpi, (height + 0.25) / dpi), dpi=dpi)
    FigureCanvasAgg(figure)
    return figure


def _stage(figure: Figure, scene: _Scene, *, animated: bool) -> Any:
    """Draw what stays on ``figure``: the axes, the model's rotation axis, legend and title."""
    from matplotlib.colors import to_rgba
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch
    from matplotlib.ticker import MaxNLocator
    from mpl_toolkits.mplot3d.axes3d import Axes3D  # type: ignore[import-untyped]

    figure.clear()
    ax = figure.add_axes((0.0, 0.07, 1.0, 0.79), projection="3d")
    assert isinstance(ax, Axes3D)
    # Everything is inside the sphere about the centre that holds the model: rotations
    # about the centre keep distances to it. Equal ranges and a cube box keep them rigid.
    c, r = scene.center, scene.radius
    ax.set_xlim(float(c[0] - 1.08 * r), float(c[0] + 1.08 * r))
    ax.set_ylim(float(c[1] - 1.08 * r), float(c[1] + 1.08 * r))
    ax.set_zlim(float(c[2] - 1.08 * r), float(c[2] + 1.08 * r))
    ax.set_box_aspect((1.0, 1.0, 1.0))
    ax.set_proj_type("ortho")
    elevation, azimuth = _view(scene)
    ax.view_init(elev=elevation, azim=azimuth)
    ax.computed_zorder = False  # the models, then the axis and the arc over them
    for name, axis in zip("xyz", (ax.xaxis, ax.yaxis, ax.zaxis), strict=True):
        axis.set_pane_color((0.96, 0.96, 0.97, 1.0))
        axis.label.set_text(name)
        axis.set_major_locator(MaxNLocator(5))
    ax.tick_params(labelsize=7, pad=0)

    handles: list[Artist] = [
        Patch(facecolor=to_rgba(BEFORE, 0.35), edgecolor=BEFORE, label="before"),
        Patch(facecolor=AFTER, label="after"),
    ]
    if scene.turns:
        start, end = c - 1.04 * r * scene.axis, c + 1.04 * r * scene.axis
        ax.quiver(*start, *(end - start), color=AXIS, linewidth=1.3, arrow_length_ratio=0.07)
        ax.plot(*np.array([c]).T, "o", color=AXIS, markersize=3, zorder=3)
        if animated:  # the whole way, faint, for the point to follow
            whole = scene.arc(np.linspace(0.0, 1.0, 61))
            ax.plot(*whole.T, "--", color=PATH, linewidth=0.8, alpha=0.5, zorder=4)
        handles += [
            Line2D([], [], color=AXIS, linewidth=1.3, label="axis"),
            Line2D(
                [],
                [],
                color=PATH,
                linewidth=2.0,
                label="path of the farthest point (○ start, ● end)",
            ),
        ]
    figure.legend(
        handles=handles, loc="lower center", ncols=len(handles), fontsize=9, frameon=False
    )
    figure.text(0.5, 0.985, _title(scene), ha="center", va="top", fontsize=12, linespacing=1.5)
    if scene.model.note:
        figure.text(0.99, 0.86, scene.model.note, ha="right", va="top", fontsize=9, color="0.3")
    return ax


def _place(ax: Any, scene: _Scene, t: float) -> list[Artist]:
    """Draw the model before and after the part ``t`` of the turn; return what was drawn."""
    from matplotlib.colors import LightSource, to_rgba
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # type: ignore[import-untyped]

    model, c = scene.model, scene.center
    after = _turned(slerp(identity(), scene.q, np.array([t]))[0], model.points, c)
    drawn: list[Artist] = []
    if model.faces is not None:
        triangles = np.concatenate([model.points[model.faces], after[model.faces]])
        count = len(model.faces)
        colours = np.array([to_rgba(BEFORE, 0.22)] * count + [to_rgba(AFTER, 1.0)] * count)
        edges = np.array([to_rgba(BEFORE, 0.35)] * count + [to_rgba(AFTER, 0.6)] * count)
        # One collection for both, so that their triangles are sorted by depth together.
        mesh = Poly3DCollection(
            list(triangles),
            facecolors=colours,
            edgecolors=edges,
            linewidths=0.4 if count <= 2000 else 0.0,
            shade=True,
            lightsource=LightSource(azdeg=140, altdeg=50),
            zorder=1,
        )
        ax.add_collection3d(mesh)
        drawn.append(mesh)
    else:
        # Marks of about the same total ink, whatever the number of points (up to MAX_POINTS).
        size = float(np.clip(8000 / len(model.points), 1.0, 16.0))
        for points, colour, alpha, order in (
            (model.points, BEFORE, 0.35, 1),
            (after, AFTER, 0.9, 2),
        ):
            drawn.append(
                ax.scatter(
                    *points.T,
                    s=size,
                    color=colour,
                    alpha=alpha,
                    linewidths=0,
                    depthshade=False,
                    zorder=order,
                )
            )
    if scene.turns:
        travelled = scene.arc(np.linspace(0.0, t, max(2, round(60 * t) + 1)))
        # Spokes from the axis to the point where it starts and where it is: the angle.
        foot = c + float((scene.traveller - c) @ scene.axis) * scene.axis
        for spoke in (travelled[0], travelled[-1]):
            drawn += ax.plot(*np.array([foot, spoke]).T, ":", color=PATH, linewidth=1.0, zorder=4)
        drawn += ax.plot(*travelled.T, "-", color=PATH, linewidth=2.0, zorder=4)
        drawn += ax.plot(*travelled[:1].T, "o", color=PATH, mfc="white", markersize=5, zorder=5)
        drawn += ax.plot(*travelled[-1:].T, "o", color=PATH, markersize=5, zorder=5)
    return drawn


def _pixels(figure: Figure, size: tuple[int, int]) -> npt.NDArray[np.uint8]:
    """The figure drawn: (height, width, 3) bytes."""
    buffer = io.BytesIO()
    figure.savefig(buffer, format="rgba", dpi=figure.dpi)
    width, height = size
    return np.frombuffer(buffer.getbuffer(), dtype=np.uint8).reshape(height, width, 4)[..., :3]


def _write_png(path: Path, scene: _Scene, size: tuple[int, int]) -> None:
    figure = _figure(size)
    _place(_stage(figure, scene, animated=False), scene, 1.0)
    figure.savefig(path, format="png", dpi=figure.dpi)


def _write_gif(path: Path, scene: _Scene, size: tuple[int, int]) -> None:
    from PIL import Image

    figure = _figure(size)
    ax = _stage(figure, scene, animated=True)
    frames = []
    for t in np.linspace(0.0, 1.0, GIF_FRAMES):
        drawn = _place(ax, scene, float(t))
        where = f"t = {t:.2f}: {t * scene.angle:.3g}° of {scene.angle:.3g}°"
        drawn.append(figure.text(0.02, 0.85, where, va="top", fontsize=10, color="0.2"))
        frames.append(Image.fromarray(_pixels(figure, size)))
        for artist in drawn:
            artist.remove()
    # A pause on the first and last pictures, so that the eye can compare them.
    durations = [700] + [80] * (GIF_FRAMES - 2) + [1500]
    frames[0].save(
        path, format="GIF", save_all=True, append_images=frames[1:], duration=durations, loop=0
    )


def render(
    target: Path,
    q: FloatArray,
    *,
    source: Path | None,
    center: FloatArray,
    size: tuple[int, int],
    force: bool,
) -> None:
    """Draw the model before and after ``q`` about ``center`` into ``target`` (.png or .gif).

    The model is the file ``source`` (points, or a mesh: see ``_files.read_model``)
    or, if None, the shipped airplane. ``size`` is the picture's (width, height)
    in pixels. ``target`` is written atomically; an existing one needs ``force``.
    """
    suffix = target.suffix.lower()
    if suffix not in FORMATS:
        raise UsageError(
            f"{target}: cannot draw a picture as {suffix or 'a file without an extension'!s};"
            f" expected {' or '.join(FORMATS)}"
        )
    _matplotlib()
    with _files.replacing(target, force=force, source=source) as temporary:
        center = np.asarray(center, dtype=np.float64)
        scene = _scene(_model(source), np.asarray(q, dtype=np.float64), center)
        if suffix == ".png":
            _write_png(temporary, scene, size)
        else:
            _write_gif(temporary, scene, size)
