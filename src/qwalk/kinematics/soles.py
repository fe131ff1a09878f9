"""The sequential solvers' shared state: the sole targets and the sole pose errors of `LegIK`.

Both sequential solvers (mink and Newton) step the same `mujoco.MjData` (the one of mink's
`Configuration`); `SoleErrors` reads its sole sites against the targets of the current solve.
"""

from __future__ import annotations

import mujoco
import numpy as np

__all__ = ["SoleErrors", "site_jacobians"]


class SoleErrors:
    """Sole targets and the (12,) pose error of both soles at the current joint angles.

    Args:
        data: the fixed-base model's data, whose forward kinematics the solvers keep current.
        site_ids: the left and the right sole site.

    Attributes:
        target_pos: (2, 3) target position [m] of the left and the right sole, trunk frame.
        target_rot: (2, 3, 3) target rotation of each sole, trunk frame.
        error: (12,) per sole (left, right) the position error [m] then the rotation error
            [rad], trunk frame, as `squared_errors` last computed them.
    """

    def __init__(self, data: mujoco.MjData, site_ids: tuple[int, ...]) -> None:
        # Preallocated buffers, and views into them and into MjData (whose arrays never move).
        self.target_pos = np.zeros((2, 3))
        self.target_rot = np.zeros((2, 3, 3))
        self.error = np.zeros(12)
        self._rot_err = np.zeros((3, 3))
        self._quat_err = np.zeros(4)
        self._soles = tuple(
            (
                self.error[6 * i : 6 * i + 3],
                self.error[6 * i + 3 : 6 * i + 6],
                data.site_xpos[site],
                data.site_xmat[site].reshape(3, 3),
                self.target_pos[i],
                self.target_rot[i],
            )
            for i, site in enumerate(site_ids)
        )

    def set_targets(self, trunk_to_left_sole: np.ndarray, trunk_to_right_sole: np.ndarray) -> None:
        """Copy the (4, 4) target poses of the left and the right sole (trunk frame)."""
        self.target_pos[0] = trunk_to_left_sole[:3, 3]
        self.target_pos[1] = trunk_to_right_sole[:3, 3]
        self.target_rot[0] = trunk_to_left_sole[:3, :3]
        self.target_rot[1] = trunk_to_right_sole[:3, :3]

    def squared_errors(self) -> tuple[float, float]:
        """Fill `error`; return the largest squared position [m²] and rotation [rad²] error.

        The error of each sole is (target position - position, rotation vector of
        target · current⁻¹), both in the trunk frame. It needs the forward kinematics of the
        current joint angles in the data (mink's `Configuration.update` or `mj_kinematics`).
        """
        rot_err, quat_err = self._rot_err, self._quat_err
        for pos_error, rot_error, site_pos, site_rot, target_pos, target_rot in self._soles:
            mujoco.mju_sub(pos_error, target_pos, site_pos)
            mujoco.mju_mulMatMatT(rot_err, target_rot, site_rot)
            mujoco.mju_mat2Quat(quat_err, rot_err.ravel())
            mujoco.mju_quat2Vel(rot_error, quat_err, 1.0)
        error = self.error
        return (
            max(mujoco.mju_dot(error[0:3], error[0:3]), mujoco.mju_dot(error[6:9], error[6:9])),
            max(mujoco.mju_dot(error[3:6], error[3:6]), mujoco.mju_dot(error[9:12], error[9:12])),
        )


def site_jacobians(
    model: mujoco.MjModel, data: mujoco.MjData, site_ids: tuple[int, ...], out: np.ndarray
) -> None:
    """Write the world-aligned Jacobians [linear; angular] of the sites into `out` (6·n, nv).

    Needs `mj_kinematics` of the current joint angles; it runs `mj_comPos` itself.
    """
    mujoco.mj_comPos(model, data)
    for i, site in enumerate(site_ids):
        mujoco.mj_jacSite(model, data, out[6 * i : 6 * i + 3], out[6 * i + 3 : 6 * i + 6], site)
