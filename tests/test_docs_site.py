"""The documentation site's parts that run outside Sphinx.

The gallery's scripts and the conventions page's pictures run standalone (the
gallery's check their own results with asserts and exit non-zero if one fails), and ``docs/check_site.py`` finds a site whose
pictures are missing. The site itself is built by
``python -m sphinx -W --keep-going -b html docs docs/_build/html``.
"""

from __future__ import annotations

import importlib.util
import os
import subprocess
import sys
import types
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
GALLERY = ROOT / "examples" / "gallery"
SCRIPTS = sorted(GALLERY.glob("plot_*.py"))
PICTURES = sorted((ROOT / "docs" / "pictures").glob("*.py"))


def _check_site() -> types.ModuleType:
    spec = importlib.util.spec_from_file_location("check_site", ROOT / "docs" / "check_site.py")
    assert spec is not None
    assert spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_gallery_has_the_promised_scripts() -> None:
    assert {p.stem for p in SCRIPTS} >= {
        "plot_axis_rotation",
        "plot_slerp_path",
        "plot_gimbal_lock",
        "plot_align_point_cloud",
    }


def test_the_conventions_page_draws_its_pictures() -> None:
    page = (ROOT / "docs" / "conventions.md").read_text(encoding="utf-8")
    assert len(PICTURES) == 3
    for picture in PICTURES:
        assert f".. plot:: pictures/{picture.name}" in page


@pytest.mark.parametrize("script", SCRIPTS + PICTURES, ids=lambda p: p.stem)
def test_script_runs_standalone(script: Path, tmp_path: Path) -> None:
    pytest.importorskip("matplotlib")
    env = {**os.environ, "MPLBACKEND": "Agg"}
    done = subprocess.run(
        [sys.executable, str(script)], cwd=tmp_path, env=env, capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr
    assert "Traceback" not in done.stderr
    assert list(tmp_path.iterdir()) == []  # draws, writes nothing


def _fake_site(root: Path, gallery_figures: list[str], conventions_pictures: int) -> Path:
    site = root / "html"
    (site / "_images").mkdir(parents=True)
    for name in gallery_figures:
        (site / "_images" / name).write_bytes(b"\x89PNG not really")
    tags = "".join(f'<img src="_images/conventions-{n}.png">' for n in range(conventions_pictures))
    for n in range(conventions_pictures):
        (site / "_images" / f"conventions-{n}.png").write_bytes(b"\x89PNG")
    (site / "conventions.html").write_text(f"<html>{tags}</html>", encoding="utf-8")
    return site


def test_check_site_accepts_a_complete_site(tmp_path: Path) -> None:
    figures = [f"sphx_glr_{p.stem}_001.png" for p in SCRIPTS]
    site = _fake_site(tmp_path, figures, conventions_pictures=3)
    assert _check_site().problems(site) == []


def test_check_site_finds_a_missing_gallery_figure(tmp_path: Path) -> None:
    figures = [f"sphx_glr_{p.stem}_001.png" for p in SCRIPTS[1:]]
    site = _fake_site(tmp_path, figures, conventions_pictures=3)
    found = _check_site().problems(site)
    assert found == [f"{SCRIPTS[0].name}: no figure in {site / '_images'}"]


def test_check_site_finds_missing_and_empty_pictures(tmp_path: Path) -> None:
    figures = [f"sphx_glr_{p.stem}_001.png" for p in SCRIPTS]
    site = _fake_site(tmp_path, figures, conventions_pictures=2)
    (site / "_images" / "empty.png").write_bytes(b"")
    (site / "page.html").write_text(
        '<img src="_images/gone.png"><img src="_images/empty.png">'
        '<img src="https://example.org/x.png">',
        encoding="utf-8",
    )
    assert _check_site().problems(site) == [
        "conventions.html: 2 pictures, expected at least 3",
        "page.html: missing picture _images/gone.png",
        "page.html: missing picture _images/empty.png",
    ]
    assert _check_site().main([str(site)]) == 1


def test_check_site_refuses_a_site_not_built(tmp_path: Path) -> None:
    assert _check_site().problems(tmp_path / "nothing") == [
        f"{tmp_path / 'nothing'}: no such folder (build the site first)"
    ]
