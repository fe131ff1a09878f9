robot: op3
study: op3-recipe
storage: journal:///studies/op3/recipe.log
sampler: recipe
trials_complete: 533
trials_failed: 1
wall_hours: 1.5269599480555556
best_trial: 389
max_speeds:
  forward: 0.3954
  backward: 0.2317
  sideward: 0.1819
  turn: 2.9726
best_commands:
  forward: 0.35
  backward: 0.15
  sideward: 0.15
  turn: 2.75
scalarized: 1.5854
note: ''
