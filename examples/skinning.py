"""Dual-quaternion skinning: a three-bone arm bends a cylinder mesh.

    python examples/skinning.py [out.obj]

A cylinder of rings along z (height 3) is bound to a chain of three bones, one
per unit of height, each vertex weighted by its height (hat functions centred
on the bones, so the lowest half unit follows the root bone alone and the top
half unit the last bone alone). The arm is posed by bending the second and
third joints about x; each bone's skinning motion (pose times inverse bind
pose) is a unit dual quaternion, the motions are blended per vertex by
``quaternio.dual.blend`` (Kavan et al.'s linear blending: unlike blended
matrices it stays rigid, so the bend does not collapse the tube) and applied
by ``quaternio.dual.transform``. The posed mesh is written as a Wavefront OBJ
text file (written to a temporary file beside it, then renamed: a reader never
sees half a file), by default into the system's temporary directory.
"""

from __future__ import annotations

import os
import sys
import tempfile
from pathlib import Path

import numpy as np

import quaternio as qn
from quaternio import dual

RINGS, SEGMENTS, RADIUS, HEIGHT = 25, 16, 0.3, 3.0
JOINTS = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, 2.0]])  # where each bone starts
POSE = np.array([0.0, 50.0, 40.0])  # the bend at each joint, degrees about x


def cylinder() -> tuple[np.ndarray, np.ndarray]:
    """The vertices (RINGS * SEGMENTS, 3), ring by ring from z = 0 up, and the quads
    between neighbouring rings (vertex indices from 0)."""
    z = np.linspace(0.0, HEIGHT, RINGS)
    phi = np.linspace(0.0, 2 * np.pi, SEGMENTS, endpoint=False)
    ring = np.stack([RADIUS * np.cos(phi), RADIUS * np.sin(phi)], axis=-1)
    vertices = np.concatenate(
        [
            np.broadcast_to(ring, (RINGS, SEGMENTS, 2)),
            np.broadcast_to(z[:, None, None], (RINGS, SEGMENTS, 1)),
        ],
        axis=-1,
    ).reshape(-1, 3)
    i, j = np.meshgrid(np.arange(RINGS - 1), np.arange(SEGMENTS), indexing="ij")
    a, b = i * SEGMENTS + j, i * SEGMENTS + (j + 1) % SEGMENTS
    faces = np.stack([a, b, b + SEGMENTS, a + SEGMENTS], axis=-1).reshape(-1, 4)
    return vertices, faces


def bone_weights(z: np.ndarray) -> np.ndarray:
    """(n, bones) weights summing to 1: hat functions of width 1 about each bone's
    centre, the first and last extended to the ends of the mesh."""
    centres = JOINTS[:, 2] + 0.5
    w = np.clip(1.0 - np.abs(z[:, None] - centres), 0.0, 1.0)
    w[z <= centres[0], 0] = 1.0
    w[z >= centres[-1], -1] = 1.0
    return w / w.sum(axis=1, keepdims=True)


def skinning_motions(angles_degrees: np.ndarray) -> np.ndarray:
    """Each bone's skinning motion, pose times inverse bind pose, as (bones, 8).

    Bone i's pose is its parent's pose, then the offset from the parent's joint to
    its own, then the turn at its joint; its bind pose is the translation to its
    joint."""
    turns = qn.from_axis_angle([1.0, 0.0, 0.0], angles_degrees, degrees=True)
    pose = []
    for i, turn in enumerate(turns):
        offset = JOINTS[i] - (JOINTS[i - 1] if i else 0.0)
        local = dual.from_rotation_translation(turn, offset)  # turn, then move to the joint
        pose.append(local if i == 0 else dual.mul(pose[-1], local))
    bind = dual.from_rotation_translation([1.0, 0.0, 0.0, 0.0], JOINTS)
    return dual.mul(np.stack(pose), dual.inv(bind))


def posed_vertices(angles_degrees: np.ndarray = POSE) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The rest vertices, the posed ones and the faces."""
    vertices, faces = cylinder()
    blended = dual.blend(skinning_motions(np.asarray(angles_degrees)), bone_weights(vertices[:, 2]))
    return vertices, dual.transform(blended, vertices), faces


def write_obj(path: Path, vertices: np.ndarray, faces: np.ndarray) -> None:
    """A Wavefront OBJ text file (faces 1-based), written atomically."""
    lines = ["# posed by dual-quaternion skinning (examples/skinning.py)"]
    lines += [f"v {x:.9g} {y:.9g} {z:.9g}" for x, y, z in vertices]
    lines += ["f " + " ".join(str(i + 1) for i in face) for face in faces]
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(handle, "w", encoding="ascii") as file:
            file.write("\n".join(lines) + "\n")
        os.replace(temporary, path)
    except BaseException:
        os.unlink(temporary)
        raise


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    path = Path(args[0]) if args else Path(tempfile.gettempdir()) / "quaternio-skinning.obj"
    rest, posed, faces = posed_vertices()
    write_obj(path, posed, faces)
    moved = np.linalg.norm(posed - rest, axis=1)
    print(
        f"{len(JOINTS)} bones posed at {POSE.tolist()} degrees, {len(posed)} vertices, {len(faces)} faces"
    )
    print(
        f"root-bound vertices moved by at most {moved[bone_weights(rest[:, 2])[:, 0] == 1].max():.3g}"
    )
    print(f"tip moved by {moved.max():.3f}; wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
