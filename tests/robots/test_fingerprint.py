"""The model hash a study records: the same for two loads, another for any changed figure."""

from __future__ import annotations

import shutil
from pathlib import Path

from qwalk.robots import load_robot, model_hash, models_dir


def _copy_of_wolfgang(tmp_path: Path) -> Path:
    folder = tmp_path / "wolfgang"
    shutil.copytree(models_dir() / "wolfgang", folder)
    return folder


def test_two_loads_of_a_robot_hash_alike_wherever_its_folder_lies(tmp_path: Path) -> None:
    builtin = model_hash(load_robot("wolfgang"))
    assert builtin == model_hash(load_robot("wolfgang"))
    assert len(builtin) == 64
    assert model_hash(load_robot(_copy_of_wolfgang(tmp_path))) == builtin
    assert model_hash(load_robot("op3")) != builtin


def test_a_changed_model_figure_or_robot_setting_changes_the_hash(tmp_path: Path) -> None:
    builtin = model_hash(load_robot("wolfgang"))
    heavier = _copy_of_wolfgang(tmp_path / "mass")
    xml = heavier / "wolfgang.xml"
    text = xml.read_text()
    assert 'mass="2.084"' in text
    xml.write_text(text.replace('mass="2.084"', 'mass="2.184"', 1))
    assert model_hash(load_robot(heavier)) != builtin

    stronger = _copy_of_wolfgang(tmp_path / "servo")
    meta = stronger / "robot.yaml"
    text = meta.read_text()
    assert "stall_torque: 10.0" in text
    meta.write_text(text.replace("stall_torque: 10.0", "stall_torque: 11.0", 1))
    assert model_hash(load_robot(stronger)) != builtin


def test_the_stabilizer_defaults_leave_the_hash_alone(tmp_path: Path) -> None:
    # Running studies of the open-loop walk are stamped with the hash: tuning the stabilizer
    # must not make them look like studies of another robot.
    tuned = _copy_of_wolfgang(tmp_path)
    meta = tuned / "robot.yaml"
    meta.write_text(meta.read_text() + "\nstabilizer:\n  pid: {roll: {p: 0.005}}\n")
    robot = load_robot(tuned)
    assert robot.stabilizer == {"pid": {"roll": {"p": 0.005}}}
    assert model_hash(robot) == model_hash(load_robot("wolfgang"))
