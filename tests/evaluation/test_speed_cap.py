"""The speed cap (``--max-speed``): a capped ladder climbs no higher than its cap, ends on the cap
itself between two rungs, and a capped direction scores at most the cap."""

from __future__ import annotations

from dataclasses import replace

import pytest

from _cli import one_line_error
from qwalk.errors import ParameterError
from qwalk.evaluation import ProtocolConfig, SpeedCap, evaluate, evaluate_robust
from qwalk.robots import load_robot

WOLFGANG = load_robot("wolfgang")
CAP = SpeedCap(vx=0.15, vy=0.03, wz=0.3)
"""Between two rungs of :data:`SHORT` forward and turn, on a rung of backward."""
SHORT = ProtocolConfig(
    ramp=((0.5, 0.5), (1.0, 1.0)),
    stop_seconds=0.5,
    standing_seconds=0.5,
    increments={"forward": 0.1, "backward": 0.05, "sideward": 0.025, "turn": 0.25},
    speed_cap=CAP,
    skating_slide=None,
)
"""2 s runs under :data:`CAP`; the slide per stance is not judged: a 1.5 s ramp has a few stances,
most of them the start's, and what is tested is the ladder."""
DIRECTIONS = ("forward", "backward", "turn")


def test_the_rungs_stop_at_the_cap_and_the_last_is_the_cap() -> None:
    assert [SHORT.top_rung(name) for name in DIRECTIONS] == [2, 3, 2]
    assert [SHORT.rung("forward", k) for k in (1, 2)] == [0.1, 0.15]
    assert SHORT.rung("backward", 3) == pytest.approx(0.15)
    assert SHORT.rung("turn", 2) == 0.3
    # 0.2 / 0.05 is 4.000000000000001: a cap on a rung ends the ladder on that rung.
    on_rung = ProtocolConfig(speed_cap=SpeedCap(vx=0.2, vy=0.1, wz=1.0))
    assert on_rung.top_rung("forward") == 4 and on_rung.rung("forward", 4) == 0.2
    below_first = ProtocolConfig(speed_cap=SpeedCap(vx=0.01, vy=0.1, wz=1.0))
    assert below_first.top_rung("backward") == 1 and below_first.rung("backward", 1) == 0.01
    assert SHORT.capped("sideward", 0.08) == 0.03 and SHORT.capped("turn", 0.1) == 0.1


def test_without_a_cap_the_ladder_is_the_papers() -> None:
    config = ProtocolConfig()
    assert config.top_rung("turn") == config.max_steps_per_direction == 100
    assert config.rung("forward", 3) == 3 * 0.05 and config.capped("forward", 9.0) == 9.0


@pytest.mark.parametrize("protocol", ["paper", "fast"])
def test_a_capped_ladder_stops_at_the_cap_and_scores_at_most_it(protocol: str) -> None:
    params = WOLFGANG.default_params
    result = evaluate(WOLFGANG, params, protocol=protocol, config=SHORT, directions=DIRECTIONS)
    for name in DIRECTIONS:
        cap = CAP.of(name)
        runs = [run for run in result.runs if run.direction == name]
        assert runs and all(run.commanded <= cap for run in runs)
        walked = [run.achieved for run in runs if not run.fell]
        assert result.max_speeds[name] == min(max(walked, default=0.0), cap) <= cap
    forward = [run for run in result.runs if run.direction == "forward"]
    # The default gait walks 0.15 m/s on this short ramp: the ladder's last rung is the cap.
    assert forward[-1].commanded == 0.15 and not forward[-1].fell
    uncapped = evaluate(
        WOLFGANG,
        params,
        protocol=protocol,
        config=replace(SHORT, speed_cap=None),
        directions=("forward",),
    )
    assert max(run.commanded for run in uncapped.runs) > 0.15, "the cap is what stopped it"


def test_every_perturbed_model_climbs_under_the_cap() -> None:
    robust = evaluate_robust(
        WOLFGANG,
        WOLFGANG.default_params,
        2,
        perturbation_seed=3,
        protocol="fast",
        config=SHORT,
        directions=("forward", "turn"),
    )
    for result in (robust.nominal, *robust.perturbed):
        for name in ("forward", "turn"):
            runs = [run for run in result.runs if run.direction == name]
            assert result.max_speeds[name] <= CAP.of(name)
            assert all(run.commanded <= CAP.of(name) for run in runs)


@pytest.mark.parametrize("bad", [0.0, -0.1, float("nan"), float("inf")])
def test_a_cap_must_be_a_speed_above_zero(bad: float) -> None:
    with pytest.raises(ParameterError, match="--max-speed vy must be a speed above 0"):
        SpeedCap(vx=0.2, vy=bad, wz=0.5)


@pytest.mark.parametrize("command", ["evaluate", "optimize"])
def test_cli_bad_cap_is_one_line(capsys: pytest.CaptureFixture[str], command: str) -> None:
    line = one_line_error(capsys, [command, "--max-speed", "0.2", "0.1", "0"])
    assert "--max-speed wz must be a speed above 0, got 0" in line
    assert "vx must be" in one_line_error(capsys, [command, "--max-speed", "-0.2", "0.1", "0.5"])
