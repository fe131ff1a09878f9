"""Parameter files for other walk implementations."""

from __future__ import annotations

from pathlib import Path

import yaml

from qwalk.gait import WalkParams

NODE_PARAMETERS = (
    "max_step_x",
    "max_step_y",
    "max_step_xy",
    "max_step_z",
    "max_step_angular",
    "x_speed_multiplier",
    "y_speed_multiplier",
    "yaw_speed_multiplier",
    "x_bias",
    "y_bias",
    "yaw_bias",
)
"""Parameters that the Bit-Bots walk reads in its node, not in its engine."""


def bitbots_layout(params: WalkParams) -> dict:
    """The ROS 2 parameter-file layout of ``bitbots_quintic_walk`` (walking: ros__parameters)."""
    values = params.to_dict()
    node = {name: values.pop(name) for name in NODE_PARAMETERS if name in values}
    node["stability_stop"] = {"pause_duration": values.pop("pause_duration")}
    return {"walking": {"ros__parameters": {"engine": values, "node": node}}}


def write_bitbots_yaml(params: WalkParams, path: Path) -> Path:
    path.write_text(yaml.safe_dump(bitbots_layout(params), sort_keys=False))
    return path
