"""Hand-made trials that look like the ones the objective stores (``_store_details``)."""

from __future__ import annotations

import optuna
from optuna.distributions import FloatDistribution

from qwalk.evaluation import DIRECTIONS, scalarize
from qwalk.gait import WalkParams
from qwalk.robots import Robot


def stored_trial(
    robot: Robot, speeds: tuple[float, float, float, float], params: WalkParams | None = None
) -> optuna.trial.FrozenTrial:
    """A COMPLETE four-objective trial of ``robot`` with ``speeds`` and its stored details."""
    params = params or robot.default_params
    max_speeds = dict(zip(DIRECTIONS, speeds, strict=True))
    attrs: dict[str, object] = {
        "worker": "elsewhere:1",
        "scalarized": scalarize(max_speeds),
        "standing": True,
        "reason": "",
        "sim_seconds": 60.0,
        "wall_seconds": 5.0,
        "walk_params": params.to_dict(),
    }
    for name, speed in max_speeds.items():
        attrs[f"{name}_max_speed"] = speed
        attrs[f"{name}_runs"] = [
            {"commanded": speed, "achieved": speed, "fell": speed == 0.0, "reason": ""}
        ]
    space = robot.search_space
    return optuna.trial.create_trial(
        values=list(speeds),
        params={name: getattr(params, name) for name in space},
        distributions={name: FloatDistribution(lo, hi) for name, (lo, hi) in space.items()},
        user_attrs=attrs,
    )
