"""WalkParams: defaults, bounds, validation messages and YAML in/out."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from qwalk.errors import ParameterError
from qwalk.gait import WalkParams

NAMES = [f.name for f in dataclasses.fields(WalkParams)]


def test_defaults_are_the_opt_2022_wolfgang_values() -> None:
    params = WalkParams()
    assert params.freq == 1.98138
    assert params.double_support_ratio == 0.03192
    assert params.foot_distance == 0.15779
    assert params.trunk_height == 0.39593
    assert params.first_step_trunk_phase == -0.5
    assert (params.kick_length, params.kick_vel, params.kick_phase) == (0.09, 0.2, 0.75)
    assert params.pause_duration == 3.0


def test_every_parameter_has_bounds_and_a_meaning() -> None:
    bounds = WalkParams.bounds()
    assert list(bounds) == NAMES
    assert bounds["trunk_pitch"] == (-1.57, 1.57)
    assert bounds["yaw_bias"] == (-0.4, 0.4)
    defaults = WalkParams()
    for f in dataclasses.fields(WalkParams):
        lo, hi = bounds[f.name]
        assert lo <= getattr(defaults, f.name) <= hi
        assert f.metadata["doc"]


@pytest.mark.parametrize(
    ("values", "message"),
    [
        ({"freq": 7.0}, "walk parameter 'freq' = 7 is outside its bounds (0, 5]"),
        ({"freq": 0}, "walk parameter 'freq' = 0 is outside its bounds (0, 5]"),
        ({"trunk_swing": -0.1}, "walk parameter 'trunk_swing' = -0.1 is outside its bounds [0, 2]"),
        (
            {"foot_rise": float("nan")},
            "walk parameter 'foot_rise' = nan is outside its bounds [0, 1]",
        ),
        ({"foot_rise": "high"}, "walk parameter 'foot_rise' must be a number, got str 'high'"),
        ({"trunk_pause": True}, "walk parameter 'trunk_pause' must be a number, got bool True"),
    ],
)
def test_invalid_values_name_the_key_and_the_bound(values: dict, message: str) -> None:
    with pytest.raises(ParameterError) as error:
        WalkParams.from_dict(values)
    assert str(error.value) == message
    assert isinstance(error.value, ValueError)


def test_unknown_key_lists_the_valid_names() -> None:
    with pytest.raises(ParameterError) as error:
        WalkParams.from_dict({"frequency": 1.0})
    assert str(error.value) == f"unknown walk parameter 'frequency' (valid: {', '.join(NAMES)})"


def test_constructor_and_replace_validate() -> None:
    with pytest.raises(ParameterError, match="'foot_distance' = 2 is outside its bounds"):
        WalkParams(foot_distance=2.0)
    changed = WalkParams().replace(freq=2, trunk_swing=0.5)
    assert changed.freq == 2.0 and isinstance(changed.freq, float)
    assert changed.trunk_swing == 0.5
    with pytest.raises(ParameterError, match="unknown walk parameter 'swing'"):
        WalkParams().replace(swing=0.5)
    with pytest.raises(dataclasses.FrozenInstanceError):
        changed.freq = 1.0  # type: ignore[misc]


def test_yaml_round_trip(tmp_path: Path) -> None:
    params = WalkParams().replace(freq=1.5, trunk_x_offset=-0.0123456789, yaw_bias=0.1)
    path = params.to_yaml(tmp_path / "walk.yaml")
    assert WalkParams.from_yaml(path) == params
    assert WalkParams.from_dict(params.to_dict()) == params


def test_yaml_partial_and_empty_files_keep_defaults(tmp_path: Path) -> None:
    partial = tmp_path / "partial.yaml"
    partial.write_text("freq: 1.2\nfoot_rise: 0.07\n")
    assert WalkParams.from_yaml(partial) == WalkParams(freq=1.2, foot_rise=0.07)
    empty = tmp_path / "empty.yaml"
    empty.write_text("")
    assert WalkParams.from_yaml(empty) == WalkParams()


def test_yaml_errors_name_the_file(tmp_path: Path) -> None:
    missing = tmp_path / "missing.yaml"
    with pytest.raises(ParameterError) as error:
        WalkParams.from_yaml(missing)
    assert str(error.value) == f"walk parameter file not found: {missing}"

    broken = tmp_path / "broken.yaml"
    broken.write_text("freq: [1.0\n")
    with pytest.raises(ParameterError) as error:
        WalkParams.from_yaml(broken)
    assert str(error.value).startswith(f"{broken} is not valid YAML: ")

    listed = tmp_path / "list.yaml"
    listed.write_text("- 1.0\n")
    with pytest.raises(ParameterError) as error:
        WalkParams.from_yaml(listed)
    assert str(error.value) == f"{listed} must be a mapping, got a list"

    bad_value = tmp_path / "bad.yaml"
    bad_value.write_text("trunk_height: 1.5\n")
    with pytest.raises(ParameterError) as error:
        WalkParams.from_yaml(bad_value)
    assert str(error.value) == "walk parameter 'trunk_height' = 1.5 is outside its bounds [0, 1]"
