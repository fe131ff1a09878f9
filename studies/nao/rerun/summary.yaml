robot: nao
study: nao-recipe
storage: journal:///studies/nao/rerun/recipe.log
sampler: recipe
trials_complete: 1500
trials_failed: 0
wall_hours: 0.2210513927777778
best_trial: 1331
max_speeds:
  forward: 0.1
  backward: 0.0
  sideward: 0.0837
  turn: 0.4941
best_commands:
  forward: 0.1
  backward: 0.0
  sideward: 0.075
  turn: 0.5
scalarized: 0.3662
note: ''
protocol_version: 4
