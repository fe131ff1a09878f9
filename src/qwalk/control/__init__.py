"""Closed-loop control: PID, the stabilizer's parts and ``WalkController`` (engine + stabilizer + IK
as a policy that maps an observation to joint targets).

May import ``qwalk.gait``, ``qwalk.kinematics`` and ``qwalk.robots``; never the env or above.

Modules: ``fused`` (fused angles), ``pid`` (the PID controllers), one module per stabilizer part
with its config (``phase_reset``, ``stability_stop``, ``footstep``, ``feedforward``,
``velocity``), ``config``
(``StabilizerConfig``, one section per part), ``stabilizer`` (``Stabilizer``, which composes the
parts), ``controller`` (``WalkController``) and ``vector`` (``VectorWalkController``, one
controller per sub-env of a Gymnasium vector env).
"""

from __future__ import annotations

from qwalk.control.config import StabilizerConfig, stabilizer_config
from qwalk.control.controller import WalkController
from qwalk.control.feedforward import FeedForward, FeedForwardConfig
from qwalk.control.footstep import FootstepAdaptation, FootstepConfig
from qwalk.control.fused import FusedAngles, fused_from_matrix, fused_from_quat, quat_from_fused
from qwalk.control.phase_reset import ImuResetSource, PhaseReset, PhaseResetConfig, ResetSource
from qwalk.control.pid import PID, PIDConfig, PIDGains
from qwalk.control.stability_stop import StabilityStop, StabilityStopConfig
from qwalk.control.stabilizer import Stabilizer
from qwalk.control.vector import VectorWalkController
from qwalk.control.velocity import LegOdometry, VelocityConfig, VelocityCorrection

__all__ = [
    "PID",
    "FeedForward",
    "FeedForwardConfig",
    "FootstepAdaptation",
    "FootstepConfig",
    "FusedAngles",
    "ImuResetSource",
    "LegOdometry",
    "PIDConfig",
    "PIDGains",
    "PhaseReset",
    "PhaseResetConfig",
    "ResetSource",
    "StabilityStop",
    "StabilityStopConfig",
    "Stabilizer",
    "StabilizerConfig",
    "VectorWalkController",
    "VelocityConfig",
    "VelocityCorrection",
    "WalkController",
    "fused_from_matrix",
    "fused_from_quat",
    "quat_from_fused",
    "stabilizer_config",
]
