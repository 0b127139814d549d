"""Shared fixtures: the repository's files the tests read."""

from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[3]


@pytest.fixture(scope="session")
def repo() -> Path:
    return REPO


@pytest.fixture
def sample(repo: Path) -> Path:
    """The built-in sample photo: an A4 page, 1600 × 1200, lying sideways (examples/README.md)."""
    return repo / "examples" / "sample-page.jpg"
