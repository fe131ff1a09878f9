robot: wolfgang
study: wolfgang-robust
storage: journal:///studies/wolfgang/robust/robust.log
sampler: recipe
trials_complete: 500
trials_failed: 0
wall_hours: 1.3505394369444443
best_trial: 466
max_speeds:
  forward: 0.0
  backward: 0.2
  sideward: 0.1
  turn: 1.0
best_commands:
  forward: 0.05
  backward: 0.2
  sideward: 0.1
  turn: 1.0
scalarized: 0.6
note: ''
