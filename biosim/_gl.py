"""Pick a headless OpenGL backend before MuJoCo is imported.

MuJoCo reads ``MUJOCO_GL`` once, at import; setting it afterwards does nothing. EGL works on
GPU-less machines through Mesa, so it is the default whenever there is no display.
"""

from __future__ import annotations

import os
import sys


def ensure_headless_gl() -> None:
    """Set ``MUJOCO_GL=egl`` when unset and no X/Wayland display exists."""
    if "MUJOCO_GL" in os.environ:
        return
    if "mujoco" in sys.modules:
        return  # too late to matter; leave the user's process alone
    if not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        os.environ["MUJOCO_GL"] = "egl"
        os.environ.setdefault("PYOPENGL_PLATFORM", "egl")
