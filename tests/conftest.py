"""Shared fixtures: real robots, loaded once per session."""

from __future__ import annotations

import functools
import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("MPLBACKEND", "Agg")
from primitives.plotting import select_offscreen_gl  # noqa: E402

select_offscreen_gl()  # offscreen rendering without a display, where the machine has one

import numpy as np  # noqa: E402
import pytest  # noqa: E402


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(12345)


@functools.cache
def _paper_run(name: str, variant: str):
    from primitives import paper

    return paper.run(name, variant)


@pytest.fixture(scope="session")
def get():
    """get(name, variant) -> PaperRun, each run simulated once per test session."""
    return _paper_run
