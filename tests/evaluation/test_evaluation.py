"""The trial protocol on real MuJoCo: determinism, early exit, and the fast ladder's agreement."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from _robots import held_gait
from qwalk.evaluation import DIRECTIONS, ProtocolConfig, evaluate, scalarize
from qwalk.evaluation.runner import NO_SHORTCUTS, Shortcuts, TrialRunner
from qwalk.robots import load_robot

WOLFGANG = load_robot("wolfgang")
MODELS = Path(__file__).resolve().parents[2] / "models"

REFERENCE_SETS = {
    "default": {},
    "tall_wide_swing": {"trunk_height": 0.41, "trunk_swing": 0.35},
    "fast_steps_long_double_support": {"freq": 2.3, "double_support_ratio": 0.1},
    "high_steps": {"foot_rise": 0.08},
    "leaning_forward": {"trunk_pitch": 0.2},
}
"""Parameter sets around the Wolfgang defaults on which the speed searches are compared."""
DIP_SET = {"freq": 1.6, "foot_rise": 0.07}
"""A set whose paper ladder stops early sideways at a dip of noise (0.215 m/s); the coarse stride
steps over the dip and finds 0.24 m/s, one increment and a millimetre per second higher."""


def _comparable(result) -> dict:  # type: ignore[no-untyped-def]
    data = result.to_dict()
    data.pop("wall_seconds")
    data.pop("engine_seconds")
    data.pop("ik_seconds")
    data.pop("physics_seconds")
    return data


def test_scalarization_is_the_papers() -> None:
    speeds = {"forward": 0.4, "backward": 0.3, "sideward": 0.1, "turn": 1.0}
    assert scalarize(speeds) == pytest.approx(0.4 + 0.3 + 2 * 0.1 + 0.2 * 1.0)


def test_distance_factor_is_the_ramp_integral() -> None:
    config = ProtocolConfig()
    assert config.distance_factor == pytest.approx(7.5)
    assert config.ramp_seconds == pytest.approx(10.0)


@pytest.mark.slow
def test_same_parameters_and_seed_give_the_same_numbers() -> None:
    first = evaluate(WOLFGANG, held_gait(), protocol="fast", seed=3)
    second = evaluate(WOLFGANG, held_gait(), protocol="fast", seed=3)
    assert _comparable(first) == _comparable(second)
    assert first.standing
    assert first.max_speeds["forward"] > 0.25


def test_a_set_that_falls_at_once_scores_zero_quickly() -> None:
    # Trunk pitched back and shifted behind the feet: the robot tips over while standing.
    leaning_back = WOLFGANG.default_params.replace(trunk_pitch=-0.5, trunk_x_offset=-0.05)
    result = evaluate(WOLFGANG, leaning_back, protocol="paper")
    assert not result.standing
    assert result.reason.startswith("not standing: fell")
    assert result.objectives == (0.0, 0.0, 0.0, 0.0)
    assert result.scalarized == 0.0
    assert len(result.runs) == 1
    assert result.sim_seconds <= ProtocolConfig().standing_seconds


def test_runs_record_commanded_achieved_and_drift() -> None:
    result = evaluate(WOLFGANG, held_gait(), protocol="fast", directions=("sideward",))
    sideward = [run for run in result.runs if run.direction == "sideward"]
    assert sideward, "the sideward ladder ran"
    increment = ProtocolConfig().increments["sideward"]
    assert all(
        run.commanded / increment == pytest.approx(round(run.commanded / increment))
        for run in sideward
    )
    walked = [run for run in sideward if not run.fell]
    assert max(run.achieved for run in walked) == pytest.approx(result.max_speeds["sideward"])
    assert all(run.sideways_drift >= 0.0 for run in sideward)
    assert result.max_speeds["forward"] == 0.0, "directions not asked for are not run"


def test_a_diverging_simulation_counts_as_a_fall_and_never_raises(tmp_path: Path) -> None:
    # Servos a million times too stiff and strong for a 2 ms step: the integration blows up (or
    # the robot is thrown over). The servos' torque comes from robot.yaml's stall torques.
    source = MODELS / "wolfgang"
    xml = (source / "wolfgang.xml").read_text()
    stiff = re.sub(r'kp="[0-9.]+"', 'kp="4.5e7"', xml)
    assert stiff != xml
    (tmp_path / "wolfgang.xml").write_text(stiff)
    meta = (source / "robot.yaml").read_text()
    (tmp_path / "robot.yaml").write_text(
        re.sub(r"stall_torque: [0-9.]+", "stall_torque: 10000000.0", meta)
    )
    unstable = load_robot(tmp_path)
    result = evaluate(unstable, unstable.default_params, protocol="fast")
    assert result.scalarized == 0.0
    assert any("diverged" in run.reason or "fell" in run.reason for run in result.runs)


@pytest.mark.slow
def test_fast_search_finds_the_paper_speed_within_one_increment() -> None:
    # The two ladders walk different runs, and a run's start depends on the runs before it, so a
    # direction near its limit can land either side of a rung: the claim is a share, not each.
    increments = ProtocolConfig().increments
    agree, fast_seconds, paper_seconds = [], 0.0, 0.0
    for changes in REFERENCE_SETS.values():
        params = WOLFGANG.default_params.replace(**changes)
        paper = evaluate(WOLFGANG, params, protocol="paper")
        fast = evaluate(WOLFGANG, params, protocol="fast")
        agree += [
            abs(fast.max_speeds[name] - paper.max_speeds[name]) <= increments[name] * (1 + 1e-9)
            for name in DIRECTIONS
        ]
        fast_seconds += fast.sim_seconds
        paper_seconds += paper.sim_seconds
    # 18 of 20 at the time of writing; the 200-trial benchmark (bench --section agreement) has
    # the share that counts.
    assert sum(agree) >= 0.9 * len(agree), agree
    assert fast_seconds < 0.85 * paper_seconds  # 0.75 at the time of writing


def test_fast_search_is_never_lower_than_the_paper_where_the_ladder_dips() -> None:
    params = WOLFGANG.default_params.replace(**DIP_SET)
    paper = evaluate(WOLFGANG, params, protocol="paper", directions=("sideward",))
    fast = evaluate(WOLFGANG, params, protocol="fast", directions=("sideward",))
    increment = ProtocolConfig().increments["sideward"]
    assert fast.max_speeds["sideward"] >= paper.max_speeds["sideward"] - increment


def test_the_fast_ladder_ends_an_overdriven_run_at_once_and_the_paper_does_not() -> None:
    # At a tenth of its rated speed every leg joint of the default walk is "overdriven" in the first
    # second: the verdict cannot change, so the fast ladder stops there; the paper runs 12 s.
    # (Its slide per stance is not judged: the paper's run would end as skating.)
    strict = ProtocolConfig(overdrive_ratio=0.1, skating_slide=None)
    results = {
        protocol: evaluate(
            WOLFGANG,
            WOLFGANG.default_params,
            protocol=protocol,
            config=strict,
            directions=("forward",),
        )
        for protocol in ("paper", "fast")
    }
    for protocol, result in results.items():
        assert result.standing, "the standing test's fast joints are the drop's, not judged"
        forward = [run for run in result.runs if run.direction == "forward"]
        assert len(forward) == 1, "a fall at the first rung ends the ladder, the fast one too"
        assert forward[0].reason.startswith("overdriving"), protocol
    paper, fast = (results[p].runs[-1] for p in ("paper", "fast"))
    assert paper.seconds == pytest.approx(strict.ramp_seconds + strict.stop_seconds)
    assert fast.seconds == pytest.approx(strict.ramp[0][0])


@pytest.mark.parametrize(("bet_after", "ends_at"), [(None, 10.0), (4.0, 4.0)])
def test_a_skating_run_ends_when_its_ramp_is_judged(
    bet_after: float | None, ends_at: float
) -> None:
    # Judged at the end of the ramp, it skips the stop (which is not judged for slip); under the
    # early bet, it ends at the first look after the bet's start.
    strict = ProtocolConfig(
        skating_slip_double=0.001, shortcuts=Shortcuts(early_skating_after=bet_after)
    )
    trial = TrialRunner(WOLFGANG, WOLFGANG.default_params, strict, 0, shortcuts=strict.shortcuts)
    try:
        trial.reinitialise()
        outcome = trial.run((0.2, 0.0, 0.0))
    finally:
        trial.close()
    assert outcome.fell and outcome.reason.startswith("skating: double-support")
    assert trial.sim_seconds == pytest.approx(ends_at)


def test_planned_air_steps_put_the_robot_down_as_the_stepped_ones_do() -> None:
    poses = []
    for shortcuts in (NO_SHORTCUTS, Shortcuts()):
        trial = TrialRunner(
            WOLFGANG, WOLFGANG.default_params, ProtocolConfig(), 0, shortcuts=shortcuts
        )
        try:
            trial.reinitialise()
            poses.append(trial.env.data.qpos.copy())
        finally:
            trial.close()
    assert poses[0] == pytest.approx(poses[1], abs=1e-4)
