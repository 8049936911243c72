"""Shared paths of the utmsim tests: the source tree and the built `utm` program (set by ctest,
tests/python/CMakeLists.txt)."""

import os
import pathlib

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("UTM_SOURCE_DIR", pathlib.Path(__file__).parents[2]))


@pytest.fixture
def source_dir():
    return SOURCE_DIR


@pytest.fixture
def utm_binary():
    path = os.environ.get("UTM_BINARY")
    if not path or not os.path.exists(path):
        pytest.skip("UTM_BINARY does not name the built utm program")
    return os.path.abspath(path)
