# Black-box search over the walker's gait parameters (shared by cmaes, tpe and random), by env id.
QuadGait-Speed-v0:
  n_trials: 40
  episodes: 2
  episode_steps: 250          # 8 s episodes
  preset: crawl
  sigma0: 0.3
  fields: [beta, cycle_time_s, step_height_m, spread_m, body_height_m, body_pitch_rad]

QuadGait-Track-v0:
  n_trials: 30
  episodes: 2
  episode_steps: 938          # whole 30 s programs: a gait that drifts into a fall late is caught
  preset: trot                # the hand-tuned set-up that tracks best (the crawl sways ±5 cm/s)
  sigma0: 0.3
