"""A PID gain search of the stabilizer by push survival (``qwalk tune-pid``).

:func:`tune_pid`: a small grid search of the P and D gains of one mode, pitch then roll, each
candidate scored by :func:`~qwalk.evaluation.push.push_benchmark`. Every random choice is
seeded: the same arguments give the same numbers.
"""

from __future__ import annotations

import functools
import itertools
import time
from collections.abc import Callable, Sequence
from typing import Any

from qwalk.control import StabilizerConfig
from qwalk.errors import QwalkError
from qwalk.evaluation.push import push_benchmark
from qwalk.evaluation.search import as_robot
from qwalk.gait import WalkParams
from qwalk.robots import Robot

__all__ = ["AXIS_DIRECTIONS", "GAIN_GRIDS", "tune_pid"]

AXIS_DIRECTIONS: dict[str, tuple[str, ...]] = {"pitch": ("front", "back"), "roll": ("side",)}
"""The push directions that score the gains of each PID axis in :func:`tune_pid`."""
GAIN_GRIDS: dict[str, tuple[tuple[float, ...], tuple[float, ...]]] = {
    "translation": ((0.0, 0.05, 0.1, 0.2), (0.0, 0.005, 0.01, 0.02)),
    "orientation": ((0.0, 0.25, 0.5, 1.0), (0.0, 0.025, 0.05, 0.1)),
}
"""Default (P values, D values) of :func:`tune_pid` per mode [m/rad, m·s/rad or rad/rad, s]."""
ORIENTATION_OUTPUT_LIMIT = 0.3
"""Output limit of :func:`tune_pid` in orientation mode without a ``base`` config [rad]."""


def tune_pid(
    robot: str | Robot = "wolfgang",
    *,
    params: WalkParams | None = None,
    base: StabilizerConfig | None = None,
    mode: str = "translation",
    p_values: Sequence[float] | None = None,
    d_values: Sequence[float] | None = None,
    trials: int = 3,
    seed: int = 100,
    resolution: float = 0.15,
    on_progress: Callable[[str], None] | None = None,
) -> dict[str, Any]:
    """A grid search of the P and D gains, one axis after the other, by push survival.

    First the pitch gains: every ``(p, d)`` of the grid is scored by the sum of the largest
    impulses survived from the front and the back (:data:`AXIS_DIRECTIONS`) in ``trials`` seeded
    trials; then the roll gains likewise from the side, with the best pitch gains in place. The
    seeds start at ``seed``, apart from the benchmark's, so that the benchmark is not tuned on its
    own trials. The other parts of ``base`` (phase reset, stability stop, I gains, output limit)
    stay as they are. ``p_values`` and ``d_values`` default to :data:`GAIN_GRIDS` of the mode.

    Returns:
        ``{"mode", "grid": {axis: [{"p", "d", "score", "impulse": {direction: N·s}}]},
        "best": {axis: {"p", "d", "score"}}, "config": the tuned StabilizerConfig as a dict,
        "wall_seconds"}``.
    """
    if mode not in GAIN_GRIDS:
        raise QwalkError(f"unknown PID mode {mode!r}; valid: {list(GAIN_GRIDS)}")
    if trials < 1:
        raise QwalkError(f"need trials >= 1, got {trials}")
    gains = _grid(mode, p_values, d_values)
    robot = as_robot(robot)
    config = _start_config(base, mode)
    start = time.perf_counter()
    benchmark = functools.partial(
        push_benchmark,
        robot,
        params=params,
        trials=trials,
        modes=("on",),
        seed=seed,
        resolution=resolution,
    )
    grids: dict[str, list[dict[str, Any]]] = {}
    best: dict[str, dict[str, float]] = {}
    for axis, directions in AXIS_DIRECTIONS.items():
        report = functools.partial(benchmark, directions=directions)
        grids[axis] = rows = _axis_rows(report, config, axis, gains, mode, on_progress)
        top = max(rows, key=lambda row: row["score"])
        best[axis] = {"p": top["p"], "d": top["d"], "score": top["score"]}
        config = config.replace({f"pid.{axis}.p": top["p"], f"pid.{axis}.d": top["d"]})
    return {
        "mode": mode,
        "grid": grids,
        "best": best,
        "config": config.to_dict(),
        "wall_seconds": time.perf_counter() - start,
    }


def _grid(
    mode: str, p_values: Sequence[float] | None, d_values: Sequence[float] | None
) -> list[tuple[float, float]]:
    """The ``(p, d)`` gains of the grid, ``p_values`` × ``d_values`` (default: :data:`GAIN_GRIDS`
    of ``mode``)."""
    p_values = GAIN_GRIDS[mode][0] if p_values is None else tuple(p_values)
    d_values = GAIN_GRIDS[mode][1] if d_values is None else tuple(d_values)
    return list(itertools.product(p_values, d_values))


def _start_config(base: StabilizerConfig | None, mode: str) -> StabilizerConfig:
    """``base`` (or the default config) with the PID on in ``mode``; in orientation mode without
    a ``base``, the output limits :data:`ORIENTATION_OUTPUT_LIMIT`."""
    config = (base or StabilizerConfig()).replace({"pid.active": True, "pid.mode": mode})
    if mode == "orientation" and base is None:
        limit = ORIENTATION_OUTPUT_LIMIT
        config = config.replace({"pid.pitch.limit": limit, "pid.roll.limit": limit})
    return config


def _axis_rows(
    benchmark: Callable[..., dict[str, Any]],
    config: StabilizerConfig,
    axis: str,
    gains: list[tuple[float, float]],
    mode: str,
    on_progress: Callable[[str], None] | None,
) -> list[dict[str, Any]]:
    """One grid row per ``(p, d)`` of ``axis`` in ``config``: the gains, the impulse survived
    per direction [N·s] (``benchmark(stabilizer=...)``, mode on) and their sum as the score."""
    rows = []
    for p, d in gains:
        candidate = config.replace({f"pid.{axis}.p": p, f"pid.{axis}.d": d})
        report = benchmark(stabilizer=candidate)
        impulse = {name: row["on"] for name, row in report["impulse"].items()}
        rows.append({"p": p, "d": d, "score": sum(impulse.values()), "impulse": impulse})
        if on_progress is not None:
            figures = ", ".join(f"{k} {v:.2f} N·s" for k, v in impulse.items())
            on_progress(f"{mode} {axis} p={p:g} d={d:g}: {figures}")
    return rows
