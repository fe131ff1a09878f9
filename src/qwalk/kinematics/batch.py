"""The batch solver of `LegIK.solve_batch`: a whole run's sole targets at once, in numpy.

The same Newton step as the sequential solver, vectorised over the ticks on the kinematic chain
of each leg read from the fixed-base model (`qwalk.kinematics.chain`: its own forward kinematics
and geometric Jacobians, which equal MuJoCo's to round-off). What makes it cheap is the initial
guess: every `BATCH_KEYFRAME_STRIDE`-th tick is solved from the seed, the ticks between start
from the interpolation of their solved neighbours, and only the ticks not yet within tolerance
iterate.
"""

from __future__ import annotations

import math

import numpy as np

from qwalk.errors import ParameterError
from qwalk.kinematics.chain import (
    chain_forward,
    chain_jacobian,
    cholesky_solve,
    interpolate,
    leg_chain,
    pose_errors,
)
from qwalk.kinematics.fixed_base import FixedBaseLegs
from qwalk.kinematics.reduced import ReducedCoordinates
from qwalk.kinematics.results import BatchIKResult
from qwalk.kinematics.settings import IKSettings

__all__ = ["BATCH_KEYFRAME_STRIDE", "BatchSolver"]

BATCH_KEYFRAME_STRIDE = 8
"""Ticks between the keyframes `LegIK.solve_batch` solves from the seed (the rest start from
their interpolation). Short enough that an interpolated tick converges in one or two steps."""


class BatchSolver:
    """Newton solves of many ticks at once on the legs' `LegChain` (see `LegIK.solve_batch`).

    The batch works on chain angles (n, 2, T): per leg its joints from the trunk down,
    padding included (seed 0, no limits). Flattened leg by leg, (2 n,) also indexes the
    rows of the reduced-coordinate map ``T``.

    Args:
        legs: the fixed-base leg model (seed, limits, sole sites, couplings).
        reduced: its reduced coordinates (used with couplings).
        trunk_body: the name of the trunk body, the root of both chains.
        settings: the tolerances, iteration limit and costs of the sequential Newton solve.

    Attributes:
        chain: the legs' `LegChain`.
        leg_from_chain: (n_left + n_right,) index into the flattened chain angles (2 n,) of
            each leg joint, in leg order.
    """

    def __init__(
        self,
        legs: FixedBaseLegs,
        reduced: ReducedCoordinates,
        trunk_body: str,
        settings: IKSettings,
    ) -> None:
        self._reduced, self._settings = reduced, settings
        self._couplings = bool(legs.couplings)
        trunk = legs.model.body(trunk_body).id
        chain = leg_chain(legs.model, trunk, legs.site_ids)
        address = chain.address.ravel()
        real = address >= 0
        position = {int(a): i for i, a in enumerate(address) if a >= 0}

        def gather(values: np.ndarray, padding: float) -> np.ndarray:
            out = np.full((address.size, *values.shape[1:]), padding)
            out[real] = values[address[real]]
            return out

        def per_joint(values: np.ndarray, padding: float) -> np.ndarray:
            return gather(values, padding).reshape(2, -1).T[..., None]

        self.chain = chain
        self._chain_seed = per_joint(legs.seed, 0.0)
        self._chain_min = per_joint(legs.q_min, -np.inf)
        self._chain_max = per_joint(legs.q_max, np.inf)
        self.leg_from_chain = np.array([position[int(a)] for a in legs.qpos_adr])
        self._chain_expand = gather(reduced.expand, 0.0)
        self._chain_offset = gather(reduced.offset, 0.0)
        self._chain_independent = np.array([position[int(i)] for i in reduced.independent])
        self._batch_weights = np.ones((6, 1, 1))
        self._batch_weights[5] = settings.yaw_weight if legs.couplings else 1.0

    def solve(
        self, trunk_to_left_sole: np.ndarray, trunk_to_right_sole: np.ndarray
    ) -> BatchIKResult:
        """Per tick of the (T, 4, 4) targets, what the Newton `LegIK.solve` reaches.

        Raises:
            ParameterError: the targets are not both of shape (T, 4, 4) with T >= 1.
        """
        targets = self._targets(trunk_to_left_sole, trunk_to_right_sole)
        ticks = targets[0].shape[-1]
        q = np.empty((self.chain.size, 2, ticks))
        squared = np.zeros((2, ticks))
        iterations = np.zeros(ticks, dtype=int)
        keys = np.unique(np.r_[np.arange(0, ticks, BATCH_KEYFRAME_STRIDE), ticks - 1])
        q[..., keys] = self._chain_seed
        self._iterate(q, targets, keys, squared, iterations)
        between = np.setdiff1d(np.arange(ticks), keys)
        q[..., between] = np.clip(interpolate(q, keys, between), self._chain_min, self._chain_max)
        self._iterate(q, targets, between, squared, iterations)
        return BatchIKResult(
            q=self.leg_angles(q),
            position_error=np.sqrt(squared[0]),
            rotation_error=np.sqrt(squared[1]),
            iterations=iterations,
        )

    def sole_poses(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(T, 4, 4) poses of the left and the right sole site in the trunk frame at (T, n) `q`."""
        pos, rot, *_ = chain_forward(self.chain, self.chain_angles(q))
        poses = np.zeros((pos.shape[-1], 2, 4, 4))
        poses[..., :3, :3] = np.moveaxis(rot, (0, 1), (-2, -1)).swapaxes(0, 1)
        poses[..., :3, 3] = np.moveaxis(pos, 0, -1).swapaxes(0, 1)
        poses[..., 3, 3] = 1.0
        return poses[:, 0], poses[:, 1]

    def chain_angles(self, q: np.ndarray) -> np.ndarray:
        """(n, 2, T) chain angles of (T, n_left + n_right) leg angles (padding at its seed 0)."""
        q = np.asarray(q, dtype=float)
        if q.ndim != 2 or q.shape[1] != len(self.leg_from_chain):
            raise ParameterError(
                f"leg angles must be of shape (T, {len(self.leg_from_chain)}), got {q.shape}"
            )
        flat = np.zeros((len(q), self._chain_seed.size))
        flat[:, self.leg_from_chain] = q
        return flat.reshape(len(q), 2, -1).T

    def leg_angles(self, q: np.ndarray) -> np.ndarray:
        """(T, n_left + n_right) leg angles of (n, 2, T) chain angles."""
        return q.T.reshape(q.shape[-1], -1)[:, self.leg_from_chain]

    @staticmethod
    def _targets(left: np.ndarray, right: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(3, 2, T) target positions and (3, 3, 2, T) rotations of two (T, 4, 4) arrays."""
        left, right = np.asarray(left, dtype=float), np.asarray(right, dtype=float)
        if left.ndim != 3 or left.shape[1:] != (4, 4) or right.shape != left.shape or not left.size:
            raise ParameterError(
                "solve_batch needs two (T, 4, 4) target arrays with T >= 1, got shapes "
                f"{left.shape} and {right.shape}"
            )
        poses = np.stack((left, right)).transpose(2, 3, 0, 1)
        return np.ascontiguousarray(poses[:3, 3]), np.ascontiguousarray(poses[:3, :3])

    def _iterate(
        self,
        q: np.ndarray,
        targets: tuple[np.ndarray, np.ndarray],
        ticks: np.ndarray,
        squared: np.ndarray,
        iterations: np.ndarray,
    ) -> None:
        """Newton steps on the ticks `ticks` of `q` (in place), each until `LegIK.solve` would stop.

        A tick stops once within both tolerances, after `iterations` steps, or (with
        couplings) once a step moved no joint by more than `step_tolerance`; only the open ticks
        are stepped. Writes the ticks' squared errors into `squared` (2, T) and their step
        counts into `iterations` (T,).
        """
        settings = self._settings
        step = self._step_reduced if self._couplings else self._step
        stalled = settings.step_tolerance if self._couplings else -math.inf
        tolerance = np.array([[settings.position_tolerance], [settings.rotation_tolerance]]) ** 2
        active = ticks
        # np.take and compress keep the tick axis contiguous (fancy indexing would not).
        target_pos, target_rot = (np.take(target, active, axis=-1) for target in targets)
        angles = np.take(q, active, axis=-1)
        kinematics = chain_forward(self.chain, angles)
        error, errors = pose_errors(kinematics, target_pos, target_rot)
        moved = np.full(len(active), np.inf)
        for iteration in range(settings.iterations + 1):
            squared[:, active] = errors
            still = (errors > tolerance).any(axis=0) & (moved > stalled)
            if iteration == settings.iterations or not still.any():
                return
            if not still.all():
                active, angles, target_pos, target_rot, error = (
                    a.compress(still, axis=-1)
                    for a in (active, angles, target_pos, target_rot, error)
                )
                kinematics = tuple(a.compress(still, axis=-1) for a in kinematics)
            angles, moved = step(angles, kinematics, error)
            q[..., active] = angles
            iterations[active] += 1
            kinematics = chain_forward(self.chain, angles)
            error, errors = pose_errors(kinematics, target_pos, target_rot)

    def _step(
        self, q: np.ndarray, kinematics: tuple[np.ndarray, ...], error: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """`NewtonSolver.step` on a batch of chain angles (n, 2, m), with `error` (6, 2, m).

        Without couplings ``JᵀJ`` is block-diagonal (a sole moves only with its own leg's
        joints), so each leg's n x n block is solved on its own; the damping ``μ`` is that of
        the whole step, from both soles' error.

        Returns:
            The clipped new angles and, as the step size is not measured, inf per tick.
        """
        settings = self._settings
        jacobian = chain_jacobian(self.chain, kinematics)
        posture = settings.posture_cost**2
        damping = (
            posture + settings.damping + settings.lm_damping * np.einsum("rlm,rlm->m", error, error)
        )
        hessian = np.einsum("rilm,rklm->iklm", jacobian, jacobian)
        diagonal = np.arange(self.chain.size)
        hessian[diagonal, diagonal] += damping
        gradient = np.einsum("rilm,rlm->ilm", jacobian, error) + posture * (self._chain_seed - q)
        step = cholesky_solve(hessian, gradient)
        return np.clip(q + step, self._chain_min, self._chain_max), np.full(q.shape[-1], np.inf)

    def _step_reduced(
        self, q: np.ndarray, kinematics: tuple[np.ndarray, ...], error: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """`NewtonSolver.step_reduced` on a batch, both soles weighted equally (no support sole).

        Returns:
            The new chain angles (n, 2, m) and each tick's largest step before clipping.
        """
        settings = self._settings
        rot = kinematics[1]
        size, ticks = self.chain.size, q.shape[-1]
        jacobian = chain_jacobian(self.chain, kinematics)
        # Rotation rows in the sole frame (as mink's FrameTask), where z is the sole normal.
        sole_jacobian = np.einsum("jilm,jklm->iklm", rot, jacobian[3:])
        sole_error = np.einsum("jilm,jlm->ilm", rot, error[3:])
        jacobian = np.concatenate((jacobian[:3], sole_jacobian)) * self._batch_weights[:, None]
        error = np.concatenate((error[:3], sole_error)) * self._batch_weights
        # (m, 12, 2 n): each sole's rows see only its own leg's columns.
        full = np.zeros((ticks, 2, 6, 2, size))
        full[:, 0, :, 0] = jacobian[..., 0, :].transpose(2, 0, 1)
        full[:, 1, :, 1] = jacobian[..., 1, :].transpose(2, 0, 1)
        reduced = full.reshape(ticks, 12, 2 * size) @ self._chain_expand
        error = error.transpose(2, 1, 0).reshape(ticks, 12)
        posture = settings.posture_cost**2
        damping = (
            posture + settings.damping + settings.lm_damping * np.einsum("ms,ms->m", error, error)
        )
        hessian = np.swapaxes(reduced, -1, -2) @ reduced
        hessian += damping[:, None, None] * self._reduced.metric
        gradient = (error[:, None] @ reduced)[:, 0]
        gradient += posture * (self._leg_major(self._chain_seed - q) @ self._chain_expand)
        step = np.linalg.solve(hessian, gradient[..., None])[..., 0]
        z = self._leg_major(q)[:, self._chain_independent] + step
        z = np.clip(z, self._reduced.z_min, self._reduced.z_max)
        flat = self._chain_offset + z @ self._chain_expand.T
        return flat.reshape(ticks, 2, size).T, np.abs(step).max(axis=-1)

    @staticmethod
    def _leg_major(q: np.ndarray) -> np.ndarray:
        """(m, 2 n) of chain angles (n, 2, m): left leg's chain joints, then the right's."""
        return q.T.reshape(q.shape[-1], -1)
