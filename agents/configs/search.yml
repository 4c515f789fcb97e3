# Black-box search over the walker's gait parameters (shared by cmaes, tpe and random), by env id.
QuadGait-Speed-v0:
  n_trials: 60
  episodes: 3
  episode_steps: 312          # 10 s episodes
  preset: trot                # the hand-tuned trot; the fastest gaits are trots (seed §3)
  objective: speed            # the task's headline figure; an episode that falls scores 0
  # Around the trot good gaits sit in a narrow ridge (β near its 0.5 bound, short cycle): at
  # σ 0.3 most samples fell or crawled and nothing beat the preset in 40 trials.
  sigma0: 0.1
  fields: [beta, cycle_time_s, step_height_m, spread_m, body_height_m, body_pitch_rad]

# The walker's speed record (train.py --method cmaes --variant record): the held air path (its
# foot speed held through the apex, a lower peak for the same stride) from the hand-tuned trot,
# searched with its ramp and the neutral stance's reach; 20 s episodes (gaits that fall late).
QuadGait-Speed-v0-record:
  n_trials: 300
  episodes: 3
  episode_steps: 625
  preset: trot
  objective: speed
  sigma0: 0.1
  fields: [beta, cycle_time_s, step_height_m, spread_m, body_height_m, body_pitch_rad, air_ramp, neutral_front_x_m, neutral_hind_x_m]
  env_kwargs: {walker_overrides: {air_path: held}}

# The Go1-scale robot (train.py --method cmaes --variant go1): from the trot opened to 2.2 m/s,
# which falls from some starts; the result is presets/go1.yaml's trot_tuned.
QuadGait-Speed-v0-go1:
  n_trials: 150
  episodes: 10          # a gait that falls from one start in ten must lose
  episode_steps: 625          # whole 20 s episodes: 10 s ones let through gaits that fall later
  preset: trot_fast
  objective: speed
  sigma0: 0.1
  fields: [beta, cycle_time_s, step_height_m, spread_m, body_height_m, body_pitch_rad]
  env_kwargs: {robot: go1}

QuadGait-Track-v0:
  n_trials: 30
  # Whole 30 s programs: a gait that drifts into a fall late is caught; 4 of them, since with 2
  # the search kept gaits that fell from one start in a few (benchmarks/contextual_gait.py).
  episodes: 4
  episode_steps: 938
  # The best fixed-schedule preset on Track's windowed tracking and energy (contextual_gait's
  # ranking; with the per-step tracking of before it was the trot).
  preset: crawl_fast
  sigma0: 0.3
