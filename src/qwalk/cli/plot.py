"""Pictures: the walk engine's trajectories, the first thing to look at when tuning, and the
survival curves of the push benchmark."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from qwalk.errors import QwalkError
from qwalk.gait import WalkEngine, WalkParams, WalkState

__all__ = ["plot_survival_curves", "plot_trajectories"]

_AXES = ("x [m]", "y [m]", "z [m]", "roll [rad]", "pitch [rad]", "yaw [rad]")


def plot_survival_curves(report: dict, out_path: str | Path) -> Path:
    """Draw the survival curves of a push benchmark report (run with ``curve_step``) as a PNG.

    One panel per push direction: the share of trials surviving each impulse of the grid, one
    line per stabilizer mode, and the all-survive figure of each mode as a dashed vertical line.

    Returns:
        ``out_path`` as a :class:`~pathlib.Path`.

    Raises:
        QwalkError: the report has no curves, or the output directory is missing.
    """
    out_path = Path(out_path)
    if "curves" not in report:
        raise QwalkError("the push report has no survival curves (run it with a curve step)")
    if not out_path.parent.is_dir():
        raise QwalkError(f"cannot write {out_path}: directory {out_path.parent} does not exist")
    curves = report["curves"]
    figure = Figure(figsize=(4.5 * len(curves), 3.8), layout="constrained")
    FigureCanvasAgg(figure)
    axes = np.atleast_1d(figure.subplots(1, len(curves), sharey=True))
    figure.suptitle(
        f"push survival, {report['robot']} at {report['command'][0]:g} m/s "
        f"({report['trials']} trials, {report['push_duration'] * 1000:.0f} ms pushes)"
    )
    for ax, (name, row) in zip(axes, curves.items(), strict=True):
        for mode, curve in row.items():
            (line,) = ax.plot(curve["values"], curve["survived"], marker="o", ms=3, label=mode)
            ax.axvline(report["impulse"][name][mode], color=line.get_color(), ls="--", lw=0.8)
        ax.set_title(f"push from the {name}", fontsize=10)
        ax.set_xlabel("impulse [N·s]")
        ax.set_ylim(-0.03, 1.03)
        ax.grid(alpha=0.3)
        ax.legend(title="stabilizer", fontsize=8)
    axes[0].set_ylabel("share of trials surviving")
    figure.savefig(out_path, dpi=90)
    return out_path


def plot_trajectories(
    params: WalkParams,
    cmd: tuple[float, float, float],
    seconds: float,
    out_path: str | Path,
    dt: float = 0.008,
) -> Path:
    """Run the engine from IDLE with a fixed command and draw its trajectories as a PNG.

    Rows 1–2: the trunk's x, y, z, roll, pitch, yaw in the support-sole frame; rows 3–4: the
    flying sole's; row 5: the phase, the state and the support (left / right / double) over time.
    Grey bands mark double support.

    Args:
        params: walk parameters.
        cmd: ``(vx [m/s], vy [m/s], wz [rad/s])``, held for the whole run.
        seconds: duration [s].
        out_path: the PNG to write (its directory must exist).
        dt: engine time step [s].

    Returns:
        ``out_path`` as a :class:`~pathlib.Path`.

    Raises:
        QwalkError: a non-positive ``seconds`` or ``dt``, or a missing output directory.
    """
    out_path = Path(out_path)
    if not seconds > 0.0 or not dt > 0.0:
        raise QwalkError(f"seconds and dt must be positive, got seconds={seconds}, dt={dt}")
    if not out_path.parent.is_dir():
        raise QwalkError(f"cannot write {out_path}: directory {out_path.parent} does not exist")
    trace = _record(params, cmd, seconds, dt)
    figure = Figure(figsize=(15, 14), layout="constrained")
    FigureCanvasAgg(figure)
    grid = figure.subplots(5, 3, sharex=True)
    vx, vy, wz = cmd
    figure.suptitle(
        f"qwalk engine, cmd = ({vx:g} m/s, {vy:g} m/s, {wz:g} rad/s), freq {params.freq:g} Hz; "
        "poses in the support-sole frame"
    )
    _draw_poses(grid, trace)
    _draw_timing(grid[4], trace)
    figure.savefig(out_path, dpi=90)
    return out_path


@dataclass(frozen=True, kw_only=True)
class _Trace:
    """The engine's outputs, one row per tick."""

    time: np.ndarray
    """(ticks,) end time of each tick [s]."""
    trunk: np.ndarray
    """(ticks, 6) trunk x, y, z [m], roll, pitch, yaw [rad] in the support-sole frame."""
    flying: np.ndarray
    """(ticks, 6) the flying sole's, likewise."""
    phase: np.ndarray
    state: np.ndarray
    left: np.ndarray
    """(ticks,) bool: the left foot supports."""
    double: np.ndarray
    """(ticks,) bool: double support."""


def _record(
    params: WalkParams, cmd: tuple[float, float, float], seconds: float, dt: float
) -> _Trace:
    """Run the engine from IDLE for ``seconds`` with ``cmd`` held."""
    engine = WalkEngine(params)
    ticks = max(1, round(seconds / dt))
    time = np.arange(1, ticks + 1) * dt
    trunk = np.empty((ticks, 6))
    flying = np.empty((ticks, 6))
    phase = np.empty(ticks)
    state = np.empty(ticks)
    left = np.empty(ticks, dtype=bool)
    double = np.empty(ticks, dtype=bool)
    for i in range(ticks):
        out = engine.update(dt, cmd)
        trunk[i] = out.trunk_xyzrpy
        flying[i] = out.flying_xyzrpy
        phase[i] = out.phase
        state[i] = out.state
        left[i] = out.left_support
        double[i] = out.double_support
    return _Trace(
        time=time, trunk=trunk, flying=flying, phase=phase, state=state, left=left, double=double
    )


def _draw_poses(grid: np.ndarray, trace: _Trace) -> None:
    """Rows 1–4: trunk and flying sole, one axis each, grey bands in double support."""
    time = trace.time
    for block, (name, values) in enumerate((("trunk", trace.trunk), ("flying foot", trace.flying))):
        for axis in range(6):
            ax = grid[2 * block + axis // 3, axis % 3]
            ax.plot(time, values[:, axis], lw=1.2)
            ax.set_title(f"{name} {_AXES[axis]}", fontsize=10)
            ax.fill_between(
                time,
                0,
                1,
                where=trace.double,
                transform=ax.get_xaxis_transform(),
                color="0.85",
                lw=0,
            )


def _draw_timing(row: np.ndarray, trace: _Trace) -> None:
    """Row 5: phase, state and support over time."""
    time = trace.time
    ax_phase, ax_state, ax_support = row
    ax_phase.plot(time, trace.phase, lw=1.2)
    ax_phase.set_title("phase [-]", fontsize=10)
    ax_state.step(time, trace.state, where="post", lw=1.2)
    ax_state.set_yticks([s.value for s in WalkState], [s.name for s in WalkState], fontsize=7)
    ax_state.set_title("state", fontsize=10)
    ax_support.step(time, np.where(trace.left, 1.0, -1.0), where="post", lw=1.2, label="support")
    ax_support.step(time, trace.double.astype(float) * 0.5, where="post", lw=1.2, label="double")
    ax_support.set_yticks([-1.0, 0.0, 0.5, 1.0], ["right", "single", "double", "left"])
    ax_support.set_title("support foot / double support", fontsize=10)
    ax_support.legend(fontsize=8, loc="lower right")
    for ax in row:
        ax.set_xlabel("time [s]")
