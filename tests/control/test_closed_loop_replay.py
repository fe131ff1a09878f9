"""The controller's joint targets on recorded closed-loop walks, against the recording: the
per-tick work may get cheaper, but what it sends may change by round-off only."""

from __future__ import annotations

import numpy as np
import pytest
from _closed_loop import RECORDING, SCENARIOS, walk

ROUND_OFF = 1e-9
"""[rad] Largest difference from the recorded targets: round-off, far below the IK's
tolerances (1e-4 m, 1e-3 rad), so a change in what the controller decides shows."""


@pytest.mark.parametrize("name", SCENARIOS)
def test_a_walk_sends_the_recorded_joint_targets(name: str) -> None:
    recorded = np.load(RECORDING)[name]
    actions = walk(SCENARIOS[name], recorded)
    np.testing.assert_allclose(actions, recorded, rtol=0.0, atol=ROUND_OFF)
