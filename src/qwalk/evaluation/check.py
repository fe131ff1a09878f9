"""``qwalk robot-check``: what the loader made of a robot, and whether it stands and walks.

:func:`check_robot` reports what was detected (or read from ``robot.yaml``): the trunk, each leg
hip to ankle with its sole site and mass, the servo figures of each leg joint as the model
carries them (``forcerange`` = stall torque, ``actuator_user[0]`` = no-load speed, both at the
supply voltage: :mod:`qwalk.robots.servos`), the standing height, the default parameters and the
search ranges. Then it stands the robot :data:`STAND_SECONDS` with its walk stopped and walks it
:data:`WALK_SECONDS` at the first rung of the forward ladder
(:class:`~qwalk.evaluation.protocol_config.ProtocolConfig` ``increments["forward"]``, 0.05 m/s),
each from the env's standing start.

The rule (:attr:`RobotCheck.passed`): the robot stands when it does not fall (the env's fall
rule) while standing; it walks when it does not fall while walking and its trunk covers at least
:data:`MIN_WALK_SHARE` of the commanded distance ``vx * WALK_SECONDS`` along the start heading.

:func:`standing_picture` renders the standing pose with the sole frames drawn (x red, y dark green,
z blue), offscreen (``MUJOCO_GL=egl`` works headless).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import mujoco
import numpy as np

from qwalk.control import WalkController
from qwalk.envs.quintic_walk import QuinticWalkEnv
from qwalk.errors import QwalkError
from qwalk.evaluation.plausibility import Plausibility
from qwalk.evaluation.protocol_config import ProtocolConfig
from qwalk.evaluation.walk import run_walk
from qwalk.geometry import SIDES
from qwalk.robots import Robot

__all__ = [
    "DEFAULT_KEYS",
    "MIN_WALK_SHARE",
    "STAND_SECONDS",
    "WALK_SECONDS",
    "JointServo",
    "LegReport",
    "RobotCheck",
    "check_robot",
    "first_rung",
    "standing_picture",
]

STAND_SECONDS = 2.0
"""[s] The robot stands this long with its walk stopped."""
WALK_SECONDS = 5.0
"""[s] Length of the check walk."""
MIN_WALK_SHARE = 0.5
"""Share of the commanded distance the check walk must cover."""
DEFAULT_KEYS = (
    "freq",
    "double_support_ratio",
    "trunk_height",
    "foot_distance",
    "foot_rise",
    "trunk_pitch",
    "trunk_x_offset",
    "trunk_y_offset",
    "trunk_swing",
)
"""The default parameters the report shows besides those with a search range."""
PICTURE_SIZE = (640, 480)
"""(width, height) [px] of :func:`standing_picture`: MuJoCo's default offscreen buffer."""
_LOOK_AT_HEIGHT_RATIO = 0.45
"""The camera looks at this share of the robot's height above the middle of the soles."""
_CAMERA_DISTANCE_PER_HEIGHT = 1.8
"""Camera distance per robot height: the whole robot in the frame."""
_CAMERA_AZIMUTH, _CAMERA_ELEVATION = 150.0, -20.0
"""[deg] From the front left, looking down (MuJoCo's convention), both soles in view."""
_AXIS_COLOURS = ((1.0, 0.1, 0.1, 1.0), (0.0, 0.4, 0.0, 1.0), (0.2, 0.3, 1.0, 1.0))
"""x red, y dark green (light green vanishes on the grass), z blue."""
_AXIS_LENGTH_PER_HEIGHT = 0.2
"""Length of a drawn sole axis per robot height: reaching out of the foot."""
_AXIS_WIDTH_RATIO = 0.04
"""Width of a drawn axis per its length."""


@dataclass(frozen=True, kw_only=True)
class JointServo:
    """The servo of one leg joint as the model carries it (None: the model has no figure).

    Attributes:
        joint: The joint.
        servo: Its servo type in the robot's servo model (None for an imported robot, whose
            types are one per joint, named like it).
        source: Where the servo model's figures come from (None without a servo model).
        stall_torque: [N m] the actuator's force limit.
        no_load_speed: [rad/s] the rated speed (``actuator_user[0]``).
    """

    joint: str
    servo: str | None
    source: str | None
    stall_torque: float | None
    no_load_speed: float | None


@dataclass(frozen=True, kw_only=True)
class LegReport:
    """One leg as the robot knows it.

    Attributes:
        side: ``"left"`` or ``"right"``.
        joints: Joint names, hip to ankle.
        sole_site: The sole site; ``sole_body`` the body it is on, ``sole_pos`` [m] its
            position in that body.
        mass: [kg] everything the hip joint moves (the leg's subtree).
        servos: The servo of each joint, hip to ankle.
    """

    side: str
    joints: tuple[str, ...]
    sole_site: str
    sole_body: str
    sole_pos: tuple[float, float, float]
    mass: float
    servos: tuple[JointServo, ...]


@dataclass(frozen=True, kw_only=True)
class RobotCheck:
    """The outcome of :func:`check_robot`.

    Attributes:
        robot: Robot name; ``model_path`` its MJCF (for an imported URDF: the URDF), ``source``
            where it comes from.
        trunk_body: The free-floating trunk; ``imu_site`` the IMU.
        legs: Left, then right.
        mass: [kg] of the whole robot.
        height: [m] of the robot; ``standing_trunk_height`` [m] of the trunk origin above the
            soles when standing; ``foot_size`` (length, width) [m] of a sole.
        default_params: The robot's default parameters of :data:`DEFAULT_KEYS` and of every
            search range.
        search_space: Parameter -> (lo, hi) of the optimizer.
        stand_seconds: [s] standing asked for; ``stood`` whether it stayed up.
        command: (vx [m/s], vy [m/s], wz [rad/s]) of the walk; ``walk_seconds`` [s] asked for,
            ``walked_seconds`` [s] walked (less after a fall), ``fell`` whether it fell, and
            ``distance`` [m] the trunk travelled along the start heading.
        plausibility: The walk's slip, slide and servo figures
            (:class:`~qwalk.evaluation.plausibility.Plausibility`; None if no tick walked), and
            ``protocol_verdict`` why the trial protocol would not count it as walking (skating
            or overdriving; "" if it would). The check's rule does not judge them: a derived
            gait at the first rung often slides, and the optimizer is what fixes that.
    """

    robot: str
    model_path: str
    source: str
    trunk_body: str
    imu_site: str
    legs: tuple[LegReport, ...]
    mass: float
    height: float
    standing_trunk_height: float
    foot_size: tuple[float, float]
    default_params: dict[str, float]
    search_space: dict[str, tuple[float, float]]
    stand_seconds: float
    stood: bool
    command: tuple[float, float, float]
    walk_seconds: float
    walked_seconds: float
    fell: bool
    distance: float
    plausibility: Plausibility | None
    protocol_verdict: str

    @property
    def commanded_distance(self) -> float:
        """[m] ``vx * walk_seconds``."""
        return self.command[0] * self.walk_seconds

    @property
    def share(self) -> float:
        """``distance`` over ``commanded_distance``."""
        return self.distance / self.commanded_distance

    @property
    def walked(self) -> bool:
        """No fall while walking, and at least :data:`MIN_WALK_SHARE` of the distance."""
        return not self.fell and self.share >= MIN_WALK_SHARE

    @property
    def passed(self) -> bool:
        """It stood and it walked."""
        return self.stood and self.walked

    @property
    def verdict(self) -> str:
        """One line: what failed, or that it stands and walks."""
        if not self.stood:
            return f"does not stand: fell within {self.stand_seconds:g} s"
        if self.fell:
            return f"does not walk: fell after {self.walked_seconds:.2f} s"
        if not self.walked:
            return (
                f"does not walk: covered {self.share:.0%} of the commanded distance "
                f"(needs {MIN_WALK_SHARE:.0%})"
            )
        return f"stands and walks: {self.share:.0%} of the commanded distance"

    def to_dict(self) -> dict:
        """The figures as a JSON-ready dict, with the derived ones and the verdict."""
        return {
            **asdict(self),
            "commanded_distance": self.commanded_distance,
            "share": self.share,
            "passed": self.passed,
            "verdict": self.verdict,
        }


def check_robot(robot: Robot, speed: float | None = None) -> RobotCheck:
    """What ``robot`` is made of, and a stand and a walk of it (the rule: module docstring).

    Args:
        robot: The robot, with its default parameters.
        speed: [m/s] forward command of the walk; None: the first rung of the forward ladder.

    Raises:
        QwalkError: ``speed`` is not positive.
    """
    speed = first_rung() if speed is None else speed
    if not speed > 0:
        raise QwalkError(f"the check walk needs a forward speed > 0 m/s, got {speed}")
    model = robot.make_model()
    trunk = model.body(robot.trunk_body).id
    command = (float(speed), 0.0, 0.0)
    walk = run_walk(robot, None, command, WALK_SECONDS)
    params = robot.default_params
    return RobotCheck(
        robot=robot.name,
        model_path=str(robot.model_path),
        source=robot.source,
        trunk_body=robot.trunk_body,
        imu_site=robot.imu_site,
        legs=tuple(_leg(robot, model, side) for side in SIDES),
        mass=float(model.body_subtreemass[trunk]),
        height=robot.height,
        standing_trunk_height=robot.standing_trunk_height,
        foot_size=robot.foot_size,
        default_params={
            key: float(getattr(params, key))
            for key in dict.fromkeys((*DEFAULT_KEYS, *robot.search_space))
        },
        search_space=dict(robot.search_space),
        stand_seconds=STAND_SECONDS,
        stood=_stands(robot, STAND_SECONDS),
        command=command,
        walk_seconds=WALK_SECONDS,
        walked_seconds=walk.sim_time,
        fell=walk.fell,
        distance=walk.displacement[0],
        plausibility=walk.plausibility,
        protocol_verdict=_protocol_verdict(walk.plausibility),
    )


def _protocol_verdict(figures: Plausibility | None) -> str:
    """Why the trial protocol would score the check walk as a fall ("" if it would not)."""
    return "" if figures is None else ProtocolConfig().verdict(figures)


def first_rung() -> float:
    """[m/s] The first forward command of the trial protocol's ladder (its increment)."""
    return ProtocolConfig().increments["forward"]


def _leg(robot: Robot, model: mujoco.MjModel, side: str) -> LegReport:
    joints = robot.leg_joints[side]
    site = model.site(robot.sole_sites[side])
    hip_body = int(model.jnt_bodyid[model.joint(joints[0]).id])
    return LegReport(
        side=side,
        joints=joints,
        sole_site=site.name,
        sole_body=model.body(int(site.bodyid[0])).name,
        sole_pos=tuple(float(v) for v in site.pos),
        mass=float(model.body_subtreemass[hip_body]),
        servos=tuple(_servo(robot, model, joint) for joint in joints),
    )


def _servo(robot: Robot, model: mujoco.MjModel, joint: str) -> JointServo:
    """The figures of the position actuator of ``joint`` (every leg joint has one)."""
    actuator = robot.actuator_joints.index(joint)
    limited = bool(model.actuator_forcelimited[actuator])
    kind = robot.servos.joints.get(joint) if robot.servos else None
    return JointServo(
        joint=joint,
        servo=kind if kind != joint else None,
        source=robot.servos.types[kind].source if robot.servos and kind else None,
        stall_torque=float(model.actuator_forcerange[actuator, 1]) if limited else None,
        no_load_speed=robot.rated_speeds.get(joint),
    )


def _stands(robot: Robot, seconds: float) -> bool:
    """Whether ``robot`` stays up ``seconds`` on the grass with its walk stopped."""
    env = QuinticWalkEnv(robot)
    controller = WalkController(robot, control_dt=env.dt)
    controller.stop = True
    try:
        obs, _ = env.reset(seed=0)
        for _ in range(round(seconds / env.dt)):
            obs, _, fell, _, _ = env.step(controller.act(obs))
            if fell:
                return False
        return True
    finally:
        env.close()


def standing_picture(robot: Robot) -> np.ndarray:
    """(height, width, 3) uint8 image of ``robot`` in its standing pose on the grass, seen from
    the front left, with the frame of each sole site drawn as three arrows (x red, y dark green,
    z blue). Size :data:`PICTURE_SIZE`."""
    env = QuinticWalkEnv(robot)
    try:
        env.reset(seed=0)
        width, height = PICTURE_SIZE
        with mujoco.Renderer(env.model, height, width) as renderer:
            # The robot drawn transparent: the sole frames lie under the feet.
            see_through = mujoco.MjvOption()
            see_through.flags[mujoco.mjtVisFlag.mjVIS_TRANSPARENT] = True
            renderer.update_scene(env.data, camera=_camera(robot, env), scene_option=see_through)
            length = _AXIS_LENGTH_PER_HEIGHT * robot.height
            for side in SIDES:
                site = env.data.site(robot.sole_sites[side])
                _draw_frame(renderer.scene, site.xpos, site.xmat.reshape(3, 3), length)
            return renderer.render()
    finally:
        env.close()


def _camera(robot: Robot, env: QuinticWalkEnv) -> mujoco.MjvCamera:
    """A free camera at the front left, looking at the middle of the robot, feet in view."""
    camera = mujoco.MjvCamera()
    camera.type = mujoco.mjtCamera.mjCAMERA_FREE
    soles = [env.data.site(robot.sole_sites[side]).xpos for side in SIDES]
    camera.lookat[:] = np.mean(soles, axis=0)
    camera.lookat[2] += _LOOK_AT_HEIGHT_RATIO * robot.height
    camera.distance = _CAMERA_DISTANCE_PER_HEIGHT * robot.height
    camera.azimuth, camera.elevation = _CAMERA_AZIMUTH, _CAMERA_ELEVATION
    return camera


def _draw_frame(
    scene: mujoco.MjvScene, position: np.ndarray, rotation: np.ndarray, length: float
) -> None:
    """Three arrows ``length`` [m] long from ``position`` (3,) along the columns of ``rotation``
    (3, 3), added to ``scene`` as user geoms (as many as it has room for)."""
    width = _AXIS_WIDTH_RATIO * length
    # Raised by their width: arrows on the sole plane would sink half into the floor.
    start = position + width * rotation[:, 2]
    for axis, rgba in enumerate(_AXIS_COLOURS):
        if scene.ngeom >= scene.maxgeom:
            return
        geom = scene.geoms[scene.ngeom]
        mujoco.mjv_initGeom(
            geom,
            mujoco.mjtGeom.mjGEOM_ARROW,
            np.zeros(3),
            np.zeros(3),
            np.zeros(9),
            np.asarray(rgba, dtype=np.float32),
        )
        tip = start + length * rotation[:, axis]
        mujoco.mjv_connector(geom, mujoco.mjtGeom.mjGEOM_ARROW, width, start, tip)
        scene.ngeom += 1
