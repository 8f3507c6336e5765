"""Check a built documentation site: every picture it shows is there.

Run after ``python -m sphinx -b html docs docs/_build/html``::

    python docs/check_site.py docs/_build/html

Fails (exit status 1, one line per problem) if a gallery script under
``examples/gallery`` has no rendered figure in ``_images/``, if a page drawn with
the plot directive (the conventions) has none, or if any ``<img>`` of any page
points at a file that is missing or empty.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path
from urllib.parse import unquote, urlsplit

ROOT = Path(__file__).resolve().parent.parent
GALLERY = ROOT / "examples" / "gallery"
# Pages whose pictures are drawn at build time, and how many each draws at least.
DRAWN_PAGES = {"conventions.html": 3}

_IMG = re.compile(r"<img\b[^>]*?\bsrc=\"([^\"]+)\"", re.IGNORECASE)


def problems(site: Path) -> list[str]:
    """Every missing picture of the site built in ``site``, as a sentence each."""
    found: list[str] = []
    images = site / "_images"
    if not site.is_dir():
        return [f"{site}: no such folder (build the site first)"]
    for script in sorted(GALLERY.glob("plot_*.py")):
        figures = sorted(images.glob(f"sphx_glr_{script.stem}_[0-9][0-9][0-9].png"))
        if not figures:
            found.append(f"{script.name}: no figure in {images}")
    for name, least in DRAWN_PAGES.items():
        path = site / name
        if not path.is_file():
            found.append(f"{name}: not built")
            continue
        shown = [src for src in _IMG.findall(path.read_text(encoding="utf-8")) if "_images/" in src]
        if len(shown) < least:
            found.append(f"{name}: {len(shown)} pictures, expected at least {least}")
    for page in sorted(site.rglob("*.html")):
        for src in _IMG.findall(page.read_text(encoding="utf-8")):
            parts = urlsplit(src)
            if parts.scheme or parts.netloc or src.startswith("data:"):
                continue
            target = (page.parent / unquote(parts.path)).resolve()
            if not target.is_file() or target.stat().st_size == 0:
                found.append(f"{page.relative_to(site)}: missing picture {src}")
    return found


def main(argv: list[str]) -> int:
    site = Path(argv[0]) if argv else ROOT / "docs" / "_build" / "html"
    found = problems(site)
    for line in found:
        print(f"check_site: {line}", file=sys.stderr)
    if not found:
        print(f"check_site: every picture of {site} is there")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
