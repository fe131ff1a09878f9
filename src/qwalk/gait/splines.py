"""Quintic splines: a scalar C2 spline through (t, position, velocity, acceleration) knots and a 6-D
pose spline (x, y, z, roll, pitch, yaw) built from six of them.

Every interval between two consecutive knots is the quintic polynomial that matches position,
velocity and acceleration at both ends, so the spline is continuous up to the second derivative at
every knot whose neighbouring interval is longer than :data:`MIN_INTERVAL`. Intervals of
:data:`MIN_INTERVAL` or less are skipped: two knots at (almost) the same time make a step from the
first knot's values to the second's, which is how the walk engine switches a signal instantly.

The scalar methods (:meth:`QuinticSpline.pos`, :meth:`QuinticSpline.state`) are the per-tick hot
path of the walk engine and use plain floats; calling a spline with an array evaluates many times at
once with numpy (plots, precomputation).
"""

from __future__ import annotations

import math
from bisect import bisect_right
from collections.abc import Iterable, Sequence
from itertools import pairwise
from operator import itemgetter

import numpy as np

__all__ = ["MIN_INTERVAL", "Knot", "PoseSpline", "QuinticSpline", "State6"]

MIN_INTERVAL = 1e-5
"""Intervals between knots of this length [s] or shorter are skipped (they make a step)."""

POSE_AXES = ("x", "y", "z", "roll", "pitch", "yaw")
"""Axis order of a :class:`PoseSpline`: position [m] then RPY Euler angles [rad]."""

Knot = tuple[float, float, float, float]
"""A knot ``(t [s], position, velocity [/s], acceleration [/s²])``."""

State6 = tuple[tuple[float, float, float], ...]
"""Six ``(pos, vel, acc)`` triples in the axis order x, y, z, roll, pitch, yaw (a pose state)."""


def _quintic_coefficients(
    duration: float, p1: float, v1: float, a1: float, p2: float, v2: float, a2: float
) -> tuple[float, float, float, float, float, float]:
    """Coefficients c0..c5 of p(τ) = Σ c_k τ^k on τ ∈ [0, duration] matching both ends' p, v, a."""
    d = duration
    d2 = d * d
    dp = p2 - p1
    c3 = (20.0 * dp - (8.0 * v2 + 12.0 * v1) * d - (3.0 * a1 - a2) * d2) / (2.0 * d2 * d)
    c4 = (-30.0 * dp + (14.0 * v2 + 16.0 * v1) * d + (3.0 * a1 - 2.0 * a2) * d2) / (2.0 * d2 * d2)
    c5 = (12.0 * dp - 6.0 * (v2 + v1) * d - (a1 - a2) * d2) / (2.0 * d2 * d2 * d)
    return (p1, v1, 0.5 * a1, c3, c4, c5)


class QuinticSpline:
    """A piecewise quintic function of time through knots ``(t, pos, vel, acc)``.

    Knots are sorted by time with a stable sort, so knots at equal times keep the order in which
    they were given; an interval of :data:`MIN_INTERVAL` or less between consecutive knots has no
    polynomial, which makes a step from the earlier knot to the later one. At a step time the later
    polynomial applies (the spline is right-continuous). Evaluation before the first polynomial or
    after the last one is clamped: it returns the values (position, velocity, acceleration) at that
    end.

    Args:
        knots: ``(t [s], position)`` pairs or ``(t, position, velocity, acceleration)`` tuples;
            velocity and acceleration default to 0. At least one knot; all values finite.

    Raises:
        ValueError: no knot, a knot of the wrong length or a non-finite value.
    """

    __slots__ = ("_coeffs", "_knots", "_piece", "_starts", "_t_first", "_t_last")

    def __init__(self, knots: Iterable[Sequence[float]]) -> None:
        full: list[Knot] = []
        for knot in knots:
            if len(knot) == 2:
                t, p = knot
                v = a = 0.0
            elif len(knot) == 4:
                t, p, v, a = knot
            else:
                raise ValueError(f"a knot is (t, pos) or (t, pos, vel, acc), got {tuple(knot)}")
            if not (
                math.isfinite(t) and math.isfinite(p) and math.isfinite(v) and math.isfinite(a)
            ):
                raise ValueError(f"knot values must be finite, got {tuple(knot)}")
            full.append((float(t), float(p), float(v), float(a)))
        if not full:
            raise ValueError("a spline needs at least one knot")
        full.sort(key=itemgetter(0))
        starts: list[float] = []
        coeffs: list[tuple[float, float, float, float, float, float]] = []
        ends: list[float] = []
        for (t1, p1, v1, a1), (t2, p2, v2, a2) in pairwise(full):
            duration = t2 - t1
            if duration > MIN_INTERVAL:
                starts.append(t1)
                ends.append(t2)
                coeffs.append(_quintic_coefficients(duration, p1, v1, a1, p2, v2, a2))
        if not coeffs:
            # One knot, or all knots within MIN_INTERVAL: the spline holds the last knot's value.
            t_last, p_last = full[-1][0], full[-1][1]
            starts, ends, coeffs = [t_last], [t_last], [(p_last, 0.0, 0.0, 0.0, 0.0, 0.0)]
        self._knots = tuple(full)
        self._starts = starts
        self._coeffs = coeffs
        self._t_first = starts[0]
        self._t_last = ends[-1]
        self._piece = (math.inf, -math.inf, coeffs[0])  # (start, end, coefficients): none yet

    @property
    def knots(self) -> tuple[Knot, ...]:
        """The knots ``(t [s], pos, vel, acc)`` in time order (stable for equal times)."""
        return self._knots

    @property
    def t_min(self) -> float:
        """Start of the first polynomial [s]; earlier times are clamped to it."""
        return self._t_first

    @property
    def t_max(self) -> float:
        """End of the last polynomial [s]; later times are clamped to it."""
        return self._t_last

    def _locate(self, t: float) -> tuple[tuple[float, float, float, float, float, float], float]:
        """Coefficients of the polynomial covering time ``t`` and the local time τ [s] in it."""
        if t <= self._t_first:
            return self._coeffs[0], 0.0
        if t >= self._t_last:
            i = len(self._starts) - 1
            return self._coeffs[i], self._t_last - self._starts[i]
        starts = self._starts
        i = bisect_right(starts, t) - 1
        end = starts[i + 1] if i + 1 < len(starts) else self._t_last
        self._piece = (starts[i], end, self._coeffs[i])
        return self._coeffs[i], t - starts[i]

    def pos(self, t: float) -> float:
        """Position at time ``t`` [s] (clamped outside the knots)."""
        # The engine's per-tick call, a dozen a tick: while t stays in the polynomial of the
        # last search (the walk's time moves on by a tick), the search is skipped.
        start, end, coefficients = self._piece
        if start <= t < end:
            (c0, c1, c2, c3, c4, c5), tau = coefficients, t - start
        else:
            (c0, c1, c2, c3, c4, c5), tau = self._locate(t)
        return c0 + tau * (c1 + tau * (c2 + tau * (c3 + tau * (c4 + tau * c5))))

    def vel(self, t: float) -> float:
        """First derivative d pos/dt at time ``t`` [s] (that of the clamped end outside)."""
        (_, c1, c2, c3, c4, c5), tau = self._locate(t)
        return c1 + tau * (2.0 * c2 + tau * (3.0 * c3 + tau * (4.0 * c4 + tau * 5.0 * c5)))

    def acc(self, t: float) -> float:
        """Second derivative d² pos/dt² at time ``t`` [s] (that of the clamped end outside)."""
        (_, _, c2, c3, c4, c5), tau = self._locate(t)
        return 2.0 * c2 + tau * (6.0 * c3 + tau * (12.0 * c4 + tau * 20.0 * c5))

    def state(self, t: float) -> tuple[float, float, float]:
        """``(pos, vel, acc)`` at time ``t`` [s] in one interval search."""
        (c0, c1, c2, c3, c4, c5), tau = self._locate(t)
        return (
            c0 + tau * (c1 + tau * (c2 + tau * (c3 + tau * (c4 + tau * c5)))),
            c1 + tau * (2.0 * c2 + tau * (3.0 * c3 + tau * (4.0 * c4 + tau * 5.0 * c5))),
            2.0 * c2 + tau * (6.0 * c3 + tau * (12.0 * c4 + tau * 20.0 * c5)),
        )

    def __call__(self, t: float | np.ndarray, derivative: int = 0) -> np.ndarray:
        """Evaluate at many times at once.

        Args:
            t: times [s], any shape.
            derivative: 0 for position, 1 for velocity, 2 for acceleration.

        Returns:
            An array of the shape of ``t``.
        """
        if derivative not in (0, 1, 2):
            raise ValueError(f"derivative must be 0, 1 or 2, got {derivative}")
        times = np.asarray(t, dtype=float)
        clamped = np.minimum(np.maximum(times, self._t_first), self._t_last)
        starts = np.asarray(self._starts)
        # clamped >= starts[0], so the index is never negative (nor past the last polynomial).
        index = np.searchsorted(starts, clamped, side="right") - 1
        tau = clamped - starts[index]
        c0, c1, c2, c3, c4, c5 = np.asarray(self._coeffs).T[:, index]
        if derivative == 0:
            return c0 + tau * (c1 + tau * (c2 + tau * (c3 + tau * (c4 + tau * c5))))
        if derivative == 1:
            return c1 + tau * (2.0 * c2 + tau * (3.0 * c3 + tau * (4.0 * c4 + tau * 5.0 * c5)))
        return 2.0 * c2 + tau * (6.0 * c3 + tau * (12.0 * c4 + tau * 20.0 * c5))

    def __repr__(self) -> str:
        return f"QuinticSpline(knots={list(self._knots)!r})"


class PoseSpline:
    """Six quintic splines over x, y, z [m] and roll, pitch, yaw [rad] (RPY Euler angles, the
    rotation being Rz(yaw)·Ry(pitch)·Rx(roll)).

    Args:
        x, y, z, roll, pitch, yaw: the spline of each axis.
    """

    __slots__ = ("_axes", "pitch", "roll", "x", "y", "yaw", "z")

    def __init__(
        self,
        *,
        x: QuinticSpline,
        y: QuinticSpline,
        z: QuinticSpline,
        roll: QuinticSpline,
        pitch: QuinticSpline,
        yaw: QuinticSpline,
    ) -> None:
        self.x, self.y, self.z = x, y, z
        self.roll, self.pitch, self.yaw = roll, pitch, yaw
        self._axes = (x, y, z, roll, pitch, yaw)

    @classmethod
    def from_knots(cls, knots: Sequence[Iterable[Sequence[float]]]) -> PoseSpline:
        """Build from six knot lists in the order x, y, z, roll, pitch, yaw."""
        if len(knots) != len(POSE_AXES):
            raise ValueError(f"a pose spline needs {len(POSE_AXES)} knot lists, got {len(knots)}")
        return cls(**{name: QuinticSpline(k) for name, k in zip(POSE_AXES, knots, strict=True)})

    @property
    def axes(self) -> tuple[QuinticSpline, ...]:
        """The six splines in the order x, y, z, roll, pitch, yaw."""
        return self._axes

    def pose(self, t: float) -> tuple[float, float, float, float, float, float]:
        """``(x, y, z, roll, pitch, yaw)`` at time ``t`` [s]."""
        x, y, z, roll, pitch, yaw = self._axes
        return x.pos(t), y.pos(t), z.pos(t), roll.pos(t), pitch.pos(t), yaw.pos(t)

    def state(self, t: float) -> State6:
        """Six ``(pos, vel, acc)`` triples at time ``t`` [s], in axis order."""
        return tuple(axis.state(t) for axis in self._axes)

    def __call__(self, t: float | np.ndarray, derivative: int = 0) -> np.ndarray:
        """Evaluate at many times: an array of shape ``t.shape + (6,)`` in axis order."""
        return np.stack([axis(t, derivative) for axis in self._axes], axis=-1)
