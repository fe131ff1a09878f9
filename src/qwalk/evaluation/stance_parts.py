"""Where in a stance the feet slide: the slide per stance of :mod:`plausibility`, taken apart.

Issue 17's slide per stance (the load-weighted slip of a loaded foot's contact points integrated
over one continuous stance) says how far the feet skate, not when. :func:`stance_parts` splits
each stance's path into the first and last :data:`EDGE_SECONDS` (touchdown and lift-off) and the
rest, and into the rows where the other foot is loaded too (double support) and where it is not;
it also gives the foot's slip on its first loaded row (how fast it meets the grass). Measured
with it on Wolfgang (``docs/slide17.md``): the landing foot meets the grass at 0.4-0.7 m/s in the
optimized walk, so most of the slide is touchdown, in double support.

Same rows, same definitions (``LOAD_MIN``, contact slots) as
:func:`~qwalk.evaluation.plausibility.plausibility`; only whole stances count (a stance cut by
the ends of the rows has no real touchdown or lift-off), so the total here can differ a little
from ``slide_per_stance``.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from qwalk.evaluation.plausibility import LOAD_MIN
from qwalk.robots import PlausibilitySensors

__all__ = ["EDGE_SECONDS", "StanceParts", "stance_parts"]

EDGE_SECONDS = 0.04
"""Length of the touchdown and the lift-off part of a stance [s]: 5 ticks at 125 Hz, about the
time a landing foot takes to stop on the grass."""
_FORCE_N, _VEL_T = 1, slice(5, 7)


@dataclass(frozen=True, kw_only=True)
class StanceParts:
    """Mean path of a loaded foot's contact points per whole stance, by part [cm]."""

    touchdown: float
    """In the first :data:`EDGE_SECONDS` of the stance [cm]."""
    middle: float
    """Between touchdown and lift-off [cm]."""
    lift_off: float
    """In the last :data:`EDGE_SECONDS` [cm]."""
    double: float
    """On rows where the other foot is loaded too [cm]."""
    single: float
    """On rows where it is not [cm]."""
    landing_slip: float
    """The foot's slip on the first loaded row of its stance, mean over stances [m/s]."""
    stances: int
    """Whole stances counted."""

    @property
    def total(self) -> float:
        """Mean slide per whole stance [cm] (touchdown + middle + lift-off)."""
        return self.touchdown + self.middle + self.lift_off

    def to_dict(self) -> dict[str, float]:
        return {**asdict(self), "total": self.total}


def stance_parts(sensors: PlausibilitySensors, sensordata: np.ndarray, dt: float) -> StanceParts:
    """The parts of the module docstring from (T, nsensordata) rows, one per tick ``dt`` [s]."""
    slots = sensordata[:, sensors.slots]
    normal = np.clip(slots[..., _FORCE_N], 0.0, None)
    load = normal.sum(axis=-1)
    moving = (normal * np.linalg.norm(slots[..., _VEL_T], axis=-1)).sum(axis=-1)
    slip = np.divide(moving, load, out=np.zeros_like(load), where=load > 0)
    loaded = load > LOAD_MIN * sensors.weight
    both = loaded.all(axis=1)
    edge = max(1, round(EDGE_SECONDS / dt))
    rows = [
        _parts(slip[a:b, foot] * dt, both[a:b], edge)
        for foot in range(loaded.shape[1])
        for a, b in _whole_stances(loaded[:, foot])
    ]
    if not rows:
        return StanceParts(
            touchdown=0.0, middle=0.0, lift_off=0.0, double=0.0, single=0.0,
            landing_slip=0.0, stances=0,
        )  # fmt: skip
    mean = np.mean(rows, axis=0)
    centimetres = 100.0 * mean[:5]
    return StanceParts(
        touchdown=float(centimetres[0]),
        middle=float(centimetres[1]),
        lift_off=float(centimetres[2]),
        double=float(centimetres[3]),
        single=float(centimetres[4]),
        landing_slip=float(mean[5]) / dt,
        stances=len(rows),
    )


def _whole_stances(loaded: np.ndarray) -> list[tuple[int, int]]:
    """(start, end) rows of each stance that starts and ends inside the rows."""
    edges = np.diff(loaded.astype(np.int8))
    starts = np.flatnonzero(edges == 1) + 1
    ends = np.flatnonzero(edges == -1) + 1
    return [(a, int(ends[ends > a][0])) for a in starts if (ends > a).any()]


def _parts(path: np.ndarray, both: np.ndarray, edge: int) -> tuple[float, ...]:
    """Touchdown, middle, lift-off, double, single path [m] and the first row's path [m] of one
    stance's per-row path; the edges are shared out so that a short stance is not counted
    twice."""
    n = len(path)
    head = min(edge, n)
    tail = min(edge, n - head)
    return (
        float(path[:head].sum()),
        float(path[head : n - tail].sum()),
        float(path[n - tail :].sum()),
        float(path[both].sum()),
        float(path[~both].sum()),
        float(path[0]),
    )
