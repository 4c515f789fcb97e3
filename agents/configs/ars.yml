# sb3-contrib's ARS (Augmented Random Search) with a linear policy on the gait parameters, by env
# id: how PMTG-style work learns on top of a structured gait. Measured as a hint on the Speed
# task (residuals on the trot, 10 s episodes): 1 085 cm/min after 69 000 steps, level with CMA-ES
# (the issue's hint; not re-measured here).
QuadGait-Speed-v0:
  policy: LinearPolicy
  n_timesteps: 7.0e4
  n_envs: 1
  normalize: false
  env_kwargs: {action_mode: gait, preset: trot}
  n_delta: 4
  n_top: 2
  delta_std: 0.05
  learning_rate: 0.02

QuadGait-Track-v0:
  policy: LinearPolicy
  n_timesteps: 1.0e5
  n_envs: 1
  normalize: false
  env_kwargs: {action_mode: gait, preset: trot}
  n_delta: 4
  n_top: 2
  delta_std: 0.05
  learning_rate: 0.02

QuadGait-Rough-v0:
  policy: LinearPolicy
  n_timesteps: 1.0e5
  n_envs: 1
  normalize: false
  env_kwargs: {action_mode: gait, preset: trot}
  n_delta: 4
  n_top: 2
  delta_std: 0.05
  learning_rate: 0.02
