robot: wolfgang
study: wolfgang-recipe
storage: journal:///studies/wolfgang/recipe.log
sampler: recipe
trials_complete: 1500
trials_failed: 0
wall_hours: 0.7928533347222222
best_trial: 931
max_speeds:
  forward: 0.2796
  backward: 0.0572
  sideward: 0.2398
  turn: 1.3072
best_commands:
  forward: 0.25
  backward: 0.05
  sideward: 0.175
  turn: 1.25
scalarized: 1.0779
note: ''
protocol_version: 4
