"""The push benchmark's survival curves: a real short run, and the tables and the plot of one."""

from __future__ import annotations

from pathlib import Path

import pytest
from rich.console import Console

from qwalk.cli.plot import plot_survival_curves
from qwalk.errors import QwalkError
from qwalk.evaluation import push_benchmark, push_curve_table, push_survived, push_table

TRIALS = 3
STEP = 0.5
"""Impulse step of the short run's grid [N·s]: coarse, to keep the run short (about 25 pushes)."""
REPORT = {
    "robot": "wolfgang",
    "command": [0.2, 0.0, 0.0],
    "trials": 4,
    "push_duration": 0.1,
    "curve_step": 0.5,
    "impulse": {"back": {"off": 0.9, "on": 1.4}},
    "gain": {"back": 1.4 / 0.9},
    "half": {"back": {"off": 1.0, "on": 1.5}},
    "curves": {
        "back": {
            "off": {"values": [0.5, 1.0, 1.5], "survived": [1.0, 0.75, 0.0]},
            "on": {"values": [0.5, 1.0, 1.5, 2.0], "survived": [1.0, 1.0, 0.5, 0.0]},
        }
    },
}
"""A made-up report of the shape ``push_benchmark`` returns with a curve step."""


@pytest.mark.slow
def test_a_short_run_gives_a_curve_that_agrees_with_its_all_survive_figure() -> None:
    report = push_benchmark(
        "wolfgang", trials=TRIALS, directions=("back",), modes=("off",), curve_step=STEP
    )
    curve = report["curves"]["back"]["off"]
    values, survived = curve["values"], curve["survived"]
    assert values == [STEP * (k + 1) for k in range(len(values))]
    assert all(0.0 <= share <= 1.0 for share in survived)
    assert all(round(share * TRIALS) == pytest.approx(share * TRIALS) for share in survived)
    assert survived[-1] == 0.0  # the grid ends where no trial survives
    # The all-survive impulse lies in the grid step where the share first drops below 1.
    loss = next(k for k, share in enumerate(survived) if share < 1.0)
    best, last_whole = report["impulse"]["back"]["off"], values[loss - 1] if loss else 0.0
    assert last_whole <= best < values[loss]
    half = report["half"]["back"]["off"]
    assert half >= best and (half == best or half in values)
    assert report["runs"]["back"]["off"] >= TRIALS * len(values)
    # The same seeded trials: a push run alone at the first loss gives the curve's share.
    alone = [push_survived("wolfgang", values[loss], "back", seed=seed) for seed in range(TRIALS)]
    assert sum(alone) / TRIALS == survived[loss]


def _text(table) -> str:  # type: ignore[no-untyped-def]
    console = Console(width=120, record=True)
    console.print(table)
    return console.export_text()


def test_the_tables_show_the_half_figure_and_the_curves() -> None:
    text = _text(push_table(REPORT))
    assert "off: all [N·s]" in text and "on: half [N·s]" in text
    assert "0.90" in text and "1.50" in text and "1.56x" in text
    curves = _text(push_curve_table(REPORT))
    assert "back off" in curves and "75%" in curves
    assert "·" in curves  # past the end of the shorter curve
    without = {key: value for key, value in REPORT.items() if key not in ("half", "curves")}
    assert "half" not in _text(push_table(without))


def test_the_plot_of_the_curves(tmp_path: Path) -> None:
    out = plot_survival_curves(REPORT, tmp_path / "push.png")
    assert out.stat().st_size > 0
    without = {key: value for key, value in REPORT.items() if key != "curves"}
    with pytest.raises(QwalkError, match="no survival curves"):
        plot_survival_curves(without, tmp_path / "x.png")
