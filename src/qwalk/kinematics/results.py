"""What `LegIK` returns: `IKResult` for one solve, `BatchIKResult` for a batch of ticks."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from qwalk.errors import ParameterError

__all__ = ["BatchIKResult", "IKResult"]


@dataclass(frozen=True, kw_only=True)
class IKResult:
    """The outcome of one `LegIK.solve`.

    Attributes:
        q: (n_left + n_right,) leg joint angles [rad] (or [m] for slide joints), in the order
            ``robot.leg_joints["left"] + robot.leg_joints["right"]``.
        position_error: [m] largest distance between a sole site and its target, by forward
            kinematics of `q`.
        rotation_error: [rad] largest rotation angle between a sole site and its target.
        iterations: solver iterations used (0 when the warm start was already within tolerance).
    """

    q: np.ndarray
    position_error: float
    rotation_error: float
    iterations: int

    def __post_init__(self) -> None:
        if self.q.ndim != 1:
            raise ParameterError(f"IKResult.q must be one-dimensional, got shape {self.q.shape}")
        if self.position_error < 0.0 or self.rotation_error < 0.0 or self.iterations < 0:
            raise ParameterError("IKResult errors and iterations must be non-negative")


@dataclass(frozen=True, kw_only=True)
class BatchIKResult:
    """The outcome of one `LegIK.solve_batch`: one `IKResult` per tick, as arrays.

    Attributes:
        q: (T, n_left + n_right) leg joint angles [rad] (or [m]), leg order as `IKResult.q`.
        position_error: (T,) [m] largest sole position error per tick, by forward kinematics.
        rotation_error: (T,) [rad] largest sole rotation error per tick.
        iterations: (T,) Newton steps each tick took from its initial guess (the seed for a
            keyframe, the interpolation of its neighbours otherwise).
    """

    q: np.ndarray
    position_error: np.ndarray
    rotation_error: np.ndarray
    iterations: np.ndarray

    def __post_init__(self) -> None:
        ticks = self.q.shape[0] if self.q.ndim == 2 else -1
        if any(a.shape != (ticks,) for a in self._per_tick()):
            raise ParameterError(
                f"BatchIKResult needs q of shape (T, n) and (T,) errors and iterations, got "
                f"{self.q.shape} and {[a.shape for a in self._per_tick()]}"
            )

    def _per_tick(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return self.position_error, self.rotation_error, self.iterations

    def tick(self, index: int) -> IKResult:
        """The `IKResult` of one tick (for code that reports a single solve)."""
        return IKResult(
            q=self.q[index].copy(),
            position_error=float(self.position_error[index]),
            rotation_error=float(self.rotation_error[index]),
            iterations=int(self.iterations[index]),
        )
