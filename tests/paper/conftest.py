from __future__ import annotations

import functools

import pytest

from primitives import paper


@functools.cache
def _run(name: str, variant: str) -> paper.PaperRun:
    return paper.run(name, variant)


@pytest.fixture(scope="session")
def get():
    """get(name, variant) -> PaperRun, each run simulated once per test session."""
    return _run
