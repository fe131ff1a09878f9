"""Each built-in robot's MJCF loaded as a bare MJCF, its robot.yaml ignored: detection finds the
legs and soles that the robot.yaml states.

``load_robot`` on an MJCF with a robot.yaml beside it reads the robot.yaml; ``load_mjcf_robot``
is the import by detection alone.
"""

from __future__ import annotations

import numpy as np
import pytest

from _robots import needs_menagerie
from qwalk.geometry import SIDES
from qwalk.robots import list_robots, load_mjcf_robot, load_robot, models_dir

SOLE_TOLERANCE = 1e-3
"""[m] How far the detected sole site may lie from the robot.yaml's, in the foot body frame."""
ROBOTS = [
    pytest.param(name, marks=needs_menagerie) if name == "op3" else name for name in list_robots()
]


@pytest.mark.parametrize("name", ROBOTS)
def test_bare_mjcf_detects_the_legs_and_soles_of_robot_yaml(name: str) -> None:
    described = load_robot(name)
    bare = load_mjcf_robot(described.model_path)
    assert bare.trunk_body == described.trunk_body
    assert bare.leg_joints == described.leg_joints
    model, bare_model = described.make_model(), bare.make_model()
    for side in SIDES:
        site, found = model.site(described.sole_sites[side]), bare_model.site(bare.sole_sites[side])
        assert bare_model.body(found.bodyid[0]).name == model.body(site.bodyid[0]).name
        assert np.abs(found.pos - site.pos).max() < SOLE_TOLERANCE
        assert np.abs(found.quat - site.quat).max() < SOLE_TOLERANCE


def test_load_robot_reads_the_robot_yaml_beside_an_mjcf() -> None:
    # Wolfgang's robot.yaml states a standing trunk height of 0.40 m; its stand keyframe, which
    # detection measures, has 0.366 m.
    path = models_dir() / "wolfgang" / "wolfgang.xml"
    assert load_robot(path).standing_trunk_height == 0.40
    assert load_mjcf_robot(path).standing_trunk_height == pytest.approx(0.366, abs=1e-3)
