"""Fixtures of the control tests: the planar arms."""

from __future__ import annotations

import pytest

import primitives as pm


@pytest.fixture(scope="session")
def planar2() -> pm.robots.RobotArm:
    return pm.robots.load("planar2")


@pytest.fixture(scope="session")
def planar5() -> pm.robots.RobotArm:
    return pm.robots.load("planar5")
