"""Files for the ``quaternio`` command: writing atomically, and the point and mesh formats.

Nothing is lost: every output is written to a temporary file in the target's
folder and renamed over the target only when complete (``replacing``), so a
failure or Ctrl-C half way leaves an earlier file at that path as it was, and no
temporary file behind.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from ._errors import CommandError, UsageError

FloatArray = npt.NDArray[np.floating[Any]]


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


def transform_file(
    source: Path,
    target: Path,
    points: Callable[[FloatArray], FloatArray],
    directions: Callable[[FloatArray], FloatArray],
    *,
    force: bool,
    chunk_points: int = CHUNK_POINTS,
) -> int:
    """Write ``target``: ``source`` with every point ``p`` replaced by ``points(p)``.

    Normals and other directions go through ``directions``; everything else in the
    file (faces, colours, other properties, a CSV header) is kept. The format is
    that of each file's extension. Returns the number of points.
    """
    raise NotImplementedError
