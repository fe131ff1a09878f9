"""The fused-angle PID controllers: their gains, their config and the controller itself."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

from qwalk.control.checks import check_flag, check_nested, check_number, field_error
from qwalk.geometry import clamp

__all__ = ["PID", "PIDConfig", "PIDGains"]

PIDMode = Literal["orientation", "translation"]

PID_MODES: tuple[str, ...] = ("orientation", "translation")


@dataclass(frozen=True, kw_only=True)
class PIDGains:
    """Gains of one PID controller (``control_toolbox::Pid`` semantics).

    ``u = p·e + clamp(I, ±i_clamp) + d·ė``, ``I = ∫ i·e dt``, then ``u`` is clamped to
    ``±limit``. Units: ``u`` is rad (orientation mode) or m (translation mode), ``e`` is rad.

    Attributes:
        p: proportional gain [u/rad].
        i: integral gain [u/(rad·s)].
        d: derivative gain [u·s/rad].
        i_clamp: bound of the integral term [u] (0: no integral action).
        limit: bound of the output [u]; default 0.04 (m in translation mode: well inside the
            reach of the IK).
        antiwindup: clamp the integral state itself to ``±i_clamp`` and stop integrating while
            the output saturates; without it the state keeps integrating and only its
            contribution is clamped, so it takes as long to unwind as it took to wind up.
    """

    p: float = 0.0
    i: float = 0.0
    d: float = 0.0
    i_clamp: float = 0.0
    limit: float = 0.04
    antiwindup: bool = True

    def __post_init__(self) -> None:
        for name in ("p", "i", "d"):
            check_number(self, name)
        check_number(self, "i_clamp", lo=0.0)
        check_number(self, "limit", lo=0.0)
        check_flag(self, "antiwindup")


@dataclass(frozen=True, kw_only=True)
class PIDConfig:
    """The two fused-angle PID controllers.

    Attributes:
        active: apply the PID correction at all.
        mode: ``"translation"`` (default; the current reference and the Bit-Bots maintainers'
            choice, "works pretty well"; on Wolfgang in MuJoCo its best gains survived
            larger pushes from the front than the best orientation gains, 2.7-3.1 against
            2.0 N·s in the ``tune_pid`` grid) or ``"orientation"`` (the paper era).
        pitch: gains of the pitch controller. Default P 0.1 m/rad, D 0.01 m·s/rad, I 0, limit
            0.034 m: the ``tune_pid`` grid on Wolfgang (seeds 100-102, apart from the
            benchmark's) put P 0.2 on top by 5 % but P 0.1 is as good from the back and keeps
            twice the margin to the instability of D ≥ 0.02, where the walk rocks itself over
            with no push at all. (The reference's P 0.0035 / D 0.004 move the trunk by
            millimetres only.) No I term: a push is over before an integral could build up,
            and the goal pitch differs from the measured one by a steady 0.05 rad that an
            integral would chase. The limit (the search of :class:`FootstepConfig`; before it
            0.04 for both controllers): pushed from behind, the PID moves the trunk back over
            the support foot, which asks the already saturated ankle for more torque.
        roll: gains of the roll controller. Default P 0.1 m/rad, D 0.017 m·s/rad, limit
            0.038 m (the search; before it D 0.02, limit 0.04, the best of the roll grid:
            2.95 N·s from the side, against 1.6 without the PID). A higher P without more D
            makes things worse (P 0.2, D 0.01: 1.0 N·s). With a strong feed-forward a lower
            limit helped from behind (3.59 against 3.30 N·s at 0.02, seeds 100-119: the
            lateral correction disturbs the fast steps after the push) but cost from the side
            (1.78 against 2.32 N·s). The reference's gains are 0.
    """

    active: bool = True
    mode: str = "translation"
    pitch: PIDGains = field(default_factory=lambda: PIDGains(p=0.1, d=0.01, limit=0.034))
    roll: PIDGains = field(default_factory=lambda: PIDGains(p=0.1, d=0.017, limit=0.038))

    def __post_init__(self) -> None:
        check_flag(self, "active")
        if self.mode not in PID_MODES:
            raise field_error("mode", f"must be one of {', '.join(PID_MODES)}, got {self.mode!r}")
        check_nested(self, "pitch", PIDGains)
        check_nested(self, "roll", PIDGains)


class PID:
    """One PID controller with an integral clamp and optional anti-windup.

    Args:
        gains: the :class:`PIDGains` (the output bound included).
    """

    def __init__(self, gains: PIDGains) -> None:
        self.gains = gains
        self.reset()

    def reset(self) -> None:
        """Clear the integral and the previous error (the next derivative is 0)."""
        self.integral = 0.0
        """The integral state ``∫ i·e dt`` [u]."""
        self._last_error: float | None = None

    def update(self, error: float, dt: float) -> float:
        """The output for ``error`` after ``dt`` [s] since the last update."""
        g = self.gains
        last = self._last_error
        derivative = 0.0 if last is None or dt <= 0 else (error - last) / dt
        self._last_error = error
        before = self.integral
        integral = before + g.i * error * dt
        if g.antiwindup:
            integral = clamp(integral, -g.i_clamp, g.i_clamp)
        self.integral = integral
        raw = g.p * error + clamp(integral, -g.i_clamp, g.i_clamp) + g.d * derivative
        output = clamp(raw, -g.limit, g.limit)
        if g.antiwindup and output != raw and (raw - output) * (integral - before) > 0:
            # Saturated and the integral would drive further into saturation: freeze it.
            self.integral = before
        return output
