robot: nugus
study: nugus-recipe
storage: journal:///studies/nugus/rerun/recipe.log
sampler: recipe
trials_complete: 1500
trials_failed: 0
wall_hours: 0.6961383922222222
best_trial: 1093
max_speeds:
  forward: 0.1453
  backward: 0.2156
  sideward: 0.2883
  turn: 0.7515
best_commands:
  forward: 0.1
  backward: 0.15
  sideward: 0.2
  turn: 0.75
scalarized: 1.0878
note: ''
protocol_version: 4
