"""Footsteps: from a velocity command to the flying foot's target, the support change when that foot
lands, and the odometry that chains the support soles in the start frame.

A footstep is a flat pose ``(x [m], y [m], z [m], yaw [rad])`` of one sole relative to another;
the support frame of a half step is the landed foot's pose projected flat in this way.
"""

from __future__ import annotations

import math

import numpy as np

from qwalk.gait.params import WalkParams
from qwalk.gait.splines import State6
from qwalk.geometry import pose_matrix, wrap_angle

__all__ = [
    "Footstep",
    "chain",
    "flat_pose",
    "footstep",
    "land",
    "reexpress",
    "start_to_support",
    "step_orders",
    "trunk_odometry",
]

Footstep = tuple[float, float, float, float]
"""A foot pose ``(x [m], y [m], z [m], yaw [rad])`` relative to the support sole."""


def _clamp(value: float, limit: float) -> float:
    """``value`` clamped to [-limit, limit]."""
    return max(-limit, min(limit, value))


def step_orders(p: WalkParams, cmd: tuple[float, float, float]) -> tuple[float, float, float]:
    """The step ``(step_x [m], step_y [m], step_yaw [rad])`` of one half step for ``cmd``."""
    vx, vy, wz = cmd
    half = 0.5 / p.freq
    step_x = _clamp(vx * half * p.x_speed_multiplier + p.x_bias, p.max_step_x)
    step_y = _clamp(2.0 * vy * half * p.y_speed_multiplier + p.y_bias, p.max_step_y)
    step_yaw = _clamp(wz * half * p.yaw_speed_multiplier + p.yaw_bias, p.max_step_angular)
    if p.max_step_xy > 0.0:
        norm = math.hypot(step_x, step_y)
        if norm > p.max_step_xy:
            step_x *= p.max_step_xy / norm
            step_y *= p.max_step_xy / norm
    return step_x, step_y, step_yaw


def footstep(
    p: WalkParams, step: tuple[float, float, float], left_support: bool, reach: float = 0.0
) -> Footstep:
    """Target of the flying foot relative to the support foot for ``step`` (x, y, yaw).

    The feet pivot about their midpoint: the foot lands on the line through the support
    foot perpendicular to the mean heading yaw/2. Lateral steps are added only outwards.
    With ``reach`` > 0 [m] (how far a toe or heel reaches from the ankle, the stabilizer's
    :attr:`~qwalk.control.FootstepConfig.clearance_reach`) the foot lands at least
    ``foot_distance + reach·|sin(yaw)|`` to the side, so that a turned foot's corner stays as
    far from the support foot as a straight one's edge.
    """
    step_x, step_y, step_yaw = step
    side = -1.0 if left_support else 1.0  # +1: the left foot flies
    x = step_x - side * math.sin(0.5 * step_yaw) * p.foot_distance
    y = side * math.cos(0.5 * step_yaw) * p.foot_distance
    if side * step_y > 0.0:
        y += step_y
    if reach > 0.0:
        y = side * max(abs(y), p.foot_distance + reach * abs(math.sin(step_yaw)))
    return x, y, 0.0, step_yaw


def flat_pose(state: State6) -> Footstep:
    """The flat pose (x, y, z, yaw) of the positions of a pose state (pos, vel, acc per axis)."""
    return (state[0][0], state[1][0], state[2][0], state[5][0])


def reexpress(state: State6, x: float, y: float, z: float, yaw: float) -> State6:
    """A pose state (pos, vel, acc per axis) in the frame of the flat pose (x, y, z, yaw).

    Positions are moved and rotated by the inverse transform, linear velocities and
    accelerations rotated by the inverse rotation Rz(-yaw). For a yaw-only frame change,
    Rz(-yaw)·Rz(ψ)·Ry(θ)·Rx(φ) = Rz(ψ - yaw)·Ry(θ)·Rx(φ): roll and pitch and every Euler rate
    stay, the yaw angle loses ``yaw``.
    """
    (px, vx, ax), (py, vy, ay), (pz, vz, az), roll, pitch, (pyaw, vyaw, ayaw) = state
    c, s = math.cos(yaw), math.sin(yaw)
    dx, dy = px - x, py - y
    return (
        (c * dx + s * dy, c * vx + s * vy, c * ax + s * ay),
        (-s * dx + c * dy, -s * vx + c * vy, -s * ax + c * ay),
        (pz - z, vz, az),
        roll,
        pitch,
        (pyaw - yaw, vyaw, ayaw),
    )


def land(trunk_state: State6, landed: Footstep) -> tuple[State6, State6, Footstep]:
    """The support change: the flying foot lands at ``landed`` and becomes the support; the old
    support foot flies.

    Returns:
        The trunk state in the new support frame, the state of the new flying foot (at rest) and
        its flat pose ``last`` in that frame.
    """
    fx, fy, fz, fyaw = landed
    trunk_state = reexpress(trunk_state, fx, fy, fz, fyaw)
    c, s = math.cos(fyaw), math.sin(fyaw)
    last = (-(c * fx + s * fy), s * fx - c * fy, -fz, -fyaw)
    foot_state = (
        (last[0], 0.0, 0.0),
        (last[1], 0.0, 0.0),
        (last[2], 0.0, 0.0),
        (0.0, 0.0, 0.0),
        (0.0, 0.0, 0.0),
        (last[3], 0.0, 0.0),
    )
    return trunk_state, foot_state, last


def chain(world_support: Footstep, landed: Footstep) -> Footstep:
    """The new support sole's pose in the start frame: the landed foot's pose ``landed`` in the
    old support frame, whose pose in the start frame is ``world_support``."""
    fx, fy, fz, fyaw = landed
    wx, wy, wz, wyaw = world_support
    wc, ws = math.cos(wyaw), math.sin(wyaw)
    return (
        wx + wc * fx - ws * fy,
        wy + ws * fx + wc * fy,
        wz + fz,
        wrap_angle(wyaw + fyaw),
    )


def trunk_odometry(
    world_support: Footstep, trunk_xyzrpy: tuple[float, ...]
) -> tuple[float, float, float]:
    """``(x [m], y [m], yaw [rad])`` of the trunk (pose ``trunk_xyzrpy`` in the support frame) in
    the start frame, where the support sole lies at ``world_support``."""
    wx, wy, _, wyaw = world_support
    tx, ty, _, _, _, tyaw = trunk_xyzrpy
    c, s = math.cos(wyaw), math.sin(wyaw)
    return (wx + c * tx - s * ty, wy + s * tx + c * ty, wrap_angle(wyaw + tyaw))


def start_to_support(world_support: Footstep) -> np.ndarray:
    """(4, 4) pose of the support sole at ``world_support`` in the start frame."""
    x, y, z, yaw = world_support
    return pose_matrix(x, y, z, 0.0, 0.0, yaw)
