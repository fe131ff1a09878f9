"""QuinticSpline and PoseSpline: exact knots, C2 continuity, derivatives, steps and clamping."""

from __future__ import annotations

import numpy as np
import pytest

from qwalk.gait import PoseSpline, QuinticSpline
from qwalk.gait.splines import MIN_INTERVAL

KNOTS = [(0.0, 0.1, 0.5, -2.0), (0.3, 0.4, -1.0, 3.0), (0.7, -0.2, 0.0, 0.0), (1.2, 0.5, 2.0, 1.0)]
INTERIOR = [k[0] for k in KNOTS[1:-1]]


def test_knots_are_interpolated_exactly() -> None:
    spline = QuinticSpline(KNOTS)
    for t, p, v, a in KNOTS:
        assert spline.state(t) == pytest.approx((p, v, a), abs=1e-9)
        assert spline.pos(t) == pytest.approx(p, abs=1e-12)
        assert spline.vel(t) == pytest.approx(v, abs=1e-9)
        assert spline.acc(t) == pytest.approx(a, abs=1e-8)


@pytest.mark.parametrize("t", INTERIOR)
def test_position_velocity_acceleration_continuous_at_interior_knots(t: float) -> None:
    spline = QuinticSpline(KNOTS)
    eps = 1e-7
    before, after = spline.state(t - eps), spline.state(t + eps)
    # Each quantity changes by at most its next derivative times 2·eps (bounded on [0, 1.2]).
    assert after[0] - before[0] == pytest.approx(0.0, abs=1e-5)
    assert after[1] - before[1] == pytest.approx(0.0, abs=1e-4)
    assert after[2] - before[2] == pytest.approx(0.0, abs=1e-3)


def test_derivatives_match_finite_differences() -> None:
    spline = QuinticSpline(KNOTS)
    h = 1e-6
    for t in np.linspace(0.01, 1.19, 37):
        fd_vel = (spline.pos(t + h) - spline.pos(t - h)) / (2 * h)
        fd_acc = (spline.vel(t + h) - spline.vel(t - h)) / (2 * h)
        assert spline.vel(t) == pytest.approx(fd_vel, abs=1e-5)
        assert spline.acc(t) == pytest.approx(fd_acc, abs=1e-4)


def test_evaluation_is_clamped_outside_the_knots() -> None:
    spline = QuinticSpline(KNOTS)
    assert spline.state(-5.0) == spline.state(0.0)
    assert spline.state(9.0) == spline.state(1.2)
    assert spline.pos(-1.0) == pytest.approx(0.1)
    assert spline.pos(3.0) == pytest.approx(0.5)
    assert (spline.t_min, spline.t_max) == (0.0, 1.2)


def test_knots_are_sorted_stably_and_equal_times_make_a_step() -> None:
    # Given out of order; the two knots at t = 1 keep their order: 1 then 0.
    spline = QuinticSpline([(2.0, 0.0), (1.0, 1.0), (0.0, 0.0), (1.0, 0.0)])
    assert [k[0] for k in spline.knots] == [0.0, 1.0, 1.0, 2.0]
    assert [k[1] for k in spline.knots] == [0.0, 1.0, 0.0, 0.0]
    assert spline.pos(1.0 - 1e-9) == pytest.approx(1.0)
    assert spline.pos(1.0) == 0.0  # right-continuous: the later polynomial
    assert spline.pos(1.5) == 0.0


def test_intervals_up_to_min_interval_are_skipped() -> None:
    short = QuinticSpline([(0.0, 0.0), (0.5, 1.0), (0.5 + MIN_INTERVAL, 2.0), (1.0, 2.0)])
    assert short.pos(0.5 - 1e-9) == pytest.approx(1.0)
    assert short.pos(0.5 + MIN_INTERVAL) == 2.0
    longer = QuinticSpline([(0.0, 0.0), (0.5, 1.0), (0.5 + 2 * MIN_INTERVAL, 2.0), (1.0, 2.0)])
    assert longer.pos(0.5 + MIN_INTERVAL) == pytest.approx(1.5)


def test_single_knot_is_constant() -> None:
    spline = QuinticSpline([(0.2, 3.0)])
    assert spline.state(-1.0) == spline.state(5.0) == (3.0, 0.0, 0.0)


def test_vectorised_evaluation_matches_scalar() -> None:
    spline = QuinticSpline(KNOTS)
    times = np.linspace(-0.5, 1.7, 101).reshape(1, 101)
    for derivative, scalar in enumerate((spline.pos, spline.vel, spline.acc)):
        values = spline(times, derivative)
        assert values.shape == times.shape
        np.testing.assert_allclose(values[0], [scalar(t) for t in times[0]], atol=1e-12)


@pytest.mark.parametrize(
    ("knots", "message"),
    [
        ([], "a spline needs at least one knot"),
        ([(0.0, 1.0, 2.0)], "a knot is (t, pos) or (t, pos, vel, acc), got (0.0, 1.0, 2.0)"),
        ([(0.0, float("nan"))], "knot values must be finite, got (0.0, nan)"),
    ],
)
def test_invalid_knots_are_rejected(knots: list, message: str) -> None:
    with pytest.raises(ValueError) as error:
        QuinticSpline(knots)
    assert str(error.value) == message


def test_pose_spline_evaluates_its_six_axes() -> None:
    knots = [[(0.0, float(i)), (1.0, float(i) + 1.0)] for i in range(6)]
    pose = PoseSpline.from_knots(knots)
    assert pose.pose(0.5) == pytest.approx([i + 0.5 for i in range(6)])
    assert pose.state(1.0)[5] == pytest.approx((6.0, 0.0, 0.0))
    values = pose(np.array([0.0, 0.5, 1.0]), 1)
    assert values.shape == (3, 6)
    np.testing.assert_allclose(values[1], 1.875)  # peak speed of a rest-to-rest quintic
    with pytest.raises(ValueError):
        PoseSpline.from_knots(knots[:5])


def test_pos_is_the_array_evaluation_to_the_bit_in_any_order_of_times() -> None:
    # pos skips the search while the time stays in the polynomial of its last one: times that
    # walk forward tick by tick (the engine's), jump back and forth, leave the knots and land
    # on them, including a step (two knots 1e-7 s apart).
    spline = QuinticSpline(
        [(0.0, 0.1, 0.2, 0.3), (0.05, 0.2), (0.1, 0.3), (0.1 + 1e-7, 0.5), (0.2, 0.25, 1.0, 0.0)]
    )
    rng = np.random.default_rng(0)
    knots = [knot[0] for knot in spline.knots]
    times = np.concatenate(
        (np.arange(-0.02, 0.25, 0.008), rng.uniform(-0.1, 0.3, 500), knots, knots[::-1])
    )
    expected = spline(times)
    assert [spline.pos(t) for t in times.tolist()] == expected.tolist()
