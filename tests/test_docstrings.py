"""The public docstrings meet the numpydoc standard, as ``numpydoc.validate`` reads it.

Every public callable is validated: each callable in ``quaternio.__all__`` (the
module functions and ``Quaternion``) and each public method, class method and
property of ``Quaternion``, its C base's ``rotate`` included. The checks that
fail the test are ``CHECKED``:

* GL01-GL03, GL05-GL10 (layout): a docstring exists, its summary starts on the
  line of the opening quotes or the next, the closing quotes of a multi-line
  docstring stand on their own line, no double blank lines, no tabs, only the
  known sections and in numpydoc's order, deprecations first, reST directives
  with two colons.
* SS01-SS06 (summary): a one-line summary that starts with a capital letter and
  no whitespace, ends with a period, and is not a third-person verb ("Returns").
* PR01-PR06, PR08-PR10 (parameters): every parameter of the signature is
  documented, no documented parameter is missing from it, in the same order, each
  with a type written as numpydoc spells it ("bool", not "boolean"; no trailing
  period; a space before the colon); a description, where there is one, is a
  sentence.
* RT01, RT02, RT04, RT05 (returns): a function or method that returns something
  has a Returns section whose first line is the type; a description, where
  there is one, is a sentence. (numpydoc does not ask properties for one.)
* YD01: a generator documents what it yields.
* EX01, for the callables in ``quaternio.__all__`` only: an Examples section.

Not checked, because the project's style differs on purpose:

* ES01 (an extended summary everywhere): a property or a one-line method that
  refers to its module function says all it needs in the summary.
* SA01-SA04 (a See Also section): docstrings cross-reference inline with
  ``:func:`` where the reference belongs in the text.
* PR07 and RT03 (a description for every parameter and every return value): the
  type line, with its shape (``array_like, shape (..., 4)``), and the module's
  conventions say what an operand is; a description is written where they do not.
* EX01 on methods and properties: each refers to its module function, whose
  examples cover it, and ``tests/test_docs.py`` runs the examples there are.
"""

from __future__ import annotations

import inspect

import pytest
from numpydoc.validate import validate

import quaternio
from quaternio import _algebra, _conversions, _rotation

CHECKED = frozenset(
    {f"GL{n:02}" for n in (1, 2, 3, 5, 6, 7, 8, 9, 10)}
    | {f"SS{n:02}" for n in range(1, 7)}
    | {f"PR{n:02}" for n in (1, 2, 3, 4, 5, 6, 8, 9, 10)}
    | {"RT01", "RT02", "RT04", "RT05", "YD01"}
)
CHECKED_IN_ALL = CHECKED | {"EX01"}  # for the callables in quaternio.__all__


def _public_objects() -> dict[str, frozenset[str]]:
    """The import path of every public callable, with the checks that apply to it."""
    objects: dict[str, frozenset[str]] = {}
    for name in quaternio.__all__:
        obj = getattr(quaternio, name)
        if not callable(obj):
            continue  # __version__, and the units i, j, k (Quaternion instances)
        objects[f"quaternio.{name}"] = CHECKED_IN_ALL
        if inspect.isclass(obj):
            for attribute in dir(obj):
                member = inspect.getattr_static(obj, attribute)
                if attribute.startswith("_") or not (
                    callable(member) or isinstance(member, (property, classmethod, staticmethod))
                ):
                    continue
                objects[f"quaternio.{name}.{attribute}"] = CHECKED
    return objects


PUBLIC = _public_objects()


def test_every_public_callable_is_validated() -> None:
    families = [*_algebra.__all__, *_rotation.__all__, *_conversions.__all__]
    assert {f"quaternio.{name}" for name in families} <= PUBLIC.keys()
    assert {"quaternio.Quaternion", "quaternio.Quaternion.rotate"} <= PUBLIC.keys()
    assert "quaternio.Quaternion.w" in PUBLIC  # properties too


@pytest.mark.parametrize("path", sorted(PUBLIC))
def test_docstring_meets_numpydoc(path: str) -> None:
    report = validate(path)
    failures = {code: message for code, message in report["errors"] if code in PUBLIC[path]}
    assert not failures, f"{path}: {failures}"
