"""The "Your own robot" example of the conventions page runs as written and does what it says."""

from __future__ import annotations

import re
from pathlib import Path

import mujoco
import numpy as np
import pytest

PAGE = Path(__file__).resolve().parents[2] / "docs" / "conventions.rst"


def test_the_own_robot_example_reaches_its_target_within_its_motors(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    blocks = re.findall(r"\.\. code-block:: python\n\n((?:(?:   .*)?\n)+)", PAGE.read_text())
    assert len(blocks) == 2, "the page has two Python examples: an MJCF arm, a URDF arm"
    monkeypatch.chdir(tmp_path)
    ns: dict[str, object] = {}
    exec(compile(re.sub(r"^   ", "", blocks[0], flags=re.M), PAGE.name, "exec"), ns)  # noqa: S102
    arm, run, target, limits = ns["arm"], ns["run"], ns["target"], ns["limits"]
    # the limits are the torques MuJoCo applies for controls far beyond the ranges
    mj = mujoco.MjModel.from_xml_path(str(tmp_path / "arm.xml"))
    data = mujoco.MjData(mj)
    data.ctrl[:] = 1e9
    mujoco.mj_forward(mj, data)
    np.testing.assert_allclose(limits, data.qfrc_actuator, rtol=1e-12)
    np.testing.assert_allclose(limits, [15.0, 8.0], rtol=1e-12)  # as the comment says
    # the record's torque is MuJoCo's, both motors saturated on the way, and the arm arrived
    assert np.all(np.abs(run.tau) <= limits + 1e-12)
    np.testing.assert_allclose(np.abs(run.tau).max(axis=0), limits, rtol=1e-12)
    assert np.abs(run.frames["ee"][-1] - target).max() < 1e-6
    # the two models of the arm agree (armature, gravity from the file, the site "ee")
    pin, mjm = arm.model, arm.mujoco_model()
    for q in ([0.3, 0.6], [1.0, -0.5]):
        pin.update(q, [0.5, -1.0])
        mjm.update(q, [0.5, -1.0])
        for f in ("mass_matrix", "bias_forces", "gravity"):
            np.testing.assert_allclose(getattr(pin, f)(), getattr(mjm, f)(), atol=1e-12)
        np.testing.assert_allclose(pin.jacobian("ee"), mjm.jacobian("ee"), atol=1e-12)
        assert np.abs(pin.gravity()).max() > 1.0  # gravity is on: the check is not trivial


def test_the_urdf_example_reads_the_efforts_and_reaches_near_its_goal() -> None:
    blocks = re.findall(r"\.\. code-block:: python\n\n((?:(?:   .*)?\n)+)", PAGE.read_text())
    ns: dict[str, object] = {}
    exec(compile(re.sub(r"^   ", "", blocks[1], flags=re.M), PAGE.name, "exec"), ns)  # noqa: S102
    arm, run, reach = ns["arm"], ns["run"], ns["reach"]
    # the efforts the comment quotes, as the file gives them (read here with ElementTree)
    import xml.etree.ElementTree as ET

    root = ET.parse(ns["urdf"]).getroot()
    efforts = [float(j.find("limit").get("effort")) for j in root.findall("joint")
               if j.get("type") != "fixed"]
    np.testing.assert_array_equal(arm.model.torque_limits, efforts)
    np.testing.assert_array_equal(efforts, [50, 50, 30, 30, 30, 20, 20])
    # "a few mm, still settling": within 1 cm of the goal, closer at the end than at 1.5 s
    gap = np.linalg.norm(run.frames["ee"] - reach.goal, axis=1)
    assert gap[-1] < 0.01 and gap[-1] < gap[np.searchsorted(run.t, 1.5)]
    assert np.linalg.norm(run.frames["ee"][0] - reach.goal) > 0.1  # it did move there
