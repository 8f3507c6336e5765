"""Make ``airplane.npz``, the model ``quaternio render`` draws when it is given none.

A small airplane: nose towards +x, wings along ±y, the tail fin up (+z), so
that every rotation of it is plain to see (only the identity keeps the nose
and the fin where they were). Closed surfaces, each triangle's corners in
counter-clockwise order seen from outside (so normals point out and shading
works), centred on the origin (its bounding box) and scaled so the farthest
vertex is 1 from it. Run ``python make_airplane.py`` in this folder to write
the file again; the tests check that the shipped file is what this makes.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]

SIDES = 8  # the fuselage's cross-section


def _fuselage() -> tuple[FloatArray, IntArray]:
    """A tube of octagonal rings along x, closed by a point at each end."""
    stations = [(-0.95, 0.035), (-0.62, 0.09), (-0.25, 0.12), (0.35, 0.12), (0.62, 0.095)]
    theta = 2 * np.pi * np.arange(SIDES) / SIDES + np.pi / SIDES
    rings = [
        np.column_stack([np.full(SIDES, x), r * np.cos(theta), r * np.sin(theta)])
        for x, r in stations
    ]
    tail, nose = np.array([[-1.0, 0.0, 0.0]]), np.array([[0.9, 0.0, -0.02]])
    vertices = np.vstack([*rings, tail, nose])
    tail_index, nose_index = len(stations) * SIDES, len(stations) * SIDES + 1
    faces = []
    for s in range(len(stations) - 1):
        for k in range(SIDES):
            a, b = s * SIDES + k, s * SIDES + (k + 1) % SIDES
            faces += [(a, b + SIDES, a + SIDES), (a, b, b + SIDES)]
    last = (len(stations) - 1) * SIDES
    for k in range(SIDES):
        faces.append((tail_index, (k + 1) % SIDES, k))
        faces.append((last + k, last + (k + 1) % SIDES, nose_index))
    return vertices, np.array(faces, dtype=np.int64)


def _slab(
    outline: list[tuple[float, float, float]], normal: tuple[float, float, float], thickness: float
) -> tuple[FloatArray, IntArray]:
    """A thin solid: the convex ``outline`` (counter-clockwise seen from ``normal``) thickened."""
    ring = np.array(outline, dtype=np.float64)
    offset = np.array(normal, dtype=np.float64) * thickness / 2
    n = len(ring)
    vertices = np.vstack([ring + offset, ring - offset])  # top 0..n-1, bottom n..2n-1
    faces = [(0, k, k + 1) for k in range(1, n - 1)]
    faces += [(n, n + k + 1, n + k) for k in range(1, n - 1)]
    for k in range(n):
        a, b = k, (k + 1) % n
        faces += [(a, a + n, b + n), (a, b + n, b)]
    return vertices, np.array(faces, dtype=np.int64)


def _parts() -> list[tuple[FloatArray, IntArray]]:
    up, side = (0.0, 0.0, 1.0), (0.0, 1.0, 0.0)
    wings = [  # seen from above, counter-clockwise; the tips a little raised (dihedral)
        (0.28, 0.0, 0.0),
        (0.08, 0.88, 0.07),
        (-0.06, 0.88, 0.07),
        (-0.16, 0.0, 0.0),
        (-0.06, -0.88, 0.07),
        (0.08, -0.88, 0.07),
    ]
    stabilizer = [
        (-0.68, 0.0, 0.02),
        (-0.86, 0.32, 0.02),
        (-0.95, 0.32, 0.02),
        (-0.95, -0.32, 0.02),
        (-0.86, -0.32, 0.02),
    ]
    fin = [  # seen from +y, counter-clockwise (x points left from there)
        (-0.60, 0.0, 0.06),
        (-0.97, 0.0, 0.06),
        (-0.99, 0.0, 0.42),
        (-0.88, 0.0, 0.42),
    ]
    return [
        _fuselage(),
        _slab(wings, up, 0.035),
        _slab(stabilizer, up, 0.025),
        _slab(fin, side, 0.025),
    ]


def airplane() -> tuple[FloatArray, IntArray]:
    """The model's vertices (n, 3) and triangles (m, 3), as described above."""
    vertices, faces, count = [], [], 0
    for v, f in _parts():
        vertices.append(v)
        faces.append(f + count)
        count += len(v)
    points = np.vstack(vertices)
    points -= (points.min(axis=0) + points.max(axis=0)) / 2
    points /= np.linalg.norm(points, axis=1).max()
    return points, np.vstack(faces)


if __name__ == "__main__":
    points, triangles = airplane()
    target = Path(__file__).with_name("airplane.npz")
    np.savez_compressed(target, vertices=points, faces=triangles)
    print(f"{target.name}: {len(points)} vertices, {len(triangles)} triangles")
