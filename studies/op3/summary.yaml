robot: op3
study: op3-recipe
storage: journal:///studies/op3/recipe.log
sampler: recipe
trials_complete: 533
trials_failed: 1
wall_hours: 1.5269599480555556
best_trial: 389
max_speeds:
  forward: 0.4127
  backward: 0.408
  sideward: 0.1661
  turn: 3.5465
best_commands:
  forward: 0.45
  backward: 0.45
  sideward: 0.125
  turn: 3.25
scalarized: 1.8623
