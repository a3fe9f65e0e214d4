"""Names are checked before MuJoCo looks them up, and a controller's bad value is its error.

MuJoCo's ``mj_name2id`` crashes the interpreter on ``None``: those calls run in a fresh
process here, so that a regression fails this test instead of killing the test run.
"""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

import primitives as pm
from primitives.eda import JointDamping
from primitives.errors import ControllerError, InvalidParameterError

_NONE_NAMES = """
import primitives as pm
from primitives.errors import InvalidParameterError
sim = pm.robots.load("planar2").simulation()
calls = {
    "push": lambda: sim.push(None, [0, 0, 1], 0.0, 1.0),
    "run": lambda: sim.run(pm.eda.JointDamping(1.0), 0.01, frames=[None]),
    "move_body": lambda: sim.move_body(None, [0, 0, 0]),
}
for what, call in calls.items():
    try:
        call()
    except InvalidParameterError as exc:
        print(what, "|", exc)
"""


def test_a_name_that_is_none_is_our_error_not_a_crash():
    out = subprocess.run([sys.executable, "-c", _NONE_NAMES], capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 0, out.stderr[-2000:]
    lines = dict(line.split(" | ", 1) for line in out.stdout.strip().splitlines())
    assert lines == {
        "push": "frame must be a frame name (a str); got None",
        "run": "frames must be a frame name (a str); got None",
        "move_body": "name must be a body name (a str); got None",
    }


@pytest.mark.parametrize("make, cause", [
    (lambda: (lambda robot, t: "ab"), "the text 'ab'"),               # a text torque
    (lambda: (lambda robot, t: JointDamping("x").torque(robot, t)), "damping"),
])
def test_our_error_inside_a_controller_is_a_controller_error_with_the_record(make, cause):
    sim = pm.robots.load("planar2").simulation()
    with pytest.raises(ControllerError, match="at t = 0.0000 s") as info:
        sim.run(make(), 0.05, dq=[0.5, 0.0])
    exc = info.value
    assert isinstance(exc.__cause__, InvalidParameterError) and cause in str(exc)
    assert exc.time == 0.0 and len(exc.record) == 0 and exc.record.stopped
    np.testing.assert_array_equal(exc.dq, [0.5, 0.0])
