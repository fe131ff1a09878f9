robot: rfc2016
study: rfc2016-recipe
storage: journal:///studies/rfc2016/rerun/recipe.log
sampler: recipe
trials_complete: 1500
trials_failed: 0
wall_hours: 0.7844612977777778
best_trial: 1227
max_speeds:
  forward: 0.1459
  backward: 0.1463
  sideward: 0.278
  turn: 1.5901
best_commands:
  forward: 0.1
  backward: 0.1
  sideward: 0.175
  turn: 1.5
scalarized: 1.1662
note: ''
protocol_version: 4
