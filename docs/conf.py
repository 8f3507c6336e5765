"""Sphinx configuration of quaternio's documentation site.

Built from the *installed* package (``pip install .``), not from ``src/``, so the
reference documents what users get. The API reference pages are written here
from ``quaternio.__all__`` and ``quaternio.dual.__all__`` at every build, so a
new public function appears in the reference without editing a list.
"""

from __future__ import annotations

import inspect
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # the gallery and the plot directive draw without a display

import quaternio
from quaternio import dual

HERE = Path(__file__).resolve().parent

project = "quaternio"
author = "the quaternio developers"
copyright = "the quaternio developers"
release = quaternio.__version__
version = release

extensions = [
    "myst_parser",
    "numpydoc",
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.doctest",
    "sphinx.ext.mathjax",
    "sphinx_copybutton",
    "sphinx_gallery.gen_gallery",
    "matplotlib.sphinxext.plot_directive",
]

source_suffix = {".md": "markdown", ".rst": "restructuredtext"}
root_doc = "index"
templates_path = ["_templates"]
exclude_patterns = ["_build", "auto_examples/*.ipynb", "auto_examples/*.py"]

# ---------------------------------------------------------------- Markdown pages
myst_enable_extensions = ["colon_fence", "dollarmath"]
myst_heading_anchors = 3

# ---------------------------------------------------------------- API reference
autosummary_generate = True
autosummary_imported_members = True
autodoc_typehints = "none"  # numpydoc's Parameters sections say the types
autodoc_member_order = "bysource"
numpydoc_show_class_members = False  # the class template lists the members
numpydoc_class_members_toctree = False
numpydoc_validation_checks: set[str] = set()
# Slerp and slerp would be one file on a case-insensitive file system.
autosummary_filename_map = {
    f"quaternio.{name}": f"quaternio.{name}-class"
    for name in quaternio.__all__
    if inspect.isclass(getattr(quaternio, name)) and name.lower() in quaternio.__all__
}

# The quaternion functions grouped by family: the private module each is defined in.
FAMILIES = {
    "quaternio._algebra": ("The algebra", "Products, conjugate, norm, inverse, exp, log, powers."),
    "quaternio._rotation": (
        "Rotations",
        "Rotating vectors, angles between rotations, random rotations.",
    ),
    "quaternio._conversions": (
        "Conversions",
        "Axis-angle, rotation vectors, MRPs, matrices, homogeneous transforms, scalar-last data.",
    ),
    "quaternio._euler": ("Euler and Davenport angles", ""),
    "quaternio._interpolation": (
        "Interpolation",
        "nlerp and Shoemake's squad (slerp is with the rotations).",
    ),
    "quaternio._keyframes": ("Keyframes in time", "Interpolators over keyframes, as SciPy's."),
    "quaternio._kinematics": ("Kinematics", "Angular velocity and its exact integration."),
    "quaternio._estimation": ("Estimation", "Means and the best alignment of two sets of vectors."),
    "quaternio._symmetry": ("Symmetry groups", "The finite rotation groups and reduction by them."),
    "quaternio._config": ("Configuration", "How quaternio was built and which CPU target it runs."),
}


def _autosummary(module: str, names: list[str]) -> str:
    # Classes get _templates/autosummary/class.rst, which lists their members.
    lines = [f".. currentmodule:: {module}", "", ".. autosummary::", "   :toctree: generated"]
    return "\n".join([*lines, "", *(f"   {name}" for name in sorted(names)), ""])


def _underlined(title: str, mark: str) -> str:
    return f"{title}\n{mark * len(title)}\n"


def write_api_pages() -> None:
    """Write ``api/functions.rst``, ``api/objects.rst`` and ``api/dual.rst``."""
    public = {name: getattr(quaternio, name) for name in quaternio.__all__}
    functions = {n: o for n, o in public.items() if inspect.isfunction(o)}
    classes = {n: o for n, o in public.items() if inspect.isclass(o)}
    by_family: dict[str, list[str]] = {}
    for name, obj in functions.items():
        by_family.setdefault(obj.__module__, []).append(name)
    # Classes of a family (Slerp, RotationSpline) go with its functions.
    class_family = {n: o.__module__ for n, o in classes.items() if o.__module__ in FAMILIES}
    unknown = set(by_family) - set(FAMILIES)
    if unknown:
        raise RuntimeError(
            f"docs/conf.py: no API section for {sorted(unknown)}; add it to FAMILIES"
        )

    parts = [
        _underlined("Functions on quaternion arrays", "="),
        "Every function takes array_like input, broadcasts like a NumPy ufunc and accepts",
        "``out=``; quaternions are the last axis of length 4, scalar first.",
        "",
    ]
    for module, (title, blurb) in FAMILIES.items():
        members = [n for n, m in class_family.items() if m == module]
        if module in by_family or members:
            parts += [_underlined(title, "-"), blurb, ""]
        if module in by_family:
            parts.append(_autosummary("quaternio", by_family[module]))
        if members:
            parts.append(_autosummary("quaternio", members))
    (HERE / "api" / "functions.rst").write_text("\n".join(parts), encoding="utf-8")

    objects = [n for n in classes if n not in class_family]
    parts = [
        _underlined("Objects", "="),
        "Immutable objects over arrays, for writing the algebra as on paper. The unit",
        "quaternions ``quaternio.i``, ``quaternio.j`` and ``quaternio.k`` are",
        ":class:`Quaternion` constants: ``i * j == k``.",
        "",
        _autosummary("quaternio", objects),
    ]
    (HERE / "api" / "objects.rst").write_text("\n".join(parts), encoding="utf-8")

    parts = [
        _underlined("quaternio.dual: rigid motions", "="),
        ".. automodule:: quaternio.dual",
        "   :no-members:",
        "",
        _autosummary("quaternio.dual", list(dual.__all__)),
    ]
    (HERE / "api" / "dual.rst").write_text("\n".join(parts), encoding="utf-8")


write_api_pages()

# ---------------------------------------------------------------- code that runs
# The pages' examples are ``{doctest}`` / ``{testcode}`` blocks, run by
# ``python -m sphinx -b doctest docs docs/_build/doctest``.
doctest_global_setup = """
import numpy as np
import quaternio as qn
np.set_printoptions(precision=4, suppress=True)
"""
doctest_test_doctest_blocks = ""  # the docstrings' examples run in tests/test_docs.py

# ---------------------------------------------------------------- gallery
sphinx_gallery_conf = {
    "examples_dirs": ["../examples/gallery"],
    "gallery_dirs": ["auto_examples"],
    "filename_pattern": r"/plot_",
    "download_all_examples": False,
    "remove_config_comments": True,
    "matplotlib_animations": False,
    "within_subsection_order": "FileNameSortKey",
    "write_computation_times": False,
}

# Pictures drawn in the pages themselves (the conventions), at build time.
plot_include_source = False
plot_html_show_source_link = False
plot_html_show_formats = False
plot_formats = [("png", 110)]
plot_pre_code = ""  # the scripts in pictures/ import what they use

# ---------------------------------------------------------------- HTML
html_theme = "pydata_sphinx_theme"
html_title = f"quaternio {release}"
html_theme_options = {
    "navigation_with_keys": False,
    "show_toc_level": 2,
}
html_show_sourcelink = False
