"""Robots: the ``Robot`` type, the built-in registry, MuJoCo model building, URDF import and the
derived default parameters and search space.

May import ``qwalk.gait`` and ``qwalk.kinematics`` (to derive what a robot can reach), never
``qwalk.control`` or anything above it.

Modules, bottom-up (each imports only those before it): ``servos`` (the servo model:
``ServoSpec``, ``ServoModel`` and their build steps), ``build`` (the MjSpec build steps and
their inputs), ``perturb`` (perturbed models: ``ModelPerturbation`` ranges, a seeded
``Perturbation`` and its model), ``robot`` (the ``Robot`` type, search-space rules, the final
check of every loader), ``derive`` (defaults and search ranges from the kinematics), ``urdf``
(the URDF import), ``registry`` (the built-in robots, ``robot.yaml`` and :func:`load_robot`),
``fingerprint`` (:func:`model_hash`, what a study records of its robot); ``sensors`` (the
plausibility sensors every model gets with its floor: foot contacts and leg actuator forces).
"""

from __future__ import annotations

from qwalk.robots.build import PRESSURE_CORNERS, ModelSource, SiteSpec
from qwalk.robots.derive import (
    DEFAULT_FOOT_RISE_RATIO,
    DEFAULT_HEIGHT_RATIO,
    derive_default_params,
    derive_search_space,
    stance_height_limit,
)
from qwalk.robots.fingerprint import model_hash
from qwalk.robots.mjcf import load_mjcf_robot
from qwalk.robots.perturb import ImuError, ModelPerturbation, Perturbation
from qwalk.robots.registry import list_robots, load_robot, models_dir
from qwalk.robots.robot import COMMON_SEARCH_SPACE, ROBOT_SEARCH_KEYS, Robot
from qwalk.robots.sensors import PlausibilitySensors, add_plausibility_sensors
from qwalk.robots.servos import CONTROL_PERIOD, ServoModel, ServoSpec, fill_control_history
from qwalk.robots.urdf import ARMATURE_PER_TORQUE, SERVO_SATURATION_ERROR, load_urdf_robot

__all__ = [
    "ARMATURE_PER_TORQUE",
    "COMMON_SEARCH_SPACE",
    "CONTROL_PERIOD",
    "DEFAULT_FOOT_RISE_RATIO",
    "DEFAULT_HEIGHT_RATIO",
    "PRESSURE_CORNERS",
    "ROBOT_SEARCH_KEYS",
    "SERVO_SATURATION_ERROR",
    "ImuError",
    "ModelPerturbation",
    "ModelSource",
    "Perturbation",
    "PlausibilitySensors",
    "Robot",
    "ServoModel",
    "ServoSpec",
    "SiteSpec",
    "add_plausibility_sensors",
    "derive_default_params",
    "derive_search_space",
    "fill_control_history",
    "list_robots",
    "load_mjcf_robot",
    "load_robot",
    "load_urdf_robot",
    "model_hash",
    "models_dir",
    "stance_height_limit",
]
