"""The Newton solver of `LegIK`: damped least squares on the sole-site Jacobians, in numpy.

The same objective as the mink path without the QP: a damped least-squares (Levenberg-
Marquardt) Gauss-Newton step on the sole-site Jacobians (`mujoco.mj_jacSite`), followed by
clipping to the joint limits. About an order of magnitude cheaper per iteration. With coupled
joints (or a support sole) it steps in the reduced coordinates of `qwalk.kinematics.reduced`.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from qwalk.kinematics.fixed_base import FixedBaseLegs
from qwalk.kinematics.reduced import ReducedCoordinates
from qwalk.kinematics.settings import IKSettings
from qwalk.kinematics.soles import SoleErrors, jacobian_rows

__all__ = ["NewtonSolver"]


class NewtonSolver:
    """Newton steps of the sequential `LegIK.solve`, in place on the data's joint angles.

    Args:
        legs: the fixed-base leg model (seed, limits, sole sites).
        reduced: its reduced coordinates (the identity map without couplings).
        errors: the sole errors of the current solve, which each step reads.
        data: the fixed-base model's data whose ``qpos`` the steps move (mink's, shared).
        settings: the costs of the objective (`posture_cost`, `damping`, `lm_damping`).

    Attributes:
        row_weights: (12,) weight of each sole error row (left, right; position, rotation) in
            `step_reduced`, set by `weigh_soles`.
    """

    def __init__(
        self,
        legs: FixedBaseLegs,
        reduced: ReducedCoordinates,
        errors: SoleErrors,
        data: mujoco.MjData,
        settings: IKSettings,
    ) -> None:
        self._legs, self._reduced, self._errors = legs, reduced, errors
        self._data, self._settings = data, settings
        nv, nz = legs.model.nv, len(reduced.independent)
        # Preallocated buffers, and views into MjData (whose arrays never move).
        self._qpos = data.qpos
        self._jacobian = np.zeros((12, nv))
        self._hessian = np.zeros((nv, nv))
        self._identity = np.eye(nv)
        self._gradient = np.zeros(nv)
        self._step = np.zeros(nv)
        self.row_weights = np.ones(12)
        self._weighted_error = np.zeros(12)
        self._z = np.zeros(nz)
        self._z_step = np.zeros(nz)
        self._reduced_jacobian = np.zeros((12, nz))
        self._reduced_hessian = np.zeros((nz, nz))
        self._reduced_gradient = np.zeros(nz)
        self._sole_rotations = tuple(
            (slice(6 * i + 3, 6 * i + 6), data.site_xmat[site].reshape(3, 3), np.zeros((3, nv)))
            for i, site in enumerate(legs.site_ids)
        )
        # What every step reads, looked up once (a step is a dozen MuJoCo calls, and a Python
        # lookup around each costs as much as a small one of them): the Jacobian's row blocks
        # per sole site, the flat views MuJoCo's vector calls take, and the constant part of
        # the damping, c² + damping, summed first as before (each step the same to the bit).
        self._jacobian_rows = jacobian_rows(legs.site_ids, self._jacobian)
        self._hessian_flat = self._hessian.ravel()
        self._identity_flat = self._identity.ravel()
        self._reduced_hessian_flat = self._reduced_hessian.ravel()
        self._metric_flat = reduced.metric.ravel()
        self._posture = settings.posture_cost**2
        self._damping = self._posture + settings.damping

    def weigh_soles(self, weights: list[float], yaw: float) -> None:
        """Weigh each sole's (left, right) error rows by `weights`, its yaw row by ``· yaw``."""
        for i, weight in enumerate(weights):
            self.row_weights[6 * i : 6 * i + 6] = weight
            self.row_weights[6 * i + 5] = weight * yaw

    def step(self) -> float:
        """One damped least-squares step on the sole error, clipped to the joint limits, then FK.

        ``dq = (JᵀJ + μ I)⁻¹ (Jᵀe + c² (q* - q))`` with ``c = posture_cost``,
        ``μ = c² + damping + lm_damping·|e|²``, ``J`` the (12, nv) sole Jacobian and ``e`` the
        (12,) sole error of `SoleErrors.squared_errors`: the step of a robot without couplings,
        soles weighted equally (`step_reduced` otherwise).

        Returns:
            math.inf: the step size is not measured here (no stall test without couplings).
        """
        legs, model, data = self._legs, self._legs.model, self._data
        qpos, step, gradient, hessian = self._qpos, self._step, self._gradient, self._hessian
        self._site_jacobians()
        self._normal_equations(
            self._jacobian,
            self._errors.error,
            self._identity_flat,
            hessian,
            self._hessian_flat,
            gradient,
        )
        mujoco.mju_addToScl(gradient, step, self._posture)
        mujoco.mju_cholFactor(hessian, 0.0)
        mujoco.mju_cholSolve(step, hessian, gradient)
        mujoco.mju_addTo(qpos, step)
        np.minimum(qpos, legs.q_max, out=qpos)
        np.maximum(qpos, legs.q_min, out=qpos)
        mujoco.mj_kinematics(model, data)
        return math.inf

    def step_reduced(self) -> float:
        """The Newton step in the independent joints ``z`` (``q = q_off + T z``), sole-weighted.

        With ``W`` the (12,) sole row weights, ``J`` and ``e`` with their rotation rows in the
        sole frame (``R_soleᵀ``; the yaw weight is about the sole's normal), ``Jz = W J T`` and
        ``M = TᵀT``::

            dz = (Jzᵀ Jz + μ M)⁻¹ (Jzᵀ W e + c² Tᵀ (q* - q)),  μ = c² + damping + lm·|W e|²

        the full-coordinate step restricted to the couplings; then ``z`` is clipped to its
        range (the intersection of the coupled joints' ranges) and ``q = q_off + T z``.

        Returns:
            The largest joint displacement of the step, before clipping [rad] (or [m]).
        """
        legs, reduced = self._legs, self._reduced
        model, data = legs.model, self._data
        jacobian, error = self._jacobian, self._weighted_error
        reduced_jacobian, hessian, gradient = (
            self._reduced_jacobian,
            self._reduced_hessian,
            self._reduced_gradient,
        )
        qpos, step, z, z_step = self._qpos, self._step, self._z, self._z_step
        self._site_jacobians()
        error[:] = self._errors.error
        for rows, site_rot, rot_jacobian in self._sole_rotations:
            # Rotation rows in the sole frame (as mink's FrameTask), where z is the sole normal.
            mujoco.mju_mulMatTMat(rot_jacobian, site_rot, jacobian[rows])
            jacobian[rows] = rot_jacobian
            mujoco.mju_mulMatTVec(error[rows], site_rot, self._errors.error[rows])
        np.multiply(jacobian, self.row_weights[:, None], out=jacobian)
        np.multiply(error, self.row_weights, out=error)
        mujoco.mju_mulMatMat(reduced_jacobian, jacobian, reduced.expand)
        self._normal_equations(
            reduced_jacobian,
            error,
            self._metric_flat,
            hessian,
            self._reduced_hessian_flat,
            gradient,
        )
        mujoco.mju_mulMatTVec(z_step, reduced.expand, step)
        mujoco.mju_addToScl(gradient, z_step, self._posture)
        mujoco.mju_cholFactor(hessian, 0.0)
        mujoco.mju_cholSolve(z_step, hessian, gradient)
        np.take(qpos, reduced.independent, out=z)
        mujoco.mju_addTo(z, z_step)
        np.minimum(z, reduced.z_max, out=z)
        np.maximum(z, reduced.z_min, out=z)
        mujoco.mju_mulMatVec(qpos, reduced.expand, z)
        mujoco.mju_addTo(qpos, reduced.offset)
        mujoco.mj_kinematics(model, data)
        return float(np.abs(z_step).max())

    def _site_jacobians(self) -> None:
        """The sole sites' Jacobians into the Jacobian buffer (`site_jacobians` with its row
        views looked up once)."""
        model, data = self._legs.model, self._data
        mujoco.mj_comPos(model, data)
        for site, linear, angular in self._jacobian_rows:
            mujoco.mj_jacSite(model, data, linear, angular, site)

    def _normal_equations(
        self,
        jacobian: np.ndarray,
        error: np.ndarray,
        metric_flat: np.ndarray,
        hessian: np.ndarray,
        hessian_flat: np.ndarray,
        gradient: np.ndarray,
    ) -> None:
        """The damped normal equations of a step, written into the buffers.

        ``hessian = JᵀJ + μ M`` with ``μ = c² + damping + lm_damping·|e|²`` (``hessian_flat``
        and ``metric_flat`` are the flat views of it and of ``M``), ``gradient = Jᵀe`` and the
        step buffer ``q* - q`` (for the posture term ``c² (q* - q)`` the caller adds, in its
        coordinates).
        """
        mujoco.mju_mulMatTMat(hessian, jacobian, jacobian)
        mujoco.mju_addToScl(
            hessian_flat,
            metric_flat,
            self._damping + self._settings.lm_damping * mujoco.mju_dot(error, error),
        )
        mujoco.mju_mulMatTVec(gradient, jacobian, error)
        mujoco.mju_sub(self._step, self._legs.seed, self._qpos)
