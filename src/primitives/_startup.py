"""Start-up costs of the libraries we load, avoided where that changes nothing else."""

from __future__ import annotations

import importlib.util
import os
import sys


def prefer_bundled_glfw() -> None:
    """Point pyGLFW at the GLFW library its own wheel ships, unless told otherwise.

    ``import mujoco`` imports its renderer, which imports pyGLFW (unless ``MUJOCO_GL`` names
    another OpenGL), and pyGLFW looks for every ``libglfw`` on the machine and asks each its
    version in a new Python process: about 0.2 s of every cold start. On a machine with no other
    GLFW it then loads the library of its wheel, which this names directly through pyGLFW's own
    ``PYGLFW_LIBRARY`` variable. Nothing is imported and nothing is set when ``PYGLFW_LIBRARY``
    or a non-GLFW ``MUJOCO_GL`` is already set, or when the wheel ships no library (Windows,
    macOS, a source build).
    """
    if os.environ.get("PYGLFW_LIBRARY") or not sys.platform.startswith("linux"):
        return
    if os.environ.get("MUJOCO_GL", "").strip().lower() not in ("", "glfw"):
        return
    try:
        spec = importlib.util.find_spec("glfw")
    except (ImportError, ValueError):
        return
    if spec is None or spec.origin is None:
        return
    variant = os.environ.get("PYGLFW_LIBRARY_VARIANT", "").lower()
    if variant not in ("x11", "wayland"):
        variant = "wayland" if os.environ.get("XDG_SESSION_TYPE") == "wayland" else "x11"
    path = os.path.join(os.path.dirname(spec.origin), variant, "libglfw.so")
    if os.path.isfile(path) and not _other_glfw():
        os.environ["PYGLFW_LIBRARY"] = path


def _other_glfw() -> bool:
    # a system GLFW could be newer than the wheel's: then pyGLFW's own choice stands
    for folder in ("/usr/lib", "/usr/local/lib", "/usr/lib64", "/usr/lib/x86_64-linux-gnu",
                   "/usr/lib/aarch64-linux-gnu", os.path.join(sys.prefix, "lib")):
        try:
            if any(f.startswith(("libglfw.so", "libglfw3.so")) for f in os.listdir(folder)):
                return True
        except OSError:
            continue
    return False
