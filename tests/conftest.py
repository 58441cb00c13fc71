"""Shared fixtures: the paper's 10 s scenario, run once per session in each backend."""
from __future__ import annotations

import pytest

import foptsmc


@pytest.fixture(scope="session")
def paper_c():
    return foptsmc.simulate(backend="c", t_final=10.0, dt=1e-4)


@pytest.fixture(scope="session")
def paper_python():
    # About a minute: the reference uses the direct O(n) full-memory fractional sum.
    return foptsmc.simulate(backend="python", t_final=10.0, dt=1e-4)


# Tests that need a full 10 s scenario from these fixtures are slow (the quick lane,
# `scripts/test.sh --quick`, deselects them with -m "not slow").
_SLOW_FIXTURES = {"paper_c", "paper_python"}


def pytest_collection_modifyitems(config, items):
    for item in items:
        if _SLOW_FIXTURES & set(getattr(item, "fixturenames", ())):
            item.add_marker(pytest.mark.slow)
