"""The stabilizer's configuration: one section per part, read from and written to YAML."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import yaml

from qwalk.control.checks import check_nested
from qwalk.control.feedforward import FeedForwardConfig
from qwalk.control.footstep import FootstepConfig
from qwalk.control.phase_reset import PhaseResetConfig
from qwalk.control.pid import PIDConfig
from qwalk.control.stability_stop import StabilityStopConfig
from qwalk.control.velocity import VelocityConfig
from qwalk.errors import ParameterError
from qwalk.yamlio import MappingFormat, read_mapping, to_mapping

if TYPE_CHECKING:
    from collections.abc import Mapping, Sequence

    from qwalk.robots import Robot

__all__ = ["StabilizerConfig", "stabilizer_config"]

_FORMAT = MappingFormat(
    file="stabilizer config file",
    unknown_key="unknown stabilizer config key '{key}' (valid: {valid})",
    not_mapping="stabilizer config must be a mapping, got {type}",
    section_not_mapping="stabilizer config {section!r} must be a mapping, got {type}",
    not_section="stabilizer config '{section}' is not a section",
    file_in_errors=True,
)
"""The nested YAML file of :meth:`StabilizerConfig.from_yaml` and its messages."""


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
          clearance_reach: 0.0
        feedforward:
          active: true
          gain: 0.25
        velocity:
          active: false
          turn_feedforward: true
          gain: 0.3
          max_x: 0.1
          max_y: 0.1
          max_yaw: 0.5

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
    velocity: VelocityConfig = field(default_factory=VelocityConfig)

    def __post_init__(self) -> None:
        check_nested(self, "pid", PIDConfig)
        check_nested(self, "phase_reset", PhaseResetConfig)
        check_nested(self, "stability_stop", StabilityStopConfig)
        check_nested(self, "footstep", FootstepConfig)
        check_nested(self, "feedforward", FeedForwardConfig)
        check_nested(self, "velocity", VelocityConfig)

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
                "velocity": {"active": False},
            }
        )

    @classmethod
    def from_dict(cls, values: Mapping[str, Any]) -> StabilizerConfig:
        """A config from a nested mapping; missing keys keep their defaults.

        Raises:
            ParameterError: an unknown key (the message names it and lists the valid ones), a
                value of the wrong type or out of range (the message names the dotted key).
        """
        return _FORMAT.from_mapping(cls, values)

    def to_dict(self) -> dict[str, Any]:
        """The config as a nested mapping (what :meth:`to_yaml` writes)."""
        return to_mapping(self)

    def replace(self, changes: Mapping[str, Any]) -> StabilizerConfig:
        """A copy with dotted keys changed, e.g. ``{"pid.pitch.p": 0.2, "pid.active": False}``.

        Raises:
            ParameterError: as :meth:`from_dict`.
        """
        return _FORMAT.replace(self, changes)

    def updated(self, values: Mapping[str, Any]) -> StabilizerConfig:
        """A copy with the keys of a nested mapping (the YAML format) changed; the rest stays.

        Raises:
            ParameterError: as :meth:`replace`.
        """
        return self.replace(_dotted(values))

    @classmethod
    def for_robot(cls, robot: Robot) -> StabilizerConfig:
        """The robot's stabilizer defaults: the ``stabilizer`` section of its ``robot.yaml``
        over the defaults of this class.

        Raises:
            ParameterError: a bad key or value in the section (the message names the robot).
        """
        try:
            return cls().updated(robot.stabilizer)
        except ParameterError as error:
            raise ParameterError(f"robot {robot.name!r} stabilizer defaults: {error}") from None

    @classmethod
    def from_yaml(cls, path: str | Path, base: StabilizerConfig | None = None) -> StabilizerConfig:
        """A config from a YAML file (an empty file gives the defaults): the keys the file has
        over ``base`` (default: the defaults of this class).

        Raises:
            ParameterError: the file is missing or not valid YAML (the message names the file),
                or a key or value is invalid (see :meth:`from_dict`).
        """
        if base is None:
            return _FORMAT.read(cls, path)
        values = read_mapping(path, _FORMAT.file)
        try:
            return base.updated(values)
        except ParameterError as error:
            raise ParameterError(f"{path}: {error}") from None

    def to_yaml(self, path: str | Path) -> Path:
        """Write the whole config as nested YAML; returns the path."""
        return _FORMAT.write(self, path)


def stabilizer_config(
    path: str | Path | None = None,
    sets: Sequence[str] = (),
    defaults: StabilizerConfig | None = None,
) -> StabilizerConfig | None:
    """The config of the CLI flags ``--stabilizer PATH`` and ``--stabilizer-set KEY=VALUE``.

    None when neither is given (the walk stays open loop); otherwise ``defaults`` (the robot's,
    :meth:`StabilizerConfig.for_robot`; None: the class defaults) with the keys of the file and
    then each ``KEY=VALUE`` applied, the key dotted (``pid.pitch.p=0.2``) and the value read as
    YAML (``true``, ``0.2``, ``orientation``).

    Raises:
        ParameterError: a bad file, key or value, or a ``KEY=VALUE`` without ``=``.
    """
    if path is None and not sets:
        return None
    config = defaults or StabilizerConfig()
    if path is not None:
        config = StabilizerConfig.from_yaml(path, base=config)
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


def _dotted(values: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """A nested mapping as dotted keys (``{"pid": {"roll": {"p": 0.1}}}`` -> ``pid.roll.p``)."""
    flat: dict[str, Any] = {}
    for key, value in values.items():
        if isinstance(value, dict):
            flat.update(_dotted(value, f"{prefix}{key}."))
        else:
            flat[f"{prefix}{key}"] = value
    return flat
