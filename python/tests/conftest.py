"""Shared fixtures of the kinerr Python tests (run through ctest, which sets the environment)."""

import os
import pathlib

import pytest


@pytest.fixture(scope="session")
def source_dir() -> pathlib.Path:
    """The repository root: KINERR_SOURCE_DIR, else two levels above this file."""
    return pathlib.Path(os.environ.get("KINERR_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))


@pytest.fixture(scope="session")
def cli() -> str:
    """The `kinerr` executable the build made. ctest always sets KINERR_CLI when the CLI is built;
    without it the tests that compare against the CLI cannot run, which is a failure, not a skip."""
    path = os.environ.get("KINERR_CLI")
    if not path:
        pytest.fail("KINERR_CLI is not set: build the CLI (KINERR_BUILD_CLI) and run through ctest")
    return path
