"""Performance figures of qwalk (each a plain function returning a JSON-ready dict)."""

from __future__ import annotations

import statistics
import time

from qwalk.engine import WalkEngine
from qwalk.errors import QwalkError
from qwalk.params import WalkParams

__all__ = ["bench_engine"]

BENCH_COMMAND = (0.2, 0.0, 0.0)
"""The command of the engine benchmark (vx [m/s], vy [m/s], wz [rad/s])."""
WARMUP_SECONDS = 1.0
"""Simulated walking before each measured run [s]."""


def bench_engine(
    params: WalkParams | None = None,
    seconds: float = 10.0,
    rate_hz: float = 125.0,
    repeats: int = 5,
) -> dict:
    """Time ``WalkEngine.update`` over ``seconds`` of walking at ``rate_hz``.

    Each repeat resets the engine, walks :data:`WARMUP_SECONDS` untimed, then times every
    ``update`` of ``seconds`` of walking with the fixed :data:`BENCH_COMMAND` (start, steady
    walking and all half-step rebuilds included) with :func:`time.perf_counter`.

    Returns:
        ``mean_us`` and ``median_us`` per update over all timed updates [µs], ``best_mean_us``
        (the fastest repeat's mean), ``updates`` per repeat, ``repeats``, ``seconds``,
        ``rate_hz``.
    """
    if not (seconds > 0.0 and rate_hz > 0.0 and repeats >= 1):
        raise QwalkError(
            f"need seconds > 0, rate_hz > 0 and repeats >= 1, got {seconds}, {rate_hz}, {repeats}"
        )
    engine = WalkEngine(params)
    dt = 1.0 / rate_hz
    updates = round(seconds * rate_hz)
    warmup = round(WARMUP_SECONDS * rate_hz)
    clock = time.perf_counter
    samples: list[float] = []
    repeat_means: list[float] = []
    for _ in range(repeats):
        engine.reset()
        for _ in range(warmup):
            engine.update(dt, BENCH_COMMAND)
        run: list[float] = []
        for _ in range(updates):
            start = clock()
            engine.update(dt, BENCH_COMMAND)
            run.append(clock() - start)
        samples += run
        repeat_means.append(statistics.fmean(run))
    return {
        "mean_us": statistics.fmean(samples) * 1e6,
        "median_us": statistics.median(samples) * 1e6,
        "best_mean_us": min(repeat_means) * 1e6,
        "updates": updates,
        "repeats": repeats,
        "seconds": seconds,
        "rate_hz": rate_hz,
    }
