"""The cameras of ``QuinticWalk-v0``'s frames: one follows the trunk from the front right, one
follows it from the side, and a still one looks at the start; distances scale with the robot.
"""

from __future__ import annotations

import mujoco
import numpy as np

__all__ = ["CAMERAS", "make_camera"]

CAMERA_DISTANCE_PER_HEIGHT = 2.0
"""Distance of the tracking cameras from the trunk, in robot heights."""
CAMERA_ELEVATION = -15.0
"""Elevation of the tracking cameras [deg] (negative: looking down)."""
CAMERA_AZIMUTH = 135.0
"""Azimuth of the ``track`` camera [deg] (MuJoCo convention: it looks along (cos, sin) of it, so
135 puts it in front of the robot and to its right, at +x, -y of the start heading)."""
SIDE_CAMERA_AZIMUTH = 90.0
"""Azimuth of the ``side`` camera [deg]: it looks along +y, so +x runs to the right."""
FIXED_CAMERA_DISTANCE_PER_HEIGHT = 4.0
"""Distance of the ``fixed`` camera from its look-at point, in robot heights."""
FIXED_CAMERA_ELEVATION = -25.0
"""Elevation of the ``fixed`` camera [deg]: steeper, to see the field lines ahead."""
FIXED_CAMERA_LOOKAT_PER_HEIGHT = (1.0, 0.0, 0.4)
"""Look-at point of the ``fixed`` camera in robot heights: ahead of the start, so that the first
metres of a forward walk stay in the picture."""
CAMERAS = ("track", "fixed", "side")
"""The camera choices of ``render``."""


def make_camera(kind: str, trunk: int, robot_height: float) -> mujoco.MjvCamera:
    """The camera ``kind`` of :data:`CAMERAS`, its distances scaled by the robot's height [m];
    the tracking ones follow body ``trunk``."""
    camera = mujoco.MjvCamera()
    if kind == "fixed":
        camera.type = mujoco.mjtCamera.mjCAMERA_FREE
        camera.lookat[:] = np.asarray(FIXED_CAMERA_LOOKAT_PER_HEIGHT) * robot_height
        camera.distance = FIXED_CAMERA_DISTANCE_PER_HEIGHT * robot_height
        camera.elevation = FIXED_CAMERA_ELEVATION
        camera.azimuth = CAMERA_AZIMUTH
        return camera
    camera.type = mujoco.mjtCamera.mjCAMERA_TRACKING
    camera.trackbodyid = trunk
    camera.distance = CAMERA_DISTANCE_PER_HEIGHT * robot_height
    camera.elevation = CAMERA_ELEVATION
    camera.azimuth = SIDE_CAMERA_AZIMUTH if kind == "side" else CAMERA_AZIMUTH
    return camera
