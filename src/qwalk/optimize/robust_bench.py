"""``qwalk bench --section robust``: ``qwalk evaluate --robust K`` against a nominal evaluation of
the same parameters, side by side in one process (issue 14: K = 8 costs at most 8.5 x)."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import replace
from typing import TYPE_CHECKING, TypeVar

from qwalk.gait import WalkParams
from qwalk.optimize.baseline import STUDIES
from qwalk.robots.perturb import ModelPerturbation
from qwalk.terrain import GRASS

if TYPE_CHECKING:
    from qwalk.robots import Robot

__all__ = ["NARROW_PERTURBATION", "ROBUST_MODELS", "bench_robust"]

T = TypeVar("T")

ROBUST_MODELS = 8
"""Perturbed models of the ``robust`` section: issue 14's K."""
NARROW_PERTURBATION = ModelPerturbation(
    mass_scale=(0.99, 1.01),
    trunk_com_offset=(0.0, 0.0),
    payload_share=(0.0, 0.0),
    friction=(GRASS.friction[0], GRASS.friction[0]),
    stall_torque_scale=(1.0, 1.0),
    no_load_speed_scale=(1.0, 1.0),
    kp_scale=(1.0, 1.0),
    latency_ticks=(0.0, 0.0),
    joint_offset=(0.0, 0.0),
)
"""Masses ±1 % and nothing else: every model climbs the nominal's ladder, the costliest case
(with the default ranges most models fall early)."""


def bench_robust(robot: str = "wolfgang", count: int = ROBUST_MODELS, seed: int = 0) -> dict:
    """``qwalk evaluate --robust count`` against a nominal ``qwalk evaluate`` of the same
    parameters (the robot's committed ``best.yaml``, else its defaults; paper protocol), with the
    robot's perturbation ranges and with :data:`NARROW_PERTURBATION`.

    Each case is measured side by side in one process after a warm-up (a robot load and a model
    build): nominal, robust, nominal again, so that the ratio sets the robust run against the
    mean of the two nominal ones. Wall and CPU seconds both (the machine is shared), simulated
    and physics seconds, both per simulated second (perturbed models fall at their own rungs, so
    they simulate other seconds than the nominal one), and the share of walk plans the models
    shared.
    """
    from qwalk.robots import load_robot

    loaded = load_robot(robot)
    best = STUDIES / robot / "best.yaml"
    params = WalkParams.from_yaml(best) if best.is_file() else loaded.default_params
    loaded.make_model()
    narrow = replace(loaded, perturbation=NARROW_PERTURBATION)
    return {
        "robot": robot,
        "params": str(best) if best.is_file() else "defaults",
        "models": count,
        "robot_ranges": _robust_case(loaded, params, count, seed),
        "narrow_ranges": _robust_case(narrow, params, count, seed),
    }


def _robust_case(robot: Robot, params: WalkParams, count: int, seed: int) -> dict:
    """One case of :func:`bench_robust`."""
    from qwalk.evaluation import evaluate, evaluate_robust

    nominal, wall_a, cpu_a = _timed(lambda: evaluate(robot, params))
    robust, wall, cpu = _timed(
        lambda: evaluate_robust(robot, params, count, perturbation_seed=seed)
    )
    _, wall_b, cpu_b = _timed(lambda: evaluate(robot, params))
    nominal_wall, nominal_cpu = (wall_a + wall_b) / 2, (cpu_a + cpu_b) / 2
    return {
        "nominal_wall_s": nominal_wall,
        "robust_wall_s": wall,
        "wall_ratio": wall / nominal_wall,
        "cpu_ratio": cpu / nominal_cpu,
        "nominal_sim_s": nominal.sim_seconds,
        "robust_sim_s": robust.sim_seconds,
        "physics_ratio": robust.physics_seconds / nominal.physics_seconds,
        "wall_per_sim_s_ratio": wall / robust.sim_seconds / (nominal_wall / nominal.sim_seconds),
        "cpu_per_sim_s_ratio": cpu / robust.sim_seconds / (nominal_cpu / nominal.sim_seconds),
        "plans_shared": robust.shared_plans / max(1, robust.plans),
        "nominal_scalarized": nominal.scalarized,
        "robust_mean_scalarized": robust.stats()["scalarized"].mean,
    }


def _timed(run: Callable[[], T]) -> tuple[T, float, float]:
    """(result, wall [s], CPU [s]) of ``run()``."""
    wall, cpu = time.perf_counter(), time.process_time()
    result = run()
    return result, time.perf_counter() - wall, time.process_time() - cpu
