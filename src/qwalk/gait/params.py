"""Walk parameters: the engine parameters of the Bit-Bots quintic walk, by their bitbots names.

:class:`WalkParams` holds every engine parameter of ``bitbots_quintic_walk`` (same names, meanings
and validation bounds, so a parameter file moves between the two), the node-level parameters that
turn a velocity command into a footstep (step limits, speed multipliers, biases) and the pause
duration of the stability stop. The defaults are the paper-era Webots-optimised Wolfgang values
("Opt-2022"); parameters added after 2022 take the bitbots defaults.

A parameter file is a flat YAML mapping ``name: value``; missing names keep their defaults.
"""

from __future__ import annotations

import dataclasses
import numbers
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from qwalk.errors import ParameterError
from qwalk.yamlio import MappingFormat, to_mapping

__all__ = ["WalkParams"]

_FORMAT = MappingFormat(
    file="walk parameter file",
    unknown_key="unknown walk parameter '{key}' (valid: {valid})",
    not_mapping="walk parameters must be a mapping name -> value, got {type}",
)
"""The flat YAML file of :meth:`WalkParams.from_yaml` and its messages."""


def _param(default: float, lo: float, hi: float, doc: str, *, open_lo: bool = False) -> Any:
    """A float dataclass field with its bounds ``[lo, hi]`` (``(lo, hi]`` if ``open_lo``) and
    meaning in its metadata."""
    return field(default=default, metadata={"bounds": (lo, hi), "open_lo": open_lo, "doc": doc})


@dataclass(frozen=True, kw_only=True, slots=True)
class WalkParams:
    """Parameters of the walk engine (all floats, SI units; a "half step" lasts 1/(2·freq) s).

    Every field's meaning, unit and bounds are in ``dataclasses.fields(WalkParams)[i].metadata``
    (``"doc"``, ``"bounds"``); :meth:`bounds` collects the bounds. Construction validates: an
    int is accepted for a float, anything else that is not a real number (a bool, a string) or a
    value outside the bounds raises :class:`~qwalk.errors.ParameterError`.
    """

    # Engine (bitbots_quintic_walk `engine.*`); defaults: Opt-2022 Wolfgang.
    freq: float = _param(
        1.98138, 0.0, 5.0, "full walking cycle (two steps) frequency [Hz]", open_lo=True
    )
    double_support_ratio: float = _param(
        0.03192, 0.0, 1.0, "fraction of each half step with both feet on the ground [-]"
    )
    foot_distance: float = _param(0.15779, 0.0, 1.0, "lateral distance between the feet [m]")
    foot_rise: float = _param(
        0.06006, 0.0, 1.0, "height of the flying foot at its apex, in the support frame [m]"
    )
    trunk_height: float = _param(0.39593, 0.0, 1.0, "trunk origin above the support sole [m]")
    trunk_pitch: float = _param(0.13486, -1.57, 1.57, "trunk pitch when standing [rad]")
    trunk_pitch_p_coef_forward: float = _param(
        0.22241, -1.0, 1.0, "extra trunk pitch per metre of step length [rad/m]"
    )
    trunk_pitch_p_coef_turn: float = _param(
        0.16552, -1.0, 1.0, "extra trunk pitch per radian of step yaw (absolute) [rad/rad]"
    )
    trunk_phase: float = _param(
        -0.00477, -1.0, 1.0, "delay of the trunk apex after mid single support [half steps]"
    )
    trunk_swing: float = _param(
        0.26477, 0.0, 2.0, "lateral trunk swing as a ratio of the half foot distance [-]"
    )
    trunk_x_offset: float = _param(-0.01776, -0.2, 0.2, "forward trunk offset [m]")
    trunk_y_offset: float = _param(-0.00036, -0.2, 0.2, "leftward trunk offset [m]")
    trunk_z_movement: float = _param(
        0.01679, -0.2, 0.2, "trunk rise from mid double support to mid single support [m]"
    )
    trunk_pause: float = _param(
        0.0, 0.0, 1.0, "time the trunk rests at each lateral apex [half steps]"
    )
    trunk_x_offset_p_coef_forward: float = _param(
        0.0, 0.0, 1.0, "extra forward trunk offset per metre of step length [m/m]"
    )
    trunk_x_offset_p_coef_turn: float = _param(
        0.0, 0.0, 1.0, "extra forward trunk offset per radian of step yaw (absolute) [m/rad]"
    )
    first_step_swing_factor: float = _param(
        1.0, 0.0, 10.0, "trunk swing multiplier of the start movement and first step [-]"
    )
    first_step_trunk_phase: float = _param(
        -0.5, -1.0, 1.0, "trunk_phase of the start movement and first step [half steps]"
    )
    foot_apex_phase: float = _param(
        0.5, 0.0, 1.0, "time of the foot apex within single support [single supports]"
    )
    foot_z_pause: float = _param(0.0, 0.0, 1.0, "time the foot rests at its apex [single supports]")
    foot_put_down_z_offset: float = _param(
        0.0, 0.0, 1.0, "height of the foot at the put-down phase above its target [m]"
    )
    foot_put_down_phase: float = _param(
        1.0, 0.0, 1.0, "time the foot reaches its target [single supports]"
    )
    foot_overshoot_ratio: float = _param(
        0.0, 0.0, 1.0, "overshoot of the foot past its target, as a ratio of the step [-]"
    )
    foot_overshoot_phase: float = _param(
        1.0, 0.0, 1.0, "time of the largest overshoot [put-down phases]"
    )
    foot_apex_pitch: float = _param(0.0, -0.5, 0.5, "pitch of the flying foot at its apex [rad]")
    kick_length: float = _param(
        0.09, 0.0, 1.0, "how far the kicking foot goes past its step target [m]"
    )
    kick_vel: float = _param(0.2, 0.0, 10.0, "forward speed of the kicking foot at the kick [m/s]")
    kick_phase: float = _param(0.75, 0.0, 1.0, "time of the kick [single supports]")
    kick_put_down_phase: float = _param(
        0.8, 0.0, 1.0, "time the kicking foot is back above its target [single supports]"
    )
    kick_rise_factor: float = _param(1.5, 0.0, 10.0, "foot_rise multiplier of a kick step [-]")
    # Node (bitbots walk node): velocity command -> footstep.
    max_step_x: float = _param(1.0, 0.0, 10000.0, "limit of the forward step |step_x| [m]")
    max_step_y: float = _param(1.0, 0.0, 10000.0, "limit of the lateral step |step_y| [m]")
    max_step_xy: float = _param(
        1.0, 0.0, 10000.0, "limit of the step norm |(step_x, step_y)|, 0 for none [m]"
    )
    max_step_z: float = _param(
        1.0,
        0.0,
        10000.0,
        "limit of the vertical step [m]; kept for parameter files shared with bitbots: the "
        "(vx, vy, wz) command has no vertical part",
    )
    max_step_angular: float = _param(1.0, 0.0, 10000.0, "limit of the step yaw |step_yaw| [rad]")
    x_speed_multiplier: float = _param(1.0, 0.0, 10.0, "step_x per commanded vx·half step [-]")
    y_speed_multiplier: float = _param(1.0, 0.0, 10.0, "step_y per commanded 2·vy·half step [-]")
    yaw_speed_multiplier: float = _param(1.0, 0.0, 10.0, "step_yaw per commanded wz·half step [-]")
    x_bias: float = _param(0.0, -0.1, 0.1, "constant added to step_x [m]")
    y_bias: float = _param(0.0, -0.1, 0.1, "constant added to step_y [m]")
    yaw_bias: float = _param(0.0, -0.4, 0.4, "constant added to step_yaw [rad]")
    # Stability stop.
    pause_duration: float = _param(3.0, 0.0, 60.0, "how long a requested pause lasts [s]")

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            if isinstance(value, bool) or not isinstance(value, numbers.Real):
                raise ParameterError(
                    f"walk parameter '{f.name}' must be a number, "
                    f"got {type(value).__name__} {value!r}"
                )
            value = float(value)
            lo, hi = f.metadata["bounds"]
            open_lo = f.metadata["open_lo"]
            inside = (lo < value if open_lo else lo <= value) and value <= hi
            if not inside:  # also catches NaN, which compares False
                bracket = "(" if open_lo else "["
                raise ParameterError(
                    f"walk parameter '{f.name}' = {value:g} is outside its bounds "
                    f"{bracket}{lo:g}, {hi:g}]"
                )
            object.__setattr__(self, f.name, value)

    @staticmethod
    def bounds() -> dict[str, tuple[float, float]]:
        """Bounds ``name -> (lo, hi)`` of every parameter (``freq`` excludes its lower bound)."""
        return {f.name: f.metadata["bounds"] for f in dataclasses.fields(WalkParams)}

    @classmethod
    def from_dict(cls, values: dict[str, Any]) -> WalkParams:
        """Parameters from a mapping ``name -> value``; missing names keep their defaults.

        Raises:
            ParameterError: an unknown name (the message lists the valid ones), a value that is
                not a number or a value out of its bounds.
        """
        return _FORMAT.from_mapping(cls, values)

    def to_dict(self) -> dict[str, float]:
        """All parameters as ``name -> value``, in declaration order."""
        return to_mapping(self)

    def replace(self, **changes: float) -> WalkParams:
        """A copy with some parameters changed (validated like :meth:`from_dict`)."""
        return WalkParams.from_dict({**self.to_dict(), **changes})

    @classmethod
    def from_yaml(cls, path: str | Path) -> WalkParams:
        """Parameters from a flat YAML mapping ``name: value`` (an empty file gives the defaults).

        Raises:
            ParameterError: the file is missing or not valid YAML (the message names the file),
                or a name or value is invalid (see :meth:`from_dict`).
        """
        return _FORMAT.read(cls, path)

    def to_yaml(self, path: str | Path) -> Path:
        """Write all parameters as a flat YAML mapping, in declaration order; returns the path."""
        return _FORMAT.write(self, path)
