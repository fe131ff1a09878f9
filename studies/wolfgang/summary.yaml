robot: wolfgang
study: wolfgang-recipe
storage: journal:///studies/wolfgang/recipe.log
sampler: recipe
trials_complete: 1154
trials_failed: 4
wall_hours: 1.7905422002777778
best_trial: 1110
max_speeds:
  forward: 0.5196
  backward: 0.426
  sideward: 0.5198
  turn: 4.2989
best_commands:
  forward: 0.55
  backward: 0.35
  sideward: 0.4
  turn: 10.75
scalarized: 2.8449
note: 'trial 1110 with x_bias 0: the default x_bias -0.0125 was hand-calibrated for
  the default gait; with it this gait drifts backward at 0.05 m/s and the paper''s
  ladder scores forward 0 (the study''s fast ladder then skipped that first rung,
  fixed since)'
