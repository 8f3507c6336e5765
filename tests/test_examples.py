"""The shipped example, the README's first command, runs and reports agreement."""

from __future__ import annotations

import runpy
from pathlib import Path

import numpy as np
import pytest

EXAMPLE = Path(__file__).resolve().parent.parent / "examples" / "worked_example.py"


def test_worked_example_reports_agreement(capsys: pytest.CaptureFixture[str]) -> None:
    namespace = runpy.run_path(str(EXAMPLE))
    assert namespace["main"]() == 0
    printed = capsys.readouterr().out
    assert "all three methods agree" in printed
    assert printed.count("[0. 1. 0.]") == 3  # Rodrigues, q v q⁻¹ and H @ [v, 1]


# ---------------------------------------------------------------- examples/skinning.py

SKINNING = EXAMPLE.parent / "skinning.py"


def _read_obj(path: Path) -> tuple[np.ndarray, np.ndarray]:
    lines = path.read_text(encoding="ascii").splitlines()
    vertices = np.array(
        [[float(x) for x in line.split()[1:]] for line in lines if line.startswith("v ")]
    )
    faces = np.array(
        [[int(i) for i in line.split()[1:]] for line in lines if line.startswith("f ")]
    )
    return vertices, faces


def _x_turn(degrees: float) -> np.ndarray:
    c, s = np.cos(np.radians(degrees)), np.sin(np.radians(degrees))
    return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])


def _shift(t: np.ndarray) -> np.ndarray:
    h = np.eye(4)
    h[:3, 3] = t
    return h


def test_skinning_example_writes_the_posed_mesh(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    example = runpy.run_path(str(SKINNING))
    out = tmp_path / "arm.obj"
    assert example["main"]([str(out)]) == 0
    assert "wrote" in capsys.readouterr().out
    assert sorted(p.name for p in tmp_path.iterdir()) == ["arm.obj"]  # no temporary left behind
    vertices, faces = _read_obj(out)
    rings, segments = example["RINGS"], example["SEGMENTS"]
    assert vertices.shape == (rings * segments, 3)
    assert faces.shape == ((rings - 1) * segments, 4)
    assert faces.min() == 1
    assert faces.max() == len(vertices)
    rest, _ = example["cylinder"]()
    weights = example["bone_weights"](rest[:, 2])
    # The root bone is not turned: the vertices it alone moves stay where they were.
    root = weights[:, 0] == 1
    assert root.sum() >= segments
    np.testing.assert_allclose(vertices[root], rest[root], atol=1e-8)
    # The vertices the last bone alone moves move rigidly, as the chain of 4x4
    # matrices says (forward kinematics in NumPy): pose times inverse bind pose.
    joints, pose = example["JOINTS"], example["POSE"]
    world = np.eye(4)
    for i, angle in enumerate(pose):
        world = world @ _shift(joints[i] - (joints[i - 1] if i else 0)) @ _x_turn(angle)
    skin = world @ _shift(-joints[-1])
    tip = weights[:, -1] == 1
    assert tip.sum() >= segments
    expected = (skin[:3, :3] @ rest[tip].T).T + skin[:3, 3]
    np.testing.assert_allclose(vertices[tip], expected, atol=1e-8)
    # In between, the tube keeps its thickness (no candy-wrapper collapse): every
    # ring's vertices stay near RADIUS from their ring's centre.
    rings_of = vertices.reshape(rings, segments, 3)
    radii = np.linalg.norm(rings_of - rings_of.mean(axis=1, keepdims=True), axis=-1)
    assert np.all(radii > 0.9 * example["RADIUS"])
    assert np.all(radii < 1.1 * example["RADIUS"])


def test_skinning_example_in_the_rest_pose_moves_nothing() -> None:
    example = runpy.run_path(str(SKINNING))
    rest, posed, _ = example["posed_vertices"](np.zeros(3))
    np.testing.assert_allclose(posed, rest, atol=1e-12)
    weights = example["bone_weights"](rest[:, 2])
    np.testing.assert_allclose(weights.sum(axis=1), 1)
    assert (weights >= 0).all()
