"""The operations timed, one file per family, in the order the tables show them.

Each family module has ``OPS``, a tuple of :class:`harness.Op`: the op's name, its
arguments (fields of :class:`ops.inputs.Data`), the quaternio function that computes
it with ``out=``, the values it reads and writes per item (its floor) and, where the
default does not fit, the tolerance of the agreement check. A new op is one entry
in its family's ``OPS``; the peers that have it add their calls in ``peers.py``.
"""

from __future__ import annotations

from harness import Op

from . import algebra, conversions, dual, estimation, euler, keyframes, kinematics, rotation

FAMILIES = (algebra, rotation, conversions, euler, kinematics, keyframes, estimation, dual)
OPS: tuple[Op, ...] = tuple(op for family in FAMILIES for op in family.OPS)
OP_NAMES = tuple(op.name for op in OPS)
