# sb3-contrib's ARS (Augmented Random Search) with a linear policy on the gait parameters, by env
# id: how PMTG-style work learns on top of a structured gait. On the Speed task (residuals on the
# trot, 10 s training episodes; `quadgait-train --method ars`, 71 766 steps, 3 min on 2 cores,
# then `quadgait-evaluate --runs <run> --presets trot`): 874 cm/min on 5 held-out seeds x 20 s
# against the trot's 724 it starts from (with 20 s training episodes 663: below its start), short
# of CMA-ES from the same trot (1 009 in `make run`); no fall. Its trunk yaws 0.60 rad/s RMS
# against the trot's 0.15: the linear map of the IMU feeds the wobble back into the gait (with
# only the planned velocity observed and a bias, `with_bias`: 856 cm/min, 0.27 rad/s). The
# issue's hint, 1 085 cm/min after 69 000 steps, did not reproduce here.
QuadGait-Speed-v0:
  policy: LinearPolicy
  n_timesteps: 7.0e4
  n_envs: 1
  normalize: false
  env_kwargs: {action_mode: gait, preset: trot, max_episode_steps: 312}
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
