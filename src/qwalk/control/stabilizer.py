"""Closed-loop stabilization of the walk: fused-angle PID, phase reset and rest, stability stop.

The open-loop engine (:mod:`qwalk.gait.engine`) knows nothing of the robot's state. The
:class:`Stabilizer` closes the loop once per control tick, between the engine and the IK (reference
§4, ``walk_stabilizer.cpp`` and ``walk_node.cpp`` of the Bit-Bots):

- **PID on fused angles.** Two PID controllers, pitch and roll, act on the error
  ``e = goal − measured`` between the fused angles (Allgeuer & Behnke) of the engine's trunk goal
  (``support_to_trunk``) and of the IMU. Mode ``"orientation"`` (the paper-era code) adds the
  outputs to the goal's fused pitch and roll; mode ``"translation"`` (the later reference) shifts
  the trunk in the support frame by ``(x, y) = (u_pitch, −u_roll)`` [m].
- **Phase reset.** The step ends early (:meth:`qwalk.gait.engine.WalkEngine.end_step`) when the
flying
  foot makes ground contact past a minimum phase. Contact is read from the foot-pressure sum of the
  flying foot, the summed joint effort of the flying leg, or the filtered lateral IMU acceleration;
  each source has its own switch, threshold and minimum phase.
- **Phase rest.** On whenever a reset source is: a step then does not end by time but waits for
  contact (:meth:`qwalk.gait.engine.WalkEngine.set_phase_rest`), at most ``max_rest`` seconds.
- **Footstep adaptation.** The trunk's tip (fused-angle error and gyro rate) moves the next
  footstep like a capture point: :meth:`Stabilizer.adapt_command` adds a clipped offset to the
  command, which the engine reads at the next half-step boundary; when the offset changes in
  mid-swing, the step under way is replanned (:meth:`qwalk.gait.engine.WalkEngine.replan_step`);
  while the trunk tips, the flying foot is turned level (:meth:`Stabilizer.flying_target`) so
  that it lands flat (:class:`FootstepConfig`). The reference has no such part.
- **Servo feed-forward.** The sagittal leg joints' targets are sent ahead by the position
  servos' own lag (:class:`FeedForwardConfig`), so that a swing leg stepping out after a push
  reaches its footstep.
- **Stability stop.** Too much roll, pitch or angular velocity requests a pause
  (:meth:`qwalk.gait.engine.WalkEngine.request_pause`): the walk stands in double support at the end
  of the step for ``pause_duration`` and then walks on. qwalk's PAUSED holds the pose (the
  reference replays the start of the previous half step, see reference §1).

Differences from the reference, all deliberate:

- Translation mode moves the trunk by ``y = −u_roll`` (the reference: ``+u_roll``), so that
  positive gains act the same way on both axes: the trunk moves against the side the robot
  tips to (positive fused roll tips the robot to −y, positive fused pitch to +x). The
  reference's roll gains are 0, where the sign does not matter.
- The stability stop compares the pitch with the engine's current trunk goal pitch (the reference
  recomputes it from the step parameters: the same value up to the knot interpolation).
- Phase reset does not fire in START_MOVEMENT and STOP_MOVEMENT (both feet are on the ground
  there, so any contact signal fires at once).
- Phase rest ends after ``max_rest`` seconds even without contact, so that a foot that never
  finds the ground cannot freeze the walk (the reference waits forever).
- The hooks act on the next tick: the method sees the output of this tick's engine update.

The configuration is :class:`StabilizerConfig`; its defaults were tuned on Wolfgang in simulation
(``qwalk.evaluation.push.tune_pid`` and ``qwalk.evaluation.push.push_benchmark``); every default
states its reason.
"""

from __future__ import annotations

import dataclasses
import math
import numbers
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal, NamedTuple

import mujoco
import numpy as np
import yaml

from qwalk.errors import ParameterError
from qwalk.gait.engine import WalkState
from qwalk.yamlio import read_mapping, write_mapping

if TYPE_CHECKING:
    from collections.abc import Mapping, Sequence

    from qwalk.gait.engine import WalkEngine, WalkOutput
    from qwalk.gait.params import WalkParams
    from qwalk.robots.robot import Robot

__all__ = [
    "PID",
    "FeedForwardConfig",
    "FootstepConfig",
    "FusedAngles",
    "ImuResetSource",
    "PIDConfig",
    "PIDGains",
    "PhaseResetConfig",
    "ResetSource",
    "StabilityStopConfig",
    "Stabilizer",
    "StabilizerConfig",
    "fused_from_matrix",
    "fused_from_quat",
    "quat_from_fused",
    "stabilizer_config",
]

PIDMode = Literal["orientation", "translation"]
PID_MODES: tuple[str, ...] = ("orientation", "translation")
_FLYING_STATES = (WalkState.START_STEP, WalkState.WALKING, WalkState.KICK, WalkState.STOP_STEP)
"""States with a flying foot, in which a phase reset may end the step."""
_HOLD_STATES = (WalkState.IDLE, WalkState.PAUSED)
"""States in which the PID is off and the pose is held: feedback on a robot standing in double
support rocks it (in MuJoCo the pitch loop oscillates at about 2 Hz there)."""
_LEGS_PER_FOOT = 4
"""Pressure cells per foot in ``observation["foot_pressure"]`` (left foot first)."""


# --- fused angles ------------------------------------------------------------------------------


class FusedAngles(NamedTuple):
    """Fused angles of a rotation (Allgeuer & Behnke, "Fused Angles: A Representation of Body
    Orientation for Balance", IROS 2015).

    Attributes:
        yaw: fused yaw ψ [rad] in (−π, π], the heading of the tilt-free part.
        pitch: fused pitch θ [rad] in [−π/2, π/2]; positive tips the body's z axis towards +x.
        roll: fused roll φ [rad] in [−π/2, π/2]; positive tips the body's z axis towards −y.
        hemi: +1 if the body's z axis points up (tilt ≤ π/2), else −1.
    """

    yaw: float
    pitch: float
    roll: float
    hemi: int


def _asin(value: float) -> float:
    return math.asin(max(-1.0, min(1.0, value)))


def fused_from_quat(quat: np.ndarray | tuple[float, ...]) -> FusedAngles:
    """Fused angles of the unit quaternion ``quat = (w, x, y, z)`` (MuJoCo order, body to world).

    ``θ = asin(2(wy − xz))``, ``φ = asin(2(wx + yz))``, ``ψ = 2·atan2(z, w)`` wrapped to
    (−π, π], ``hemi = sign(w² + z² − ½)`` (the sign of the world-z component of the body z axis).
    """
    w, x, y, z = (float(c) for c in quat)
    norm = math.sqrt(w * w + x * x + y * y + z * z)
    if norm == 0.0:
        raise ParameterError("fused angles of a zero quaternion")
    w, x, y, z = w / norm, x / norm, y / norm, z / norm
    yaw = math.remainder(2.0 * math.atan2(z, w), 2.0 * math.pi)
    hemi = 1 if w * w + z * z >= 0.5 else -1
    return FusedAngles(yaw, _asin(2.0 * (w * y - x * z)), _asin(2.0 * (w * x + y * z)), hemi)


def fused_from_matrix(rotation: np.ndarray) -> FusedAngles:
    """Fused angles of a (3, 3) rotation matrix (body to world): ``θ = asin(−R₂₀)``,
    ``φ = asin(R₂₁)``, yaw and hemisphere via the quaternion."""
    return fused_from_quat(_quat_from_matrix(np.asarray(rotation, dtype=float)))


def quat_from_fused(angles: FusedAngles | tuple[float, float, float, int]) -> np.ndarray:
    """(4,) unit quaternion (w, x, y, z) of fused angles ``(yaw, pitch, roll, hemi)``.

    The rotation is the yaw ψ about world z after a tilt by α about the horizontal axis
    ``(cos γ, sin γ, 0)`` with ``sin α = √(sin²θ + sin²φ)`` (α > π/2 when ``hemi < 0``) and
    ``γ = atan2(sin θ, sin φ)``. Pitch and roll whose sines square to more than 1 are scaled down
    onto the boundary of the valid region.
    """
    yaw, pitch, roll, hemi = angles
    s_pitch, s_roll = math.sin(pitch), math.sin(roll)
    crit = s_pitch * s_pitch + s_roll * s_roll
    if crit > 1.0:
        scale = 1.0 / math.sqrt(crit)
        s_pitch, s_roll, crit = s_pitch * scale, s_roll * scale, 1.0
    alpha = math.asin(math.sqrt(crit))
    if hemi < 0:
        alpha = math.pi - alpha
    gamma = math.atan2(s_pitch, s_roll)
    ch, sh = math.cos(0.5 * alpha), math.sin(0.5 * alpha)
    cy, sy = math.cos(0.5 * yaw), math.sin(0.5 * yaw)
    cg, sg = math.cos(gamma), math.sin(gamma)
    # q_yaw ⊗ q_tilt with q_yaw = (cy, 0, 0, sy), q_tilt = (ch, cg·sh, sg·sh, 0).
    return np.array((cy * ch, sh * (cy * cg - sy * sg), sh * (cy * sg + sy * cg), sy * ch))


def _quat_from_matrix(r: np.ndarray) -> np.ndarray:
    """(4,) unit quaternion (w, x, y, z) of a (3, 3) rotation matrix (Shepperd's method)."""
    trace = r[0, 0] + r[1, 1] + r[2, 2]
    if trace > 0.0:
        s = 2.0 * math.sqrt(1.0 + trace)
        q = (0.25 * s, (r[2, 1] - r[1, 2]) / s, (r[0, 2] - r[2, 0]) / s, (r[1, 0] - r[0, 1]) / s)
    elif r[0, 0] > r[1, 1] and r[0, 0] > r[2, 2]:
        s = 2.0 * math.sqrt(1.0 + r[0, 0] - r[1, 1] - r[2, 2])
        q = ((r[2, 1] - r[1, 2]) / s, 0.25 * s, (r[0, 1] + r[1, 0]) / s, (r[0, 2] + r[2, 0]) / s)
    elif r[1, 1] > r[2, 2]:
        s = 2.0 * math.sqrt(1.0 + r[1, 1] - r[0, 0] - r[2, 2])
        q = ((r[0, 2] - r[2, 0]) / s, (r[0, 1] + r[1, 0]) / s, 0.25 * s, (r[1, 2] + r[2, 1]) / s)
    else:
        s = 2.0 * math.sqrt(1.0 + r[2, 2] - r[0, 0] - r[1, 1])
        q = ((r[1, 0] - r[0, 1]) / s, (r[0, 2] + r[2, 0]) / s, (r[1, 2] + r[2, 1]) / s, 0.25 * s)
    quat = np.array(q)
    return quat / np.linalg.norm(quat)


def _matrix_from_quat(quat: np.ndarray) -> np.ndarray:
    """(3, 3) rotation matrix of a unit quaternion (w, x, y, z)."""
    w, x, y, z = quat
    return np.array(
        (
            (1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)),
            (2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)),
            (2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)),
        )
    )


# --- configuration -----------------------------------------------------------------------------


class _FieldError(ParameterError):
    """A field of a stabilizer config is invalid; ``key`` is its (dotted) name."""

    def __init__(self, key: str, reason: str) -> None:
        super().__init__(f"stabilizer config '{key}': {reason}")
        self.key, self.reason = key, reason


def _number(obj: object, name: str, *, lo: float = -math.inf, hi: float = math.inf) -> None:
    """Check (and coerce to float) the numeric field ``name`` of the dataclass ``obj``."""
    value = getattr(obj, name)
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise _FieldError(name, f"must be a number, got {type(value).__name__} {value!r}")
    value = float(value)
    if not lo <= value <= hi:  # also catches NaN
        raise _FieldError(name, f"= {value:g} is outside [{lo:g}, {hi:g}]")
    object.__setattr__(obj, name, value)


def _flag(obj: object, name: str) -> None:
    value = getattr(obj, name)
    if not isinstance(value, bool):
        raise _FieldError(name, f"must be true or false, got {type(value).__name__} {value!r}")


def _nested(obj: object, name: str, cls: type) -> None:
    value = getattr(obj, name)
    if not isinstance(value, cls):
        raise _FieldError(name, f"must be a {cls.__name__}, got {type(value).__name__}")


@dataclass(frozen=True, kw_only=True)
class PIDGains:
    """Gains of one PID controller (``control_toolbox::Pid`` semantics).

    ``u = p·e + clamp(I, ±i_clamp) + d·ė``, ``I = ∫ i·e dt``, then ``u`` is clamped to
    ``±limit``. Units: ``u`` is rad (orientation mode) or m (translation mode), ``e`` is rad.

    Attributes:
        p: proportional gain [u/rad].
        i: integral gain [u/(rad·s)].
        d: derivative gain [u·s/rad].
        i_clamp: bound of the integral term [u] (0: no integral action).
        limit: bound of the output [u]; default 0.04 (m in translation mode: well inside the
            reach of the IK).
        antiwindup: clamp the integral state itself to ``±i_clamp`` and stop integrating while
            the output saturates; without it the state keeps integrating and only its
            contribution is clamped, so it takes as long to unwind as it took to wind up.
    """

    p: float = 0.0
    i: float = 0.0
    d: float = 0.0
    i_clamp: float = 0.0
    limit: float = 0.04
    antiwindup: bool = True

    def __post_init__(self) -> None:
        for name in ("p", "i", "d"):
            _number(self, name)
        _number(self, "i_clamp", lo=0.0)
        _number(self, "limit", lo=0.0)
        _flag(self, "antiwindup")


@dataclass(frozen=True, kw_only=True)
class PIDConfig:
    """The two fused-angle PID controllers.

    Attributes:
        active: apply the PID correction at all.
        mode: ``"translation"`` (default; the current reference and the Bit-Bots maintainers'
            choice, "works pretty well"; on Wolfgang in MuJoCo its best gains survived
            larger pushes from the front than the best orientation gains, 2.7-3.1 against
            2.0 N·s in the ``tune_pid`` grid) or ``"orientation"`` (the paper era).
        pitch: gains of the pitch controller. Default P 0.1 m/rad, D 0.01 m·s/rad, I 0, limit
            0.034 m: the ``tune_pid`` grid on Wolfgang (seeds 100-102, apart from the
            benchmark's) put P 0.2 on top by 5 % but P 0.1 is as good from the back and keeps
            twice the margin to the instability of D ≥ 0.02, where the walk rocks itself over
            with no push at all. (The reference's P 0.0035 / D 0.004 move the trunk by
            millimetres only.) No I term: a push is over before an integral could build up,
            and the goal pitch differs from the measured one by a steady 0.05 rad that an
            integral would chase. The limit (the search of :class:`FootstepConfig`; before it
            0.04 for both controllers): pushed from behind, the PID moves the trunk back over
            the support foot, which asks the already saturated ankle for more torque.
        roll: gains of the roll controller. Default P 0.1 m/rad, D 0.017 m·s/rad, limit
            0.038 m (the search; before it D 0.02, limit 0.04, the best of the roll grid:
            2.95 N·s from the side, against 1.6 without the PID). A higher P without more D
            makes things worse (P 0.2, D 0.01: 1.0 N·s). With a strong feed-forward a lower
            limit helped from behind (3.59 against 3.30 N·s at 0.02, seeds 100-119: the
            lateral correction disturbs the fast steps after the push) but cost from the side
            (1.78 against 2.32 N·s). The reference's gains are 0.
    """

    active: bool = True
    mode: str = "translation"
    pitch: PIDGains = field(default_factory=lambda: PIDGains(p=0.1, d=0.01, limit=0.034))
    roll: PIDGains = field(default_factory=lambda: PIDGains(p=0.1, d=0.017, limit=0.038))

    def __post_init__(self) -> None:
        _flag(self, "active")
        if self.mode not in PID_MODES:
            raise _FieldError("mode", f"must be one of {', '.join(PID_MODES)}, got {self.mode!r}")
        _nested(self, "pitch", PIDGains)
        _nested(self, "roll", PIDGains)


@dataclass(frozen=True, kw_only=True)
class ResetSource:
    """One contact signal of the phase reset.

    Attributes:
        active: use this source.
        threshold: contact when the signal exceeds it (effort, pressure) or falls below it (IMU).
        min_phase: the reset may fire only after this fraction of the half step [0, 1].
    """

    active: bool = False
    threshold: float = 0.0
    min_phase: float = 0.5

    def __post_init__(self) -> None:
        _flag(self, "active")
        _number(self, "threshold", lo=0.0)
        _number(self, "min_phase", lo=0.0, hi=1.0)


@dataclass(frozen=True, kw_only=True)
class ImuResetSource(ResetSource):
    """The IMU source: contact when ``|EMA(acc_y)| < threshold`` [m/s²] (the lateral
    acceleration of the trunk passes zero when the weight moves to the landing foot).

    Attributes:
        tau: time constant of the exponential moving average [s], ``α = 1 − exp(−dt/τ)``.
    """

    tau: float = 0.1

    def __post_init__(self) -> None:
        super().__post_init__()
        _number(self, "tau", lo=1e-6)


@dataclass(frozen=True, kw_only=True)
class PhaseResetConfig:
    """Phase reset (early step end on contact) and phase rest (the step waits for contact).

    Phase rest is on automatically whenever a source is (see :attr:`phase_rest`).

    Attributes:
        pressure: sum of the flying foot's four pressure cells [N]. Default on, 10 N (a sixth of
            Wolfgang's weight; the lifted foot reads 0 N, a landing foot 40-70 N within one tick)
            after 60 % of the half step (the foot lifts off at about 27 %; at the end of the
            half step a foot on flat grass already reads over 40 N).
        effort: sum of |actuator force| of the flying leg's joints [N·m], computed from the last
            action and the observed joint positions and velocities. Default off at 30 N·m
            (reference sim): in MuJoCo the swing-leg effort (7-23 N·m) shows no clear landing.
        imu: filtered lateral acceleration [m/s²]. Default off, 1.4 m/s², τ 0.1 s, after 90 %
            (reference sim): with the pressure cells there is no need for it.
        max_rest: longest time a step may wait for contact under phase rest [s] (0: forever,
            as the reference). Default 0.05 s (6 ticks at 125 Hz): longer waits survived no
            larger pushes, and where the pressure cells miss a contact (MuJoCo's touch sensors
            only see contacts inside their corner sites, so on a height field most of the load
            goes unseen) each step would otherwise stand still for the whole wait.
    """

    pressure: ResetSource = field(
        default_factory=lambda: ResetSource(active=True, threshold=10.0, min_phase=0.6)
    )
    effort: ResetSource = field(
        default_factory=lambda: ResetSource(active=False, threshold=30.0, min_phase=0.6)
    )
    imu: ImuResetSource = field(
        default_factory=lambda: ImuResetSource(active=False, threshold=1.4, min_phase=0.9, tau=0.1)
    )
    max_rest: float = 0.05

    def __post_init__(self) -> None:
        _nested(self, "pressure", ResetSource)
        _nested(self, "effort", ResetSource)
        _nested(self, "imu", ImuResetSource)
        _number(self, "max_rest", lo=0.0)

    @property
    def phase_rest(self) -> bool:
        """Phase rest is on whenever any reset source is (reference ``setPhaseRest``)."""
        return self.pressure.active or self.effort.active or self.imu.active


@dataclass(frozen=True, kw_only=True)
class StabilityStopConfig:
    """Pause the walk in double support when the trunk tips or turns too fast.

    **Use it without the feed-forward and the mid-step replan.** With both on (the
    defaults), the walk's restart from a pause after a 2 N·s push from behind tips Wolfgang
    again within 0.1 s (roll rate 2.6 rad/s, pitch 0.2 rad off its goal), the stop pauses once
    more, and the walk may not get going again within seconds; with
    ``feedforward.active: false`` and ``footstep.replan: false`` it restarts cleanly. The
    cause is not found yet.

    Attributes:
        active: default off, as in every shipped configuration of the reference. On Wolfgang
            in MuJoCo (with the default PID and phase reset, 5 trials) it raises the survived
            push from the front from 2.2 to 2.9 N·s but lowers it from the back from 2.2 to
            2.0 N·s: a robot pushed forward needs to keep stepping, and standing still in
            double support does not catch it.
        roll_limit: |roll| of the IMU (RPY) [rad]; default 0.4 (reference).
        pitch_limit: |pitch − goal pitch| [rad]; default 0.19 (reference).
        roll_rate_limit: |ω_x| of the gyro [rad/s]; default 5.7 (reference; a normal Wolfgang
            walk reaches 1.2).
        pitch_rate_limit: |ω_y| of the gyro [rad/s]; default 1.3 (reference; a normal walk
            reaches 0.5, 0.53 with the default feed-forward).
        pause_duration: how long the pause lasts [s]; set into the engine's ``WalkParams`` when
            a pause is requested. Default 1.0: enough for the trunk to settle after a push
            (about 0.5 s in simulation) without standing for the reference's 3 s.
    """

    active: bool = False
    roll_limit: float = 0.4
    pitch_limit: float = 0.19
    roll_rate_limit: float = 5.7
    pitch_rate_limit: float = 1.3
    pause_duration: float = 1.0

    def __post_init__(self) -> None:
        _flag(self, "active")
        for name in ("roll_limit", "pitch_limit", "roll_rate_limit", "pitch_rate_limit"):
            _number(self, name, lo=0.0)
        _number(self, "pause_duration", lo=0.0, hi=60.0)


@dataclass(frozen=True, kw_only=True)
class FootstepConfig:
    """Footstep adaptation: step towards where the trunk tips (a capture-point style rule).

    The PID only moves the trunk over the support foot; a robot pushed hard enough has to put
    its next foot elsewhere. Every tick the stabilizer measures how the trunk tips from the IMU
    alone, as a fused-angle error against the engine's goal and the gyro rate,

        ``tip_x = θ_measured − θ_goal``, ``ṫip_x = ω_y``  (forward, +x),
        ``tip_y = φ_goal − φ_measured``, ``ṫip_y = −ω_x``  (to the left, +y),

    and turns each axis into a step offset [m] like the capture point ``ξ = x + ẋ/ω₀`` of an
    inverted pendulum (for a trunk pivoting about the support foot, ``x ≈ h·tip``,
    ``ẋ ≈ h·ṫip``):

        ``s = angle_gain·tip + rate_gain·ṫip``, ``offset = clip(s − clip(s, ±deadband), ±max)``.

    The deadband keeps the normal walk's own sway (and the steady few hundredths of a radian
    between goal and measured pitch) out of the steps. The offset is added to the command as a
    velocity, ``Δvx = offset_x / (H·x_speed_multiplier)`` and
    ``Δvy = offset_y / (2·H·y_speed_multiplier)`` with the half-step time ``H``, so the engine
    places the next footstep by that much further at its next half-step boundary (it reads the
    command only there; a lateral step is taken only by the foot on the side it goes to, see
    :class:`~qwalk.gait.engine.WalkEngine`). Nothing is added outside the stepping states (IDLE,
    PAUSED, START_MOVEMENT, STOP_MOVEMENT).

    **Mid-step replan.** So far a push in mid-swing would be answered by the next step only,
    a quarter second late. With ``replan`` on, whenever the offset has moved by more than
    ``replan_threshold`` (on either axis) from the one the step under way was planned with,
    before ``replan_max_phase`` of a WALKING half step, the stabilizer calls
    :meth:`~qwalk.gait.engine.WalkEngine.replan_step` with the adapted command: the flying foot
    (and the trunk's plan) bends smoothly towards the new footstep and lands there at the
    step's usual end.

    **Landing level.** A robot pushed from behind tips forward on the toes of its support foot;
    the IK places the flying foot relative to the trunk, so it swings tipped by as much, toe
    first, touches down early (the phase reset then cuts the step short) and on its toe. While a
    foot flies, its target orientation is therefore turned back by ``level_gain·tip`` beyond a
    deadband, about the support frame (``R ← (Ry(tip_x)·Rx(−tip_y))ᵀ·R``): with gain 1 it lands
    flat on level ground. The deadband is one-sided in pitch: the normal walk tips back by up
    to 0.07 rad (a steady offset from the goal pitch) but never forward, so a forward tip is
    levelled from the first radian and a backward one only beyond 0.1 rad. Its position is left
    alone: turning it about the support foot's toe or edge as well, or placing it in the support
    frame measured from the joint encoders, survived less in every direction (the walk's own
    lateral sway already moves the measured frame by 5 cm).

    **Tuning.** The first defaults came from small grids of
    :func:`qwalk.evaluation.push.push_benchmark`
    on Wolfgang at 0.2 m/s on seeds 100-107, apart from the benchmark's 0-19 (their figures are
    in the attributes below, as front / back / side). The push landscape is rough: neighbouring
    gains differ by up to 0.5 N·s, and a change in the third decimal can turn one of 20 trials
    over. The one-sided level deadband, the feed-forward (:class:`FeedForwardConfig`) and the
    PID's own output limits then made the gap from behind closable (figures in
    :class:`StabilizerConfig`). ``angle_gain_x``, ``rate_gain_x``, ``angle_gain_y``,
    ``level_gain_y``, ``level_deadband_backward``, the two PID limits, the roll D and the
    feed-forward gain were then searched together with Optuna's TPE, twice. The first search
    (82 configs on seeds 100-119) left the feed-forward free and chose 0.9, which rocks the
    walk (see :class:`FeedForwardConfig`); on the benchmark that config reached 3.30 N·s from
    behind. The second (74 configs) bounded the gain to 0.7, dropped every config whose walk
    rocks at over 0.8 rad/s, and scored each by the trials of seeds 100-139 that survive the
    target of 1.5× the open loop in each direction, and of seeds 100-119 that survive 1.1×
    it. The defaults are the round centre of its best configs, with the lateral gains of
    before (see ``angle_gain_y``). Before the benchmark ran they were checked to reach the
    target in every trial of seeds 100-159, in every direction, and to walk at the commanded
    speed.

    Attributes:
        active: adapt the footsteps at all. Default on.
        angle_gain_x: forward step per rad of forward tip [m/rad]. Default 0.25 (the search;
            before it 0.3): 0.5 survived about as much from behind but less from the front and
            the side; 0.8 walks itself over without a push (a step that feeds the tip back).
        rate_gain_x: forward step per rad/s of forward tip rate [m·s/rad]. Default 0.035 (the
            search; before it 0.02, which with the other defaults fails the target from behind
            in 6 of 60 trials of seeds 100-159): the gyro sees a push at once, the tip angle
            only a quarter step later, too late for the step being planned.
        deadband_x: forward and backward offsets below this are dropped [m]. Default 0.02: the
            normal walk's tip (−0.07 to −0.02 rad, a steady offset from the goal pitch) and
            pitch rate (±0.45 rad/s) stay inside it. Without it (0) the walk's own backward
            tip shortens every step: commanded 0.2 m/s, it walks 0.18 instead of 0.22 m/s.
        max_x: bound of the forward offset [m]. Default 0.1 (about twice the step at 0.2 m/s,
            well inside the IK's reach); 0.14 survived no larger pushes.
        angle_gain_y: lateral step per rad of sideways tip [m/rad]. Default 0.2: the second
            search preferred 0.38 (with ``level_gain_y`` 0.7), but that steps sideways on every
            step of the normal walk, whose roll error reaches ±0.1 rad, and slows it from 0.22
            to 0.19 m/s; 0.2 keeps the speed and still reaches the target in every trial of
            seeds 100-159. With the step offset alone (no rate, no levelling) 0.3 survived 2.8
            against 2.1 N·s from the side (seeds 100-103).
        rate_gain_y: lateral step per rad/s of sideways tip rate [m·s/rad]. Default 0: the gait
            itself rolls the trunk at up to ±1.5 rad/s, as fast as a push does, and 0.02
            survived less from the side.
        deadband_y: lateral offsets below this are dropped [m]. Default 0.02 (the normal
            walk's roll error of ±0.1 rad gives at most 0.03 m, mostly inside it).
        max_y: bound of the lateral offset [m]. Default 0.08 (half the foot distance).
        level_gain_x: fraction of the forward or backward tip by which the flying foot is
            levelled [0, 1]. Default 1: from behind 2.9 against 2.4 N·s with 0.5 and 2.3
            without (seeds 100-103); 1.3 (over-levelling for the ankle's lag) survived less.
        level_gain_y: the same for the sideways tip [0, 1]. Default 0.3 (see
            ``angle_gain_y``; before it 0.5, and levelling the roll fully survived less from
            the side).
        level_deadband_forward: forward tips below this are not levelled [rad]. Default 0:
            the walk never tips forward by itself. From behind, 3.23 against 2.88 N·s with the
            0.1 of before (seeds 100-119), front and side no worse.
        level_deadband_backward: backward tips below this are not levelled [rad]. Default
            0.13 (the search; before it 0.1): the normal walk tips back by up to 0.07 rad and
            is left as it is; 0 survived less from the front (2.46 against 2.88 N·s) and the
            side (seeds 100-119).
        level_deadband_y: sideways tips below this are not levelled [rad]. Default 0.1 (the
            normal walk's roll error stays within ±0.1 rad).
        replan: move the footstep of the step under way when the offset changes
            (:meth:`~qwalk.gait.engine.WalkEngine.replan_step`). Default on: 2.88 / 2.88 / 2.16
            against 2.25 / 2.81 / 1.88 N·s without. Keeping the trunk's plan and moving only
            the foot survived less from behind (2.81 / 2.74 / 1.97).
        replan_max_phase: no replan after this fraction of the half step [0, 1]. Default 0.7:
            later the foot has too little time to go anywhere (0.85 survived the same as 0.7),
            and 0.5 misses what the push shows after mid-swing (2.53 / 2.95 / 1.78).
        replan_threshold: the change of the offset on either axis that replans [m]. Default
            0.01, half the deadband: 0.005 survived less from the side (1.78), 0.02 and 0.04
            less from the front and the side (2.81 / 2.88 / 1.97 and 2.53 / 2.95 / 1.88).
    """

    active: bool = True
    angle_gain_x: float = 0.25
    rate_gain_x: float = 0.035
    deadband_x: float = 0.02
    max_x: float = 0.1
    angle_gain_y: float = 0.2
    rate_gain_y: float = 0.0
    deadband_y: float = 0.02
    max_y: float = 0.08
    level_gain_x: float = 1.0
    level_gain_y: float = 0.3
    level_deadband_forward: float = 0.0
    level_deadband_backward: float = 0.13
    level_deadband_y: float = 0.1
    replan: bool = True
    replan_max_phase: float = 0.7
    replan_threshold: float = 0.01

    def __post_init__(self) -> None:
        _flag(self, "active")
        _flag(self, "replan")
        _number(self, "replan_max_phase", lo=0.0, hi=1.0)
        _number(self, "replan_threshold", lo=0.0)
        for name in ("angle_gain_x", "rate_gain_x", "angle_gain_y", "rate_gain_y"):
            _number(self, name)
        for name in ("deadband_x", "max_x", "deadband_y", "max_y"):
            _number(self, name, lo=0.0)
        _number(self, "level_deadband_forward", lo=0.0)
        _number(self, "level_deadband_backward", lo=0.0)
        _number(self, "level_deadband_y", lo=0.0)
        _number(self, "level_gain_x", lo=0.0, hi=1.0)
        _number(self, "level_gain_y", lo=0.0, hi=1.0)


@dataclass(frozen=True, kw_only=True)
class FeedForwardConfig:
    """Velocity feed-forward of the leg servos' lag, on the sagittal joints.

    A position servo of gain ``kp`` whose motor brakes with a damping ``b`` (MuJoCo's joint
    damping, the motor's back-EMF) follows a target moving at ``q̇`` a steady ``τ·q̇`` behind,
    ``τ = b/kp``: on Wolfgang 38 ms, 0.15 rad at the 4 rad/s of a swing hip stepping out after a
    push, so the flying foot lands centimetres short of the footstep the stabilizer chose. Each
    tick the target is therefore sent ahead by ``gain·τ·Δq/dt``, ``Δq`` the change of the IK's
    target since the last tick; ``τ`` is read per joint from the robot's model. Only the joints
    whose axis is the trunk's y axis in the model's zero pose (hip pitch, knee, ankle pitch: the
    sagittal plane, where the steps after a push from the front or behind are made) get it.

    Attributes:
        active: apply the feed-forward. Default on: it makes the sagittal leg joints follow
            their targets closer in the normal walk as well (the mean tracking error falls by
            18 %), and from behind (seeds 100-119) gain 0.5 survived 3.51 against 3.36 N·s on
            average and no less from the front and the side.
        gain: fraction of the lag sent ahead [0, 2]. Default 0.25 (the second search of
            :class:`FootstepConfig`). The first search, free to choose, went to 0.9, which
            reached 3.30 N·s from behind but doubles the normal walk's pitch rate (1.19 against
            0.50 rad/s): the trunk rocks, and the stability stop's rate limit would fire as the
            walk starts. At 0.25 the walk rocks at 0.53 rad/s. On all leg joints (the roll
            joints too) gain 0.5 survived less from the side (1.59 against 2.53 N·s, seeds
            100-119): the walk's lateral sway is made by the hip and ankle roll servos
            lagging, and leading them changes it.
    """

    active: bool = True
    gain: float = 0.25

    def __post_init__(self) -> None:
        _flag(self, "active")
        _number(self, "gain", lo=0.0, hi=2.0)


_SECTIONS: dict[type, dict[str, type]] = {}
"""Per config class: the names of its nested config fields and their classes."""


@dataclass(frozen=True, kw_only=True)
class StabilizerConfig:
    """Everything the :class:`Stabilizer` does, each part with its own switch.

    YAML (every key optional, missing keys keep their defaults)::

        pid:
          active: true
          mode: translation          # or orientation
          pitch: {p: 0.1, i: 0.0, d: 0.01, i_clamp: 0.0, limit: 0.034, antiwindup: true}
          roll: {p: 0.1, i: 0.0, d: 0.017, i_clamp: 0.0, limit: 0.038, antiwindup: true}
        phase_reset:
          pressure: {active: true, threshold: 10.0, min_phase: 0.6}
          effort: {active: false, threshold: 30.0, min_phase: 0.6}
          imu: {active: false, threshold: 1.4, min_phase: 0.9, tau: 0.1}
          max_rest: 0.05
        stability_stop:
          active: false
          roll_limit: 0.4
          pitch_limit: 0.19
          roll_rate_limit: 5.7
          pitch_rate_limit: 1.3
          pause_duration: 1.0
        footstep:
          active: true
          angle_gain_x: 0.25
          rate_gain_x: 0.035
          deadband_x: 0.02
          max_x: 0.1
          angle_gain_y: 0.2
          rate_gain_y: 0.0
          deadband_y: 0.02
          max_y: 0.08
          level_gain_x: 1.0
          level_gain_y: 0.3
          level_deadband_forward: 0.0
          level_deadband_backward: 0.13
          level_deadband_y: 0.1
          replan: true
          replan_max_phase: 0.7
          replan_threshold: 0.01
        feedforward:
          active: true
          gain: 0.25

    With these defaults Wolfgang at 0.2 m/s survives 2.95 / 3.38 / 2.39 N·s from the front /
    back / side in :func:`qwalk.evaluation.push.push_benchmark` (seeds 0-19; open loop 1.31 / 2.25 /
    1.44), walking 0.218 m/s (open loop 0.210). The steps there, on the tuning seeds 100-119
    (back / side / front, before the searches): the earlier defaults 2.88 / 2.16 / 2.88 N·s;
    the one-sided level deadband 3.23 / 2.46 / 2.88; with the feed-forward at gain 0.5 3.23 /
    2.53 / 3.09; both PID limits 0.02 3.59 / 1.78 / 2.88, and the roll D 0.03 winning back the
    side, 3.43 / 2.16 / 2.88.
    """

    pid: PIDConfig = field(default_factory=PIDConfig)
    phase_reset: PhaseResetConfig = field(default_factory=PhaseResetConfig)
    stability_stop: StabilityStopConfig = field(default_factory=StabilityStopConfig)
    footstep: FootstepConfig = field(default_factory=FootstepConfig)
    feedforward: FeedForwardConfig = field(default_factory=FeedForwardConfig)

    def __post_init__(self) -> None:
        _nested(self, "pid", PIDConfig)
        _nested(self, "phase_reset", PhaseResetConfig)
        _nested(self, "stability_stop", StabilityStopConfig)
        _nested(self, "footstep", FootstepConfig)
        _nested(self, "feedforward", FeedForwardConfig)

    @property
    def phase_rest(self) -> bool:
        """Whether phase rest is on (any phase-reset source is)."""
        return self.phase_reset.phase_rest

    @classmethod
    def off(cls) -> StabilizerConfig:
        """Every part switched off (the stabilizer then changes nothing)."""
        return cls.from_dict(
            {
                "pid": {"active": False},
                "phase_reset": {
                    "pressure": {"active": False},
                    "effort": {"active": False},
                    "imu": {"active": False},
                },
                "stability_stop": {"active": False},
                "footstep": {"active": False},
                "feedforward": {"active": False},
            }
        )

    @classmethod
    def from_dict(cls, values: Mapping[str, Any]) -> StabilizerConfig:
        """A config from a nested mapping; missing keys keep their defaults.

        Raises:
            ParameterError: an unknown key (the message names it and lists the valid ones), a
                value of the wrong type or out of range (the message names the dotted key).
        """
        return _build(cls, values, "")

    def to_dict(self) -> dict[str, Any]:
        """The config as a nested mapping (what :meth:`to_yaml` writes)."""
        return dataclasses.asdict(self)

    def replace(self, changes: Mapping[str, Any]) -> StabilizerConfig:
        """A copy with dotted keys changed, e.g. ``{"pid.pitch.p": 0.2, "pid.active": False}``.

        Raises:
            ParameterError: as :meth:`from_dict`.
        """
        values = self.to_dict()
        for dotted, value in changes.items():
            node = values
            *parents, leaf = dotted.split(".")
            for depth, part in enumerate(parents):
                child = node.get(part) if isinstance(node, dict) else None
                if not isinstance(child, dict):
                    raise ParameterError(
                        f"stabilizer config '{'.'.join(parents[: depth + 1])}' is not a section"
                    )
                node = child
            if leaf not in node:
                valid = ", ".join(node)
                raise ParameterError(f"unknown stabilizer config key '{dotted}' (valid: {valid})")
            node[leaf] = value
        return StabilizerConfig.from_dict(values)

    @classmethod
    def from_yaml(cls, path: str | Path) -> StabilizerConfig:
        """A config from a YAML file (an empty file gives the defaults).

        Raises:
            ParameterError: the file is missing or not valid YAML (the message names the file),
                or a key or value is invalid (see :meth:`from_dict`).
        """
        values = read_mapping(path, "stabilizer config file")
        try:
            return cls.from_dict(values)
        except ParameterError as error:
            raise ParameterError(f"{path}: {error}") from None

    def to_yaml(self, path: str | Path) -> Path:
        """Write the whole config as nested YAML; returns the path."""
        return write_mapping(path, self.to_dict())


def stabilizer_config(
    path: str | Path | None = None, sets: Sequence[str] = ()
) -> StabilizerConfig | None:
    """The config of the CLI flags ``--stabilizer PATH`` and ``--stabilizer-set KEY=VALUE``.

    None when neither is given (the walk stays open loop); otherwise the file (or the defaults)
    with each ``KEY=VALUE`` applied, the key dotted (``pid.pitch.p=0.2``) and the value read as
    YAML (``true``, ``0.2``, ``orientation``).

    Raises:
        ParameterError: a bad file, key or value, or a ``KEY=VALUE`` without ``=``.
    """
    if path is None and not sets:
        return None
    config = StabilizerConfig() if path is None else StabilizerConfig.from_yaml(path)
    changes: dict[str, Any] = {}
    for item in sets:
        key, sep, text = item.partition("=")
        if not sep or not key.strip():
            raise ParameterError(f"stabilizer setting must be KEY=VALUE, got {item!r}")
        try:
            changes[key.strip()] = yaml.safe_load(text)
        except yaml.YAMLError:
            raise ParameterError(f"stabilizer setting {item!r}: the value is not valid") from None
    return config.replace(changes) if changes else config


_SECTIONS.update(
    {
        StabilizerConfig: {
            "pid": PIDConfig,
            "phase_reset": PhaseResetConfig,
            "stability_stop": StabilityStopConfig,
            "footstep": FootstepConfig,
            "feedforward": FeedForwardConfig,
        },
        PIDConfig: {"pitch": PIDGains, "roll": PIDGains},
        PhaseResetConfig: {
            "pressure": ResetSource,
            "effort": ResetSource,
            "imu": ImuResetSource,
        },
    }
)


def _build(cls: type, values: object, prefix: str) -> Any:
    """Construct the config class ``cls`` from a mapping, naming bad keys by their dotted path."""
    where = prefix.rstrip(".") or "the top level"
    if not isinstance(values, dict):
        raise ParameterError(
            f"stabilizer config {where!r} must be a mapping, got {type(values).__name__}"
            if prefix
            else f"stabilizer config must be a mapping, got {type(values).__name__}"
        )
    names = [f.name for f in dataclasses.fields(cls)]
    for key in values:
        if key not in names:
            raise ParameterError(
                f"unknown stabilizer config key '{prefix}{key}' (valid: {', '.join(names)})"
            )
    sections = _SECTIONS.get(cls, {})
    kwargs = {
        key: _build(sections[key], value, f"{prefix}{key}.") if key in sections else value
        for key, value in values.items()
    }
    try:
        return cls(**kwargs)
    except _FieldError as error:
        raise _FieldError(f"{prefix}{error.key}", error.reason) from None


# --- PID ---------------------------------------------------------------------------------------


class PID:
    """One PID controller with an integral clamp and optional anti-windup.

    Args:
        gains: the :class:`PIDGains` (the output bound included).
    """

    def __init__(self, gains: PIDGains) -> None:
        self.gains = gains
        self.reset()

    def reset(self) -> None:
        """Clear the integral and the previous error (the next derivative is 0)."""
        self.integral = 0.0
        """The integral state ``∫ i·e dt`` [u]."""
        self._last_error: float | None = None

    def update(self, error: float, dt: float) -> float:
        """The output for ``error`` after ``dt`` [s] since the last update."""
        g = self.gains
        derivative = 0.0 if self._last_error is None or dt <= 0 else (error - self._last_error) / dt
        self._last_error = error
        before = self.integral
        self.integral += g.i * error * dt
        if g.antiwindup:
            self.integral = max(-g.i_clamp, min(g.i_clamp, self.integral))
        i_term = max(-g.i_clamp, min(g.i_clamp, self.integral))
        raw = g.p * error + i_term + g.d * derivative
        output = max(-g.limit, min(g.limit, raw))
        if g.antiwindup and output != raw and (raw - output) * (self.integral - before) > 0:
            # Saturated and the integral would drive further into saturation: freeze it.
            self.integral = before
        return output


# --- stabilizer --------------------------------------------------------------------------------


SAGITTAL_COSINE = 0.9
"""A leg joint is sagittal when its axis is within 25° of the trunk's y axis (|cos| above this)
in the model's zero pose."""


def _sagittal_servo_lags(robot: Robot, model: mujoco.MjModel) -> tuple[np.ndarray, np.ndarray]:
    """Actuator indices of the sagittal leg joints driven by position servos, and each servo's
    lag ``τ = damping / kp`` [s] (see :class:`FeedForwardConfig`)."""
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    trunk = data.xmat[model.body(robot.trunk_body).id].reshape(3, 3)
    index, lag = [], []
    for side in ("left", "right"):
        for name in robot.leg_joints[side]:
            joint = model.joint(name).id
            actuator = robot.actuator_joints.index(name)
            kp = float(model.actuator_gainprm[actuator, 0])
            servo = model.actuator_biasprm[actuator, 1] == -kp and kp > 0.0
            axis = trunk.T @ data.xaxis[joint]
            if servo and abs(axis[1]) > SAGITTAL_COSINE:
                index.append(actuator)
                lag.append(float(model.dof_damping[model.jnt_dofadr[joint]]) / kp)
    return np.array(index, dtype=int), np.array(lag)


def _adapt(signal: float, deadband: float | tuple[float, float], limit: float) -> float:
    """``signal`` less its part inside the deadband, clipped to ``±limit``.

    ``deadband`` is its half width, or ``(below, above)`` for one that reaches ``below`` under 0
    and ``above`` over it.
    """
    below, above = deadband if isinstance(deadband, tuple) else (deadband, deadband)
    value = signal - max(-below, min(above, signal))
    return max(-limit, min(limit, value))


class Stabilizer:
    """The closed loop between engine and IK: call :meth:`update` once per tick.

    Args:
        config: what to do (:class:`StabilizerConfig`).
        robot: the robot; its leg joints, actuator order and actuator gains (for the effort
            source) are read once.

    Attributes:
        last_error: (pitch, roll) fused-angle error ``goal − measured`` of the last tick [rad].
        last_correction: (pitch, roll) PID outputs of the last tick [m or rad].
        step_offset: (x, y) footstep offset of the last tick [m], in the support frame
            (:class:`FootstepConfig`); :meth:`adapt_command` adds it to the next command.
        resets: number of phase resets fired since :meth:`reset`.
        replans: number of mid-step footstep replans since :meth:`reset`
            (:attr:`FootstepConfig.replan`).
        pauses: number of ticks since :meth:`reset` on which a pause was requested.
    """

    def __init__(self, config: StabilizerConfig, robot: Robot) -> None:
        if not isinstance(config, StabilizerConfig):
            raise ParameterError(f"config must be a StabilizerConfig, got {type(config).__name__}")
        self.config = config
        self.robot = robot
        self.pitch_pid = PID(config.pid.pitch)
        self.roll_pid = PID(config.pid.roll)
        actuators = robot.actuator_joints
        self._leg_index = {
            side: np.array([actuators.index(name) for name in robot.leg_joints[side]])
            for side in ("left", "right")
        }
        self._actuator_model: tuple[np.ndarray, ...] | None = None
        model = (
            robot.make_model()
            if config.phase_reset.effort.active or config.feedforward.active
            else None
        )
        self._lag_index, self._lag = (
            _sagittal_servo_lags(robot, model)
            if config.feedforward.active
            else (np.zeros(0, dtype=int), np.zeros(0))
        )
        if config.phase_reset.effort.active:
            force_range = np.where(
                model.actuator_forcelimited[:, None].astype(bool),
                model.actuator_forcerange,
                np.array((-np.inf, np.inf)),
            )
            self._actuator_model = (
                model.actuator_gainprm[:, 0].copy(),
                model.actuator_biasprm[:, :3].copy(),
                force_range,
            )
        self.reset()

    def reset(self) -> None:
        """Back to the start: PIDs and the IMU filter cleared, counters zeroed."""
        self.pitch_pid.reset()
        self.roll_pid.reset()
        self._acc_y_filtered: float | None = None
        self._last_state: WalkState | None = None
        self._last_phase: float | None = None
        self._rest_time = 0.0
        self.last_error = (0.0, 0.0)
        self.last_correction = (0.0, 0.0)
        self.step_offset = (0.0, 0.0)
        self._planned_offset = (0.0, 0.0)
        self._last_time = 0.0
        self._level = (0.0, 0.0)
        self._last_target: np.ndarray | None = None
        self.resets = 0
        self.replans = 0
        self.pauses = 0

    def update(
        self,
        engine: WalkEngine,
        output: WalkOutput,
        observation: Mapping[str, np.ndarray],
        dt: float,
        action: np.ndarray | None = None,
    ) -> np.ndarray:
        """One tick: drive the engine hooks and return the corrected ``support_to_trunk``.

        Args:
            engine: the engine that produced ``output``; its phase rest is set, and it may get an
                :meth:`~qwalk.gait.engine.WalkEngine.end_step` or a
                :meth:`~qwalk.gait.engine.WalkEngine.request_pause` (effective from the next
                update).
            output: this tick's engine output.
            observation: the ``QuinticWalk-v0`` observation (``imu_quat``, ``gyro``,
                ``accelerometer``, ``joint_pos``, ``joint_vel``, ``foot_pressure``).
            dt: the control period [s].
            action: the joint targets sent on the previous tick (for the effort source).

        Returns:
            (4, 4) pose of the trunk in the support-sole frame, corrected by the PID.
        """
        cfg = self.config
        state = output.state
        if state not in _HOLD_STATES and self._last_state in (None, *_HOLD_STATES):
            # The walk starts (the reference resets the PID when a walk starts from standing)
            # or resumes after a pause.
            self.pitch_pid.reset()
            self.roll_pid.reset()
        if state != self._last_state or output.half_step_time < self._last_time:
            # A new half step: the engine planned it with the command of this tick, whose
            # footstep offset is the one of the last tick.
            self._planned_offset = self.step_offset
        self._last_state = state
        self._last_time = output.half_step_time
        engine.set_phase_rest(cfg.phase_rest)
        self._filter_imu(observation, dt)
        self._phase_reset(engine, output, observation, dt, action)
        measured = fused_from_quat(observation["imu_quat"])
        self._stability_stop(engine, output, observation)
        support_to_trunk = output.support_to_trunk
        goal = fused_from_matrix(support_to_trunk[:3, :3])
        self._footstep(state, goal, measured, observation)
        self._replan(engine, output, observation)
        if not cfg.pid.active or state in _HOLD_STATES:
            self.last_error = self.last_correction = (0.0, 0.0)
            return support_to_trunk
        error_pitch = goal.pitch - measured.pitch
        error_roll = goal.roll - measured.roll
        u_pitch = self.pitch_pid.update(error_pitch, dt)
        u_roll = self.roll_pid.update(error_roll, dt)
        self.last_error = (error_pitch, error_roll)
        self.last_correction = (u_pitch, u_roll)
        corrected = support_to_trunk.copy()
        if cfg.pid.mode == "translation":
            corrected[0, 3] += u_pitch
            corrected[1, 3] -= u_roll
        else:
            target = FusedAngles(goal.yaw, goal.pitch + u_pitch, goal.roll + u_roll, goal.hemi)
            corrected[:3, :3] = _matrix_from_quat(quat_from_fused(target))
        return corrected

    def adapt_command(
        self, cmd: tuple[float, float, float], params: WalkParams
    ) -> tuple[float, float, float]:
        """The command ``(vx, vy, wz)`` with the footstep offset of the last :meth:`update` added
        (see :class:`FootstepConfig`); ``cmd`` itself when footstep adaptation is off.

        Args:
            cmd: the commanded ``(vx [m/s], vy [m/s], wz [rad/s])``.
            params: the engine's walk parameters (half-step time and speed multipliers).
        """
        if not self.config.footstep.active:
            return cmd
        offset_x, offset_y = self.step_offset
        if offset_x == 0.0 and offset_y == 0.0:
            return cmd
        half = 0.5 / params.freq
        vx, vy, wz = cmd
        return (
            vx + offset_x / (half * params.x_speed_multiplier),
            vy + offset_y / (2.0 * half * params.y_speed_multiplier),
            wz,
        )

    def flying_target(self, output: WalkOutput) -> np.ndarray:
        """(4, 4) pose of the flying sole in the support frame, its orientation turned back by
        the support foot's tip so that it lands level (see :class:`FootstepConfig`)."""
        level_x, level_y = self._level
        if output.double_support or (level_x == 0.0 and level_y == 0.0):
            return output.support_to_flying
        cx, sx = math.cos(level_x), math.sin(level_x)
        cy, sy = math.cos(level_y), math.sin(level_y)
        # Tip of the support frame in the world: Ry(tip_x)·Rx(−tip_y); the foot gets its inverse.
        tip = np.array(((cx, 0.0, sx), (0.0, 1.0, 0.0), (-sx, 0.0, cx))) @ np.array(
            ((1.0, 0.0, 0.0), (0.0, cy, sy), (0.0, -sy, cy))
        )
        target = output.support_to_flying.copy()
        target[:3, :3] = tip.T @ target[:3, :3]
        return target

    def feed_forward(self, action: np.ndarray, dt: float) -> np.ndarray:
        """The joint targets ``action`` (actuator order) sent ahead by the servos' lag on the
        sagittal leg joints (:class:`FeedForwardConfig`); ``action`` itself when that is off
        or on the first tick."""
        previous, self._last_target = self._last_target, action
        if not self.config.feedforward.active or previous is None:
            return action
        index = self._lag_index
        sent = action.copy()
        sent[index] += (
            self.config.feedforward.gain * self._lag * (action[index] - previous[index]) / dt
        )
        return sent

    # -- parts -------------------------------------------------------------------------------

    def _footstep(
        self,
        state: WalkState,
        goal: FusedAngles,
        measured: FusedAngles,
        observation: Mapping[str, np.ndarray],
    ) -> None:
        """Set :attr:`step_offset` from the trunk's tip (see :class:`FootstepConfig`)."""
        cfg = self.config.footstep
        if not cfg.active or state not in _FLYING_STATES:
            self.step_offset = (0.0, 0.0)
            self._level = (0.0, 0.0)
            return
        gyro = observation["gyro"]
        tip_x, rate_x = measured.pitch - goal.pitch, float(gyro[1])
        tip_y, rate_y = goal.roll - measured.roll, -float(gyro[0])
        self._level = (
            cfg.level_gain_x
            * _adapt(tip_x, (cfg.level_deadband_backward, cfg.level_deadband_forward), math.inf),
            cfg.level_gain_y * _adapt(tip_y, cfg.level_deadband_y, math.inf),
        )
        self.step_offset = (
            _adapt(cfg.angle_gain_x * tip_x + cfg.rate_gain_x * rate_x, cfg.deadband_x, cfg.max_x),
            _adapt(cfg.angle_gain_y * tip_y + cfg.rate_gain_y * rate_y, cfg.deadband_y, cfg.max_y),
        )

    def _replan(
        self, engine: WalkEngine, output: WalkOutput, observation: Mapping[str, np.ndarray]
    ) -> None:
        """Move the current footstep (:meth:`~qwalk.gait.engine.WalkEngine.replan_step`) when the
        offset has changed by more than the threshold since the step was planned."""
        cfg = self.config.footstep
        if (
            not (cfg.active and cfg.replan)
            or output.state is not WalkState.WALKING
            or output.double_support
            or output.step_fraction > cfg.replan_max_phase
        ):
            return
        (x, y), (planned_x, planned_y) = self.step_offset, self._planned_offset
        if max(abs(x - planned_x), abs(y - planned_y)) <= cfg.replan_threshold:
            return
        vx, vy, wz = (float(c) for c in observation["command"])
        if engine.replan_step(self.adapt_command((vx, vy, wz), engine.params)):
            self._planned_offset = self.step_offset
            self.replans += 1

    def _filter_imu(self, observation: Mapping[str, np.ndarray], dt: float) -> None:
        acc_y = float(observation["accelerometer"][1])
        if self._acc_y_filtered is None:
            self._acc_y_filtered = acc_y
            return
        alpha = 1.0 - math.exp(-dt / self.config.phase_reset.imu.tau)
        self._acc_y_filtered += alpha * (acc_y - self._acc_y_filtered)

    def _contact(
        self,
        output: WalkOutput,
        observation: Mapping[str, np.ndarray],
        action: np.ndarray | None,
    ) -> bool:
        """Whether an active source sees the flying foot on the ground past its min phase."""
        sources = self.config.phase_reset
        fraction = output.step_fraction
        flying = "right" if output.left_support else "left"
        pressure = sources.pressure
        if pressure.active and fraction > pressure.min_phase:
            cells = np.asarray(observation["foot_pressure"])
            start = _LEGS_PER_FOOT if flying == "right" else 0
            if float(cells[start : start + _LEGS_PER_FOOT].sum()) > pressure.threshold:
                return True
        effort = sources.effort
        if (
            effort.active
            and fraction > effort.min_phase
            and action is not None
            and self._leg_effort(flying, observation, action) > effort.threshold
        ):
            return True
        imu = sources.imu
        return (
            imu.active
            and fraction > imu.min_phase
            and self._acc_y_filtered is not None
            and abs(self._acc_y_filtered) < imu.threshold
        )

    def _leg_effort(
        self, side: str, observation: Mapping[str, np.ndarray], action: np.ndarray
    ) -> float:
        """Σ |actuator force| of the leg ``side`` [N·m]: MuJoCo's position servo
        ``gain·ctrl + b₀ + b₁·q + b₂·q̇``, clamped to the force range."""
        assert self._actuator_model is not None
        gain, bias, force_range = self._actuator_model
        index = self._leg_index[side]
        q = np.asarray(observation["joint_pos"])[index]
        qdot = np.asarray(observation["joint_vel"])[index]
        force = (
            gain[index] * np.asarray(action)[index]
            + bias[index, 0]
            + bias[index, 1] * q
            + bias[index, 2] * qdot
        )
        force = np.clip(force, force_range[index, 0], force_range[index, 1])
        return float(np.abs(force).sum())

    def _phase_reset(
        self,
        engine: WalkEngine,
        output: WalkOutput,
        observation: Mapping[str, np.ndarray],
        dt: float,
        action: np.ndarray | None,
    ) -> None:
        resting = (
            output.state is WalkState.WALKING
            and self._last_phase is not None
            and output.phase == self._last_phase
        )
        self._last_phase = output.phase
        self._rest_time = self._rest_time + dt if resting else 0.0
        if output.state not in _FLYING_STATES or output.double_support:
            return
        max_rest = self.config.phase_reset.max_rest
        timed_out = resting and max_rest > 0.0 and self._rest_time >= max_rest
        if timed_out or self._contact(output, observation, action):
            engine.end_step()
            self.resets += 1
            self._rest_time = 0.0
            self._last_phase = None

    def _stability_stop(
        self, engine: WalkEngine, output: WalkOutput, observation: Mapping[str, np.ndarray]
    ) -> None:
        stop = self.config.stability_stop
        if not stop.active or output.state not in (WalkState.WALKING, WalkState.PAUSED):
            return
        w, x, y, z = (float(c) for c in observation["imu_quat"])
        roll = math.atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))
        pitch = _asin(2.0 * (w * y - z * x))
        gyro = observation["gyro"]
        unstable = (
            abs(roll) > stop.roll_limit
            or abs(pitch - output.trunk_xyzrpy[4]) > stop.pitch_limit
            or abs(float(gyro[0])) > stop.roll_rate_limit
            or abs(float(gyro[1])) > stop.pitch_rate_limit
        )
        if not unstable:
            return
        if engine.params.pause_duration != stop.pause_duration:
            engine.params = engine.params.replace(pause_duration=stop.pause_duration)
        engine.request_pause()
        self.pauses += 1
