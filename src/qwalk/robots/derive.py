"""Reachability: the robot-specific search ranges and default stance, from the leg kinematics.

Every check is an IK problem (:class:`qwalk.kinematics.ik.LegIK`, Newton method, joint limits
respected by clipping): a stance is *reachable* when both soles reach their targets, flat, within
:data:`REACH_POSITION_TOLERANCE` and :data:`REACH_ROTATION_TOLERANCE`. The stance at trunk height
``h`` [m] with feet ``d`` [m] apart, trunk offsets ``(dx, dy)`` [m] and one foot lifted by ``r``
[m] puts the soles, in the trunk frame (trunk upright), at::

    left  = (-dx,  d/2 - dy, -h + r_left)      right = (-dx, -d/2 - dy, -h + r_right)

Limits along one coordinate are found by bisection (:data:`BISECTION_STEPS`) from a reachable
value. :func:`derive_search_space` gives, with ``H`` the highest reachable stance height at the
default foot distance (the legs straight):

==================  ==========================================================================
trunk_height        [max(lowest h where the stance and a lift of the lowest foot_rise are
                    reachable, MIN_TRUNK_HEIGHT_RATIO * H), H]
foot_distance       [foot width (the feet side by side), the widest reachable stance at the
                    default trunk height, at most the q = 0 sole spacing + 2 H tan(MAX_LEG_SPREAD)]
foot_rise           [MIN_FOOT_RISE_RATIO * H (at most MAX_DEFAULT_FOOT_RISE and the default), the
                    highest reachable lift of either foot with the trunk at H minus that lowest
                    rise (near the top of its range; at the default trunk height where the
                    legs cannot stand that high)]
trunk_x_offset      ± half the foot length (the centre of mass stays over the sole), as far as
                    reachable at the default trunk height, widened to hold the default
trunk_y_offset      ± half the foot width, likewise
trunk_z_movement    [0, half the trunk_height range]: from the middle of the range the trunk can
                    rise to straight legs
==================  ==========================================================================

Each range is rounded inwards to 0.1 mm, then widened to hold its default.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from qwalk.errors import RobotError
from qwalk.gait import WalkParams
from qwalk.geometry import SIDES
from qwalk.kinematics import LegIK, standing_leg_angles
from qwalk.robots.overrides import override_default_params, override_search_space
from qwalk.robots.robot import ROBOT_SEARCH_KEYS, Robot, merge_search_space

__all__ = [
    "derive_default_params",
    "derive_robot",
    "derive_search_space",
    "stance_height_limit",
]

REACH_POSITION_TOLERANCE = 1e-3
"""[m] A sole closer than this to its target is reached."""
REACH_ROTATION_TOLERANCE = 1e-2
"""[rad] ... and turned less than this from it."""
REACH_ITERATIONS = 200
"""Newton iterations per reachability check (from the bent-knee seed)."""
BISECTION_STEPS = 14
"""Halvings per searched limit (a 0.5 m interval to 0.03 mm)."""
MIN_TRUNK_HEIGHT_RATIO = 0.5
"""Lowest searched trunk height, per straight-leg height H: the trial protocol counts a trunk below
half the trunk height as a fall, and a deeper crouch needs a knee torque growing with tan."""
MIN_FOOT_RISE_RATIO = 0.1
"""Lowest searched foot rise, per H (Wolfgang 0.044 m, OP3 0.028 m: below both references)."""
MAX_LEG_SPREAD = 0.2
"""[rad] Widest searched stance: each leg this far out from the q = 0 sole spacing."""
DEFAULT_HEIGHT_RATIO = 0.85
"""Default trunk height per H (Wolfgang's tuned 0.396 m is 0.91 H, OP3's 0.21 m is 0.76 H)."""
DEFAULT_FOOT_RISE_RATIO = 0.15
"""Default foot rise per H (Wolfgang 0.14 H, OP3 0.18 H)."""
REFERENCE_LEG_HEIGHT = 0.43
"""[m] Wolfgang's straight-leg height H, for which the default step timing was tuned. A tall
robot's legs swing slower: its default freq scales like a pendulum's, by sqrt(this / H)."""
TALL_LEG_HEIGHT = 0.6
"""[m] Straight-leg height H above which a robot is tall (a G1, an Apollo) and gets the scaled
timing; the kid-size robots (Wolfgang, the OP3, the test bipeds) keep the default timing."""
TALL_DOUBLE_SUPPORT_RATIO = 0.2
"""Default double_support_ratio of a tall robot (the OP3's tuned value): a
heavy robot needs time to shift its weight between the feet."""
MAX_DEFAULT_FOOT_RISE = 0.06
"""[m] Highest default foot rise (Wolfgang's 0.14 H): a taller robot need not lift its feet
higher above the same floor, and a high swing of a heavy leg unbalances it."""
LIFT_SHARE = 0.8
"""A default foot rise that is out of reach becomes this share of the highest reachable lift."""
FOOT_GAP_RATIO = 0.2
"""The default foot distance leaves at least this fraction of the foot width between the feet."""
BALANCE_ITERATIONS = 4
"""Trunk offset corrections that bring the centre of mass over the middle of the soles."""
START_HEIGHT_RATIOS = (1.0, 0.9, 0.8, 0.7, 0.6, 0.5, 0.4)
"""Trunk heights tried, per the standing height, for a first reachable stance."""
_CONTROL_DT = 0.008
"""[s] Control period of the idle engine step whose pose balances the default stance."""


class _Reach:
    """Reachability checks of stances (see the module docstring)."""

    def __init__(self, robot: Robot) -> None:
        self.robot = robot
        self.ik = LegIK(robot, method="newton", iterations=REACH_ITERATIONS)

    def soles(
        self, h: float, d: float, dx: float = 0.0, dy: float = 0.0, lift: tuple = (0.0, 0.0)
    ) -> tuple[np.ndarray, np.ndarray]:
        poses = []
        for sign, rise in zip((1.0, -1.0), lift, strict=True):
            pose = np.eye(4)
            pose[:3, 3] = (-dx, sign * d / 2.0 - dy, -h + rise)
            poses.append(pose)
        return poses[0], poses[1]

    def reachable(self, left: np.ndarray, right: np.ndarray) -> bool:
        self.ik.reset()
        result = self.ik.solve(left, right)
        return bool(
            result.position_error < REACH_POSITION_TOLERANCE
            and result.rotation_error < REACH_ROTATION_TOLERANCE
        )

    def stance(
        self, h: float, d: float, dx: float = 0.0, dy: float = 0.0, rise: float = 0.0
    ) -> bool:
        """Whether the stance is reachable (with `rise`: lifting either foot, one at a time)."""
        lifts = [(0.0, 0.0)] if rise == 0.0 else [(rise, 0.0), (0.0, rise)]
        return all(self.reachable(*self.soles(h, d, dx, dy, lift)) for lift in lifts)

    def sole_spacing_at_zero(self) -> float:
        """[m] Lateral distance of the sole sites at q = 0."""
        model = self.ik.model
        data = mujoco.MjData(model)
        mujoco.mj_kinematics(model, data)
        left, right = (data.site_xpos[model.site(self.robot.sole_sites[s]).id] for s in SIDES)
        return float(abs(left[1] - right[1]))

    def highest(self, d: float) -> float:
        """[m] The highest reachable stance height with the feet `d` apart (legs straight)."""
        start = next(
            (
                ratio * self.robot.standing_trunk_height
                for ratio in START_HEIGHT_RATIOS
                if self.stance(ratio * self.robot.standing_trunk_height, d)
            ),
            None,
        )
        if start is None:
            raise RobotError(
                f"robot {self.robot.name!r}: no reachable stance with the soles flat under the "
                f"trunk {d:.3f} m apart below {self.robot.standing_trunk_height:.3f} m"
            )
        return _bisect(lambda h: self.stance(h, d), start, start + self.robot.height)


def _bisect(ok: Callable[[float], bool], good: float, bad: float) -> float:
    """The last value from `good` towards `bad` for which `ok` holds (`ok(good)` is assumed)."""
    for _ in range(BISECTION_STEPS):
        middle = (good + bad) / 2.0
        if ok(middle):
            good = middle
        else:
            bad = middle
    return good


def _limit(ok: Callable[[float], bool], good: float, bound: float) -> float:
    """`bound` if `ok(bound)`, else the bisected limit between `good` and `bound`."""
    return bound if ok(bound) else _bisect(ok, good, bound)


def stance_height_limit(robot: Robot, foot_distance: float | None = None) -> float:
    """[m] H: the highest reachable trunk height with flat soles under the trunk (straight legs).

    Args:
        robot: The robot.
        foot_distance: [m] lateral distance of the soles; default ``robot.default_params``'.
    """
    reach = _Reach(robot)
    return reach.highest(foot_distance or robot.default_params.foot_distance)


def _holding(default: float, bounds: list[float]) -> tuple[float, float]:
    """``bounds`` widened to hold ``default``: the balancing trunk offset of a robot whose centre
    of mass lies far from its hips can lie beyond half the foot."""
    return min(bounds[0], default), max(bounds[1], default)


def derive_search_space(robot: Robot) -> dict[str, tuple[float, float]]:
    """The robot-specific search ranges from the kinematics (see the module docstring).

    Uses ``robot.default_params`` (trunk_height, foot_distance) as the reference stance and
    ``robot.foot_size``. Returns ``name -> (lo, hi)`` for the six keys of
    :data:`qwalk.robots.robot.ROBOT_SEARCH_KEYS`, rounded inwards to 0.1 mm.

    Raises:
        RobotError: no stance with flat soles under the trunk is reachable.
    """
    reach = _Reach(robot)
    params = robot.default_params
    d, h0 = params.foot_distance, params.trunk_height
    length, width = robot.foot_size
    top = reach.highest(d)
    if not reach.stance(h0, d):
        h0 = top * DEFAULT_HEIGHT_RATIO
    # Capped like the default foot rise, so that a tall robot's default lies inside its range.
    rise_lo = min(MIN_FOOT_RISE_RATIO * top, MAX_DEFAULT_FOOT_RISE, params.foot_rise)
    low = _bisect(lambda h: reach.stance(h, d, rise=rise_lo), min(h0, top), 0.0)
    height = (max(low, MIN_TRUNK_HEIGHT_RATIO * top), top)
    lifted = top - rise_lo  # straight legs converge slowly: stand a minimal rise lower
    if not reach.stance(lifted, d):
        lifted = h0  # legs that shorten little stand only near their default height
    rise_hi = _bisect(lambda r: reach.stance(lifted, d, rise=r), 0.0, lifted)
    spread = reach.sole_spacing_at_zero() + 2.0 * top * math.tan(MAX_LEG_SPREAD)
    distance = (
        _limit(lambda x: reach.stance(h0, x), d, min(width, d)),
        _limit(lambda x: reach.stance(h0, x), d, max(spread, d)),
    )
    x_offset = _holding(
        params.trunk_x_offset,
        [_limit(lambda x: reach.stance(h0, d, dx=x), 0.0, s * length / 2) for s in (-1, 1)],
    )
    y_offset = _holding(
        params.trunk_y_offset,
        [_limit(lambda y: reach.stance(h0, d, dy=y), 0.0, s * width / 2) for s in (-1, 1)],
    )
    ranges = {
        "trunk_height": height,
        "foot_distance": distance,
        "foot_rise": (rise_lo, max(rise_hi, rise_lo)),
        "trunk_x_offset": x_offset,
        "trunk_y_offset": y_offset,
        "trunk_z_movement": (0.0, (height[1] - height[0]) / 2.0),
    }
    # Rounded inwards, then widened to hold the default again (the rounding may cut it off).
    return {
        name: _holding(
            getattr(params, name), [math.ceil(lo * 1e4) / 1e4, math.floor(hi * 1e4) / 1e4]
        )
        for name, (lo, hi) in ranges.items()
    }


def _com_offset(robot: Robot, model: mujoco.MjModel, q: np.ndarray) -> np.ndarray:
    """(x, y) [m] of the centre of mass from the middle of the soles, in the left sole frame."""
    data = mujoco.MjData(model)
    names = robot.leg_joints["left"] + robot.leg_joints["right"]
    for name, angle in [*zip(names, q, strict=True), *robot.arm_pose.items()]:
        data.qpos[model.joint(name).qposadr[0]] = angle
    mujoco.mj_kinematics(model, data)
    mujoco.mj_comPos(model, data)
    soles = [model.site(robot.sole_sites[s]).id for s in SIDES]
    middle = data.site_xpos[soles].mean(axis=0)
    sole_to_world = data.site_xmat[soles[0]].reshape(3, 3)
    return (sole_to_world.T @ (data.subtree_com[0] - middle))[:2]


def _timing(params: WalkParams, top: float) -> WalkParams:
    """``params`` with the step timing of a robot of straight-leg height ``top`` [m]."""
    if top <= TALL_LEG_HEIGHT:
        return params
    return params.replace(
        freq=params.freq * math.sqrt(REFERENCE_LEG_HEIGHT / top),
        double_support_ratio=TALL_DOUBLE_SUPPORT_RATIO,
    )


def _default_stance(reach: _Reach, top: float, d: float) -> tuple[float, float]:
    """[m] The default (trunk height, foot rise) with the feet `d` apart: DEFAULT_HEIGHT_RATIO
    and DEFAULT_FOOT_RISE_RATIO of the straight-leg height `top` (the rise at most
    MAX_DEFAULT_FOOT_RISE). Where that crouch is out of reach, the middle of the reachable
    heights, and a rise within LIFT_SHARE of the highest lift there: the Berkeley Humanoid's
    ankles bend 0.52 rad, so it stands between 0.53 and 0.56 m (above 0.85 H) and lifts a foot
    3 cm at most."""
    height = DEFAULT_HEIGHT_RATIO * top
    rise = min(DEFAULT_FOOT_RISE_RATIO * top, MAX_DEFAULT_FOOT_RISE)
    if reach.stance(height, d):
        return height, rise
    height = (_bisect(lambda h: reach.stance(h, d), top, 0.0) + top) / 2.0
    if reach.stance(height, d, rise=rise):
        return height, rise
    return height, LIFT_SHARE * _bisect(lambda r: reach.stance(height, d, rise=r), 0.0, rise)


def derive_default_params(
    robot: Robot, standing_spacing: float | None = None
) -> tuple[WalkParams, dict[str, float], float]:
    """Default walk parameters scaled from the legs, the trunk balanced over the feet.

    With H the straight-leg height (:func:`stance_height_limit`): foot_distance = the q = 0 sole
    spacing (or ``standing_spacing``, the spacing of the model's own standing pose, where that
    is narrower), at least (1 + FOOT_GAP_RATIO) foot widths; trunk_height = DEFAULT_HEIGHT_RATIO H
    and foot_rise = DEFAULT_FOOT_RISE_RATIO H, at most MAX_DEFAULT_FOOT_RISE, both within reach
    (:func:`_default_stance`); trunk_z_movement 0;
    trunk_x_offset / trunk_y_offset put the centre of mass of the standing pose over the middle of
    the soles. Timing and trunk shape keep the :class:`WalkParams` defaults, but for a robot
    with H above TALL_LEG_HEIGHT: freq times sqrt(REFERENCE_LEG_HEIGHT / H) and
    double_support_ratio TALL_DOUBLE_SUPPORT_RATIO.

    Returns:
        (parameters, ik_seed = the leg angles of their standing pose [rad], standing trunk
        height [m]).
    """
    reach = _Reach(robot)
    spacing = min(reach.sole_spacing_at_zero(), standing_spacing or math.inf)
    d = max(spacing, (1.0 + FOOT_GAP_RATIO) * robot.foot_size[1])
    top = reach.highest(d)
    height, rise = _default_stance(reach, top, d)
    params = _timing(WalkParams(), top).replace(
        foot_distance=d,
        trunk_height=height,
        foot_rise=rise,
        trunk_z_movement=0.0,
        trunk_x_offset=0.0,
        trunk_y_offset=0.0,
    )
    model = robot.make_spec().compile()
    for _ in range(BALANCE_ITERATIONS):
        q = standing_leg_angles(reach.ik, params, control_dt=_CONTROL_DT, max_solves=1)
        dx, dy = _com_offset(robot, model, q)
        params = params.replace(
            trunk_x_offset=params.trunk_x_offset - dx, trunk_y_offset=params.trunk_y_offset - dy
        )
    q = standing_leg_angles(reach.ik, params, control_dt=_CONTROL_DT, max_solves=1)
    names = robot.leg_joints["left"] + robot.leg_joints["right"]
    seed = {name: float(angle) for name, angle in zip(names, q, strict=True)}
    return params, seed, params.trunk_height


def derive_robot(
    robot: Robot,
    overrides: dict[str, Any],
    path: Path,
    where: Path | None,
    standing_spacing: float | None = None,
) -> Robot:
    """An imported ``robot`` with its stance, defaults and search ranges from the kinematics; the
    overrides (read from ``where``) have the last word. The last step of the URDF and MJCF
    imports; ``standing_spacing`` [m] is the sole spacing of the model's own standing pose
    (an MJCF's keyframe; see :func:`derive_default_params`).

    Raises:
        RobotError: no stance is reachable, or the overrides are bad.
    """
    params, seed, standing = derive_default_params(robot, standing_spacing)
    params = override_default_params(params, overrides, where)
    robot = replace(robot, default_params=params, ik_seed=seed, standing_trunk_height=standing)
    own = override_search_space(derive_search_space(robot), overrides, where)
    missing = [k for k in ROBOT_SEARCH_KEYS if k not in own]
    if missing:
        raise RobotError(f"{path}: no search range for {missing}")
    return replace(robot, search_space=merge_search_space(own, where or path))
