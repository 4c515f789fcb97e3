# Black-box search over the walker's gait parameters (shared by cmaes, tpe and random), by env id.
QuadGait-Speed-v0:
  n_trials: 40
  episodes: 2
  episode_steps: 250          # 8 s episodes
  preset: crawl
  sigma0: 0.3
  fields: [beta, cycle_time_s, step_height_m, spread_m, body_height_m, body_pitch_rad]

QuadGait-Track-v0:
  n_trials: 40
  episodes: 2
  episode_steps: 400
  preset: crawl
  sigma0: 0.3
