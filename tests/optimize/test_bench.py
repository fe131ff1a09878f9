"""`qwalk bench` sections run on the real parts and report consistent figures (no timing limits:
speed targets are the benchmark's to show, not a test's)."""

from __future__ import annotations

import pytest

from qwalk.optimize import STUDIES, Summary, bench_recipe, bench_trial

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
    assert figures["core_s_per_trial"] == pytest.approx(2 * figures["mean_wall_s_per_trial"])
    summary = Summary.from_yaml(STUDIES / "wolfgang" / "summary.yaml")
    assert figures["committed_study_wall_h"] == summary.wall_hours
