robot: op3
study: op3-recipe
storage: journal:///studies/op3/recipe.log
sampler: recipe
trials_complete: 1500
trials_failed: 0
wall_hours: 0.9870785438888889
best_trial: 1372
max_speeds:
  forward: 0.2753
  backward: 0.2211
  sideward: 0.224
  turn: 1.6886
best_commands:
  forward: 0.2
  backward: 0.2
  sideward: 0.15
  turn: 1.5
scalarized: 1.2822
note: ''
protocol_version: 4
