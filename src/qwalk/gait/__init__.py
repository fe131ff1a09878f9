"""The gait: walk parameters, quintic splines and the walk engine (state machine, footsteps, knots).

Numpy only: no MuJoCo, no Optuna. It imports nothing of qwalk but ``qwalk.errors``, ``qwalk.yamlio``
and ``qwalk.geometry``, so the engine can be used, tested and timed alone.

Modules, bottom-up: ``params`` (WalkParams), ``splines`` (QuinticSpline, PoseSpline), ``output``
(WalkState, WalkOutput, WalkPlan), ``footsteps`` (command to footstep, support change, odometry),
``knots`` (the knot tables of a stepping half step), ``halfstep`` (the trajectories of one half
step), ``transitions`` (the state machine's next state) and ``engine`` (WalkEngine).
"""

from __future__ import annotations

from qwalk.gait.engine import WalkEngine
from qwalk.gait.output import WalkOutput, WalkPlan, WalkState
from qwalk.gait.params import WalkParams
from qwalk.gait.splines import PoseSpline, QuinticSpline

__all__ = [
    "PoseSpline",
    "QuinticSpline",
    "WalkEngine",
    "WalkOutput",
    "WalkParams",
    "WalkPlan",
    "WalkState",
]
