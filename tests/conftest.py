"""Shared fixtures: the default patient of docs/design/physics.md and its estimate."""

from __future__ import annotations

import importlib.util
import os
import shutil
import tempfile

import pytest

from estimator.estimate.compute import Estimate, estimate
from estimator.estimate.inputs import EstimateInput


@pytest.fixture(scope="session")
def default_request() -> EstimateInput:
    """The 75 kg, 1.75 m male of docs/design/physics.md with every default."""
    return EstimateInput(body_mass_kg=75.0, height_m=1.75, sex="male")


@pytest.fixture(scope="session")
def default_estimate(default_request: EstimateInput) -> Estimate:
    """The estimate for :func:`default_request`."""
    return estimate(default_request)


#: The data folder of every app and server the tests make (its SQLite store), kept out of the checkout.
_DATA_DIR: list[str] = []


def pytest_configure(config: pytest.Config) -> None:
    """Point ``STS_DATA_DIR`` at a folder of this run's own, unless the caller chose one."""
    if "STS_DATA_DIR" not in os.environ:
        _DATA_DIR.append(tempfile.mkdtemp(prefix="sts-test-data-"))
        os.environ["STS_DATA_DIR"] = _DATA_DIR[0]


def pytest_unconfigure(config: pytest.Config) -> None:
    """Remove the folder :func:`pytest_configure` made."""
    for folder in _DATA_DIR:
        shutil.rmtree(folder, ignore_errors=True)


OPTIONAL_ENGINES = ("pinocchio", "opensim")
CHROMIUM = "/usr/bin/chromium"


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    """Skip engine and browser tests only where they are truly absent, and never in CI."""
    missing = [name for name in OPTIONAL_ENGINES if importlib.util.find_spec(name) is None]
    if not os.path.exists(CHROMIUM):
        missing.append("browser")
    if not missing:
        return
    if os.environ.get("CI"):
        raise pytest.UsageError(f"CI must run every test, but these are not installed: {missing}")
    for item in items:
        for name in missing:
            if name in item.keywords:
                item.add_marker(pytest.mark.skip(reason=f"{name} is not installed"))
