"""Shared fixtures of the Python tests (scripts/test-python runs them; CI: scripts/ci/python.sh).

The `exoleg` CLI of the quick test build is the reference for "the Python results equal the
C++ ones": EXOLEG_CLI names it (scripts/test-python sets it to build/test/src/exoleg); without
it the tests look there, and fail if it is missing (a comparison that cannot run is not skipped
silently).
"""

from __future__ import annotations

import json
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


def cli_path() -> str:
    path = os.environ.get("EXOLEG_CLI") or str(ROOT / "build" / "test" / "src" / "exoleg")
    if not os.access(path, os.X_OK):
        pytest.fail(f"the exoleg CLI is needed for the comparison: {path} (set EXOLEG_CLI)")
    return path


class Cli:
    """Runs the exoleg CLI."""

    def __init__(self, path: str) -> None:
        self.path = path

    def run(self, *args: str, check: bool = True) -> subprocess.CompletedProcess:
        p = subprocess.run([self.path, *args], capture_output=True, text=True)
        if check and p.returncode != 0:
            raise AssertionError(f"exoleg {' '.join(args)}: exit {p.returncode}: {p.stderr}")
        return p

    def json(self, *args: str):
        return json.loads(self.run(*args, "--json").stdout)


@pytest.fixture(scope="session")
def cli() -> Cli:
    return Cli(cli_path())
