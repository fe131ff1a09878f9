robot: rfc2016
study: rfc2016-recipe
storage: journal:///studies/rfc2016/recipe.log
sampler: recipe
trials_complete: 1500
trials_failed: 23
wall_hours: 1.3182737238888889
best_trial: 1400
max_speeds:
  forward: 0.1869
  backward: 0.1296
  sideward: 0.3509
  turn: 1.2427
best_commands:
  forward: 0.15
  backward: 0.1
  sideward: 0.25
  turn: 1.25
scalarized: 1.2669
note: ''
protocol_version: 4
