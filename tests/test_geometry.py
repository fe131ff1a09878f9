"""Shared frames: a world vector in a robot's heading frame."""

from __future__ import annotations

import math

import pytest

from qwalk.geometry import to_heading


@pytest.mark.parametrize(
    ("world", "yaw", "heading"),
    [
        ((1.0, 0.0), 0.0, (1.0, 0.0)),
        ((0.0, 1.0), math.pi / 2, (1.0, 0.0)),  # facing +y: +y is forward
        ((1.0, 0.0), math.pi / 2, (0.0, -1.0)),  # and +x is to the right
        ((1.0, 1.0), -math.pi / 4, (0.0, math.sqrt(2.0))),
    ],
)
def test_a_world_vector_in_the_heading_frame(world, yaw, heading) -> None:
    assert to_heading(*world, yaw) == pytest.approx(heading, abs=1e-12)
