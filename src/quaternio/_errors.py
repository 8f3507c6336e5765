"""The errors of the ``quaternio`` command, each reported as one line.

The command (``_cli.py``) turns each into ``quaternio: error: MESSAGE`` on
standard error and its exit status; the file and picture modules raise them
with a message that names the file, the line or the argument at fault.
"""

from __future__ import annotations


class CommandError(Exception):
    """A failure the command reports in one line, with exit status ``status``."""

    status = 1


class UsageError(CommandError):
    """A bad argument: an unknown choice, a malformed number, a zero axis (exit status 2)."""

    status = 2


class DataError(CommandError):
    """Bad data in a file or on standard input: nothing was written (exit status 1)."""


class MissingExtraError(CommandError):
    """An optional dependency is not installed; the message names the extra that brings it."""

    def __init__(self, what: str, module: str, extra: str) -> None:
        super().__init__(
            f"{what} needs {module}, which is not installed: pip install 'quaternio[{extra}]'"
        )
