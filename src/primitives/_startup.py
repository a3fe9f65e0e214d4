"""Start-up costs of the libraries we load, avoided where that changes nothing else."""

from __future__ import annotations

import importlib.util
import os
import sys
import threading
import types
from typing import Any

__all__ = ["prefer_bundled_glfw", "defer_glfw", "defer", "is_deferred"]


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


# --- modules executed on first use (pyGLFW) ----------------------------------------------------
class _Deferred:
    """What a deferred module needs to run later: its namespace then, a lock, a flag."""

    def __init__(self, namespace: dict[str, Any]) -> None:
        self.namespace = namespace
        self.lock = threading.RLock()
        self.loading = False


_STATES: dict[str, _Deferred] = {}


class _DeferredModule(types.ModuleType):
    """A module whose code runs on the first access to any of its attributes.

    ``importlib.util.LazyLoader``'s idea, with a lock: before Python 3.12 its module could run
    twice when two threads touched it at once. While the code runs, the loading thread (an
    import inside the module) sees the module as it stands, as a normal import would; other
    threads wait. An ``import`` of the module reads ``__spec__`` only, which runs nothing.
    Attributes set before the load (``glfw.ERROR_REPORTING = ...``) win over the
    module's own, as they would have after an eager import. Afterwards it is a plain module.
    """

    def __getattribute__(self, attr: str) -> Any:
        get = types.ModuleType.__getattribute__
        state = _STATES.get(get(self, "__name__"))
        if state is not None and attr != "__spec__":  # `import glfw` reads __spec__ only
            with state.lock:
                if type(self) is _DeferredModule and not state.loading:
                    state.loading = True
                    try:
                        _execute(self, state)
                    finally:
                        state.loading = False
        return get(self, attr)


def _execute(module: types.ModuleType, state: _Deferred) -> None:
    namespace = module.__dict__
    changed = {k: v for k, v in namespace.items()
               if k not in state.namespace or state.namespace[k] is not v}
    spec = module.__spec__
    assert spec is not None and spec.loader is not None
    try:
        spec.loader.exec_module(module)
    except BaseException:
        # as a failed import: not in sys.modules; the next access runs (and fails) again
        namespace.clear()
        namespace.update(state.namespace)
        namespace.update(changed)
        if sys.modules.get(spec.name) is module:
            del sys.modules[spec.name]
        raise
    namespace.update(changed)
    module.__class__ = types.ModuleType
    del _STATES[spec.name]


def defer_glfw() -> None:
    """Put pyGLFW in ``sys.modules`` unexecuted: its code runs when something first uses it.

    ``import mujoco`` imports its GLFW context class, which imports pyGLFW (unless ``MUJOCO_GL``
    names another OpenGL), and pyGLFW imports cffi, which imports pycparser: about 40 ms of a
    cold start spent for rendering, which most runs never do. Deferred, ``import glfw`` (by
    MuJoCo or anyone) binds the module at once and its code runs on the first use of any of
    its names (``mujoco.Renderer`` creating a context, the viewer), with the library chosen
    as before (see :func:`prefer_bundled_glfw`). Nothing happens when pyGLFW is already imported
    or not installed, or when ``MUJOCO_GL`` names another OpenGL (then MuJoCo does not import
    it).
    """
    if os.environ.get("MUJOCO_GL", "").strip().lower() not in (
            "egl", "osmesa", "disable", "disabled", "off", "false", "0"):
        defer("glfw")


def defer(name: str) -> bool:
    """Put the top-level module ``name`` in ``sys.modules`` unexecuted (a `_DeferredModule`).

    Returns False, and does nothing, when it is imported already or not found.
    """
    if name in sys.modules or "." in name:
        return False
    try:
        spec = importlib.util.find_spec(name)
    except (ImportError, ValueError):
        return False
    if spec is None or spec.loader is None or not hasattr(spec.loader, "exec_module"):
        return False
    module = importlib.util.module_from_spec(spec)
    _STATES[spec.name] = _Deferred(module.__dict__.copy())
    module.__class__ = _DeferredModule
    sys.modules[spec.name] = module
    return True


def is_deferred(name: str) -> bool:
    """Whether the module ``name`` is in ``sys.modules`` but its code has not run yet."""
    return type(sys.modules.get(name)) is _DeferredModule
