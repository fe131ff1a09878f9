"""A picture of the walk engine's trajectories, the first thing to look at when tuning."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from qwalk.errors import QwalkError
from qwalk.gait.engine import WalkEngine, WalkState
from qwalk.gait.params import WalkParams

__all__ = ["plot_trajectories"]

_AXES = ("x [m]", "y [m]", "z [m]", "roll [rad]", "pitch [rad]", "yaw [rad]")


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

    figure = Figure(figsize=(15, 14), layout="constrained")
    FigureCanvasAgg(figure)
    grid = figure.subplots(5, 3, sharex=True)
    vx, vy, wz = cmd
    figure.suptitle(
        f"qwalk engine, cmd = ({vx:g} m/s, {vy:g} m/s, {wz:g} rad/s), freq {params.freq:g} Hz; "
        "poses in the support-sole frame"
    )
    for block, (name, values) in enumerate((("trunk", trunk), ("flying foot", flying))):
        for axis in range(6):
            ax = grid[2 * block + axis // 3, axis % 3]
            ax.plot(time, values[:, axis], lw=1.2)
            ax.set_title(f"{name} {_AXES[axis]}", fontsize=10)
            ax.fill_between(
                time, 0, 1, where=double, transform=ax.get_xaxis_transform(), color="0.85", lw=0
            )
    ax_phase, ax_state, ax_support = grid[4]
    ax_phase.plot(time, phase, lw=1.2)
    ax_phase.set_title("phase [-]", fontsize=10)
    ax_state.step(time, state, where="post", lw=1.2)
    ax_state.set_yticks([s.value for s in WalkState], [s.name for s in WalkState], fontsize=7)
    ax_state.set_title("state", fontsize=10)
    ax_support.step(time, np.where(left, 1.0, -1.0), where="post", lw=1.2, label="support")
    ax_support.step(time, double.astype(float) * 0.5, where="post", lw=1.2, label="double")
    ax_support.set_yticks([-1.0, 0.0, 0.5, 1.0], ["right", "single", "double", "left"])
    ax_support.set_title("support foot / double support", fontsize=10)
    ax_support.legend(fontsize=8, loc="lower right")
    for ax in grid[4]:
        ax.set_xlabel("time [s]")
    figure.savefig(out_path, dpi=90)
    return out_path
