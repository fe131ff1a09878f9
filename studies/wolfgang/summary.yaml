robot: wolfgang
study: wolfgang-recipe
storage: journal:///studies/wolfgang/recipe.log
sampler: recipe
trials_complete: 1500
trials_failed: 0
wall_hours: 0.9477283994444445
best_trial: 1471
max_speeds:
  forward: 0.0
  backward: 0.3495
  sideward: 0.2696
  turn: 1.92
best_commands:
  forward: 0.05
  backward: 0.2
  sideward: 0.225
  turn: 1.75
scalarized: 1.2727
note: ''
