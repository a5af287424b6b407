"""YORI: a declarative recipe engine for a torque-controlled dual-arm cooking robot."""

import os as _os
import sys as _sys

from yori.exceptions import YoriError

__all__ = ["YoriError", "__version__"]
__version__ = "0.1.0"

# MuJoCo picks its GL platform once, when it is first imported. On a Linux machine without a
# display its default (GLFW) cannot make a context, and the first offscreen render (the friction
# estimate's view of an object, `--video`) aborts the whole process in native code; EGL renders
# offscreen without a display. A value the user set is kept.
if (
    _sys.platform.startswith("linux")
    and not _os.environ.get("DISPLAY")
    and not _os.environ.get("WAYLAND_DISPLAY")
):
    _os.environ.setdefault("MUJOCO_GL", "egl")
