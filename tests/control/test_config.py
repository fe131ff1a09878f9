"""The stabilizer config: YAML round trip, errors that name the key, dotted changes, CLI flags."""

from __future__ import annotations

import argparse
import re
import shutil
from pathlib import Path

import pytest

import qwalk.cli.options as options
from qwalk.control import PIDGains, StabilizerConfig, stabilizer_config
from qwalk.errors import ParameterError, RobotError
from qwalk.robots import Robot, load_robot, models_dir


def test_config_yaml_round_trip(tmp_path) -> None:
    config = StabilizerConfig().replace({"pid.mode": "orientation", "pid.roll.p": 0.25})
    path = config.to_yaml(tmp_path / "stabilizer.yaml")
    assert StabilizerConfig.from_yaml(path) == config
    (tmp_path / "empty.yaml").write_text("")
    assert StabilizerConfig.from_yaml(tmp_path / "empty.yaml") == StabilizerConfig()


def test_phase_rest_follows_the_reset_sources() -> None:
    assert StabilizerConfig().phase_rest
    assert not StabilizerConfig.off().phase_rest
    only_imu = StabilizerConfig.off().replace({"phase_reset.imu.active": True})
    assert only_imu.phase_rest


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (
            "phase_reset:\n  pressure:\n    treshold: 3\n",
            "unknown stabilizer config key 'phase_reset.pressure.treshold' "
            "(valid: active, threshold, min_phase)",
        ),
        ("pid:\n  mode: sideways\n", "'pid.mode': must be one of orientation, translation"),
        ("pid:\n  pitch:\n    p: fast\n", "'pid.pitch.p': must be a number, got str 'fast'"),
        (
            "phase_reset:\n  imu:\n    min_phase: 1.5\n",
            "'phase_reset.imu.min_phase': = 1.5 is outside [0, 1]",
        ),
        ("stability_stop:\n  active: 1\n", "'stability_stop.active': must be true or false"),
        ("stability_stop: 3\n", "'stability_stop' must be a mapping, got int"),
        ("[1, 2]\n", "must be a mapping, got a list"),
        ("pid: {p: [\n", "is not valid YAML"),
    ],
)
def test_config_yaml_errors_name_the_key(tmp_path, text: str, message: str) -> None:
    path = tmp_path / "stabilizer.yaml"
    path.write_text(text)
    with pytest.raises(ParameterError, match="stabilizer") as error:
        StabilizerConfig.from_yaml(path)
    assert message in str(error.value)
    assert str(path) in str(error.value)


def test_config_file_not_found(tmp_path) -> None:
    with pytest.raises(ParameterError, match=r"stabilizer config file not found: .*nope\.yaml"):
        StabilizerConfig.from_yaml(tmp_path / "nope.yaml")


def test_config_replace_names_unknown_keys() -> None:
    with pytest.raises(ParameterError, match=r"unknown stabilizer config key 'pid\.pitch\.k'"):
        StabilizerConfig().replace({"pid.pitch.k": 1.0})
    with pytest.raises(ParameterError, match=r"'pid\.mode' is not a section"):
        StabilizerConfig().replace({"pid.mode.x": 1.0})


def test_cli_settings() -> None:
    assert stabilizer_config() is None
    config = stabilizer_config(sets=["pid.mode=orientation", "stability_stop.active=false"])
    assert config.pid.mode == "orientation"
    assert not config.stability_stop.active
    with pytest.raises(ParameterError, match=r"must be KEY=VALUE, got 'pid\.mode'"):
        stabilizer_config(sets=["pid.mode"])


def test_direct_construction_names_the_field() -> None:
    with pytest.raises(ParameterError, match="'i_clamp': = -1 is outside"):
        PIDGains(i_clamp=-1.0)


def _robot_with(tmp_path: Path, section: str) -> Robot:
    folder = tmp_path / "wolfgang"
    shutil.copytree(models_dir() / "wolfgang", folder)
    meta = folder / "robot.yaml"
    text = re.sub(r"(?ms)^stabilizer:.*?(?=^\S|\Z)", "", meta.read_text())
    meta.write_text(text + f"\nstabilizer:\n{section}")
    return load_robot(folder)


def test_a_robot_yaml_section_sets_the_robots_stabilizer_defaults(tmp_path: Path) -> None:
    robot = _robot_with(tmp_path, "  pid:\n    roll: {p: 0.02, d: 0.01}\n")
    defaults = StabilizerConfig.for_robot(robot)
    assert defaults == StabilizerConfig().replace({"pid.roll.p": 0.02, "pid.roll.d": 0.01})
    # What a command with --stabilizer-set or a partial --stabilizer file starts from.
    changed = stabilizer_config(None, ["pid.pitch.p=0.05"], defaults)
    assert changed is not None and (changed.pid.roll.p, changed.pid.pitch.p) == (0.02, 0.05)
    (tmp_path / "partial.yaml").write_text("feedforward: {active: true}\n")
    from_file = stabilizer_config(tmp_path / "partial.yaml", (), defaults)
    assert from_file == defaults.replace({"feedforward.active": True})
    assert stabilizer_config(None, (), defaults) is None, "no flag: open loop"


def test_the_options_of_a_command_read_the_robots_defaults(tmp_path: Path) -> None:
    robot = _robot_with(tmp_path, "  pid: {pitch: {p: 0.07}}\n")
    args = argparse.Namespace(stabilizer=None, stabilizer_set=["pid.roll.p=0.03"])
    config = options.stabilizer(args, robot)
    assert (config.pid.pitch.p, config.pid.roll.p) == (0.07, 0.03)


def test_a_bad_robot_stabilizer_section_names_the_robot_and_key(tmp_path: Path) -> None:
    robot = _robot_with(tmp_path, "  pid: {roll: {q: 1}}\n")
    with pytest.raises(ParameterError, match=r"robot 'wolfgang' stabilizer defaults: .*pid.roll.q"):
        StabilizerConfig.for_robot(robot)
    with pytest.raises(RobotError, match="stabilizer must be a mapping"):
        _robot_with(tmp_path / "scalar", "  3\n")
