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

# Contextual gait policies (benchmarks/contextual_gait.py, --variant contextual): a linear map
# from the command to residuals on the crawl and its pattern.
QuadGait-Track-v0-contextual:
  policy: LinearPolicy
  n_timesteps: 3.0e5
  n_envs: 1
  normalize: true             # ARS V2: the observation standardised (commands are ~0.05 m/s)
  # 10 s training episodes (4 command kinds each): 2 500 steps an update, 120 updates.
  env_kwargs: {action_mode: gait, preset: crawl, pattern_action: true, gait_fields: [beta, cycle_time_s, body_height_m], observation_entries: [command], max_episode_steps: 312}
  n_delta: 4
  n_top: 2
  # A perturbation moves the action by about delta_std × sqrt(3 command entries + bias) = 2 × it.
  delta_std: 0.03
  learning_rate: 0.02

QuadGait-Rough-v0-contextual:
  policy: LinearPolicy
  n_timesteps: 3.0e5
  n_envs: 1
  normalize: true             # ARS V2: the observation standardised (commands are ~0.05 m/s)
  # 10 s training episodes (4 command kinds each): 2 500 steps an update, 120 updates.
  env_kwargs: {action_mode: gait, preset: crawl, pattern_action: true, gait_fields: [beta, cycle_time_s, body_height_m], observation_entries: [command], max_episode_steps: 312}
  n_delta: 4
  n_top: 2
  # A perturbation moves the action by about delta_std × sqrt(3 command entries + bias) = 2 × it.
  delta_std: 0.03
  learning_rate: 0.02
