"""The combined-command benchmark: its seeded sequences, its tracking figure against a plain walk,
its report and the command line's errors (real MuJoCo, short runs: 2 seeds x 4 s)."""

from __future__ import annotations

import itertools
import json
from dataclasses import asdict
from pathlib import Path

import pytest
import yaml
from rich.console import Console

from _cli import one_line_error
from qwalk.cli.main import main
from qwalk.cli.report import omni_table
from qwalk.envs.quintic_walk import QuinticWalkEnv
from qwalk.errors import QwalkError
from qwalk.evaluation import (
    OmniLimits,
    OmniReport,
    command_sequence,
    omni_benchmark,
    walk_sequence,
)
from qwalk.evaluation.omni import (
    OMNI_MARGIN,
    SEGMENT_SECONDS,
    SETTLE_SECONDS,
    CommandSegment,
    ModeReport,
    SegmentResult,
    SequenceResult,
)
from qwalk.evaluation.search import WalkTrial
from qwalk.optimize import recorded_speeds
from qwalk.robots import load_robot

LIMITS = OmniLimits(forward=0.45, backward=0.36, sideward=0.15, turn=2.0)
"""Wolfgang-like limits (its protocol-3 best.yaml, ``tests/data/wolfgang_sliding.yaml``)."""
SEEDS = 2
SECONDS = 4.0
WOLFGANG_BEST = Path(__file__).parents[1] / "data" / "wolfgang_sliding.yaml"
COMMITTED = Path(__file__).parents[2] / "studies" / "wolfgang" / "best.yaml"
"""The committed baseline, with the summary.yaml beside it."""


def test_a_sequence_is_the_same_for_the_same_seed_and_stays_inside_the_limits() -> None:
    sequence = command_sequence(LIMITS, 30.0, seed=3)
    assert sequence == command_sequence(LIMITS, 30.0, seed=3)
    assert sequence != command_sequence(LIMITS, 30.0, seed=4)
    assert sequence[0].start == 0.0
    assert sequence[-1].end == pytest.approx(30.0)
    for before, after in itertools.pairwise(sequence):
        assert after.start == pytest.approx(before.end)
    low, high = SEGMENT_SECONDS
    assert all(low <= segment.duration <= high for segment in sequence[:-1])
    assert 0.0 < sequence[-1].duration <= high
    for segment in sequence:
        assert LIMITS.diamond_norm(segment.command) <= OMNI_MARGIN + 1e-12
        assert all(c != 0.0 for c in segment.command)  # a mix of all three


def test_a_zero_limit_keeps_its_axis_at_zero_and_bad_limits_are_refused() -> None:
    no_side = OmniLimits(forward=0.3, backward=0.2, sideward=0.0, turn=1.0)
    assert all(s.command[1] == 0.0 for s in command_sequence(no_side, 20.0, seed=0))
    with pytest.raises(QwalkError, match="limit turn must be finite and >= 0, got -1"):
        OmniLimits(forward=0.3, backward=0.2, sideward=0.1, turn=-1.0)
    with pytest.raises(QwalkError, match="seconds must be positive, got 0"):
        command_sequence(LIMITS, 0.0, seed=0)


def test_a_constant_command_tracks_over_the_whole_walk_cycles_after_settling() -> None:
    robot = load_robot("wolfgang")
    command = (0.2, 0.0, 0.0)
    segment = CommandSegment(start=0.0, duration=SECONDS, command=command)
    env = QuinticWalkEnv(robot)
    walked = walk_sequence(env, robot, robot.default_params, [segment], seed=1)
    assert not walked.fell
    (result,) = walked.segments
    assert result.achieved is not None
    # The same walk tick by tick: the trunk's world x at the starts of left support (the cycle
    # boundaries) after the settling time, first to last.
    trial = WalkTrial(
        env=env, robot=robot, params=robot.default_params, stabilizer=None, seed=1, command=command
    )
    controller, obs = trial.start()
    x, starts, left = [float(env.base_pos[0])], [], True
    for tick in range(round(SECONDS / env.dt)):
        obs, _ = trial.step(controller, obs)
        x.append(float(env.base_pos[0]))
        now = controller.engine.output.left_support
        if now and not left and tick >= round(SETTLE_SECONDS / env.dt):
            starts.append(tick)  # x[tick] is the position before this tick
        left = now
    assert len(starts) >= 3
    plain = (x[starts[-1]] - x[starts[0]]) / ((starts[-1] - starts[0]) * env.dt)
    assert result.achieved[0] == pytest.approx(plain, abs=0.002)
    assert result.error is not None
    assert result.error[0] == pytest.approx(plain - command[0], abs=0.002)


def test_a_short_benchmark_reports_shares_in_0_1_and_repeats_its_numbers() -> None:
    report = omni_benchmark("wolfgang", LIMITS, seeds=SEEDS, seconds=SECONDS)
    assert set(report.modes) == {"off", "on"}
    for mode in report.modes.values():
        assert 0.0 <= mode.survived <= 1.0
        assert len(mode.sequences) == SEEDS
        assert mode.sim_seconds <= SEEDS * SECONDS + 1e-9
    again = omni_benchmark("wolfgang", LIMITS, seeds=SEEDS, seconds=SECONDS)
    for name, mode in report.modes.items():
        assert [asdict(s) for s in mode.sequences] == [
            asdict(s) for s in again.modes[name].sequences
        ]
    figures = json.loads(json.dumps(report.to_dict()))
    assert figures["limits"] == asdict(LIMITS)
    assert isinstance(report.goal_met(), bool)


def test_a_committed_best_yaml_takes_its_limits_from_its_summary(tmp_path: Path) -> None:
    summary = yaml.safe_load((COMMITTED.parent / "summary.yaml").read_text())
    assert recorded_speeds(COMMITTED, "wolfgang") == summary["max_speeds"]
    other = tmp_path / "walk.yaml"
    other.write_text(COMMITTED.read_text())
    assert recorded_speeds(other, "wolfgang") is None
    with pytest.raises(QwalkError, match="is wolfgang's walk, not op3's"):
        recorded_speeds(COMMITTED, "op3")


def test_the_command_line_runs_a_short_benchmark(capsys: pytest.CaptureFixture[str]) -> None:
    argv = ["bench", "--omni", "--params", str(COMMITTED), "--seeds", "1", "--seconds", "3"]
    assert main([*argv, "--json"]) == 0
    figures = json.loads(capsys.readouterr().out)
    summary = yaml.safe_load((COMMITTED.parent / "summary.yaml").read_text())
    assert figures["limits"] == summary["max_speeds"]
    assert figures["limits_source"].endswith("summary.yaml")
    assert set(figures["modes"]) == {"off", "on"}


@pytest.mark.parametrize(
    ("flags", "message"),
    [
        (["--seeds", "0"], "seeds must be at least 1, got 0"),
        (["--seconds", "0"], "seconds must be positive, got 0.0"),
        (["--seconds", "-2"], "seconds must be positive, got -2.0"),
        (["--robot", "op3", "--params", str(COMMITTED)], "is wolfgang's walk, not op3's"),
        (["--params", "a.yaml", "--params", "b.yaml"], "bench --omni takes one --params, got 2"),
    ],
)
def test_bad_input_is_one_line_exit_2(
    capsys: pytest.CaptureFixture[str], flags: list[str], message: str
) -> None:
    assert message in one_line_error(capsys, ["bench", "--omni", *flags])


def test_params_outside_omni_are_refused(capsys: pytest.CaptureFixture[str]) -> None:
    line = one_line_error(capsys, ["bench", "--params", str(COMMITTED)])
    assert line.endswith("--params is for --omni or --transfer")


def _mode(achieved: tuple[float, float, float] | None, *, fell: bool = False) -> ModeReport:
    """A made-up mode of one sequence with one 3 s segment at (0.1, 0, 0.2)."""
    segment = CommandSegment(start=0.0, duration=3.0, command=(0.1, 0.0, 0.2))
    scored = SegmentResult(segment=segment, achieved=achieved)
    sequence = SequenceResult(seed=0, segments=(scored,), fell=fell, sim_time=3.0)
    return ModeReport(mode="on", sequences=(sequence,), wall_seconds=1.0)


def test_the_figures_and_the_table_of_a_made_up_report() -> None:
    mode = _mode((0.09, 0.0, 0.15))
    assert mode.rms_error() == pytest.approx((0.01, 0.0, 0.05))
    assert mode.relative_error() == pytest.approx((0.1, 0.25))
    report = OmniReport(
        robot="wolfgang",
        limits=LIMITS,
        limits_source="given",
        margin=OMNI_MARGIN,
        seeds=1,
        seconds=3.0,
        modes={"on": mode},
    )
    assert report.goal_met() is False  # the turn error is not under 25 %
    console = Console(width=200, record=True)
    console.print(omni_table(report))
    text = console.export_text()
    assert "RMS vx [m/s]" in text and "RMS wz [rad/s]" in text
    assert "10%" in text and "25%" in text
    unscored = _mode(None, fell=True)
    assert unscored.survived == 0.0 and unscored.relative_error() is None
