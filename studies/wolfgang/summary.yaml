robot: wolfgang
study: wolfgang-recipe
storage: journal:///studies/wolfgang/recipe.log
sampler: recipe
trials_complete: 1501
trials_failed: 40
wall_hours: 0.7893589619444444
best_trial: 1139
max_speeds:
  forward: 0.451
  backward: 0.3604
  sideward: 0.155
  turn: 2.0122
best_commands:
  forward: 0.4
  backward: 0.25
  sideward: 0.125
  turn: 2.0
scalarized: 1.5238
note: ''
