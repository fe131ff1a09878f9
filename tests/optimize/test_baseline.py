"""Committed baselines: the files written from a study, the CI guard, and the velocity table."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from _robots import HELD_GAIT
from qwalk.cli.main import main
from qwalk.evaluation import PROTOCOL_VERSION, ProtocolConfig, evaluate, versioned_config
from qwalk.gait import WalkParams
from qwalk.optimize import (
    Summary,
    committed_baselines,
    guard,
    velocity_table,
    write_baseline,
)
from qwalk.robots import load_robot

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def baseline(tmp_path_factory: pytest.TempPathFactory) -> Path:
    root = tmp_path_factory.mktemp("studies")
    url = f"journal:///{root}/study.log"
    argv = ["optimize", "--robot", "wolfgang", "--storage", url, "--study", "tiny"]
    assert main([*argv, "--sampler", "motpe", "--trials", "2", "--enqueue", str(HELD_GAIT)]) == 0
    write_baseline("wolfgang", "tiny", url, root / "wolfgang")
    return root


def test_a_baseline_folder_has_every_file(baseline: Path) -> None:
    folder = baseline / "wolfgang"
    for name in ("best.yaml", "summary.yaml", "pareto.csv", "pareto.png", "history.png"):
        assert (folder / name).stat().st_size > 0, name
    summary = Summary.from_yaml(folder / "summary.yaml")
    assert summary.trials_complete == 2
    assert summary.sampler == "motpe"
    assert summary.max_speeds["forward"] > 0.3, "the enqueued held gait is the best"
    WalkParams.from_yaml(folder / "best.yaml")
    assert committed_baselines(baseline) == [folder]


def test_the_guard_reproduces_the_record_and_catches_a_regression(baseline: Path) -> None:
    folder = baseline / "wolfgang"
    results = guard(folder)
    assert all(result.passed for result in results)
    recorded = Summary.from_yaml(folder / "summary.yaml").max_speeds
    assert {r.direction: r.achieved for r in results} == pytest.approx(recorded, abs=1e-4)

    summary = yaml.safe_load((folder / "summary.yaml").read_text())
    summary["max_speeds"]["sideward"] *= 2.0
    inflated = baseline / "inflated" / "wolfgang"
    inflated.mkdir(parents=True)
    (inflated / "summary.yaml").write_text(yaml.safe_dump(summary))
    (inflated / "best.yaml").write_text((folder / "best.yaml").read_text())
    assert main(["guard", "--studies", str(inflated.parent)]) == 1


def test_velocity_table_shows_ours_beside_the_paper(baseline: Path) -> None:
    table = velocity_table(baseline)
    row = next(line for line in table.splitlines() if line.startswith("| wolfgang"))
    assert "Hamburg Bit-Bots" in row and "(0.48)" in row and "(1.89)" in row
    cells = [cell.strip() for cell in row.strip("|").split("|")]
    assert cells[9] == str(PROTOCOL_VERSION), "the protocol its speeds were scored under"
    slide = float(cells[11])
    assert 0.0 < slide <= ProtocolConfig().skating_slide, "its best runs held their feet"
    rows = {line.split(" | ")[0].removeprefix("| "): line for line in table.splitlines()}
    assert "no public model" in rows["karen"] and "- (0.54)" in rows["karen"]
    assert "no baseline yet" in rows["nao"], "a built-in robot of Table 2 without a baseline"


def test_a_protocol_3_baseline_is_guarded_under_protocol_3(tmp_path: Path) -> None:
    # The default gait walks under protocol 3 and slides more than protocol 4 allows: recorded
    # under 3, its guard passes; the same record claimed for protocol 4 fails.
    robot = load_robot("wolfgang")
    old = evaluate(robot, robot.default_params, protocol="paper", config=versioned_config(3))
    assert old.max_speeds["forward"] > 0.3
    folder = tmp_path / "wolfgang"
    folder.mkdir()
    robot.default_params.to_yaml(folder / "best.yaml")
    summary = {
        "robot": "wolfgang",
        "study": "old",
        "storage": "none",
        "sampler": "motpe",
        "trials_complete": 1,
        "trials_failed": 0,
        "wall_hours": 0.0,
        "best_trial": 0,
        "max_speeds": old.max_speeds,
        "best_commands": dict.fromkeys(old.max_speeds, 0.0),
        "scalarized": old.scalarized,
    }
    (folder / "summary.yaml").write_text(yaml.safe_dump(summary))  # no version: written as 3
    assert all(result.passed for result in guard(folder))
    (folder / "summary.yaml").write_text(yaml.safe_dump({**summary, "protocol_version": 4}))
    assert not any(result.passed for result in guard(folder))


def test_sampler_comparison_resumes_and_tabulates(tmp_path: Path) -> None:
    from qwalk.optimize import compare_samplers

    runs = (("cmaes", 2), ("random", 3))
    table = compare_samplers("wolfgang", tmp_path, runs=runs, jobs=1)
    rows = [line.split("|")[1:4] for line in table.splitlines()[2:]]
    assert [(r[0].strip(), int(r[1])) for r in rows] == [("cmaes", 2), ("random", 3)]
    logs = sorted(path.name for path in tmp_path.glob("*.log"))
    assert logs == ["wolfgang-cmaes-2.log", "wolfgang-random-3.log"]
    assert compare_samplers("wolfgang", tmp_path, runs=runs, jobs=1) == table, "nothing re-run"
