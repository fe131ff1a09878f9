robot: op3
study: op3-recipe
storage: journal:///studies/op3/recipe.log
sampler: recipe
trials_complete: 790
trials_failed: 0
wall_hours: 0.5660192855555556
best_trial: 784
max_speeds:
  forward: 0.3742
  backward: 0.2747
  sideward: 0.1769
  turn: 3.4125
best_commands:
  forward: 0.35
  backward: 0.2
  sideward: 0.15
  turn: 3.0
scalarized: 1.6851
note: ''
