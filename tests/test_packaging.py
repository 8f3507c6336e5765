"""What a release ships: one version number, the files the installed package needs,
and a wheel configuration that covers the Pythons the project claims.

The release path itself (an sdist, a wheel built from it, installed without a
compiler and tested) is `.ci/wheel-tests`, run by `.ci/run`.
"""

from __future__ import annotations

import importlib.metadata
import importlib.resources
import re
import subprocess
import sys
from pathlib import Path

import pytest

import quaternio as qn

if sys.version_info >= (3, 11):
    import tomllib
else:  # meson-python's own dependency on Python 3.10
    import tomli as tomllib

ROOT = Path(__file__).resolve().parent.parent
PYPROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
RELEASE = (ROOT / ".github" / "workflows" / "release.yml").read_text(encoding="utf-8")


def meson_version() -> str:
    """The version in meson.build's project(), read as the release workflow reads it."""
    text = (ROOT / "meson.build").read_text(encoding="utf-8")
    found = re.findall(r"^  version: '(.*)',$", text, flags=re.MULTILINE)
    assert len(found) == 1, "meson.build must name the version once, on a line of its own"
    return found[0]


def test_one_version_number() -> None:
    version = meson_version()
    assert re.fullmatch(r"\d+\.\d+\.\d+([ab]\d+|rc\d+)?", version), version
    assert qn.__version__ == version
    assert importlib.metadata.version("quaternio") == version
    assert PYPROJECT["project"]["dynamic"] == ["version"]
    assert "version" not in PYPROJECT["project"]
    # The release workflow checks the tag against the same line.
    assert "sed -n \"s/^  version: '\\(.*\\)',$/\\1/p\" meson.build" in RELEASE


def source_files() -> list[Path]:
    """The checkout's files: git's list where there is one, else every file outside
    build folders (and hidden ones, such as the build folders meson-python makes)."""
    try:
        listed = subprocess.run(
            ["git", "ls-files", "-z"], cwd=ROOT, capture_output=True, check=True
        ).stdout.decode()
    except (OSError, subprocess.CalledProcessError):
        return [
            path
            for path in ROOT.rglob("*")
            if path.is_file()
            and not any(
                part.startswith(".") or part in {"build", "dist", "_build"}
                for part in path.relative_to(ROOT).parts
            )
        ]
    return [ROOT / name for name in listed.split("\0") if name]


def test_no_other_file_names_the_version() -> None:
    version = re.escape(meson_version())
    pattern = re.compile(rf"""(version|__version__)\s*[:=]\s*["']{version}["']""")
    offenders = [
        str(path.relative_to(ROOT))
        for path in source_files()
        if path.suffix in {".py", ".toml", ".md", ".in", ".yml", ".cfg", ".txt"}
        and pattern.search(path.read_text(encoding="utf-8"))
    ]
    assert offenders == []


@pytest.mark.parametrize(
    "name",
    [
        "py.typed",
        "_gufuncs.pyi",
        "_gufuncs.py",
        "_cpu.pyi",
        "_build.py",
        "data/airplane.npz",
        "__main__.py",
        "_version.py",
    ],
)
def test_installed_package_has_its_files(name: str) -> None:
    # The wheel must carry what the typed API, the command line and `render` read.
    resource = importlib.resources.files("quaternio").joinpath(name)
    assert resource.is_file(), f"{name} is not installed with the package"


def test_console_script_is_declared() -> None:
    entry_points = importlib.metadata.entry_points(group="console_scripts")
    (script,) = [e for e in entry_points if e.name == "quaternio"]
    assert script.value == "quaternio._cli:main"


def test_wheels_cover_the_supported_pythons() -> None:
    config = PYPROJECT["tool"]["cibuildwheel"]
    lowest = re.fullmatch(r">=3\.(\d+)", PYPROJECT["project"]["requires-python"])
    assert lowest is not None
    built = sorted(int(minor) for minor in re.findall(r"cp3(\d+)-\*", config["build"]))
    # Every CPython from requires-python's lower bound on, with no gap.
    assert built == list(range(int(lowest[1]), built[-1] + 1))
    assert built[-1] >= 13
    classified = sorted(
        int(c.rsplit(".", 1)[1])
        for c in PYPROJECT["project"]["classifiers"]
        if re.fullmatch(r"Programming Language :: Python :: 3\.\d+", c)
    )
    assert classified == built
    assert config["test-extras"] == ["test"]
    assert "{project}/tests" in config["test-command"]
    assert set(config["linux"]["archs"]) == {"x86_64", "aarch64"}
    assert set(config["macos"]["archs"]) == {"x86_64", "arm64"}
    assert config["windows"]["archs"] == ["AMD64"]


def test_release_workflow_builds_tests_and_publishes() -> None:
    # Each architecture of the configuration has a runner that builds it natively
    # (so its tests run), and publishing waits for the version check and every build.
    for arch in ("x86_64", "aarch64", "arm64", "AMD64"):
        assert f"arch: {arch} }}" in RELEASE
    assert "pypa/cibuildwheel@" in RELEASE
    assert "needs: [version, sdist, wheels]" in RELEASE
    assert "id-token: write" in RELEASE
    assert 'tags: ["v*"]' in RELEASE
