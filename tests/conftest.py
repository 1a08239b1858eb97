"""Shared fixtures: the reference material in ../shared and the rcssserver binary for live tests."""

from __future__ import annotations

from pathlib import Path

import pytest

from team.server import find_rcssserver

ROOT = Path(__file__).resolve().parent.parent
SHARED = ROOT.parent / "shared"


@pytest.fixture(scope="session")
def shared_dir() -> Path:
    """../shared beside the project root; tests that need it skip when it is absent."""
    if not SHARED.is_dir():
        pytest.skip(f"reference material not found at {SHARED}")
    return SHARED


@pytest.fixture(scope="session")
def rcssserver() -> str:
    """Path of a real rcssserver for live tests; skips with the reason when none is installed."""
    path = find_rcssserver()
    if path is None:
        pytest.skip("no rcssserver on PATH and $RCSSSERVER unset: live test skipped")
    return path


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    """Live tests skip visibly (not silently pass) when no rcssserver is found."""
    if find_rcssserver() is not None:
        return
    skip = pytest.mark.skip(reason="no rcssserver on PATH and $RCSSSERVER unset: live test skipped")
    for item in items:
        if "live" in item.keywords:
            item.add_marker(skip)
