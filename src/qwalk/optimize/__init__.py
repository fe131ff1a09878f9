"""Optimization: Optuna studies (storage, samplers, the recipe, workers), baselines and the guard,
the paper's figures and the benchmarks behind ``qwalk bench``.

The only layer besides the CLI that imports Optuna. Never imports ``qwalk.cli``.
"""
