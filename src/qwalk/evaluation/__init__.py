"""Evaluation: the paper's trial protocol and its fast ladder, the trial runner, walks with a
report, and the push and rough-ground benchmarks.

May import everything below it (``qwalk.envs`` and down); never Optuna, ``qwalk.optimize`` or the
CLI.
"""
