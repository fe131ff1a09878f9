"""The subcommands of ``qwalk``, grouped by what they drive; each registers its parser and handler.

``walking``: robots, plot, walk, evaluate; ``checking``: robot-check; ``studies``: optimize,
export, baseline, guard, compare-samplers; ``benchmarks``: bench, tune-pid. A handler imports
what it needs when it runs, so ``qwalk --help`` stays fast.
"""
