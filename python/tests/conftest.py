"""Paths the tests share."""

import pathlib

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture
def repo():
    return REPO


@pytest.fixture
def cache(tmp_path_factory):
    """One workspace cache for the session's environments."""
    return str(tmp_path_factory.getbasetemp() / "cache")
