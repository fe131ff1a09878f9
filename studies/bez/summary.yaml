robot: bez
study: bez-recipe
storage: journal:///studies/bez/recipe.log
sampler: recipe
trials_complete: 1512
trials_failed: 2
wall_hours: 1.8350358319444444
best_trial: 1325
max_speeds:
  forward: 0.2411
  backward: 0.3099
  sideward: 0.2039
  turn: 3.1852
best_commands:
  forward: 0.2
  backward: 0.25
  sideward: 0.2
  turn: 3.0
scalarized: 1.5959
note: ''
