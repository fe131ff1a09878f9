robot: darwin_op2
study: darwin_op2-recipe
storage: journal:///studies/darwin_op2/recipe.log
sampler: recipe
trials_complete: 1500
trials_failed: 2
wall_hours: 3.2959248475
best_trial: 1158
max_speeds:
  forward: 0.2619
  backward: 0.2357
  sideward: 0.1902
  turn: 3.7575
best_commands:
  forward: 0.15
  backward: 0.15
  sideward: 0.2
  turn: 3.5
scalarized: 1.6294
note: ''
