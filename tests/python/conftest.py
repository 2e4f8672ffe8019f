# SPDX-License-Identifier: BSD-3-Clause
"""Shared fixtures of the Python tests: the real-data folder, the example programs, output."""
import os
import pathlib

import pytest

OXFORD_SCAN = "oxford_tiny/radar/1547131046353776.png"


def data_dir():
    """$RADAR_EXTRACT_DATA, else the folder CMake configured (../shared/data)."""
    path = os.environ.get("RADAR_EXTRACT_DATA") or os.environ.get("RADAR_EXTRACT_DEFAULT_DATA")
    if not path:
        path = str(pathlib.Path(__file__).resolve().parents[2] / ".." / "shared" / "data")
    return pathlib.Path(path)


def data_file(relative):
    """A file of the shared data, or a clear skip when it is absent."""
    path = data_dir() / relative
    if not path.exists():
        pytest.skip(f"SKIPPED: {path} not found (set RADAR_EXTRACT_DATA to the shared data)")
    return path


def program(name):
    """An example program CMake built (RADAR_EXTRACT_<NAME>_PROGRAM), or a clear skip."""
    path = os.environ.get(f"RADAR_EXTRACT_{name.upper()}_PROGRAM")
    if not path or not os.access(path, os.X_OK):
        pytest.skip(f"SKIPPED: the `{name}` program is not built (cmake --build ... --target {name})")
    return path


@pytest.fixture
def oxford_scan_path():
    return data_file(OXFORD_SCAN)


@pytest.fixture
def output_dir(tmp_path):
    path = os.environ.get("RADAR_EXTRACT_TEST_OUTPUT")
    return pathlib.Path(path) if path else tmp_path
