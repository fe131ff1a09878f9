robot: op3
study: op3-recipe
storage: journal:///studies/op3/recipe.log
sampler: recipe
trials_complete: 1500
trials_failed: 0
wall_hours: 0.7133223880555555
best_trial: 1250
max_speeds:
  forward: 0.1816
  backward: 0.1376
  sideward: 0.124
  turn: 2.1524
best_commands:
  forward: 0.2
  backward: 0.1
  sideward: 0.1
  turn: 2.0
scalarized: 0.9977
note: ''
