"""Batched kinematics of the two trunk-to-sole leg chains, vectorised over the ticks of a run.

The numerical core of `LegIK.solve_batch` (driven by `qwalk.kinematics.batch`), in numpy: the
constants of each leg's chain read once from the fixed-base MuJoCo model (`leg_chain`,
`LegChain`), their forward kinematics (`chain_forward`) and geometric Jacobians
(`chain_jacobian`), which equal MuJoCo's to round-off, the sole pose errors (`pose_errors`,
`rotation_vectors`) and the small solvers of the batched Newton step (`cholesky_solve`) and of
its initial guess (`interpolate`). MuJoCo itself only reads the model and converts the rare
rotations near π.

Why not MuJoCo: a run's open-loop targets are all known before the physics runs, and one numpy
operation per joint over all ticks at once is much cheaper than one `mj_kinematics` /
`mj_jacSite` call per tick. The arrays put the vector components first and (leg, tick) last so
that every operation runs over long contiguous rows of ticks.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

__all__ = [
    "LegChain",
    "chain_forward",
    "chain_jacobian",
    "cholesky_solve",
    "interpolate",
    "leg_chain",
    "pose_errors",
    "rotation_vectors",
]

SMALL_SINE = 1e-8
"""Below this sine of a rotation angle, ``angle / sin(angle)`` is 1 to double precision."""
NEAR_PI_COSINE = -0.999
"""Rotations whose angle's cosine is below this (within 0.045 rad of π) have an axis the closed
form of `rotation_vectors` cannot resolve; MuJoCo converts those one by one."""


@dataclass(frozen=True, kw_only=True)
class LegChain:
    """Constants of the batched forward kinematics of both legs, laid out for numpy broadcasting.

    Each leg is the product ``F_0 · X_1 · … · X_n`` of its fixed root pose ``F_0`` (the trunk
    body and the fixed body offsets down to the first joint) and one local transform per joint,
    ``X_k = J_k(θ) · F_k``: the joint's motion, then the fixed offsets down to the next joint
    (the last one down to the sole site). With ``θ = q - qpos0``, ``s = sin θ`` and
    ``v = 1 - cos θ``, a hinge's ``X_k`` is ``(A0 + s A1 + v A2, b0 + s b1 + v b2)`` (Rodrigues'
    formula folded into the constant ``F_k``) and a slide's ``(A0, b0 + θ b3)``. A leg with
    fewer joints than the other is padded with joints of zero axis: identity transforms with
    zero Jacobian columns.

    Batched arrays put the vector components first and (leg, tick) last, so that every numpy
    operation runs over long contiguous rows of ticks; the constants below end in (2, 1) (leg,
    broadcast over ticks). "n" is the number of joints per leg, padding included.

    Attributes:
        address: (2, n) qpos (= dof) address of each chain joint in the fixed-base model, -1 for
            padding.
        ref: (n, 2, 1) ``qpos0`` of each joint.
        root_rot, root_pos: (3, 3, 2, 1) and (3, 2, 1): ``F_0``.
        axis, anchor: (n, 3, 2, 1) joint axis and a point on it, in the joint's body frame.
        hinge: (n, 2, 1) 1.0 for a hinge, 0.0 for a slide.
        rot_terms: (n, 3, 3, 3, 2, 1) ``A0, A1, A2`` of each joint.
        pos_terms: (n, 4, 3, 2, 1) ``b0, b1, b2, b3`` of each joint.
    """

    address: np.ndarray
    ref: np.ndarray
    root_rot: np.ndarray
    root_pos: np.ndarray
    axis: np.ndarray
    anchor: np.ndarray
    hinge: np.ndarray
    rot_terms: np.ndarray
    pos_terms: np.ndarray

    @property
    def size(self) -> int:
        """Joints per leg, padding included."""
        return self.address.shape[1]


Frame = tuple[np.ndarray, np.ndarray]
"""A rigid transform as (3, 3) rotation and (3,) translation."""


def _compose(first: Frame, second: Frame) -> Frame:
    """``first · second``."""
    return first[0] @ second[0], first[0] @ second[1] + first[1]


def _quat_frame(pos: np.ndarray, quat: np.ndarray) -> Frame:
    """The transform of a MuJoCo position and unit quaternion."""
    rot = np.empty(9)
    mujoco.mju_quat2Mat(rot, quat)
    return rot.reshape(3, 3), pos.copy()


def _skew(vector: np.ndarray) -> np.ndarray:
    """The (3, 3) matrix of ``vector ×``."""
    x, y, z = vector
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def _leg_frames(model: mujoco.MjModel, trunk: int, site: int) -> tuple[list[int], list[Frame]]:
    """The joints from the trunk body down to a site, and the fixed transforms around them.

    Returns:
        The joint ids in chain order and ``[F_0, …, F_n]`` (see `LegChain`); ``F_0`` starts
        at the trunk body's pose in the model's world frame (the trunk frame up to round-off).
    """
    bodies = []
    body = int(model.site_bodyid[site])
    while body != trunk:
        bodies.append(body)
        body = int(model.body_parentid[body])
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    fixed = (data.xmat[trunk].reshape(3, 3).copy(), data.xpos[trunk].copy())
    joints: list[int] = []
    frames: list[Frame] = []
    for body in reversed(bodies):
        fixed = _compose(fixed, _quat_frame(model.body_pos[body], model.body_quat[body]))
        first = model.body_jntadr[body]
        for joint in range(first, first + model.body_jntnum[body]):
            joints.append(joint)
            frames.append(fixed)
            fixed = (np.eye(3), np.zeros(3))
    frames.append(_compose(fixed, _quat_frame(model.site_pos[site], model.site_quat[site])))
    return joints, frames


def _joint_terms(model: mujoco.MjModel, joint: int, after: Frame) -> tuple[np.ndarray, ...]:
    """``A0, A1, A2, b0, b1, b2, b3`` of one joint followed by the fixed transform `after`."""
    rot, pos = after
    zero3, zero33 = np.zeros(3), np.zeros((3, 3))
    axis = model.jnt_axis[joint]
    if model.jnt_type[joint] == mujoco.mjtJoint.mjJNT_SLIDE:
        return rot, zero33, zero33, pos, zero3, zero3, axis.copy()
    skew = _skew(axis)
    offset = pos - model.jnt_pos[joint]
    return rot, skew @ rot, skew @ skew @ rot, pos, skew @ offset, skew @ skew @ offset, zero3


def leg_chain(model: mujoco.MjModel, trunk: int, site_ids: tuple[int, ...]) -> LegChain:
    """The `LegChain` of both legs of the fixed-base model (hinge and slide joints only)."""
    legs = [_leg_frames(model, trunk, site) for site in site_ids]
    size = max(len(joints) for joints, _ in legs)
    address = -np.ones((2, size), dtype=int)
    ref, hinge = np.zeros((size, 2)), np.ones((size, 2))
    axis, anchor = np.zeros((size, 3, 2)), np.zeros((size, 3, 2))
    rot_terms, pos_terms = np.zeros((size, 3, 3, 3, 2)), np.zeros((size, 4, 3, 2))
    rot_terms[:, 0] = np.eye(3)[..., None]  # padding: identity transforms
    for leg, (joints, frames) in enumerate(legs):
        for k, joint in enumerate(joints):
            address[leg, k] = model.jnt_qposadr[joint]
            ref[k, leg] = model.qpos0[address[leg, k]]
            hinge[k, leg] = float(model.jnt_type[joint] == mujoco.mjtJoint.mjJNT_HINGE)
            axis[k, :, leg], anchor[k, :, leg] = model.jnt_axis[joint], model.jnt_pos[joint]
            terms = _joint_terms(model, joint, frames[k + 1])
            rot_terms[k, ..., leg], pos_terms[k, ..., leg] = terms[:3], terms[3:]
    return LegChain(
        address=address,
        ref=ref[..., None],
        root_rot=np.stack([frames[0][0] for _, frames in legs], axis=-1)[..., None],
        root_pos=np.stack([frames[0][1] for _, frames in legs], axis=-1)[..., None],
        axis=axis[..., None],
        anchor=anchor[..., None],
        hinge=hinge[..., None],
        rot_terms=rot_terms[..., None],
        pos_terms=pos_terms[..., None],
    )


def _matmul3(first: np.ndarray, second: np.ndarray) -> np.ndarray:
    """Batched ``first @ second`` of (3, 3, ...) matrices, or of a matrix and a (3, ...) vector."""
    if second.ndim < first.ndim:
        return np.einsum("ij...,j...->i...", first, second)
    return np.einsum("ij...,jk...->ik...", first, second)


def _cross3(first: np.ndarray, second: np.ndarray) -> np.ndarray:
    """Batched cross product of (3, ...) vectors."""
    a, b, c = first
    x, y, z = second
    return np.stack((b * z - c * y, c * x - a * z, a * y - b * x))


def chain_forward(chain: LegChain, q: np.ndarray) -> tuple[np.ndarray, ...]:
    """Batched forward kinematics of both legs at chain joint angles `q` (n, 2, m).

    Returns:
        Sole positions (3, 2, m) and rotations (3, 3, 2, m) in the trunk frame, and the joints'
        frames (n, 3, 3, 2, m) and (n, 3, 2, m), which the Jacobian needs.
    """
    theta = q - chain.ref
    sine, versine = np.sin(theta), 1.0 - np.cos(theta)
    rot = np.broadcast_to(chain.root_rot, (3, 3, *q.shape[1:]))
    pos = np.broadcast_to(chain.root_pos, (3, *q.shape[1:]))
    joint_rots, joint_pos = [], []
    for k, ((a0, a1, a2), (b0, b1, b2, b3)) in enumerate(
        zip(chain.rot_terms, chain.pos_terms, strict=True)
    ):
        joint_rots.append(rot)
        joint_pos.append(pos)
        s, v = sine[k], versine[k]
        pos = pos + _matmul3(rot, b0 + s * b1 + v * b2 + theta[k] * b3)
        rot = _matmul3(rot, a0 + s * a1 + v * a2)
    return pos, rot, np.stack(joint_rots), np.stack(joint_pos)


def chain_jacobian(chain: LegChain, kinematics: tuple[np.ndarray, ...]) -> np.ndarray:
    """(6, n, 2, m) geometric Jacobians of the soles, from `chain_forward`.

    Column k of a leg is ``[z × (p_sole - p_k); z]`` for a hinge, ``[z; 0]`` for a slide (with
    ``z`` the joint's axis and ``p_k`` a point on it): MuJoCo's world-aligned site Jacobian, here
    in the trunk frame.
    """
    pos, _, joint_rots, joint_pos = kinematics
    axes = np.einsum("kij...,kj...->ik...", joint_rots, chain.axis)
    anchors = np.moveaxis(joint_pos, 0, 1) + np.einsum(
        "kij...,kj...->ik...", joint_rots, chain.anchor
    )
    moment = _cross3(axes, pos[:, None] - anchors)
    hinge = chain.hinge
    return np.concatenate((hinge * moment + (1.0 - hinge) * axes, hinge * axes))


def rotation_vectors(rotation: np.ndarray) -> np.ndarray:
    """(3, ...) rotation vectors of (3, 3, ...) rotations, as `mju_mat2Quat` + `mju_quat2Vel`.

    The closed form ``angle / sin(angle) · vee(R - Rᵀ) / 2`` is exact and cheap away from π;
    the rare rotations near π, whose axis it cannot resolve, go through MuJoCo one by one.
    """
    vee = 0.5 * np.stack(
        (
            rotation[2, 1] - rotation[1, 2],
            rotation[0, 2] - rotation[2, 0],
            rotation[1, 0] - rotation[0, 1],
        )
    )
    sine = np.sqrt(np.einsum("i...,i...->...", vee, vee))
    cosine = 0.5 * (rotation[0, 0] + rotation[1, 1] + rotation[2, 2] - 1.0)
    scale = np.ones_like(sine)
    np.divide(np.arctan2(sine, cosine), sine, out=scale, where=sine > SMALL_SINE)
    vectors = vee * scale
    quat, vector = np.empty(4), np.empty(3)
    for index in zip(*np.nonzero(cosine < NEAR_PI_COSINE), strict=True):
        mujoco.mju_mat2Quat(quat, np.ascontiguousarray(rotation[(..., *index)]).ravel())
        mujoco.mju_quat2Vel(vector, quat, 1.0)
        vectors[(..., *index)] = vector
    return vectors


def pose_errors(
    kinematics: tuple[np.ndarray, ...], target_pos: np.ndarray, target_rot: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """The sole errors of `qwalk.kinematics.ik.LegIK._squared_errors`, batched.

    Returns:
        (6, 2, m) errors ``[target_pos - pos; rotation vector of target · rotᵀ]`` per sole,
        and (2, m) the largest squared position [m²] and rotation [rad²] error of the two soles
        per tick.
    """
    pos, rot = kinematics[:2]
    rotation = rotation_vectors(np.einsum("ij...,kj...->ik...", target_rot, rot))
    error = np.concatenate((target_pos - pos, rotation))
    squares = error * error
    squared = np.stack((squares[:3].sum(axis=0), squares[3:].sum(axis=0)))
    return error, squared.max(axis=1)


def interpolate(q: np.ndarray, keys: np.ndarray, between: np.ndarray) -> np.ndarray:
    """Ticks `between` of `q` (..., T) by cubic Hermite interpolation of the ticks `keys`.

    The tangent at a keyframe is the mean slope of its two intervals (one-sided at the ends),
    as in a Catmull-Rom spline. A walk's joint trajectories are smooth, so this guess is off
    by O(h⁴) against linear interpolation's O(h²), and most ticks then need only one Newton
    step. `keys` is sorted and brackets every tick of `between`.
    """
    values = q[..., keys]
    slopes = np.diff(values, axis=-1) / np.diff(keys)
    tangents = np.concatenate(
        (slopes[..., :1], 0.5 * (slopes[..., 1:] + slopes[..., :-1]), slopes[..., -1:]), axis=-1
    )
    right = np.searchsorted(keys, between)
    left = right - 1
    width = keys[right] - keys[left]
    u = (between - keys[left]) / width
    return (
        (1.0 + 2.0 * u) * (1.0 - u) ** 2 * values[..., left]
        + u * (1.0 - u) ** 2 * width * tangents[..., left]
        + u**2 * (3.0 - 2.0 * u) * values[..., right]
        + u**2 * (u - 1.0) * width * tangents[..., right]
    )


def cholesky_solve(matrix: np.ndarray, vector: np.ndarray) -> np.ndarray:
    """``matrix⁻¹ vector`` for symmetric positive definite (n, n, ...) matrices, (n, ...) vectors.

    A Cholesky factorisation written out over the small n with the batch in the trailing
    axes: a few dozen whole-batch numpy operations, cheaper than `np.linalg.solve`'s one LAPACK
    call per tiny matrix. Only the lower triangle of the factor is read.
    """
    factor, x = matrix.copy(), vector.copy()
    size = len(factor)
    for j in range(size):
        factor[j, j] = np.sqrt(factor[j, j])
        factor[j + 1 :, j] /= factor[j, j]
        factor[j + 1 :, j + 1 :] -= factor[j + 1 :, None, j] * factor[None, j + 1 :, j]
    for j in range(size):  # L y = b
        x[j] /= factor[j, j]
        x[j + 1 :] -= factor[j + 1 :, j] * x[j]
    for j in reversed(range(size)):  # Lᵀ x = y
        x[j] /= factor[j, j]
        x[:j] -= factor[j, :j] * x[j]
    return x
