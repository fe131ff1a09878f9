robot: darwin_op2
study: darwin_op2-recipe
storage: journal:///studies/darwin_op2/recipe.log
sampler: recipe
trials_complete: 1500
trials_failed: 0
wall_hours: 0.40315631749999997
best_trial: 1458
max_speeds:
  forward: 0.0933
  backward: 0.0871
  sideward: 0.1442
  turn: 1.7907
best_commands:
  forward: 0.05
  backward: 0.05
  sideward: 0.15
  turn: 1.75
scalarized: 0.8269
note: ''
protocol_version: 4
