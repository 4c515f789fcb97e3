# sb3-contrib's TQC (truncated quantile critics) on the gait parameters, by env id.
QuadGait-Speed-v0:
  policy: MlpPolicy
  n_timesteps: 2.0e4
  normalize: false
  env_kwargs: {action_mode: gait, preset: trot}
  learning_rate: 3.0e-4
  buffer_size: 100000
  learning_starts: 500
  batch_size: 128
  gamma: 0.98
  policy_kwargs: "dict(net_arch=[64, 64], activation_fn=nn.ReLU)"

QuadGait-Track-v0:
  policy: MlpPolicy
  n_timesteps: 5.0e4
  normalize: false
  env_kwargs: {action_mode: gait, preset: trot}
  learning_rate: 3.0e-4
  buffer_size: 100000
  learning_starts: 500
  batch_size: 128
  gamma: 0.98
  policy_kwargs: "dict(net_arch=[64, 64], activation_fn=nn.ReLU)"

QuadGait-Rough-v0:
  policy: MlpPolicy
  n_timesteps: 5.0e4
  normalize: false
  env_kwargs: {action_mode: gait, preset: trot}
  learning_rate: 3.0e-4
  buffer_size: 100000
  learning_starts: 500
  batch_size: 128
  gamma: 0.98
  policy_kwargs: "dict(net_arch=[64, 64], activation_fn=nn.ReLU)"

# Contextual gait policies (benchmarks/contextual_gait.py, --variant contextual), observing the
# command only (configs/ppo.yml says why).
QuadGait-Track-v0-contextual:
  policy: MlpPolicy
  n_timesteps: 3.0e5
  normalize: true             # the command alone is observed (~0.05 m/s): standardised
  env_kwargs: {action_mode: gait, preset: crawl, pattern_action: true, gait_fields: [beta, cycle_time_s, body_height_m], observation_entries: [command]}
  learning_rate: 3.0e-4
  buffer_size: 300000
  learning_starts: 1000
  batch_size: 256
  gamma: 0.98
  train_freq: 4
  gradient_steps: 1
  # gSDE with a small initial noise: SAC's default unit noise makes every gait fall.
  use_sde: true
  policy_kwargs: "dict(net_arch=[64, 64], activation_fn=nn.ReLU, log_std_init=-3.0)"

QuadGait-Rough-v0-contextual:
  policy: MlpPolicy
  n_timesteps: 3.0e5
  normalize: true             # the command alone is observed (~0.05 m/s): standardised
  env_kwargs: {action_mode: gait, preset: crawl, pattern_action: true, gait_fields: [beta, cycle_time_s, body_height_m], observation_entries: [command]}
  learning_rate: 3.0e-4
  buffer_size: 300000
  learning_starts: 1000
  batch_size: 256
  gamma: 0.98
  train_freq: 4
  gradient_steps: 1
  # gSDE with a small initial noise: SAC's default unit noise makes every gait fall.
  use_sde: true
  policy_kwargs: "dict(net_arch=[64, 64], activation_fn=nn.ReLU, log_std_init=-3.0)"
