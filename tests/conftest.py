"""Shared test settings: Hypothesis profiles and a seeded random generator."""

from __future__ import annotations

import os

import numpy as np
import pytest
from hypothesis import HealthCheck, settings

# CI (.ci/run sets QUATERNIO_HYPOTHESIS_DERANDOMIZE=1) draws a fixed set of
# examples, derived from each test, so that a run fails for what its change
# did, never for an example that happens to be drawn that day; local runs draw
# new examples each time, and QUATERNIO_FUZZ_EXAMPLES=N searches longer.
settings.register_profile(
    "default",
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
    print_blob=True,
    derandomize=os.environ.get("QUATERNIO_HYPOTHESIS_DERANDOMIZE") == "1",
)
# CI runs more examples; QUATERNIO_HYPOTHESIS_PROFILE=ci selects it. Most of its
# budget goes to the compiled kernels' fuzz (tests/test_fuzz.py, 150 examples a
# function there); the properties of the pure-Python layers get 200.
settings.register_profile("ci", parent=settings.get_profile("default"), max_examples=200)
settings.load_profile(os.environ.get("QUATERNIO_HYPOTHESIS_PROFILE", "default"))


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(20261213)
