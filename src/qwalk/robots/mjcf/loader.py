"""``load_mjcf_robot``: the MJCF import as a pipeline.

read and prepare the spec (:func:`prepared_spec`) → compile it in the standing pose → detect
trunk, legs, soles and IMU (:mod:`~qwalk.robots.mjcf.detect`) → the servos
(:mod:`~qwalk.robots.mjcf.actuators`) → the generic steps of :mod:`qwalk.robots.build` →
derive the defaults (:func:`qwalk.robots.derive.derive_robot`), the config having the last word →
stiffen the leg servos too soft for the derived standing pose
(:func:`~qwalk.robots.mjcf.actuators.standing_gains`).
"""

from __future__ import annotations

from dataclasses import replace
from functools import partial
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from qwalk.errors import RobotError
from qwalk.gait import WalkParams
from qwalk.geometry import SIDES
from qwalk.robots.build import (
    ModelSource,
    SiteSpec,
    mujoco_message,
    pressure_sensor_names,
    strip_visual_meshes,
)
from qwalk.robots.derive import derive_robot
from qwalk.robots.mjcf.actuators import (
    MotorServo,
    Servo,
    convert_motors,
    max_standing_sag,
    servo_model,
    servos,
    standing_gains,
    stiffen,
)
from qwalk.robots.mjcf.detect import (
    Foot,
    collision_geoms,
    enable_collisions,
    find_feet,
    find_trunk,
    imu_site,
    leg_seed,
    named_feet,
    sole_sites,
    stand_qpos,
)
from qwalk.robots.overrides import override_arm_pose, read_overrides
from qwalk.robots.robot import Robot, finalize_robot

__all__ = ["load_mjcf_robot", "prepared_spec"]


def _read(path: Path) -> mujoco.MjSpec:
    """The MJCF's spec, its collisions enabled (:func:`~.detect.enable_collisions`)."""
    try:
        spec = mujoco.MjSpec.from_file(str(path))
    except ValueError as error:
        raise RobotError(f"{path}: MuJoCo cannot read the MJCF: {mujoco_message(error)}") from None
    enable_collisions(spec)
    return spec


def prepared_spec(
    path: Path, motors: tuple[MotorServo, ...] = (), gains: dict[str, float] | None = None
) -> mujoco.MjSpec:
    """The MJCF's spec made ready for the generic build steps: collisions enabled, the
    keyframes dropped (qwalk places the robot itself), the ``motors`` made position servos,
    the position servos of ``gains`` (joint -> kp [N m/rad]) stiffened."""
    spec = _read(path)
    for key in list(spec.keys):
        spec.delete(key)
    convert_motors(spec, motors)
    stiffen(spec, gains or {})
    return spec


def _standing(path: Path) -> tuple[str, mujoco.MjModel, mujoco.MjData]:
    """The model's name, the model without its visual meshes, and its data in the standing
    pose."""
    spec = _read(path)
    strip_visual_meshes(spec)
    try:
        model = spec.compile()
    except ValueError as error:
        message = mujoco_message(error)
        raise RobotError(f"{path}: MuJoCo cannot compile the MJCF: {message}") from None
    data = mujoco.MjData(model)
    data.qpos[:] = stand_qpos(model)
    mujoco.mj_kinematics(model, data)
    return spec.modelname or path.stem, model, data


def load_mjcf_robot(path: str | Path, config: str | Path | None = None) -> Robot:
    """Import the robot of an MJCF file without a ``robot.yaml`` (see :mod:`qwalk.robots.mjcf`).

    Args:
        path: The ``.xml`` file.
        config: An override YAML (:mod:`qwalk.robots.overrides`), if any.

    Raises:
        RobotError: one line naming what is missing or wrong: the file, the trunk, two legs,
            the actuators; or a bad config.
    """
    path = Path(path).expanduser().resolve()
    if not path.is_file():
        raise RobotError(f"{path}: no such MJCF file")
    overrides, where = read_overrides(path, config)
    model_name, model, data = _standing(path)
    trunk = find_trunk(path, model, overrides.get("trunk"))
    feet = _feet(path, model, data, trunk, overrides, where)
    names, sites, foot_size = sole_sites(model, data, feet)
    imu, added = imu_site(model, trunk, overrides.get("imu"))
    found, motors = servos(path, model, overrides, where)
    leg_joints = {side: feet[side].joints for side in SIDES}
    name = str(overrides.get("name", model_name))
    ground = min(foot.lowest for foot in feet.values())
    robot = Robot(
        name=name,
        team=str(overrides.get("team", "unknown")),
        height=float(overrides.get("height", _top(model, data) - ground)),
        licence=str(overrides.get("licence", "see the MJCF")),
        source=str(overrides.get("source", f"MJCF {path.name}, imported by qwalk.robots.mjcf")),
        model_path=path,
        leg_joints=leg_joints,
        sole_sites=names,
        imu_site=imu,
        trunk_body=model.body(trunk).name,
        pressure_sensors=pressure_sensor_names(),
        foot_size=foot_size,
        standing_trunk_height=float(data.xpos[trunk, 2] - ground),
        arm_pose=_held(
            path, feet, override_arm_pose(_arm_pose(model, data, leg_joints), overrides, where)
        ),
        ik_seed=leg_seed(path, model, data, feet),
        default_params=WalkParams(),
        search_space={},
        model_source=ModelSource(
            path=path,
            builder=partial(prepared_spec, path, motors),
            strip_visual_meshes=True,
            add_sites=tuple(sites) + ((added,) if added else ()),
            servos=servo_model(name, found),
        ),
    )
    spacing = _standing_spacing(model, data, trunk, feet, names, sites)
    robot = derive_robot(finalize_robot(robot), overrides, path, where, spacing)
    return _stiffened(robot, motors, found)


def _standing_spacing(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    trunk: int,
    feet: dict[str, Foot],
    names: dict[str, str],
    sites: list[SiteSpec],
) -> float:
    """[m] Lateral distance of the soles in the trunk frame, in the standing pose: the stance
    the model's authors stood it in (the Berkeley Humanoid's 0.22 m; 0.32 m at q = 0)."""
    added = {site.name: site for site in sites}
    soles = []
    for side in SIDES:
        site = added.get(names[side])
        if site is None:
            soles.append(data.site_xpos[model.site(names[side]).id])
            continue
        body = feet[side].body
        soles.append(data.xpos[body] + data.xmat[body].reshape(3, 3) @ np.array(site.pos))
    offset = data.xmat[trunk].reshape(3, 3).T @ (soles[0] - soles[1])
    return float(abs(offset[1]))


def _stiffened(robot: Robot, motors: tuple[MotorServo, ...], found: dict[str, Servo]) -> Robot:
    """``robot`` with the kept leg position servos that are too soft for its derived standing
    pose stiffened (:func:`~qwalk.robots.mjcf.actuators.standing_gains`)."""
    gains = standing_gains(
        robot.make_spec().compile(),
        {**robot.ik_seed, **robot.arm_pose},
        robot.leg_joints,
        robot.sole_sites,
        found,
        motors,
        max_standing_sag(robot.foot_size[0], robot.default_params.trunk_height),
    )
    if not gains:
        return robot
    builder = partial(prepared_spec, robot.model_path, motors, gains)
    return replace(robot, model_source=replace(robot.model_source, builder=builder))


def _feet(
    path: Path,
    model: mujoco.MjModel,
    data: mujoco.MjData,
    trunk: int,
    overrides: dict[str, Any],
    where: Path | None,
) -> dict[str, Foot]:
    """The feet: the bodies of ``soles`` or of the last ``legs`` joints, else detected."""
    if "soles" in overrides:
        return named_feet(path, model, data, trunk, overrides["soles"])
    if "legs" in overrides:
        bodies = {}
        for side in SIDES:
            last = str(list(overrides["legs"][side])[-1])
            joint = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, last)
            if joint < 0:
                raise RobotError(f"{where}: legs.{side} names no joint {last!r}")
            bodies[side] = model.body(int(model.jnt_bodyid[joint])).name
        return named_feet(path, model, data, trunk, bodies)
    hint = str(where.name) if where else "a robot config (--robot-config)"
    return find_feet(path, model, data, trunk, hint)


def _arm_pose(
    model: mujoco.MjModel, data: mujoco.MjData, leg_joints: dict[str, tuple[str, ...]]
) -> dict[str, float]:
    """Every actuated non-leg joint (arms, waist, head) at its angle of the standing pose."""
    in_legs = {j for side in SIDES for j in leg_joints[side]}
    pose = {}
    for i in range(model.nu):
        joint = int(model.actuator_trnid[i, 0])
        name = model.joint(joint).name
        if name not in in_legs:
            pose[name] = float(data.qpos[model.jnt_qposadr[joint]])
    return pose


def _held(path: Path, feet: dict[str, Foot], pose: dict[str, float]) -> dict[str, float]:
    """``pose``, checked to hold the joints both legs hang from (the IK freezes them there).

    Raises:
        RobotError: such a joint has no actuator to hold it.
    """
    loose = [name for name in feet["left"].hangs_from if name not in pose]
    if loose:
        raise RobotError(f"{path}: the legs hang from the joints {loose}, which no actuator holds")
    return pose


def _top(model: mujoco.MjModel, data: mujoco.MjData) -> float:
    """[m] world z of the highest point of the colliding geoms in the standing pose."""
    tops = [
        float(data.geom_xpos[g, 2] + model.geom_rbound[g])
        for b in range(model.nbody)
        for g in collision_geoms(model, b)
    ]
    return max(tops) if tops else float(np.max(data.xpos[:, 2]))
