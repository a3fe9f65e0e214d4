"""Render the bundled robots offscreen with MuJoCo into ``docs/_static/robots/*.png``.

The pictures are committed, so building the docs needs no OpenGL. Re-run this script after a
change to a robot model (it needs an offscreen OpenGL: EGL, e.g. ``apt-get install libegl1``,
or OSMesa)::

    MUJOCO_GL=egl python docs/render_robots.py
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

os.environ.setdefault("MUJOCO_GL", "egl")  # before MuJoCo is imported

import mujoco  # noqa: E402
from PIL import Image  # noqa: E402

import primitives as pm  # noqa: E402

OUT = Path(__file__).resolve().parent / "_static" / "robots"

#: name -> (posture, camera look-at, distance [m], elevation [deg], azimuth [deg])
SCENES = {
    "planar2": ([np.pi / 12, 5 * np.pi / 6], [0.0, 0.8, 0.0], 4.2, -90.0, 90.0),
    "planar2-box": ([np.pi / 12, 5 * np.pi / 6], [0.0, 0.8, 0.0], 4.2, -90.0, 90.0),
    "planar5": ([0.9] * 5, [-0.6, 1.2, 0.0], 7.5, -90.0, 90.0),
    "panda": ([np.pi / 4, -np.pi / 4, 0.0, -3 * np.pi / 4, 0.0, np.pi / 2, np.pi / 4],
              [0.25, 0.0, 0.4], 1.5, -15.0, 135.0),
}


def render(name: str, width: int = 640, height: int = 480) -> Path:
    """Render one robot at its posture; returns the PNG written."""
    q, lookat, distance, elevation, azimuth = SCENES[name]
    arm = pm.robots.load(name)
    model = arm.mj_model
    data = mujoco.MjData(model)
    data.qpos[: len(q)] = q
    mujoco.mj_forward(model, data)
    cam = mujoco.MjvCamera()
    cam.lookat[:] = lookat
    cam.distance, cam.elevation, cam.azimuth = distance, elevation, azimuth
    with mujoco.Renderer(model, height, width) as renderer:
        renderer.update_scene(data, camera=cam)
        pixels = renderer.render()
    background = (pixels == 0).all(axis=2)  # no skybox: the empty scene renders black
    pixels[background] = 255
    OUT.mkdir(parents=True, exist_ok=True)
    path = OUT / f"{name}.png"
    Image.fromarray(pixels).save(path, optimize=True)
    return path


if __name__ == "__main__":
    for robot in SCENES:
        print(render(robot))
