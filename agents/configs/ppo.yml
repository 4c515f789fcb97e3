# PPO hyperparameters by env id (rl-baselines3-zoo layout). Read by agents/config.py (strict).
QuadGait-Speed-v0:
  n_timesteps: 2.0e4
  n_envs: 2
  policy: MlpPolicy
  normalize: true
  env_kwargs: {action_mode: gait}
  n_steps: 256
  batch_size: 128
  n_epochs: 10
  learning_rate: 3.0e-4
  gamma: 0.995               # a 6 s horizon: walking on beats diving forward and falling
  gae_lambda: 0.95
  ent_coef: 0.0
  clip_range: 0.2
  # A gait parameter acts over a cycle, not a 32 ms step: per-step noise averages out and PPO
  # never leaves the preset. gSDE (noise drawn once per rollout) holds each perturbed gait long
  # enough to be scored.
  use_sde: true
  sde_sample_freq: -1
  policy_kwargs: "dict(net_arch=[64, 64], activation_fn=nn.Tanh, log_std_init=-3.0)"

QuadGait-Track-v0:
  policy: MlpPolicy
  n_timesteps: 5.0e4
  n_envs: 2
  normalize: true
  # From the trot, gait parameters only: the requests go to the walker as commanded (a learned
  # velocity residual only added noise to ω).
  env_kwargs: {action_mode: gait, preset: trot}
  n_steps: 512
  batch_size: 128
  learning_rate: 3.0e-4
  gamma: 0.98
  # gSDE as on Speed: with per-step noise (log std -1) ω RMSE was 0.22, with gSDE 0.18.
  use_sde: true
  sde_sample_freq: -1
  policy_kwargs: "dict(net_arch=[64, 64], activation_fn=nn.Tanh, log_std_init=-3.0)"

QuadGait-Waypoints-v0:
  policy: MlpPolicy
  n_timesteps: 5.0e4
  n_envs: 2
  normalize: true
  env_kwargs: {action_mode: command}
  n_steps: 512
  batch_size: 128
  learning_rate: 3.0e-4
  gamma: 0.99
  policy_kwargs: "dict(net_arch=[64, 64], activation_fn=nn.Tanh, log_std_init=-1.0)"

# The end-to-end baseline: PPO on raw joint targets of the same robot (as Gymnasium's Ant).
QuadGait-Speed-v0-joints:
  policy: MlpPolicy
  n_timesteps: 2.0e5
  n_envs: 2
  normalize: true
  env_kwargs: {action_mode: joints}
  n_steps: 512
  batch_size: 256
  learning_rate: 3.0e-4
  gamma: 0.995
  policy_kwargs: "dict(net_arch=[128, 128], activation_fn=nn.Tanh, log_std_init=-0.5)"

# Walk to the ball and kick it: the task's approach twist plus a learned residual, and the
# motion-request channel (kicks, walk, turn, stand).
QuadGait-Kick-v0:
  policy: MlpPolicy
  n_timesteps: 5.0e4
  n_envs: 2
  normalize: true
  n_steps: 512
  batch_size: 128
  learning_rate: 3.0e-4
  gamma: 0.99
  policy_kwargs: "dict(net_arch=[64, 64], activation_fn=nn.Tanh, log_std_init=-1.0)"

# Track's program on rough ground with the robot's properties randomised (QuadGait-Rough-v0).
QuadGait-Rough-v0:
  policy: MlpPolicy
  n_timesteps: 5.0e4
  n_envs: 2
  normalize: true
  env_kwargs: {action_mode: gait, preset: trot}
  n_steps: 512
  batch_size: 128
  learning_rate: 3.0e-4
  gamma: 0.98
  use_sde: true
  sde_sample_freq: -1
  policy_kwargs: "dict(net_arch=[64, 64], activation_fn=nn.Tanh, log_std_init=-3.0)"

# Contextual gait policies (benchmarks/contextual_gait.py, --variant contextual): residuals of
# beta, cycle time, body height and the gait pattern (crawl -> trot) on the crawl (the benchmark
# puts them on a searched gait, gait_overrides), so that one policy can stand (beta 1) on a zero
# command, crawl slow ones and trot fast ones. They observe the command only: a policy that sees
# the in-cycle signals (IMU, joints, contacts, phases) moves the gait a little every step, and that
# jitter alone cost PPO on Track about 230 of its origin's 1 192 (benchmarks/contextual_gait.py).
QuadGait-Track-v0-contextual:
  policy: MlpPolicy
  n_timesteps: 3.0e5
  n_envs: 2
  normalize: true
  env_kwargs: {action_mode: gait, preset: crawl, pattern_action: true, gait_fields: [beta, cycle_time_s, body_height_m], observation_entries: [command]}
  n_steps: 1024
  batch_size: 256
  n_epochs: 10
  learning_rate: 3.0e-4
  gamma: 0.98
  gae_lambda: 0.95
  use_sde: true
  sde_sample_freq: 32
  # Small exploration: a gait perturbed by more than a few percent of its range falls.
  policy_kwargs: "dict(net_arch=[64, 64], activation_fn=nn.Tanh, log_std_init=-3.0)"

QuadGait-Rough-v0-contextual:
  policy: MlpPolicy
  n_timesteps: 3.0e5
  n_envs: 2
  normalize: true
  env_kwargs: {action_mode: gait, preset: crawl, pattern_action: true, gait_fields: [beta, cycle_time_s, body_height_m], observation_entries: [command]}
  n_steps: 1024
  batch_size: 256
  n_epochs: 10
  learning_rate: 3.0e-4
  gamma: 0.98
  gae_lambda: 0.95
  use_sde: true
  sde_sample_freq: 32
  # Small exploration: a gait perturbed by more than a few percent of its range falls.
  policy_kwargs: "dict(net_arch=[64, 64], activation_fn=nn.Tanh, log_std_init=-3.0)"

# The end-to-end baselines of the contextual benchmark: PPO on raw joint targets.
QuadGait-Track-v0-joints:
  policy: MlpPolicy
  n_timesteps: 3.0e5
  n_envs: 2
  normalize: true
  env_kwargs: {action_mode: joints}
  n_steps: 512
  batch_size: 256
  learning_rate: 3.0e-4
  gamma: 0.99
  policy_kwargs: "dict(net_arch=[128, 128], activation_fn=nn.Tanh, log_std_init=-0.5)"

QuadGait-Rough-v0-joints:
  policy: MlpPolicy
  n_timesteps: 3.0e5
  n_envs: 2
  normalize: true
  env_kwargs: {action_mode: joints}
  n_steps: 512
  batch_size: 256
  learning_rate: 3.0e-4
  gamma: 0.99
  policy_kwargs: "dict(net_arch=[128, 128], activation_fn=nn.Tanh, log_std_init=-0.5)"
