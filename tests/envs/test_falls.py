"""The one fall rule, shared by the env and the trial protocol."""

from __future__ import annotations

import math

import numpy as np
import pytest

from qwalk.envs import FALL_HEIGHT_RATIO, FALL_TILT, FallRule
from qwalk.errors import QwalkError


def _pitched(pitch: float) -> np.ndarray:
    """(4,) quaternion (w, x, y, z) of a rotation by ``pitch`` [rad] about y."""
    return np.array([math.cos(pitch / 2.0), 0.0, math.sin(pitch / 2.0), 0.0])


def test_defaults_are_45_degrees_and_half_the_reference() -> None:
    rule = FallRule(reference_height=0.4)
    assert math.degrees(FALL_TILT) == pytest.approx(45.0)
    assert (rule.tilt_limit, rule.height_ratio) == (FALL_TILT, FALL_HEIGHT_RATIO)
    assert FALL_HEIGHT_RATIO == 0.5


def test_checks_judge_each_state_with_its_reason() -> None:
    rule = FallRule(reference_height=0.4)
    quats = np.stack([_pitched(0.0), _pitched(math.radians(50.0)), _pitched(0.0)])
    heights = np.array([0.3, 0.3, 0.19])
    (tilted, tilt_reason), (low, low_reason) = rule.checks(quats, heights)
    assert tilted.tolist() == [False, True, False]
    assert low.tolist() == [False, False, True]
    assert tilt_reason == "fell: trunk tilted beyond the fall angle"
    assert low_reason == "fell: trunk below half the trunk height"
    assert rule.fallen(quats, heights).tolist() == [False, True, True]


def test_nan_is_no_fall_by_this_rule() -> None:
    rule = FallRule(reference_height=0.4)
    assert not rule.fallen(np.full((1, 4), np.nan), np.array([np.nan]))[0]


def test_another_ratio_names_itself() -> None:
    assert FallRule(reference_height=0.4, height_ratio=0.3).low_reason == (
        "fell: trunk below 0.3 of the trunk height"
    )


def test_a_reference_height_must_be_positive() -> None:
    with pytest.raises(QwalkError, match="positive reference height"):
        FallRule(reference_height=0.0)
