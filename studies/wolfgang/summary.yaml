robot: wolfgang
study: wolfgang-recipe
storage: journal:///studies/wolfgang/recipe.log
sampler: recipe
trials_complete: 1500
trials_failed: 0
wall_hours: 0.9376337247222222
best_trial: 1420
max_speeds:
  forward: 0.3913
  backward: 0.3961
  sideward: 0.2
  turn: 2.3881
best_commands:
  forward: 0.4
  backward: 0.25
  sideward: 0.15
  turn: 2.25
scalarized: 1.6651
note: ''
