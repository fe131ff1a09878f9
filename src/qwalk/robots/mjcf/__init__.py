"""MJCF import: ``load_robot("path/to/robot.xml")`` for an MJCF file without a ``robot.yaml``.

MJCF files as people publish them (the MuJoCo Menagerie's humanoids) load with no hand-written
config. In the model's standing pose (keyframe ``stand`` or ``home``, else ``qpos0``):

- the trunk is the body with the free joint (the pelvis of a robot with waist joints: the walk's
  trunk frame); every actuated joint outside the legs (waist, arms, head) is held at its angle of
  the standing pose (``arm_pose``);
- the collision geoms are those with ``contype`` or ``conaffinity``; in a model where no geom has
  them (it collides through ``<contact><pair>`` of its scene file) those of geom group 3; every
  geom gets priority 0 so that the floor's contact settings hold; visual meshes are dropped;
- the feet are the two bodies whose collision geoms reach lowest (within
  :data:`~qwalk.robots.urdf.legs.GROUND_TOLERANCE`), each at the end of at least
  :data:`~qwalk.robots.stance.MIN_LEG_JOINTS` hinge joints from the trunk; the one at +y of the
  trunk is the left leg;
- a leg of five joints (the Unitree H1: no ankle roll) is refused in one line naming the joint
  it lacks (:data:`~qwalk.robots.stance.FULL_LEG_JOINTS`);
- the sole is the bottom of the box around the foot's collision geoms (a box, meshes or several
  spheres), in the frame of its largest box (else of the foot body) with its axes snapped to the
  world's (:mod:`qwalk.robots.stance`); the foot's own site whose name contains ``sole`` is the
  sole site if it lies on that bottom face, z up and x forward
  (:data:`~.detect.SOLE_SITE_TOLERANCE`, :data:`~.detect.SOLE_SITE_TILT`), else a new site goes
  at the bottom centre; the IMU is a site of the trunk whose name contains ``imu``, else a new
  one at the trunk origin;
- position actuators are kept, torque motors become position servos, and every actuated joint gets
  the servo model (stall torque, no-load speed) by the rules of :mod:`.actuators`;
- default walk parameters and search ranges are derived from the kinematics
  (:mod:`qwalk.robots.derive`), as for a URDF;
- kept leg servos too soft to hold that derived standing pose under the robot's weight are
  stiffened, all by one factor (:func:`.actuators.standing_gains`).

A config YAML given with ``load_robot(path, config=...)`` or ``--robot-config`` has the last
word, with the keys of the URDF override file (:data:`qwalk.robots.overrides.OVERRIDE_KEYS`;
``trunk`` and ``soles`` name bodies, ``imu`` a site).
"""

from __future__ import annotations

from qwalk.robots.mjcf.detect import COLLISION_GROUP, STAND_KEYS
from qwalk.robots.mjcf.loader import load_mjcf_robot

__all__ = ["COLLISION_GROUP", "STAND_KEYS", "load_mjcf_robot"]
