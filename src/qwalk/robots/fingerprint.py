"""A stable hash of a robot: what a study's trials were scored on.

The hash covers the MJCF text MuJoCo writes for the robot's compiled spec (bodies, joints,
inertias, geoms, actuators with the servo figures applied), the compiled mesh and height-field
data (which that text only references by file name), and the settings the walk reads of the
robot (legs, soles, stance, default parameters, search space, control delay). Two loads of the
same robot give the same hash wherever its folder lies; any changed figure gives another.
"""

from __future__ import annotations

import hashlib
import json

import numpy as np

from qwalk.robots.build import compile_spec
from qwalk.robots.robot import Robot

__all__ = ["model_hash"]


def model_hash(robot: Robot) -> str:
    """The SHA-256 hex digest of the robot's compiled description and its robot settings."""
    spec = robot.make_spec()
    model = compile_spec(spec, robot.name)
    digest = hashlib.sha256(spec.to_xml().encode())
    for array in (model.mesh_vert, model.mesh_face, model.hfield_data):
        digest.update(np.ascontiguousarray(array).tobytes())
    digest.update(json.dumps(_settings(robot), sort_keys=True).encode())
    return digest.hexdigest()


def _settings(robot: Robot) -> dict[str, object]:
    """The robot's figures outside its MJCF that change how a trial on it is scored."""
    return {
        "name": robot.name,
        "leg_joints": robot.leg_joints,
        "sole_sites": robot.sole_sites,
        "imu_site": robot.imu_site,
        "trunk_body": robot.trunk_body,
        "pressure_sensors": robot.pressure_sensors,
        "foot_size": robot.foot_size,
        "standing_trunk_height": robot.standing_trunk_height,
        "arm_pose": robot.arm_pose,
        "ik_seed": robot.ik_seed,
        "default_params": robot.default_params.to_dict(),
        "search_space": robot.search_space,
        "control_delay": robot.control_delay,
    }
