"""The ``loop`` section's closed-loop split is consistent (no timing limits: speed targets are
the benchmark's to show, not a test's)."""

from __future__ import annotations

import pytest

from qwalk.optimize import bench_closed_loop


def test_the_closed_loop_split_compares_the_controller_and_the_env_with_the_bare_physics() -> None:
    figures = bench_closed_loop("wolfgang", seconds=0.4, repeats=3)
    assert figures["ticks"] == 50 and figures["repeats"] == 3 and not figures["fell"]
    parts = ("engine_and_stabilizer_us", "ik_us", "controller_us", "bare_physics_us")
    assert all(figures[name] > 0.0 for name in parts)
    assert figures["env_overhead_us"] == pytest.approx(
        figures["env_step_us"] - figures["bare_physics_us"]
    )
    # Ratios are medians of the repeats' ratios, so they need not equal the ratio of medians.
    assert figures["controller_over_physics"] > 0.0
    assert figures["real_time_factor"] > 0.0
