"""The trajectories of one half step: trunk and flying-foot pose splines in its support frame.

A half step holds (IDLE), settles (PAUSED), returns to standing (STOP_MOVEMENT) or steps (the other
states, built from :func:`~qwalk.gait.knots.step_knots`); times run from its start.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from qwalk.gait.footsteps import footstep, step_orders
from qwalk.gait.knots import StepPlan, join, put_down_time, standing, step_knots
from qwalk.gait.output import WalkOutput, WalkPlan, WalkState
from qwalk.gait.params import WalkParams
from qwalk.gait.splines import PoseSpline, State6

__all__ = ["SETTLE_HALF_STEPS", "HalfStep", "plan_poses"]

SETTLE_HALF_STEPS = 0.5
"""How long a pause takes to settle (:meth:`HalfStep.settle`), in half steps: half of one, about
0.13 s on Wolfgang, so that the robot stands still well within the shortest pause."""
TRUNK_COAST = 0.25
"""How far the trunk coasts as a pause settles, as a fraction of ``v·T`` (its velocity at the end
of the step times the settle time). On Wolfgang, a pause requested by hand in the steady walk,
then the restart's first 1.5 s: 0 (the trunk stops dead, the hold of before) rolls the trunk to
0.13 rad at 1.44 rad/s; 0.5 (a constant deceleration) leaves it so far forward that the restart
tips it 0.21 rad off its goal pitch (the steady walk: 0.17); 0.25 rolls it 0.11 rad at 1.14
rad/s, 0.16 rad off its pitch, and walks 0.58 m in the 3 s after the pause (0 walks 0.55)."""


@dataclass(frozen=True, kw_only=True, slots=True)
class HalfStep:
    """The trajectories of one half step.

    Attributes:
        trunk: the trunk's pose spline, support frame.
        foot: the flying sole's pose spline, support frame.
        ds_end: end of the double support [s]; infinite when both feet stay down.
        plan: what a stepping half step was built from (None for the others).
    """

    trunk: PoseSpline
    foot: PoseSpline
    ds_end: float
    plan: StepPlan | None = None

    @classmethod
    def hold(cls, trunk: tuple[float, ...], foot: tuple[float, ...]) -> HalfStep:
        """Constant trajectories at the given poses, both feet down (IDLE)."""
        return cls(
            trunk=PoseSpline.from_knots([[(0.0, v)] for v in trunk]),
            foot=PoseSpline.from_knots([[(0.0, v)] for v in foot]),
            ds_end=math.inf,
        )

    @classmethod
    def settle(cls, p: WalkParams, trunk_state: State6, foot_state: State6) -> HalfStep:
        """Both feet down for a pause (PAUSED): the trunk comes to rest and the other foot is
        set flat on the support plane, C2-continuously from the states a half step ended with,
        within :data:`SETTLE_HALF_STEPS` half steps; then the pose holds.

        A phase reset ends a step on early contact, with the landing foot still above the
        plan's ground (after a push up to 4 cm on Wolfgang): holding that pose would stand on
        legs of unequal length for the whole pause. Each axis of the trunk comes to rest at
        ``x + TRUNK_COAST·v·T`` (``T`` the settle time).
        """
        settle = SETTLE_HALF_STEPS * 0.5 / p.freq
        trunk = [[(0.0, *s), (settle, s[0] + TRUNK_COAST * s[1] * settle)] for s in trunk_state]
        flat = (True, True, False, False, False, True)  # x, y, yaw stay; z, roll, pitch go to 0
        foot = [
            [(0.0, *s), (settle, s[0] if keep else 0.0)]
            for s, keep in zip(foot_state, flat, strict=True)
        ]
        return cls(
            trunk=PoseSpline.from_knots(trunk),
            foot=PoseSpline.from_knots(foot),
            ds_end=math.inf,
        )

    @classmethod
    def stop_movement(
        cls, p: WalkParams, trunk_state: State6, foot_state: State6, left_support: bool
    ) -> HalfStep:
        """Both feet down; the foot (if displaced) and the trunk go to standing, reached at H."""
        half = 0.5 / p.freq
        trunk, foot = standing(p, 1.0 if left_support else -1.0)
        return cls(
            trunk=PoseSpline.from_knots(
                [[(0.0, *s), (half, v)] for s, v in zip(trunk_state, trunk, strict=True)]
            ),
            foot=PoseSpline.from_knots(
                [[(0.0, *s), (half, v)] for s, v in zip(foot_state, foot, strict=True)]
            ),
            ds_end=math.inf,
        )

    @classmethod
    def step(cls, plan: StepPlan, cmd: tuple[float, float, float]) -> HalfStep:
        """The trajectories of a stepping half step towards the footstep of the command."""
        p, state = plan.params, plan.state
        in_place = state is WalkState.START_MOVEMENT or state is WalkState.STOP_STEP
        step = (0.0, 0.0, 0.0) if in_place else step_orders(p, cmd)
        foot, trunk = step_knots(plan, footstep(p, step, plan.left_support, plan.foot_reach))
        ds = p.double_support_ratio * 0.5 / p.freq
        return cls(
            trunk=PoseSpline.from_knots(trunk),
            foot=PoseSpline.from_knots(foot),
            ds_end=math.inf if state is WalkState.START_MOVEMENT else ds,
            plan=plan,
        )

    def replanned(self, t: float, cmd: tuple[float, float, float]) -> HalfStep | None:
        """This stepping half step built again towards the footstep of ``cmd`` and joined to
        the current trajectories at time ``t`` [s] (their position, velocity and acceleration).

        None (nothing to replan) before the end of the double support, from the put-down time on,
        or when the half step is not a stepping one.
        """
        plan = self.plan
        if plan is None or t < self.ds_end:
            return None
        p = plan.params
        if t >= put_down_time(p, self.ds_end):
            return None
        step = step_orders(p, cmd)
        foot, trunk = step_knots(plan, footstep(p, step, plan.left_support, plan.foot_reach))
        return HalfStep(
            trunk=join(trunk, t, self.trunk.state(t)),
            foot=join(foot, t, self.foot.state(t)),
            ds_end=self.ds_end,
            plan=plan,
        )

    def output(self, state: WalkState, phase: float, t: float, left_support: bool) -> WalkOutput:
        """The output at walk ``phase`` and trajectory time ``t`` [s]."""
        trunk = self.trunk.pose(t)
        foot = self.foot.pose(t)
        return WalkOutput(
            state=state,
            phase=phase,
            half_step_time=t,
            left_support=left_support,
            double_support=t < self.ds_end,
            trunk_xyzrpy=trunk,
            flying_xyzrpy=foot,
        )


def plan_poses(
    segments: list[tuple[int, HalfStep]], times: np.ndarray, left_support: np.ndarray
) -> WalkPlan:
    """The poses of ticks at trajectory ``times`` [s], evaluated in bulk per half step.

    ``segments`` lists each half step with its first tick, in tick order.
    """
    n = len(times)
    trunk, foot = np.empty((n, 6)), np.empty((n, 6))
    bounds = [start for start, _ in segments[1:]] + [n]
    for (start, half_step), end in zip(segments, bounds, strict=True):
        trunk[start:end] = half_step.trunk(times[start:end])
        foot[start:end] = half_step.foot(times[start:end])
    return WalkPlan(trunk_xyzrpy=trunk, flying_xyzrpy=foot, left_support=left_support)
