"""Performance figures of qwalk (each a plain function returning a JSON-ready dict)."""

from __future__ import annotations

import os
import platform
import statistics
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

from optuna.trial import TrialState

from qwalk.errors import QwalkError
from qwalk.evaluation import DIRECTIONS, REASON_KINDS, reason_kind
from qwalk.gait import WalkEngine, WalkParams
from qwalk.optimize.agreement import fast_against_paper
from qwalk.optimize.baseline import STUDIES, Summary
from qwalk.optimize.robust_bench import bench_robust
from qwalk.optimize.study import StudyConfig, snapshot
from qwalk.optimize.workers import run_to_budget

if TYPE_CHECKING:
    import numpy as np
    from optuna.trial import FrozenTrial

    from qwalk.robots import Robot

__all__ = [
    "SECTIONS",
    "bench_agreement",
    "bench_closed_loop",
    "bench_engine",
    "bench_loop",
    "bench_recipe",
    "bench_robust",
    "bench_trial",
    "run_bench",
]


RECIPE_TRIALS = 1500
"""The paper's recipe: 1000 multivariate + 500 independent MOTPE trials."""
RECIPE_WORKERS = 2
"""Workers of the projected recipe: the cores of the reference machine."""

BENCH_COMMAND = (0.2, 0.0, 0.0)
"""The command of the engine benchmark (vx [m/s], vy [m/s], wz [rad/s])."""
WARMUP_SECONDS = 1.0
"""Simulated walking before each measured run [s]."""
CLOSED_LOOP_REPEATS = 5
"""Interleaved repeats of the closed-loop split in the ``loop`` section (medians are kept)."""


def bench_engine(
    params: WalkParams | None = None,
    seconds: float = 10.0,
    rate_hz: float = 125.0,
    repeats: int = 5,
) -> dict:
    """Time ``WalkEngine.update`` over ``seconds`` of walking at ``rate_hz``.

    Each repeat resets the engine, walks :data:`WARMUP_SECONDS` untimed, then times every
    ``update`` of ``seconds`` of walking with the fixed :data:`BENCH_COMMAND` (start, steady
    walking and all half-step rebuilds included) with :func:`time.perf_counter`.

    Returns:
        ``mean_us`` and ``median_us`` per update over all timed updates [µs], ``best_mean_us``
        (the fastest repeat's mean), ``updates`` per repeat, ``repeats``, ``seconds``,
        ``rate_hz``.
    """
    if not (seconds > 0.0 and rate_hz > 0.0 and repeats >= 1):
        raise QwalkError(
            f"need seconds > 0, rate_hz > 0 and repeats >= 1, got {seconds}, {rate_hz}, {repeats}"
        )
    engine = WalkEngine(params)
    dt = 1.0 / rate_hz
    updates = round(seconds * rate_hz)
    warmup = round(WARMUP_SECONDS * rate_hz)
    clock = time.perf_counter
    samples: list[float] = []
    repeat_means: list[float] = []
    for _ in range(repeats):
        engine.reset()
        for _ in range(warmup):
            engine.update(dt, BENCH_COMMAND)
        run: list[float] = []
        for _ in range(updates):
            start = clock()
            engine.update(dt, BENCH_COMMAND)
            run.append(clock() - start)
        samples += run
        repeat_means.append(statistics.fmean(run))
    return {
        "mean_us": statistics.fmean(samples) * 1e6,
        "median_us": statistics.median(samples) * 1e6,
        "best_mean_us": min(repeat_means) * 1e6,
        "updates": updates,
        "repeats": repeats,
        "seconds": seconds,
        "rate_hz": rate_hz,
    }


def bench_loop(robot: str = "wolfgang", seconds: float = 10.0, repeats: int = 3) -> dict:
    """The walk tick by tick (controller + physics) forward at 0.2 m/s, open and closed loop.

    The top-level figures are the open-loop walk of :func:`qwalk.evaluation.run_walk`: µs per
    control tick split into engine, IK and ``env.step`` (physics substeps plus the observation),
    raw ``mj_step`` alone (the floor, from a fresh model), their ratio, and the real-time factor;
    the fastest of ``repeats`` runs is kept. ``closed_loop`` is the stabilized controller as the
    policy of ``QuinticWalk-v0`` (:func:`bench_closed_loop`): the tick split the closed loop's
    speed targets are stated in.
    """

    from qwalk.evaluation import run_walk
    from qwalk.robots import load_robot

    loaded = load_robot(robot)
    reports = [
        run_walk(loaded, loaded.default_params, BENCH_COMMAND, seconds) for _ in range(repeats)
    ]
    best = min(reports, key=lambda report: report.wall_time)
    raw_physics_us = _raw_physics_us(loaded)
    controller_us = best.engine_us + best.ik_us
    return {
        "robot": robot,
        "engine_us": best.engine_us,
        "ik_us": best.ik_us,
        "env_step_us": best.physics_us,
        "raw_physics_us": raw_physics_us,
        "controller_over_physics": controller_us / best.physics_us,
        "real_time_factor": best.sim_time / best.wall_time,
        "fell": best.fell,
        "closed_loop": bench_closed_loop(robot, seconds, repeats=CLOSED_LOOP_REPEATS),
    }


def bench_closed_loop(robot: str = "wolfgang", seconds: float = 10.0, repeats: int = 5) -> dict:
    """``QuinticWalk-v0`` (``gymnasium.make``) walked by the stabilized :class:`WalkController`
    (the default :class:`StabilizerConfig`) at :data:`BENCH_COMMAND`, against the bare physics.

    Each repeat walks ``seconds`` from a seeded reset on one core, timing ``act`` (split by the
    controller's own clocks into the engine with the stabilizer, and the IK) and ``env.step``;
    then it replays the same actions through bare ``mj_step`` substeps from the same reset: the
    physics of exactly those ticks. The two interleave, and every ratio is the median of the
    repeats' ratios (the machine is shared, so absolute µs drift between runs).

    Returns:
        µs per tick (medians): ``engine_and_stabilizer_us``, ``ik_us``, ``controller_us``,
        ``env_step_us``, ``bare_physics_us``, ``env_overhead_us`` (``env_step`` less the bare
        physics: observation, info, reward, fall check, wrappers); the ratios
        ``controller_over_physics`` and ``env_overhead_over_physics`` to the bare physics;
        ``real_time_factor`` (simulated over wall seconds of ``act`` plus ``env.step``); ``fell``,
        ``ticks``, ``repeats``.
    """
    import gymnasium

    from qwalk.control import StabilizerConfig, WalkController
    from qwalk.envs import ENV_ID
    from qwalk.robots import load_robot

    loaded = load_robot(robot)
    env = gymnasium.make(ENV_ID, robot=loaded)
    dt = env.unwrapped.dt
    controller = WalkController(loaded, control_dt=dt, stabilizer=StabilizerConfig())
    ticks = round(seconds / dt)
    runs = []
    for _ in range(repeats):
        run = _closed_loop_run(env, controller, ticks)
        actions = run.pop("actions")
        runs.append({**run, "bare_physics_us": _bare_physics_us(env, actions)})
    env.close()
    median = {key: statistics.median(run[key] for run in runs) for key in runs[0] if key != "fell"}
    return {
        "engine_and_stabilizer_us": median["engine_us"],
        "ik_us": median["ik_us"],
        "controller_us": median["act_us"],
        "env_step_us": median["step_us"],
        "bare_physics_us": median["bare_physics_us"],
        "env_overhead_us": median["step_us"] - median["bare_physics_us"],
        "controller_over_physics": statistics.median(
            run["act_us"] / run["bare_physics_us"] for run in runs
        ),
        "env_overhead_over_physics": statistics.median(
            (run["step_us"] - run["bare_physics_us"]) / run["bare_physics_us"] for run in runs
        ),
        "real_time_factor": statistics.median(
            dt * 1e6 / (run["act_us"] + run["step_us"]) for run in runs
        ),
        "fell": any(run["fell"] for run in runs),
        "ticks": ticks,
        "repeats": repeats,
    }


def _closed_loop_run(env: Any, controller: Any, ticks: int) -> dict:
    """One timed walk of ``ticks`` from the seeded reset: µs per tick of ``act`` (and its engine
    and IK parts) and of ``env.step``, whether it fell, and the (ticks, nu) actions sent."""
    clock = time.perf_counter
    controller.reset()
    obs, _ = env.reset(seed=0, options={"command": BENCH_COMMAND})
    actions = []
    act_s = step_s = engine_us = ik_us = 0.0
    fell = False
    for _ in range(ticks):
        start = clock()
        action = controller.act(obs)
        acted = clock()
        obs, _, fell, _, _ = env.step(action)
        step_s += clock() - acted
        act_s += acted - start
        engine_us += controller.engine_us
        ik_us += controller.ik_us
        actions.append(action)
        if fell:
            break
    n = len(actions)
    return {
        "act_us": act_s * 1e6 / n,
        "step_us": step_s * 1e6 / n,
        "engine_us": engine_us / n,
        "ik_us": ik_us / n,
        "fell": bool(fell),
        "actions": actions,
    }


def _bare_physics_us(env: Any, actions: list[np.ndarray]) -> float:
    """µs per tick of the bare ``mj_step`` substeps through ``actions`` from the seeded reset."""
    import mujoco

    env.reset(seed=0, options={"command": BENCH_COMMAND})
    inner = env.unwrapped
    model, data, substeps = inner.model, inner.data, inner.n_substeps
    start = time.perf_counter()
    for action in actions:
        data.ctrl[:] = action
        mujoco.mj_step(model, data, nstep=substeps)
    return (time.perf_counter() - start) * 1e6 / len(actions)


def _raw_physics_us(robot: Robot, ticks: int = 500) -> float:
    """µs of the bare ``mj_step`` substeps of one 125 Hz control tick: the floor of a trial."""
    import mujoco

    from qwalk.envs import DEFAULT_CONTROL_HZ

    model = robot.make_model()
    data = mujoco.MjData(model)
    substeps = round(1.0 / (DEFAULT_CONTROL_HZ * model.opt.timestep))
    mujoco.mj_step(model, data, nstep=100)
    start = time.perf_counter()
    for _ in range(ticks):
        mujoco.mj_step(model, data, nstep=substeps)
    return (time.perf_counter() - start) / ticks * 1e6


def bench_trial(robot: str = "wolfgang", trials: int = 20, seed: int = 0) -> dict:
    """Wall seconds per trial: ``trials`` mmotpe trials in one process, and one good trial.

    The good trial is the robot's committed ``best.yaml`` under both protocols (its defaults
    where it has no baseline: under protocol 4 Wolfgang's defaults slide and fall at the first
    rung, so they are no longer a good trial). Its fast trial is
    split per control tick into the engine, the IK and the rest (the physics rollout, the fall
    checks and the resets between runs), against the bare ``mj_step`` cost of a tick. The
    projection of the 1500-trial recipe assumes :data:`RECIPE_WORKERS` workers at the measured
    mean of the ``trials`` mmotpe trials (mostly early, cheap ones: an optimistic figure; the
    ``recipe`` section and a real study measure it).
    """
    from qwalk.evaluation import ProtocolConfig, evaluate
    from qwalk.robots import load_robot

    loaded = load_robot(robot)
    committed = STUDIES / robot / "best.yaml"
    params = WalkParams.from_yaml(committed) if committed.is_file() else loaded.default_params
    good = {
        protocol: evaluate(loaded, params, protocol=protocol, seed=seed)
        for protocol in ("paper", "fast")
    }
    raw_physics_us = _raw_physics_us(loaded)
    fast = good["fast"]
    ticks = fast.sim_seconds * ProtocolConfig().control_hz
    engine_us, ik_us = fast.engine_seconds / ticks * 1e6, fast.ik_seconds / ticks * 1e6
    other_us = fast.wall_seconds / ticks * 1e6 - engine_us - ik_us
    wall, sim, _, stored = _timed_study(robot, "mmotpe", trials=trials, jobs=1, seed=seed)
    mean_trial = wall / trials
    return {
        "robot": robot,
        "trials": trials,
        "mean_trial_s": mean_trial,
        "sim_s_per_wall_s": sim / wall,
        "good_trial_paper_s": good["paper"].wall_seconds,
        "good_trial_fast_s": fast.wall_seconds,
        "good_trial_paper_sim_s": good["paper"].sim_seconds,
        "good_trial_fast_sim_s": fast.sim_seconds,
        "good_trial_sim_s_per_wall_s": fast.sim_seconds / fast.wall_seconds,
        "trial_engine_us_per_tick": engine_us,
        "trial_ik_us_per_tick": ik_us,
        "trial_physics_and_rest_us_per_tick": other_us,
        "raw_physics_us_per_tick": raw_physics_us,
        "trial_controller_over_physics": (engine_us + ik_us) / other_us,
        "trial_controller_over_raw_physics": (engine_us + ik_us) / raw_physics_us,
        "projected_recipe_h": mean_trial * RECIPE_TRIALS / RECIPE_WORKERS / 3600.0,
        "good_trial_physics_share": fast.physics_seconds / fast.wall_seconds,
        "good_trial_controller_share": (fast.engine_seconds + fast.ik_seconds) / fast.wall_seconds,
        "good_trial_python_share": 1.0
        - (fast.physics_seconds + fast.engine_seconds + fast.ik_seconds) / fast.wall_seconds,
        "study_sim_s_per_trial": sim / trials,
        "study_sim_share": sim_breakdown(stored),
    }


RUN_KINDS = ("standing", "walked", *REASON_KINDS)


def sim_breakdown(trials: list[FrozenTrial]) -> dict[str, float]:
    """Share of the simulated seconds of ``trials`` per kind of run, from their stored runs.

    A run "walked", or it ended as :func:`~qwalk.evaluation.reason_kind` names its reason (a
    "fell" of trunk tilt or height, "slip", "slide", "overdrive", "IK", "diverged"). The standing
    test is what the runs leave of a trial's seconds.
    """
    seconds = dict.fromkeys(RUN_KINDS, 0.0)
    for trial in trials:
        ran = 0.0
        for name in DIRECTIONS:
            runs = trial.user_attrs.get(f"{name}_runs") or []
            for run in runs:
                seconds[_run_kind(run)] += run.get("seconds", 0.0)
                ran += run.get("seconds", 0.0)
        seconds["standing"] += max(0.0, trial.user_attrs.get("sim_seconds", 0.0) - ran)
    total = sum(seconds.values()) or 1.0
    return {kind: value / total for kind, value in seconds.items()}


def _run_kind(run: dict) -> str:
    if not run["fell"]:
        return "walked"
    return reason_kind(run["reason"]) or "fell"


def bench_recipe(robot: str = "wolfgang", trials: int = 50, jobs: int = 2, seed: int = 0) -> dict:
    """``trials`` recipe trials with ``jobs`` worker processes on one study: wall s per trial.

    The first trials of a study are cheaper than its mean (most random start-up sets fall at
    once), so the projection from them is a lower bound. Where the robot has a committed
    baseline (``studies/<robot>/summary.yaml``), its measured wall time and trial count are
    reported beside it: the real recipe, not a projection.
    """
    wall, sim, final, stored = _timed_study(robot, "recipe", trials=trials, jobs=jobs, seed=seed)
    figures = {
        "robot": robot,
        "trials": trials,
        "jobs": jobs,
        "complete": final.complete,
        "wall_s": wall,
        "mean_wall_s_per_trial": wall / trials,
        "core_s_per_trial": wall * jobs / trials,
        "sim_s_per_wall_s": sim / wall,
        "projected_recipe_h": wall / trials * RECIPE_TRIALS / 3600.0,
        "trial_time_split": trial_time_split(stored),
    }
    summary_path = STUDIES / robot / "summary.yaml"
    if summary_path.is_file():
        summary = Summary.from_yaml(summary_path)
        figures["committed_study_trials"] = summary.trials_complete + summary.trials_failed
        figures["committed_study_wall_h"] = summary.wall_hours
    return figures


def trial_time_split(trials: list[FrozenTrial]) -> dict[str, float]:
    """Where the complete trials' wall time went, as shares of their summed durations (start to
    complete): the protocol's evaluation (``wall_seconds``), the bias calibration before it
    (``calibration.wall_seconds``; 0 for a trial without one), and the rest: the sampler's
    suggestions, the storage's reads and writes, the worker's own Python."""
    done = [t for t in trials if t.state == TrialState.COMPLETE and t.datetime_start]
    total = sum((t.datetime_complete - t.datetime_start).total_seconds() for t in done) or 1.0
    evaluation = sum(t.user_attrs.get("wall_seconds", 0.0) for t in done)
    calibration = sum(
        (t.user_attrs.get("calibration") or {}).get("wall_seconds", 0.0) for t in done
    )
    return {
        "evaluation": evaluation / total,
        "calibration": calibration / total,
        "sampler_storage_and_rest": 1.0 - (evaluation + calibration) / total,
    }


def _timed_study(robot: str, sampler: str, *, trials: int, jobs: int, seed: int) -> tuple:
    """Run a fresh study in a temporary journal: (wall [s], simulated [s], final Progress,
    its trials)."""
    with tempfile.TemporaryDirectory() as folder:
        config = StudyConfig(
            robot=robot,
            sampler=sampler,
            storage=f"journal:///{Path(folder) / 'bench.log'}",
            trials=trials,
            jobs=jobs,
            seed=seed,
        )
        start = time.perf_counter()
        study = run_to_budget(config)
        wall = time.perf_counter() - start
        trials = study.get_trials()
        sim = sum(trial.user_attrs.get("sim_seconds", 0.0) for trial in trials)
        final = snapshot(study)
    return wall, sim, final, trials


def bench_agreement(robot: str = "wolfgang", trials: int = 200, jobs: int = 2) -> dict:
    """The fast ladder against the paper's on the first ``trials`` trials of the robot's
    committed recipe (``studies/<robot>/recipe.log``; gunzip the committed ``.log.gz`` first)."""
    journal = STUDIES / robot / "recipe.log"
    if not journal.is_file():
        raise QwalkError(f"no study journal {journal}: gunzip -k {journal}.gz first")
    storage = f"journal:///{journal}"
    figures = fast_against_paper(robot, f"{robot}-recipe", storage, trials=trials, jobs=jobs)
    return {"robot": robot, **figures.to_dict()}


SECTIONS: dict[str, Callable[..., dict]] = {
    "engine": lambda robot: bench_engine(),
    "loop": lambda robot: bench_loop(robot),
    "trial": lambda robot: bench_trial(robot),
    "recipe": lambda robot: bench_recipe(robot),
    "agreement": lambda robot: bench_agreement(robot),
    "robust": lambda robot: bench_robust(robot),
}
DEFAULT_SECTIONS = ("engine", "loop", "trial", "recipe")
"""What ``qwalk bench`` runs without ``--section``: ``agreement`` needs a study journal."""


def machine() -> dict:
    return {
        "python": platform.python_version(),
        "platform": platform.platform(),
        "processor": platform.processor() or platform.machine(),
        "cpus": os.cpu_count(),
    }


def run_bench(sections: list[str] | None = None, robot: str = "wolfgang") -> dict:
    """Run the named sections (all by default) and return their figures with the machine."""
    chosen = sections or list(DEFAULT_SECTIONS)
    unknown = [name for name in chosen if name not in SECTIONS]
    if unknown:
        raise QwalkError(f"unknown bench section {unknown[0]!r}; choose from {', '.join(SECTIONS)}")
    report: dict = {"machine": machine()}
    for name in chosen:
        report[name] = SECTIONS[name](robot)
    return report
