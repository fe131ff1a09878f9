"""Evaluation: the paper's trial protocol and its fast ladder, the trial runner, walks with a
report, and the push, rough-ground and combined-command benchmarks.

May import everything below it (``qwalk.envs`` and down); never Optuna, ``qwalk.optimize`` or the
CLI.

Modules: ``plausibility`` (slip, servo and flight figures of a run from its sensor rows),
``stance_parts`` (where in a stance the feet slide),
``lockstep`` (simulation as generators: one runner's physics, several in lockstep, their shared
plans), ``protocol_config`` (``ProtocolConfig``, the fast ladder's ``Shortcuts``, the field's
``SpeedCap``), ``runner`` (``TrialRunner``, the simulation of protocol runs),
``protocol`` (the trial protocol, :func:`evaluate`, the skating rule), ``robust`` (the protocol
on K perturbed models, :func:`evaluate_robust`), ``walk`` (one walk with a report,
:func:`run_walk`), ``video`` (its video: size, camera, overlay), ``check`` (``qwalk
robot-check``: what a robot is made of, and whether it stands and walks, :func:`check_robot`),
``search`` (what the stabilizer benchmarks share), ``push`` (push recovery), ``rough_ground``
(walking over a bumpy height field), ``omni`` (seeded combined-command sequences), ``tuning`` (the
PID gain search; the stabilizer search's space, figures and constraints).
"""

from __future__ import annotations

from qwalk.evaluation.check import RobotCheck, check_robot, standing_picture
from qwalk.evaluation.omni import (
    OmniLimits,
    OmniReport,
    command_sequence,
    measured_limits,
    omni_benchmark,
    walk_sequence,
)
from qwalk.evaluation.plausibility import Plausibility, plausibility
from qwalk.evaluation.protocol import (
    DIRECTIONS,
    PROTOCOL_VERSION,
    PROTOCOLS,
    EvaluationResult,
    ProtocolConfig,
    RunRecord,
    SpeedCap,
    evaluate,
    scalarize,
    versioned_config,
)
from qwalk.evaluation.protocol_config import REASON_KINDS, reason_kind
from qwalk.evaluation.push import (
    PUSH_COMMAND,
    PUSH_DIRECTIONS,
    PUSH_DURATION,
    push_benchmark,
    push_curve_table,
    push_survived,
    push_table,
)
from qwalk.evaluation.robust import (
    ROBUST_OBJECTIVES,
    DirectionStats,
    RobustResult,
    evaluate_perturbed,
    evaluate_robust,
)
from qwalk.evaluation.rough_ground import (
    FIELD_EXTENT,
    FIELD_RESOLUTION,
    FLAT_START,
    grass_heightfield,
    make_heightfield_model,
    rough_ground_benchmark,
    rough_ground_table,
)
from qwalk.evaluation.tuning import (
    AXIS_DIRECTIONS,
    GAIN_GRIDS,
    STABILIZER_SPACE,
    StabilizerFigures,
    score_stabilizer,
    tune_pid,
)
from qwalk.evaluation.walk import WalkReport, run_walk

__all__ = [
    "AXIS_DIRECTIONS",
    "DIRECTIONS",
    "FIELD_EXTENT",
    "FIELD_RESOLUTION",
    "FLAT_START",
    "GAIN_GRIDS",
    "PROTOCOLS",
    "PROTOCOL_VERSION",
    "PUSH_COMMAND",
    "PUSH_DIRECTIONS",
    "PUSH_DURATION",
    "REASON_KINDS",
    "ROBUST_OBJECTIVES",
    "STABILIZER_SPACE",
    "DirectionStats",
    "EvaluationResult",
    "OmniLimits",
    "OmniReport",
    "Plausibility",
    "ProtocolConfig",
    "RobotCheck",
    "RobustResult",
    "RunRecord",
    "SpeedCap",
    "StabilizerFigures",
    "WalkReport",
    "check_robot",
    "command_sequence",
    "evaluate",
    "evaluate_perturbed",
    "evaluate_robust",
    "grass_heightfield",
    "make_heightfield_model",
    "measured_limits",
    "omni_benchmark",
    "plausibility",
    "push_benchmark",
    "push_curve_table",
    "push_survived",
    "push_table",
    "reason_kind",
    "rough_ground_benchmark",
    "rough_ground_table",
    "run_walk",
    "scalarize",
    "score_stabilizer",
    "standing_picture",
    "tune_pid",
    "versioned_config",
    "walk_sequence",
]
