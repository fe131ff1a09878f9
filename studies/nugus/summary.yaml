robot: nugus
study: nugus-recipe
storage: journal:///studies/nugus/recipe.log
sampler: recipe
trials_complete: 1500
trials_failed: 0
wall_hours: 1.6234835
best_trial: 1496
max_speeds:
  forward: 0.258
  backward: 0.197
  sideward: 0.3205
  turn: 0.7408
best_commands:
  forward: 0.2
  backward: 0.15
  sideward: 0.25
  turn: 0.75
scalarized: 1.2443
note: ''
protocol_version: 4
