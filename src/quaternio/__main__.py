"""``python -m quaternio``: the ``quaternio`` command (``_cli.py``)."""

from quaternio._cli import main

if __name__ == "__main__":
    raise SystemExit(main())
