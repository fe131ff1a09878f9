"""`qwalk bench` sections run on the real parts and report consistent figures (no timing limits:
speed targets are the benchmark's to show, not a test's)."""

from __future__ import annotations

from pathlib import Path

import pytest

from _robots import HELD_GAIT
from qwalk.cli.main import main
from qwalk.optimize import STUDIES, Summary, bench_recipe, bench_trial, fast_against_paper

pytestmark = pytest.mark.slow


def test_the_trial_section_splits_a_tick_into_engine_ik_and_the_rest() -> None:
    figures = bench_trial("wolfgang", trials=2)
    parts = ("trial_engine_us_per_tick", "trial_ik_us_per_tick")
    assert all(figures[name] > 0.0 for name in parts)
    controller = sum(figures[name] for name in parts)
    rest = figures["trial_physics_and_rest_us_per_tick"]
    assert figures["trial_controller_over_physics"] == pytest.approx(controller / rest)
    assert figures["good_trial_fast_sim_s"] < figures["good_trial_paper_sim_s"]


def test_the_recipe_section_runs_two_workers_and_reads_the_committed_study() -> None:
    figures = bench_recipe("wolfgang", trials=4, jobs=2)
    assert figures["complete"] == 4
    # Every trial calibrates its biases before the protocol: both take a share of its time.
    split = figures["trial_time_split"]
    assert split["evaluation"] > 0.0 and split["calibration"] > 0.0
    assert split["evaluation"] + split["calibration"] < 1.0
    assert figures["core_s_per_trial"] == pytest.approx(2 * figures["mean_wall_s_per_trial"])
    summary = Summary.from_yaml(STUDIES / "wolfgang" / "summary.yaml")
    assert figures["committed_study_wall_h"] == summary.wall_hours


def test_the_agreement_rescores_a_fast_study_with_the_papers_ladder(tmp_path: Path) -> None:
    url = f"journal:///{tmp_path}/fast.log"
    args = ["optimize", "--robot", "wolfgang", "--storage", url, "--sampler", "random"]
    assert main([*args, "--trials", "3", "--enqueue", str(HELD_GAIT)]) == 0
    figures = fast_against_paper("wolfgang", "wolfgang-random", url, trials=3, jobs=1)
    assert figures.trials == 3
    # The enqueued held gait walks: both ladders find a speed, the paper's with more seconds.
    assert figures.best_fast > 0.0 and figures.best_paper > 0.0
    assert figures.best_difference == pytest.approx(
        abs(figures.best_fast - figures.best_paper) / figures.best_paper
    )
    assert 0.0 <= figures.within_one_increment <= 1.0
    assert figures.sim_seconds_fast < figures.sim_seconds_paper
    assert figures.sim_seconds_fast <= figures.sim_seconds_uncut
