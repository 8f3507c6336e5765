"""The examples in the docstrings run and print what they say."""

from __future__ import annotations

import doctest
import re
import sys
import types
from pathlib import Path

import numpy as np
import pytest

import quaternio
from quaternio import _quaternion

# quaternio itself, the object layer, and every module a public function lives
# in (one per family: _algebra, _rotation, _conversions, ...).
MODULES = sorted(
    {quaternio, _quaternion}
    | {
        sys.modules[f.__module__]
        for f in map(quaternio.__dict__.get, quaternio.__all__)
        if callable(f)
    },
    key=lambda m: m.__name__,
)


@pytest.mark.parametrize("module", MODULES, ids=lambda m: m.__name__)
def test_docstring_examples(module: types.ModuleType) -> None:
    result = doctest.testmod(
        module, extraglobs={"np": np}, optionflags=doctest.NORMALIZE_WHITESPACE
    )
    assert result.attempted > 0
    assert result.failed == 0


def test_every_public_function_has_an_example() -> None:
    missing = [
        name
        for name in quaternio.__all__
        if callable(getattr(quaternio, name))
        and ">>>" not in (getattr(quaternio, name).__doc__ or "")
    ]
    assert missing == []


def test_readme_tour_runs() -> None:
    readme = (Path(__file__).resolve().parent.parent / "README.md").read_text(encoding="utf-8")
    blocks = re.findall(r"```python\n(.*?)```", readme, flags=re.DOTALL)
    assert blocks
    for block in blocks:
        exec(compile(block, "README.md", "exec"), {})
