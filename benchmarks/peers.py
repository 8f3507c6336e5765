"""The libraries quaternio is timed against, one declaration each, in the tables' order.

Each :class:`harness.Peer` says how it holds the inputs (in its own types, built
before timing: a SciPy user holds ``Rotation`` objects, a numpy-quaternion user
quaternion arrays), how to read back one of its quaternion results, and its calls,
keyed by op name (the names in ``ops/``). An op it has no call for gets a "—" row,
with the reason in ``lacks`` where one is given. A peer whose module is not
installed is skipped.

What a timed call includes beyond the op is noted at the call.
"""

from __future__ import annotations

import inspect
from types import SimpleNamespace
from typing import Any

import numpy as np
from harness import Array, Call, Peer, optional
from ops.inputs import Data
from ops.rotation import SEED

import quaternio as qn

# The peers, under their own module names (numpy-quaternion's module is ``quaternion``).
_transform = optional("scipy.spatial.transform")
Rotation: Any = getattr(_transform, "Rotation", None)
Slerp: Any = getattr(_transform, "Slerp", None)
RigidTransform: Any = getattr(_transform, "RigidTransform", None)  # SciPy 1.16 and later
quaternion = optional("quaternion")
quaternionic = optional("quaternionic")
rowan = optional("rowan")


def has_assume_valid() -> bool:
    """Whether the installed SciPy's ``Rotation.from_matrix`` takes ``assume_valid``."""
    return (
        Rotation is not None
        and "assume_valid" in inspect.signature(Rotation.from_matrix).parameters
    )


# Calls several peers write alike.
_PRODUCT = Call("p * q", lambda h: h.p * h.q)
_CONJ = Call("q.conj()", lambda h: h.q.conj())


# quaternio's own object layer: the module functions behind an immutable object.
def _hold_objects(d: Data) -> SimpleNamespace:
    """The inputs as quaternio's objects: Quaternion, and DualQuaternion for the motions."""
    motions = {k: qn.DualQuaternion(getattr(d, k)) for k in ("dq_a", "dq_b", "dq1", "bones")}
    return d.held_as(qn.Quaternion, **motions)


QUATERNION = Peer(
    "Quaternion",
    "quaternio",
    qn,
    hold=_hold_objects,
    as_wxyz=lambda r: r.array,
    calls={
        "mul": (_PRODUCT,),
        "conj": (_CONJ,),
        "normalize": (Call("q.normalized()", lambda h: h.q_raw.normalized()),),
        "inv": (Call("q.inverse()", lambda h: h.q.inverse()),),
        "rotate": (Call("q.rotate(v)", lambda h: h.q.rotate(h.v)),),
        "rotate1": (Call("q1.rotate(v)", lambda h: h.q1.rotate(h.v)),),
        "to_matrix": (Call("q.to_matrix()", lambda h: h.q.to_matrix()),),
        "from_matrix": (
            Call("Quaternion.from_matrix(m)", lambda h: qn.Quaternion.from_matrix(h.m)),
        ),
        "from_axis_angle": (
            Call(
                "Quaternion.from_axis_angle(axis, angle)",
                lambda h: qn.Quaternion.from_axis_angle(h.axis, h.angle),
            ),
        ),
        "from_rotvec": (
            Call("Quaternion.from_rotvec(rotvec)", lambda h: qn.Quaternion.from_rotvec(h.rotvec)),
        ),
        "exp": (Call("q.exp()", lambda h: h.half_rotvec.exp()),),
        "log": (Call("q.log()", lambda h: h.q.log()),),
        "from_euler": (
            Call(
                "Quaternion.from_euler('ZYX', angles)",
                lambda h: qn.Quaternion.from_euler("ZYX", h.euler),
            ),
        ),
        "to_euler": (Call("q.to_euler('ZYX')", lambda h: h.q.to_euler("ZYX")),),
        "random": (
            Call("Quaternion.random(n, rng=seed)", lambda h: qn.Quaternion.random(h.n, rng=SEED)),
        ),
        "slerp": (Call("p.slerp(q, t)", lambda h: h.p.slerp(h.q_near, h.t)),),
        "integrate": (Call("q.integrate(omega, dt)", lambda h: h.q.integrate(h.omega, h.dt)),),
        "angular_velocity": (
            Call("p.angular_velocity(q, dt)", lambda h: h.p.angular_velocity(h.q, h.dt)),
        ),
        "mean": (Call("q.mean()", lambda h: h.q.mean()),),
        "align_vectors": (
            Call(
                "Quaternion.align_vectors(a, b)[0]",
                lambda h: qn.Quaternion.align_vectors(h.v_turned, h.v)[0],
            ),
        ),
        "dual_mul": (Call("a * b (DualQuaternion)", lambda h: h.dq_a * h.dq_b),),
        "dual_transform": (Call("a.transform(v)", lambda h: h.dq_a.transform(h.v)),),
        "dual_transform1": (Call("one.transform(v)", lambda h: h.dq1.transform(h.v)),),
        "dual_blend": (
            Call(
                "DualQuaternion.blend(bones, weights)",
                lambda h: qn.DualQuaternion.blend(h.bones, h.bone_weights),
            ),
        ),
    },
)


def _hold_scipy(d: Data) -> SimpleNamespace:
    def rotation(wxyz: Array) -> Any:
        return Rotation.from_quat(qn.to_xyzw(wxyz))

    # Slerp interpolates along one sequence of keys, so N independent pairs become the
    # keys p₀ q₀ p₁ q₁ … at times 0, 1, 2, …, evaluated at 2k + t, inside pair k.
    keys = np.stack([d.p, d.q_near], axis=-2).reshape(-1, 4)
    pairs = len(keys) // 2
    return SimpleNamespace(
        **vars(d),
        rp=rotation(d.p),
        rq=rotation(d.q),
        rq_near=rotation(d.q_near),
        r1=rotation(d.q1),
        xyzw_raw=qn.to_xyzw(d.q_raw),  # SciPy's layout of normalize's input
        keys=rotation(keys),
        keyframe_rotations=rotation(d.keyframes),
        key_times=np.arange(2 * pairs),
        at=2 * np.arange(pairs) + d.t,
        **_rigid_transforms(d),
    )


def _rigid_transforms(d: Data) -> dict[str, Any]:
    """The rigid motions as SciPy's RigidTransform, where SciPy has it."""
    if RigidTransform is None:
        return {}

    def rigid(dq: Array) -> Any:
        return RigidTransform.from_dual_quat(dq, scalar_first=True)

    return {"ta": rigid(d.dq_a), "tb": rigid(d.dq_b), "t1": rigid(d.dq1)}


def _scipy_as_wxyz(result: Any) -> Array:
    """A Rotation's quaternion, or a RigidTransform's dual quaternion, scalar first."""
    if RigidTransform is not None and isinstance(result, RigidTransform):
        dual_quaternion: Array = result.as_dual_quat(scalar_first=True)
        return dual_quaternion
    return qn.from_xyzw(result.as_quat())


# SciPy's rigid motions: RigidTransform, where the installed SciPy has it.
_SCIPY_RIGID = {
    "dual_mul": (Call("ta * tb", lambda s: s.ta * s.tb),),
    "dual_transform": (Call("ta.apply(v)", lambda s: s.ta.apply(s.v)),),
    "dual_transform1": (Call("t1.apply(v)", lambda s: s.t1.apply(s.v)),),
}
_NO_RIGID = "RigidTransform needs SciPy 1.16 or later"
_NO_BLEND = "no blending of rigid transforms"


# SciPy's from_matrix skips its orthogonalization with assume_valid=True, where it has it.
_ASSUME_VALID = (
    (
        Call(
            "Rotation.from_matrix(m, assume_valid=True)",
            lambda s: Rotation.from_matrix(s.m, assume_valid=True),
        ),
    )
    if has_assume_valid()
    else ()
)

SCIPY = Peer(
    "scipy",
    "scipy",
    Rotation,
    hold=_hold_scipy,
    as_wxyz=_scipy_as_wxyz,
    calls={
        "mul": (Call("rp * rq", lambda s: s.rp * s.rq),),  # composition
        # SciPy normalizes when it builds a Rotation: the construction is the op.
        "normalize": (Call("Rotation.from_quat(xyzw)", lambda s: Rotation.from_quat(s.xyzw_raw)),),
        "inv": (Call("rq.inv()", lambda s: s.rq.inv()),),
        "rotate": (Call("rq.apply(v)", lambda s: s.rq.apply(s.v)),),
        "rotate1": (Call("r1.apply(v)", lambda s: s.r1.apply(s.v)),),
        "to_matrix": (Call("rq.as_matrix()", lambda s: s.rq.as_matrix()),),
        "from_matrix": (
            Call("Rotation.from_matrix(m)", lambda s: Rotation.from_matrix(s.m)),
            *_ASSUME_VALID,
        ),
        # No axis-angle constructor: forming axis * angle is part of the timed call.
        "from_axis_angle": (
            Call(
                "Rotation.from_rotvec(axis * angle[..., None])",
                lambda s: Rotation.from_rotvec(s.axis * s.angle[..., None]),
            ),
        ),
        "from_rotvec": (
            Call("Rotation.from_rotvec(rotvec)", lambda s: Rotation.from_rotvec(s.rotvec)),
        ),
        "slerp": (
            # Building the Slerp is timed: it computes the arcs (and N − 1 unwanted
            # ones between pairs, the price of one key sequence).
            Call("Slerp(key_times, keys)(at)", lambda s: Slerp(s.key_times, s.keys)(s.at)),
            Call("rp * (rp.inv() * rq) ** t", lambda s: s.rp * (s.rp.inv() * s.rq_near) ** s.t),
        ),
        "from_euler": (
            Call(
                "Rotation.from_euler('ZYX', angles)", lambda s: Rotation.from_euler("ZYX", s.euler)
            ),
        ),
        "to_euler": (Call("rq.as_euler('ZYX')", lambda s: s.rq.as_euler("ZYX")),),
        "random": (Call("Rotation.random(n, seed)", lambda s: Rotation.random(s.n, SEED)),),
        "integrate": (
            Call(
                "rq * Rotation.from_rotvec(omega * dt)",
                lambda s: s.rq * Rotation.from_rotvec(s.omega * s.dt),
            ),
        ),
        "angular_velocity": (
            Call(
                "(rp.inv() * rq).as_rotvec() / dt", lambda s: (s.rp.inv() * s.rq).as_rotvec() / s.dt
            ),
        ),
        "Slerp": (
            Call(
                "Slerp(keyframe_times, keyframes)(times)",
                lambda s: Slerp(s.keyframe_times, s.keyframe_rotations)(s.times),
            ),
        ),
        "mean": (Call("rq.mean()", lambda s: s.rq.mean()),),
        "align_vectors": (
            Call(
                "Rotation.align_vectors(a, b)[0]",
                lambda s: Rotation.align_vectors(s.v_turned, s.v)[0],
            ),
        ),
        **(_SCIPY_RIGID if RigidTransform is not None else {}),
    },
    lacks={
        **({} if RigidTransform is not None else dict.fromkeys(_SCIPY_RIGID, _NO_RIGID)),
        "dual_blend": _NO_BLEND,
        "conj": "no conjugate; a Rotation's inverse is one (see inv)",
        "exp": "no quaternion exponential (from_rotvec is exp(r/2) of rotations)",
        "log": "no quaternion logarithm (as_rotvec is 2 log q of rotations)",
    },
)


def _hold_npq(d: Data) -> SimpleNamespace:
    # as_quat_array is a view of float64 data and copies float32 to float64.
    v_pure = quaternion.from_vector_part(d.v)  # v as pure quaternions, for the sandwich
    return d.held_as(quaternion.as_quat_array, vq=v_pure)


NUMPY_QUATERNION = Peer(
    "numpy-quaternion",
    "numpy-quaternion",
    quaternion,
    hold=_hold_npq,
    as_wxyz=lambda r: quaternion.as_float_array(r),
    calls={
        "mul": (_PRODUCT,),
        "conj": (Call("np.conjugate(q)", lambda h: np.conjugate(h.q)),),
        # np.normalized is a ufunc that numpy-quaternion registers on NumPy.
        "normalize": (
            Call(
                "np.normalized(q)",
                lambda h: np.normalized(h.q_raw),  # type: ignore[attr-defined]
            ),
        ),
        "inv": (Call("np.reciprocal(q)", lambda h: np.reciprocal(h.q)),),
        # rotate_vectors takes the outer product (every q on every v), so element-wise
        # rotation is the sandwich on v held as pure quaternions; taking the vector
        # part is timed.
        "rotate": (
            Call(
                "as_vector_part(q * v * np.conjugate(q))",
                lambda h: quaternion.as_vector_part(h.q * h.vq * np.conjugate(h.q)),
            ),
        ),
        "rotate1": (
            Call(
                "quaternion.rotate_vectors(q1, v)", lambda h: quaternion.rotate_vectors(h.q1, h.v)
            ),
        ),
        "to_matrix": (
            Call("quaternion.as_rotation_matrix(q)", lambda h: quaternion.as_rotation_matrix(h.q)),
        ),
        # The default (nonorthogonal=True) solves a 4x4 eigenproblem per matrix
        # (Bar-Itzhack); nonorthogonal=False is Markley's formula, as quaternio's.
        "from_matrix": (
            Call(
                "quaternion.from_rotation_matrix(m)",
                lambda h: quaternion.from_rotation_matrix(h.m),
                slow=True,
            ),
            Call(
                "quaternion.from_rotation_matrix(m, nonorthogonal=False)",
                lambda h: quaternion.from_rotation_matrix(h.m, nonorthogonal=False),
            ),
        ),
        # No axis-angle constructor: forming axis * angle is part of the timed call.
        "from_axis_angle": (
            Call(
                "quaternion.from_rotation_vector(axis * angle[..., None])",
                lambda h: quaternion.from_rotation_vector(h.axis * h.angle[..., None]),
            ),
        ),
        "from_rotvec": (
            Call(
                "quaternion.from_rotation_vector(rotvec)",
                lambda h: quaternion.from_rotation_vector(h.rotvec),
            ),
        ),
        "slerp": (
            Call(
                "quaternion.slerp(p, q, 0, 1, t)",
                lambda h: quaternion.slerp(h.p, h.q_near, 0.0, 1.0, h.t),
            ),
        ),
        "exp": (Call("np.exp(q)", lambda h: np.exp(h.half_rotvec)),),
        "log": (Call("np.log(q)", lambda h: np.log(h.q)),),
    },
    lacks={
        "from_euler": "Euler angles in the z-y-z convention only",
        "to_euler": "Euler angles in the z-y-z convention only",
        "mean": "mean_rotor_in_chordal_metric averages signed quaternions (q and −q differ)",
    },
)


def _hold_quaternionic(d: Data) -> SimpleNamespace:
    # quaternionic.array is float64 only: float32 is copied to float64.
    v_pure = quaternionic.array.from_vector_part(d.v)
    return d.held_as(quaternionic.array, vq=v_pure)


QUATERNIONIC = Peer(
    "quaternionic",
    "quaternionic",
    quaternionic,
    hold=_hold_quaternionic,
    as_wxyz=lambda r: r.ndarray,
    calls={
        "mul": (_PRODUCT,),
        "conj": (_CONJ,),
        "normalize": (Call("q.normalized", lambda h: h.q_raw.normalized),),
        "inv": (Call("q.inverse", lambda h: h.q.inverse),),
        # Its rotate takes the outer product (every q on every v), so element-wise
        # rotation is the sandwich on v held as pure quaternions; taking the vector
        # part is timed.
        "rotate": (Call("(q * v * q.conj()).vector", lambda h: (h.q * h.vq * h.q.conj()).vector),),
        "rotate1": (Call("q1.rotate(v)", lambda h: h.q1.rotate(h.v)),),
        "to_matrix": (Call("q.to_rotation_matrix", lambda h: h.q.to_rotation_matrix),),
        # The default (nonorthogonal=True) solves a 4x4 eigenproblem per matrix, as
        # numpy-quaternion's does; nonorthogonal=False is Markley's formula.
        "from_matrix": (
            Call(
                "quaternionic.array.from_rotation_matrix(m)",
                lambda h: quaternionic.array.from_rotation_matrix(h.m),
                slow=True,
            ),
            Call(
                "quaternionic.array.from_rotation_matrix(m, nonorthogonal=False)",
                lambda h: quaternionic.array.from_rotation_matrix(h.m, nonorthogonal=False),
            ),
        ),
        # Its from_axis_angle is its from_rotation_vector: one vector θû, so forming
        # axis * angle is part of the timed call.
        "from_axis_angle": (
            Call(
                "quaternionic.array.from_axis_angle(axis * angle[..., None])",
                lambda h: quaternionic.array.from_axis_angle(h.axis * h.angle[..., None]),
            ),
        ),
        "from_rotvec": (
            Call(
                "quaternionic.array.from_rotation_vector(rotvec)",
                lambda h: quaternionic.array.from_rotation_vector(h.rotvec),
            ),
        ),
        "slerp": (
            Call("quaternionic.slerp(p, q, t)", lambda h: quaternionic.slerp(h.p, h.q_near, h.t)),
        ),
        "exp": (Call("np.exp(q)", lambda h: np.exp(h.half_rotvec)),),
        "log": (Call("np.log(q)", lambda h: np.log(h.q)),),
    },
)

ROWAN = Peer(
    "rowan",
    "rowan",
    rowan,
    hold=lambda d: d,  # plain (..., 4) arrays, w first
    as_wxyz=np.asarray,
    calls={
        "mul": (Call("rowan.multiply(p, q)", lambda d: rowan.multiply(d.p, d.q)),),
        "conj": (Call("rowan.conjugate(q)", lambda d: rowan.conjugate(d.q)),),
        "normalize": (Call("rowan.normalize(q)", lambda d: rowan.normalize(d.q_raw)),),
        "inv": (Call("rowan.inverse(q)", lambda d: rowan.inverse(d.q)),),
        "rotate": (Call("rowan.rotate(q, v)", lambda d: rowan.rotate(d.q, d.v)),),
        "rotate1": (Call("rowan.rotate(q1, v)", lambda d: rowan.rotate(d.q1, d.v)),),
        "to_matrix": (
            Call("rowan.to_matrix(q)", lambda d: rowan.to_matrix(d.q)),  # checks ‖q‖ = 1
            Call(
                "rowan.to_matrix(q, require_unit=False)",
                lambda d: rowan.to_matrix(d.q, require_unit=False),
            ),
        ),
        "from_matrix": (
            Call("rowan.from_matrix(m)", lambda d: rowan.from_matrix(d.m)),  # checks m mᵀ = 1
            Call(
                "rowan.from_matrix(m, require_orthogonal=False)",
                lambda d: rowan.from_matrix(d.m, require_orthogonal=False),
            ),
        ),
        "from_axis_angle": (
            Call(
                "rowan.from_axis_angle(axis, angle)",
                lambda d: rowan.from_axis_angle(d.axis, d.angle),
            ),
        ),
        "slerp": (
            Call(
                "rowan.interpolate.slerp(p, q, t)",
                lambda d: rowan.interpolate.slerp(d.p, d.q_near, d.t),
            ),
        ),
        "exp": (Call("rowan.exp(q)", lambda d: rowan.exp(d.half_rotvec)),),
        "log": (Call("rowan.log(q)", lambda d: rowan.log(d.q)),),
        "random": (Call("rowan.random.rand(n)", lambda d: rowan.random.rand(d.n)),),
        "from_euler": (
            Call(
                "rowan.from_euler(*angles.T, 'zyx', 'intrinsic')",
                lambda d: rowan.from_euler(*d.euler.T, convention="zyx", axis_type="intrinsic"),
            ),
        ),
        "to_euler": (
            Call(
                "rowan.to_euler(q, 'zyx', 'intrinsic')",
                lambda d: rowan.to_euler(d.q, convention="zyx", axis_type="intrinsic"),
            ),
        ),
    },
    lacks={"from_rotvec": "no rotation-vector constructor (see from_axis_angle)"},
)


def _hold_numpy(d: Data) -> SimpleNamespace:
    # The motions as the 4x4 homogeneous matrices H = [R t; 0 1] a NumPy user holds,
    # their blocks R and t, and the points as (p, 1).
    h = SimpleNamespace(
        **{name: qn.dual.to_homogeneous(getattr(d, name)) for name in ("dq_a", "dq_b", "dq1")}
    )
    return SimpleNamespace(
        **vars(d),
        ha=h.dq_a,
        hb=h.dq_b,
        h1=h.dq1,
        ra=np.ascontiguousarray(h.dq_a[..., :3, :3]),
        ta=np.ascontiguousarray(h.dq_a[..., :3, 3]),
        r1_t=np.ascontiguousarray(h.dq1[:3, :3].T),
        t1=np.ascontiguousarray(h.dq1[:3, 3]),
        v_h=np.concatenate([d.v, np.ones((*d.v.shape[:-1], 1), d.v.dtype)], axis=-1),
    )


def _numpy_blend(bones: Array, weights: Array) -> Array:
    """Dual-quaternion linear blending as a NumPy user writes it: signs against the
    first bone, the weighted sum, then the unit real part and d ⟂ r."""
    signs = np.where(
        np.einsum("...ki,...i->...k", bones[..., :4], bones[..., 0, :4]) < 0, -1.0, 1.0
    )
    blended = np.einsum("...k,...ki->...i", weights * signs.astype(weights.dtype), bones)
    r, d = blended[..., :4], blended[..., 4:]
    length = np.linalg.norm(r, axis=-1, keepdims=True)
    r, d = r / length, d / length
    d = d - np.sum(r * d, axis=-1, keepdims=True) * r
    return np.concatenate([r, d], axis=-1)


# Plain NumPy on homogeneous matrices: what rigid motions cost without a library.
NUMPY = Peer(
    "NumPy",
    "numpy",
    np,
    hold=_hold_numpy,
    # A product of homogeneous matrices is read back as a dual quaternion (untimed).
    as_wxyz=lambda r: qn.dual.from_homogeneous(r) if r.shape[-2:] == (4, 4) else r,
    calls={
        "dual_mul": (Call("ha @ hb", lambda n: n.ha @ n.hb),),
        "dual_transform": (
            Call(
                "(ha @ v_h[..., None])[..., :3, 0]", lambda n: (n.ha @ n.v_h[..., None])[..., :3, 0]
            ),
            Call(
                "np.einsum('nij,nj->ni', r, v) + t",
                lambda n: np.einsum("...ij,...j->...i", n.ra, n.v) + n.ta,
            ),
        ),
        "dual_transform1": (
            Call("(v_h @ h1.T)[..., :3]", lambda n: (n.v_h @ n.h1.T)[..., :3]),
            Call("v @ r1.T + t1", lambda n: n.v @ n.r1_t + n.t1),
        ),
        "dual_blend": (
            Call("einsum blend, then normalize", lambda n: _numpy_blend(n.bones, n.bone_weights)),
        ),
    },
)

PEERS: tuple[Peer, ...] = (QUATERNION, SCIPY, NUMPY_QUATERNION, QUATERNIONIC, ROWAN, NUMPY)
