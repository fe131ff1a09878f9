"""The gait: walk parameters, quintic splines and the walk engine (state machine, footsteps, knots).

Numpy only: no MuJoCo, no Optuna. It imports nothing of qwalk but ``qwalk.errors``, ``qwalk.yamlio``
and ``qwalk.geometry``, so the engine can be used, tested and timed alone.
"""
