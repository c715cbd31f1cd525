"""Shared pytest options of the urdfscrew tests."""

from __future__ import annotations

import pytest


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption(
        "--long", action="store_true", default=False,
        help="long robustness profile: every bad-input case as its own `python -m urdfscrew`"
             " subprocess, and 1000 random rigid motions per model in the invariance tests",
    )


@pytest.fixture(scope="session")
def long_profile(request: pytest.FixtureRequest) -> bool:
    """True under ``pytest --long``."""
    return bool(request.config.getoption("--long"))
