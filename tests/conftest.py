"""Test set-up: headless rendering (EGL) before anything imports mujoco, and the env registered."""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")
