"""The command line, in-process through ``main(argv)``: results and one-line errors."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from _cli import one_line_error
from _robots import HELD_GAIT
from qwalk.cli.main import main
from qwalk.cli.report import fall_label
from qwalk.robots import list_robots, load_robot


@pytest.fixture
def bad_yaml(tmp_path: Path) -> Path:
    path = tmp_path / "bad.yaml"
    path.write_text("freq: [1, 2\n")
    return path


@pytest.fixture
def out_of_range(tmp_path: Path) -> Path:
    path = tmp_path / "range.yaml"
    path.write_text("freq: 7.0\n")
    return path


def test_unknown_robot(capsys: pytest.CaptureFixture[str]) -> None:
    line = one_line_error(capsys, ["optimize", "--robot", "robbie", "--trials", "1"])
    assert "unknown robot 'robbie'" in line and "wolfgang" in line


def test_unknown_sampler(capsys: pytest.CaptureFixture[str]) -> None:
    line = one_line_error(capsys, ["optimize", "--sampler", "gridzilla"])
    assert line == (
        "qwalk: error: unknown sampler 'gridzilla'; choose one of "
        "motpe, mmotpe, nsga2, random, recipe, tpe, mtpe, cmaes"
    )


@pytest.mark.parametrize("url", ["sqlite:/relative.db", "mongodb://host/db", "no-scheme"])
def test_malformed_storage_url(capsys: pytest.CaptureFixture[str], url: str) -> None:
    line = one_line_error(capsys, ["optimize", "--trials", "1", "--storage", url])
    assert "storage URL" in line and url in line


def test_missing_parameter_file(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    missing = tmp_path / "nope.yaml"
    line = one_line_error(capsys, ["evaluate", "--params", str(missing)])
    assert str(missing) in line and "not found" in line


def test_bad_yaml(capsys: pytest.CaptureFixture[str], bad_yaml: Path) -> None:
    line = one_line_error(capsys, ["evaluate", "--params", str(bad_yaml)])
    assert str(bad_yaml) in line and "YAML" in line


def test_out_of_range_parameter(capsys: pytest.CaptureFixture[str], out_of_range: Path) -> None:
    line = one_line_error(capsys, ["evaluate", "--params", str(out_of_range)])
    assert "'freq'" in line and "bounds" in line


def test_zero_trials(capsys: pytest.CaptureFixture[str]) -> None:
    line = one_line_error(capsys, ["optimize", "--trials", "0"])
    assert line == "qwalk: error: --trials must be at least 1, got 0"


def test_usage_error_is_one_line_too(capsys: pytest.CaptureFixture[str]) -> None:
    line = one_line_error(capsys, ["optimize", "--trials", "many"])
    assert "invalid int value" in line


def test_export_of_a_missing_study(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    url = f"journal:///{tmp_path}/empty.log"
    line = one_line_error(capsys, ["export", "--study", "ghost", "--storage", url])
    assert "no study 'ghost'" in line


def test_robots_lists_every_built_in_robot(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["robots", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert [row["name"] for row in rows] == list_robots()
    wolfgang = next(row for row in rows if row["name"] == "wolfgang")
    assert wolfgang["dof"] == 20
    assert wolfgang["mass"] == pytest.approx(6.12, rel=0.03)


@pytest.mark.parametrize("wide", [False, True])
def test_robots_fits_80_columns(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch, wide: bool
) -> None:
    monkeypatch.setenv("COLUMNS", "80")
    assert main(["robots", "--wide"] if wide else ["robots"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert max(len(line) for line in lines) <= 80
    header = next(line for line in lines if "servos" in line and "status" in line)
    for name in list_robots():
        height = f"{load_robot(name).height:.2f}"
        # The name, height and servos stand whole on the robot's first line.
        line = next(line for line in lines if line.startswith(f"│ {name} "))
        cells = [cell.strip() for cell in line.split("│")[1:-1]]
        assert cells[:2] == [name, height] and cells[3] == "ok", line
        assert re.fullmatch(r"\d+ (\S+|of \d+ types)", cells[2]), line
    assert ("team" in header and "source" in header) is wide


def test_robots_json_has_the_long_texts(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["robots", "--json"]) == 0
    wolfgang = next(r for r in json.loads(capsys.readouterr().out) if r["name"] == "wolfgang")
    assert wolfgang["status"] == "ok" and wolfgang["team"] == "Hamburg Bit-Bots"
    assert wolfgang["servo_types"] == ["MX-106", "XH540-W270", "MX-64"]
    assert wolfgang["source"].startswith("Figures (masses")


def test_walk_reports_distance_and_speed(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["walk", "--cmd", "0.2", "0", "0", "--seconds", "4", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["fell"] is False
    assert report["displacement"][0] > 0.4
    figures = report["plausibility"]
    assert 0.0 <= figures["slip_single"] < 0.05
    assert figures["seconds"] == pytest.approx(4.0)
    assert {"slip_double", "slide_per_stance", "over_speed_share", "flight_share"} <= set(figures)


def test_walk_prints_the_plausibility_figures(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["walk", "--cmd", "0.2", "0", "0", "--seconds", "2"]) == 0
    out = capsys.readouterr().out
    assert "stance slip" in out and "over rated speed" in out


def test_walk_films_with_the_size_camera_and_overlay_asked_for(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    video = tmp_path / "fixed.mp4"
    argv = ["walk", "--seconds", "0.2", "--video", str(video), "--size", "160", "120"]
    assert main([*argv, "--camera", "fixed", "--overlay", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["video"] == str(video)
    assert video.stat().st_size > 0


def test_video_options_without_a_video(capsys: pytest.CaptureFixture[str]) -> None:
    line = one_line_error(capsys, ["walk", "--seconds", "0.1", "--camera", "side"])
    assert line.endswith("--size, --camera and --overlay need --video")


def test_the_walk_command_offers_the_env_cameras() -> None:
    from qwalk.cli.commands.walking import VIDEO_CAMERAS
    from qwalk.envs.quintic_walk import CAMERAS

    assert VIDEO_CAMERAS == CAMERAS


def test_bench_push_plot_needs_curves_and_a_folder(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    argv = ["bench", "--push", "--plot", str(tmp_path / "push.png"), "--curve-step", "0"]
    assert one_line_error(capsys, argv).endswith("it needs a --curve-step above 0")
    missing = str(tmp_path / "no" / "push.png")
    line = one_line_error(capsys, ["bench", "--push", "--plot", missing])
    assert line.endswith(f"cannot write {missing}: its directory does not exist")


def test_evaluate_json_has_the_figures_per_direction(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["evaluate", "--protocol", "fast", "--params", str(HELD_GAIT), "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert set(result["plausibility"]) == {"standing", "forward", "backward", "sideward", "turn"}
    forward = result["plausibility"]["forward"]
    assert forward["slip_stance"] <= 0.05, "the best run counts, so it is not skating"
    assert forward["seconds"] == pytest.approx(10.0)
    assert all(run["plausibility"] is not None for run in result["runs"])


@pytest.mark.slow
def test_evaluate_prints_the_table_with_the_paper_value(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["evaluate", "--protocol", "fast"]) == 0
    out = capsys.readouterr().out
    assert "forward" in out and "0.48" in out, "Table 2's Wolfgang forward speed is shown"
    assert "plausibility of the best run" in out and "standing" in out
    assert "[m/s]" in out, "the slip column keeps its unit (rich markup escaped)"


def test_plot_writes_a_png(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    out = tmp_path / "traj.png"
    assert main(["plot", "--cmd", "0.2", "0", "0", "--seconds", "2", "--out", str(out)]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_bad_stabilizer_setting(capsys: pytest.CaptureFixture[str]) -> None:
    line = one_line_error(capsys, ["walk", "--seconds", "1", "--stabilizer-set", "bogus=1"])
    assert "unknown stabilizer config key 'bogus'" in line


def test_walk_with_the_stabilizer_on(capsys: pytest.CaptureFixture[str]) -> None:
    argv = ["walk", "--seconds", "4", "--stabilizer-set", "pid.mode=orientation", "--json"]
    assert main(argv) == 0
    assert json.loads(capsys.readouterr().out)["fell"] is False


def test_the_ladder_names_why_a_run_did_not_count() -> None:
    reasons = (
        "fell: trunk tilted beyond the fall angle",
        "skating: slide 0.88 cm per stance above 0.5 cm",
        "skating: double-support slip 0.061 m/s above 0.05 m/s",
        "overdriving: leg joint at 1.12 x its rated speed, above 1.05",
        "IK failed: sole error 0.061 m",
        "diverged: MuJoCo instability warning",
    )
    labels = ["fall", "slide", "slip", "overdrive", "IK", "diverged"]
    assert [fall_label(reason) for reason in reasons] == labels


def test_zero_total(capsys: pytest.CaptureFixture[str]) -> None:
    line = one_line_error(capsys, ["optimize", "--total", "0"])
    assert line == "qwalk: error: --total must be at least 1, got 0"


def test_trials_and_total_together_are_refused(capsys: pytest.CaptureFixture[str]) -> None:
    line = one_line_error(capsys, ["optimize", "--trials", "3", "--total", "3"])
    assert "not allowed with argument" in line


def test_total_runs_a_study_up_to_its_budget_and_no_further(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    url = f"journal:///{tmp_path}/total.log"
    argv = ["optimize", "--sampler", "random", "--storage", url, "--study", "budget", "--json"]
    for total, complete in ((2, 2), (2, 2), (3, 3)):  # the second run adds nothing
        assert main([*argv, "--total", str(total)]) == 0
        assert json.loads(capsys.readouterr().out)["complete"] == complete
