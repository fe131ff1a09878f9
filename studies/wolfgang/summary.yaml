robot: wolfgang
study: wolfgang-recipe
storage: journal:///studies/wolfgang/recipe.log
sampler: recipe
trials_complete: 1500
trials_failed: 0
wall_hours: 0.9477283994444445
best_trial: 1190
max_speeds:
  forward: 0.6191
  backward: 0.4313
  sideward: 0.2923
  turn: 2.2708
best_commands:
  forward: 0.7
  backward: 0.5
  sideward: 0.375
  turn: 2.25
scalarized: 2.0891
note: ''
