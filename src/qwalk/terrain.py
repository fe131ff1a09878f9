"""The one terrain of qwalk: artificial grass like that of the RoboCup HLVS, and the world options.

Every robot walks on the same floor, so that the figures of different robots compare. The HLVS
Webots world uses artificial grass with Coulomb friction 0.5 and a soft contact (ODE ``softCFM``
0.03): the feet sink slightly into the grass. :data:`GRASS` mimics it in MuJoCo terms; all its
numbers live here. :func:`add_to_spec` lays the flat floor; :func:`add_heightfield` puts a height
field with the same contact settings in its place (the rough-ground benchmark).

The soft contact: MuJoCo makes each contact a soft constraint with a time constant ``solref[0]``
[s], a damping ratio ``solref[1]`` and an impedance ``d`` that grows with the penetration from
``solimp[0]`` at the surface to ``solimp[1]`` at ``solimp[2]`` [m] deep. A contact settles where
its softness ``(1 - d) / d`` balances the load: with ``d`` 0.01 at the surface and 0.95 at 7.5 mm
the grass gives way under the first millimetres and stiffens below. MuJoCo's soft contacts set an
acceleration, not a stiffness, so the sink hardly depends on the robot's mass.

Friction that holds: the friction rows share the normal row's softness, so with the pyramidal
cone a foot loaded well inside its friction cone still creeps (a Wolfgang foot, 7 kg on 0.199 x
0.106 m, creeps 130 mm/s under 0.8 μ·N). The elliptic cone with ``impratio`` 100 makes friction
100 times stiffer than the normal contact, which stays soft. Measured (MuJoCo 4.1.0, 2 ms step;
box pushed after 0.5 s settling, speed over the last 2 of 2.5 s; cost = µs per ``mj_step`` of a
6 s Wolfgang walk at 0.15 m/s replayed open loop, median of 7 interleaved runs in one process,
±10 % on the shared machine; slip = load-weighted speed of the sole contact points, default gait
at 0.2 m/s, single support):

============================== =========== =========== ======== ============= ===========
grass                          creep 0.8μN slide 1.2μN box sink cost per step slip single
============================== =========== =========== ======== ============= ===========
old: pyramidal                 130 mm/s    2.07 m/s    2.6 mm   18.6 µs ×1.00 0.040 m/s
elliptic, impratio 100         0.17 mm/s   1.96 m/s    4.3 mm   22.1 µs ×1.19 0.0065 m/s
elliptic, noslip 2             0.000 mm/s  1.96 m/s    4.3 mm   26.3 µs ×1.41 0.0070 m/s
elliptic, impratio 100, cond 4 0.17 mm/s   1.96 m/s    4.3 mm   24.6 µs ×1.32 —
============================== =========== =========== ======== ============= ===========

(solimp width 10 mm there.) ``impratio`` 100 is chosen: it meets < 1 mm/s with the same walking
slip as the noslip pass at less than half its extra cost, which the 1-hour recipe budget needs.
A standing Wolfgang's soles drift 0.03 mm/s (old 0.26). Torsional friction (condim 4) adds
another 10 % and changed nothing measurable: a flat foot has several contact points, whose sliding
friction already resists turning; the OP3 ``best.yaml`` over-turns by the same 14-17 % at 1-2
rad/s on the old contact, the new one and with condim 4, so that is the gait, not foot spin. The
elliptic cone sinks deeper than the pyramidal one (whose friction rows stiffen the normal
direction too), so the impedance width went from 10 to 7.5 mm to keep the robots' sink: the box
now sinks 3.4 mm, creeps 0.14 mm/s at 0.8 μ·N and slides 1.96 m/s at 1.2 μ·N.
``tests/test_terrain.py`` measures and checks creep, slide, sink and the standing drift (its
``_pushed_box`` is the box above); ``qwalk bench --section loop`` reports ``raw_physics_us``, the
bare ``mj_step`` cost of a control tick on this grass (one model, so no ratio).

Measured sink of :data:`GRASS` (sole site below the floor surface, robot standing in its bent-knee
pose under its own servos, after 5 s; ``tests/robots/test_robots.py`` checks 2-5 mm):

========== ======== ========
robot      mass     sink
========== ======== ========
op3        3.15 kg  3.5 mm
wolfgang   6.12 kg  4.1 mm
========== ======== ========
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np

from qwalk.errors import ParameterError
from qwalk.field import add_field_material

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
        rgba: Mean colour of the grass (green); the floor shows a field drawn on it
            (:mod:`qwalk.field`, visual only).
        timestep: Simulation step [s].
        integrator: ``euler``, ``implicitfast``, ``implicit`` or ``rk4``.
        cone: Friction cone, ``pyramidal`` or ``elliptic``.
        impratio: Ratio of frictional to normal constraint impedance [-] (MuJoCo ``impratio``;
            only with the elliptic cone): above 1 the friction is stiffer than the normal contact.
        noslip_iterations: Iterations of MuJoCo's noslip post-pass, which removes the slip the
            soft friction constraints leave inside the cone (0: off).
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
    impratio: float
    noslip_iterations: int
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
        if self.impratio <= 0:
            raise ParameterError(f"impratio must be positive, got {self.impratio}")
        if self.noslip_iterations < 0:
            raise ParameterError(f"noslip_iterations must be >= 0, got {self.noslip_iterations}")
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
    # 0.01 at the surface to 0.95 at 7.5 mm deep, so a standing robot sinks 3.5-4 mm.
    solref=(0.02, 1.0),
    solimp=(0.01, 0.95, 0.0075, 0.5, 2.0),
    priority=1,
    rgba=(0.22, 0.55, 0.20, 1.0),
    timestep=0.002,
    # implicitfast integrates the joint damping of the servos implicitly: stable at 2 ms for
    # small, light robots where Euler needs damping / armature tuning, at the cost of Euler.
    integrator="implicitfast",
    # Friction that holds (module docstring): the elliptic cone, with friction 100 times stiffer
    # than the soft normal contact. noslip_iterations 2 holds as well but costs twice the extra.
    # Newton needs 1-2 iterations per step on these robots; the caps (MuJoCo's defaults: 100 /
    # 50) only bound the worst case.
    cone="elliptic",
    impratio=100.0,
    noslip_iterations=0,
    iterations=20,
    ls_iterations=10,
)
"""The HLVS artificial grass and qwalk's simulation options (2 ms step)."""


def add_to_spec(spec: mujoco.MjSpec, terrain: Terrain = GRASS) -> mujoco.MjSpec:
    """Add the floor, a light and the simulation options of ``terrain`` to ``spec`` (in place).

    The floor's material shows the lines of a KidSize field on the grass (:mod:`qwalk.field`):
    a visual property only, which no contact reads.

    The floor is an infinite plane at z = 0 named ``floor`` with ``contype=1 conaffinity=3``: it
    touches the feet (contype 1) and every other robot geom (contype 2).

    Args:
        spec: The robot's spec; modified in place.
        terrain: The terrain to add.

    Returns:
        The same ``spec``, for chaining.
    """
    add_field_material(spec, _material(terrain), terrain.rgba[:3])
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
    option.impratio = terrain.impratio
    option.noslip_iterations = terrain.noslip_iterations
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
