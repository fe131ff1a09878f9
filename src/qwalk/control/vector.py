"""`VectorWalkController`: one `WalkController` per sub-env of a Gymnasium vector env."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from qwalk.control.controller import DEFAULT_CONTROL_DT, WalkController
from qwalk.errors import ParameterError

if TYPE_CHECKING:
    from collections.abc import Mapping

    from qwalk.control.config import StabilizerConfig
    from qwalk.gait import WalkParams
    from qwalk.kinematics import IKMethod
    from qwalk.robots import Robot

__all__ = ["VectorWalkController"]


class VectorWalkController:
    """The walk as the policy of ``gymnasium.make_vec("QuinticWalk-v0", num_envs=N)``.

    A vector env batches the observations: each key holds an (N, ...) array. :meth:`act`
    hands row ``i`` to the ``i``-th :class:`WalkController` and stacks their actions (N, nu).
    Sub-envs run Gymnasium's default autoreset (``NEXT_STEP``): after a step that ends the
    episode of sub-env ``i``, the next step resets it and ignores its action. Pass that step's
    ``terminated | truncated`` as ``done`` to the next :meth:`act`: the controller of a
    resetting sub-env starts over and sends its last action (ignored), so that its first tick
    is the first observation of the new episode.

    Example::

        robot = qwalk.load_robot("wolfgang")
        envs = gymnasium.make_vec("QuinticWalk-v0", num_envs=4, vectorization_mode="sync")
        policy = VectorWalkController(robot, num_envs=4, control_dt=0.008)
        obs, _ = envs.reset(seed=0, options={"command": (0.2, 0.0, 0.0)})
        done = np.zeros(4, dtype=bool)
        for _ in range(1250):
            obs, reward, terminated, truncated, _ = envs.step(policy.act(obs, done))
            done = terminated | truncated

    Args:
        robot, params, control_dt, ik_method, stabilizer: as for :class:`WalkController`, the
            same for every sub-env.
        num_envs: the number of sub-envs ``N`` (at least 1).

    Attributes:
        controllers: the ``N`` controllers, in sub-env order.
    """

    def __init__(
        self,
        robot: Robot,
        params: WalkParams | None = None,
        *,
        num_envs: int,
        control_dt: float = DEFAULT_CONTROL_DT,
        ik_method: IKMethod = "newton",
        stabilizer: StabilizerConfig | None = None,
    ) -> None:
        if num_envs < 1:
            raise ParameterError(f"num_envs must be at least 1, got {num_envs}")
        self.controllers = tuple(
            WalkController(
                robot, params, control_dt=control_dt, ik_method=ik_method, stabilizer=stabilizer
            )
            for _ in range(num_envs)
        )
        self._last_actions: list[np.ndarray | None] = [None] * num_envs

    def reset(self) -> None:
        """Every controller back to a standing start (after ``envs.reset``)."""
        for controller in self.controllers:
            controller.reset()
        self._last_actions = [None] * len(self.controllers)

    def act(
        self, observations: Mapping[str, np.ndarray], done: np.ndarray | None = None
    ) -> np.ndarray:
        """(N, nu) joint position targets [rad] for the batched ``observations``.

        Args:
            observations: the vector env's observation, each key an (N, ...) array.
            done: (N,) the last step's ``terminated | truncated`` (None: no sub-env resets).
        """
        actions = []
        for i, controller in enumerate(self.controllers):
            last = self._last_actions[i]
            if done is not None and done[i] and last is not None:
                controller.reset()  # this step resets the sub-env and ignores its action
                action = last
            else:
                action = controller.act({key: value[i] for key, value in observations.items()})
            self._last_actions[i] = action
            actions.append(action)
        return np.stack(actions)
