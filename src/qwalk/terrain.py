"""The one terrain of qwalk: artificial grass like that of the RoboCup HLVS, and the world options.

Every robot walks on the same floor, so that the figures of different robots compare. The HLVS
Webots world uses artificial grass with Coulomb friction 0.5 and a soft contact (ODE ``softCFM``
0.03): the feet sink slightly into the grass. :data:`GRASS` mimics it in MuJoCo terms; all its
numbers live here. :func:`add_to_spec` lays the flat floor; :func:`add_heightfield` puts a height
field with the same contact settings in its place (the rough-ground benchmark).

The soft contact: MuJoCo makes each contact a soft constraint with a time constant ``solref[0]``
[s], a damping ratio ``solref[1]`` and an impedance ``d`` that grows with the penetration from
``solimp[0]`` at the surface to ``solimp[1]`` at ``solimp[2]`` [m] deep. A contact settles where
its softness ``(1 - d) / d`` balances the load: with ``d`` 0.01 at the surface and 0.95 at 10 mm
the grass gives way under the first millimetres and stiffens below. MuJoCo's soft contacts set an
acceleration, not a stiffness, so the sink hardly depends on the robot's mass.

Measured sink of :data:`GRASS` (sole site below the floor surface, robot standing in its bent-knee
pose under its own servos, after 5 s; ``tests/test_robots.py`` checks 2-5 mm):

========== ======== ========
robot      mass     sink
========== ======== ========
op3        3.15 kg  3.2 mm
wolfgang   6.12 kg  3.8 mm
========== ======== ========
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np

from qwalk.errors import ParameterError

__all__ = ["GRASS", "MIN_FIELD_HEIGHT", "Terrain", "add_heightfield", "add_to_spec"]

_INTEGRATORS = {
    "euler": mujoco.mjtIntegrator.mjINT_EULER,
    "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST,
    "implicit": mujoco.mjtIntegrator.mjINT_IMPLICIT,
    "rk4": mujoco.mjtIntegrator.mjINT_RK4,
}
_CONES = {
    "pyramidal": mujoco.mjtCone.mjCONE_PYRAMIDAL,
    "elliptic": mujoco.mjtCone.mjCONE_ELLIPTIC,
}
_CONDIMS = (1, 3, 4, 6)
MIN_FIELD_HEIGHT = 1e-6
"""Smallest height of a height field [m]: MuJoCo needs a positive size, so 0 becomes this."""


@dataclass(frozen=True, kw_only=True)
class Terrain:
    """A flat floor with its contact parameters, and the simulation options that go with it.

    The floor geom gets ``priority`` above every robot geom, so MuJoCo uses the floor's friction,
    ``condim``, ``solref`` and ``solimp`` for every foot contact whatever the robot's own geoms say.

    Attributes:
        name: Name of the terrain (the floor geom is called ``floor``).
        friction: (sliding [-], torsional [m], rolling [m]) friction coefficients of the floor.
        condim: Contact dimensionality: 3 = sliding friction only (what the HLVS ODE world does);
            4 adds torsional, 6 adds rolling friction.
        solref: (time constant [s], damping ratio [-]) of the soft contact.
        solimp: (dmin, dmax, width [m], midpoint, power) impedance of the soft contact.
        priority: Geom priority of the floor (above the robots' default 0).
        rgba: Colour of the floor material (grass green).
        timestep: Simulation step [s].
        integrator: ``euler``, ``implicitfast``, ``implicit`` or ``rk4``.
        cone: Friction cone, ``pyramidal`` or ``elliptic``.
        iterations: Maximum iterations of the constraint solver (Newton).
        ls_iterations: Maximum line-search iterations of the solver.
    """

    name: str
    friction: tuple[float, float, float]
    condim: int
    solref: tuple[float, float]
    solimp: tuple[float, float, float, float, float]
    priority: int
    rgba: tuple[float, float, float, float]
    timestep: float
    integrator: str
    cone: str
    iterations: int
    ls_iterations: int

    def __post_init__(self) -> None:
        if len(self.friction) != 3 or min(self.friction) < 0:
            raise ParameterError(f"friction must be 3 non-negative numbers, got {self.friction}")
        if self.condim not in _CONDIMS:
            raise ParameterError(f"condim must be one of {_CONDIMS}, got {self.condim}")
        if len(self.solref) != 2 or self.solref[0] < 2 * self.timestep:
            raise ParameterError(
                f"solref must be (time constant >= 2 timesteps, damping ratio), got {self.solref}"
            )
        if len(self.solimp) != 5 or not 0 < self.solimp[0] <= self.solimp[1] < 1:
            raise ParameterError(f"solimp must be (dmin <= dmax in (0, 1), ...), got {self.solimp}")
        if self.timestep <= 0:
            raise ParameterError(f"timestep must be positive, got {self.timestep}")
        if self.integrator not in _INTEGRATORS:
            raise ParameterError(f"integrator must be one of {sorted(_INTEGRATORS)}")
        if self.cone not in _CONES:
            raise ParameterError(f"cone must be one of {sorted(_CONES)}")
        if self.iterations < 1 or self.ls_iterations < 1:
            raise ParameterError("iterations and ls_iterations must be at least 1")


GRASS = Terrain(
    name="grass",
    # Coulomb friction 0.5 of the HLVS grass; torsional and rolling are small and only matter with
    # condim 4 / 6. A flat foot has several contact points, whose sliding friction resists
    # turning already, so condim 3 (like ODE in Webots) is enough and the cheapest.
    friction=(0.5, 0.005, 0.0001),
    condim=3,
    # Soft grass: 20 ms time constant (10 steps), critically damped; the impedance ramps from
    # 0.01 at the surface to 0.95 at 10 mm deep, so a standing robot sinks 3-4 mm.
    solref=(0.02, 1.0),
    solimp=(0.01, 0.95, 0.01, 0.5, 2.0),
    priority=1,
    rgba=(0.22, 0.55, 0.20, 1.0),
    timestep=0.002,
    # implicitfast integrates the joint damping of the servos implicitly: stable at 2 ms for
    # small, light robots where Euler needs damping / armature tuning, at the cost of Euler.
    integrator="implicitfast",
    # For speed: the pyramidal cone (measured 15-25 % more steps/s than elliptic) and condim 3
    # (10-20 % more than condim 4, 30-50 % more than 6). Newton needs 1-2 iterations per step on
    # these robots; the caps (MuJoCo's defaults: 100 / 50) only bound the worst case.
    cone="pyramidal",
    iterations=20,
    ls_iterations=10,
)
"""The HLVS artificial grass and qwalk's simulation options (2 ms step)."""


def add_to_spec(spec: mujoco.MjSpec, terrain: Terrain = GRASS) -> mujoco.MjSpec:
    """Add the floor, a light and the simulation options of ``terrain`` to ``spec`` (in place).

    The floor is an infinite plane at z = 0 named ``floor`` with ``contype=1 conaffinity=3``: it
    touches the feet (contype 1) and every other robot geom (contype 2).

    Args:
        spec: The robot's spec; modified in place.
        terrain: The terrain to add.

    Returns:
        The same ``spec``, for chaining.
    """
    spec.add_material(name=_material(terrain), rgba=list(terrain.rgba), reflectance=0.0)
    spec.worldbody.add_geom(
        name="floor",
        type=mujoco.mjtGeom.mjGEOM_PLANE,
        size=[0.0, 0.0, 0.05],
        group=0,
        **_contact(terrain),
    )
    spec.worldbody.add_light(
        name=f"{terrain.name}_light",
        pos=[0.0, 0.0, 3.0],
        dir=[0.0, 0.0, -1.0],
        type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL,
        castshadow=True,
    )
    option = spec.option
    option.timestep = terrain.timestep
    option.integrator = _INTEGRATORS[terrain.integrator]
    option.cone = _CONES[terrain.cone]
    option.solver = mujoco.mjtSolver.mjSOL_NEWTON
    option.iterations = terrain.iterations
    option.ls_iterations = terrain.ls_iterations
    return spec


def add_heightfield(
    spec: mujoco.MjSpec,
    heights: np.ndarray,
    *,
    extent: tuple[tuple[float, float], tuple[float, float]],
    height: float,
    base: float,
    terrain: Terrain = GRASS,
    name: str = "grass_field",
) -> mujoco.MjSpec:
    """Add a height field with the floor's contact settings to a spec that has the floor (in place).

    The flat floor of :func:`add_to_spec` stays visible but no longer collides: the field
    replaces it as the ground.

    Args:
        spec: A spec that went through :func:`add_to_spec` with ``terrain``; modified in place.
        heights: (nrow, ncol) heights in [0, 1]; rows run along y, columns along x (MuJoCo's
            layout).
        extent: ((x0, x1), (y0, y1)) world ranges the field covers [m].
        height: Height of a 1 in ``heights`` [m] (change it later through
            ``model.hfield_size[i, 2]``); at least :data:`MIN_FIELD_HEIGHT`.
        base: Thickness of the field below z = 0 [m].
        terrain: The terrain whose contact parameters the field takes.
        name: Name of the height-field asset and of its geom.

    Returns:
        The same ``spec``, for chaining.
    """
    floor = spec.geom("floor")
    floor.contype = 0
    floor.conaffinity = 0
    (x0, x1), (y0, y1) = extent
    nrow, ncol = heights.shape
    spec.add_hfield(
        name=name,
        size=[0.5 * (x1 - x0), 0.5 * (y1 - y0), max(height, MIN_FIELD_HEIGHT), base],
        nrow=nrow,
        ncol=ncol,
        userdata=np.asarray(heights, dtype=float).ravel().tolist(),
    )
    spec.worldbody.add_geom(
        name=name,
        type=mujoco.mjtGeom.mjGEOM_HFIELD,
        hfieldname=name,
        pos=[0.5 * (x0 + x1), 0.5 * (y0 + y1), 0.0],
        **_contact(terrain),
    )
    return spec


def _material(terrain: Terrain) -> str:
    return f"{terrain.name}_material"


def _contact(terrain: Terrain) -> dict[str, Any]:
    """The ground's geom settings, one definition for the floor and a height field: the contact
    parameters of ``terrain``, the collision bits of :func:`add_to_spec` and the material."""
    return {
        "contype": 1,
        "conaffinity": 3,
        "condim": terrain.condim,
        "priority": terrain.priority,
        "friction": list(terrain.friction),
        "solref": list(terrain.solref),
        "solimp": list(terrain.solimp),
        "material": _material(terrain),
    }
