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
