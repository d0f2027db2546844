"""Shared fixtures of the Python module's tests (tests/python/CMakeLists.txt runs them).

CTest sets HOPTUNE_SOURCE_DIR (the repository), HOPTUNE_BINARY (the built
`hoptune` program) and PYTHONPATH (the build tree's python/ folder, or an
installed prefix's dist-packages). The tests run from the repository root.
"""
import os
import pathlib

import pytest


@pytest.fixture(scope="session")
def source_dir():
    return pathlib.Path(os.environ.get("HOPTUNE_SOURCE_DIR", pathlib.Path(__file__).parents[2]))


@pytest.fixture(scope="session")
def hoptune_binary():
    binary = os.environ.get("HOPTUNE_BINARY")
    if not binary:
        pytest.fail("HOPTUNE_BINARY is not set (run the tests through CTest)")
    return binary
