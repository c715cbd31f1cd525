"""Shared pytest options of the urdfscrew tests."""

from __future__ import annotations

import os

# One BLAS thread: LAPACK then takes the same code path whatever the machine's load, so a
# property test's derandomised draws decide the same way in every run (and two cores are not
# oversubscribed). Set before anything imports NumPy; a caller's own setting is kept.
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import pytest  # noqa: E402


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
