"""Fixtures: the CLI built beside the module and the source tree (set by ctest)."""

import os
import pathlib
import subprocess

import pytest


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("HYDROSERVO_CLI")
    if not path:
        pytest.skip("HYDROSERVO_CLI is not set (ctest sets it)")
    return path


@pytest.fixture(scope="session")
def source_dir():
    return pathlib.Path(os.environ.get("HYDROSERVO_SOURCE_DIR",
                                       pathlib.Path(__file__).resolve().parents[2]))


@pytest.fixture(scope="session")
def examples(source_dir):
    return source_dir / "examples"


def run_cli(cli, *args, check=True):
    return subprocess.run([cli, *map(str, args)], capture_output=True, text=True, check=check)
