# Black-box search over the walker's gait parameters (shared by cmaes, tpe and random), by env id.
QuadGait-Speed-v0:
  # 150 trials (about 75 s on 2 cores): at 60 the outcome followed ULP-level differences of the
  # walker and its install (seed 0 found 1085 cm/min at trial 48 in one run and 874 at trial 10
  # in a later one); at 150 CMA-ES seeds 0-3 reach 1067, 1017, 1077 and 945 on the training
  # episodes.
  n_trials: 150
  episodes: 3
  episode_steps: 312          # 10 s episodes
  preset: trot                # the hand-tuned trot; the fastest gaits are trots (seed §3)
  objective: speed            # the task's headline figure; an episode that falls scores 0
  # Around the trot good gaits sit in a narrow ridge (β near its 0.5 bound, short cycle): at
  # σ 0.3 most samples fell or crawled and nothing beat the preset in 40 trials.
  sigma0: 0.1
  fields: [beta, cycle_time_s, step_height_m, spread_m, body_height_m, body_pitch_rad]

# The first speed record (train.py --method cmaes --variant record; the presets'
# record_trot_first): from the hand-tuned trot
# with the held air path (its foot speed held through the apex, a lower peak for the same
# stride), the wide search space: the air path's shape (its ramp), the neutral stance (front and
# hind x and y), the lift and touchdown speeds, the neutral phase and the walker's swing margin
# (a walker setting: walker_fields); 20 s episodes (gaits that fall late).
QuadGait-Speed-v0-record:
  n_trials: 300
  episodes: 3
  episode_steps: 625
  preset: trot
  objective: speed
  sigma0: 0.1
  fields: [beta, cycle_time_s, step_height_m, spread_m, body_height_m, body_pitch_rad, air_ramp, neutral_front_x_m, neutral_hind_x_m, neutral_front_y_m, neutral_hind_y_m, lift_velocity_mps, touchdown_velocity_mps, neutral_phase]
  walker_fields: [swing_speed_margin]
  env_kwargs: {walker_overrides: {air_path: held}}

# The record's second search (--variant record_more): the first record (record_trot_first,
# found by the entry above) searched on in the same space at σ 0.05, on the model's friction.
# Its best (trial 277) is where record_robust starts.
QuadGait-Speed-v0-record_more:
  n_trials: 300
  episodes: 3
  episode_steps: 625
  preset: record_trot_first
  objective: speed
  sigma0: 0.05
  fields: [beta, cycle_time_s, step_height_m, spread_m, body_height_m, body_pitch_rad, air_ramp, neutral_front_x_m, neutral_hind_x_m, neutral_front_y_m, neutral_hind_y_m, lift_velocity_mps, touchdown_velocity_mps, neutral_phase]
  walker_fields: [swing_speed_margin]
  env_kwargs: {walker_overrides: {air_path: held, retarget_swing: true}}

# The 900-trial speed record (--variant record_robust; the presets' record_trot_900): record_more's
# best gait (trial 277, its fields rounded to 4 decimals as gait_overrides, its swing margin
# 1.369) searched on with each episode's paw and floor friction drawn from 0.6-1.2 and its trunk
# mass from +-10 % (benchmarks/robustness.py's draws, on the search's own seeds): record_more's
# best walks 1969 cm/min on 5 held-out seeds but falls in 19 of robustness.py's 30 draws.
QuadGait-Speed-v0-record_robust:
  n_trials: 300
  episodes: 3
  episode_steps: 625
  preset: record_trot_first
  objective: speed
  sigma0: 0.05
  fields: [beta, cycle_time_s, step_height_m, spread_m, body_height_m, body_pitch_rad, air_ramp, neutral_front_x_m, neutral_hind_x_m, neutral_front_y_m, neutral_hind_y_m, lift_velocity_mps, touchdown_velocity_mps, neutral_phase]
  walker_fields: [swing_speed_margin]
  env_kwargs:
    walker_overrides: {air_path: held, retarget_swing: true, swing_speed_margin: 1.369}
    gait_overrides: {beta: 0.5259, cycle_time_s: 0.3187, step_height_m: 0.0016, spread_m: -0.0025, body_height_m: 0.1365, body_pitch_rad: 0.0105, air_ramp: 0.1437, neutral_front_x_m: 0.0468, neutral_hind_x_m: -0.0663, neutral_front_y_m: 0.0517, neutral_hind_y_m: 0.0954, lift_velocity_mps: 0.2958, touchdown_velocity_mps: 0.3013, neutral_phase: 0.3923}
    friction_range: [0.6, 1.2]
    trunk_mass_scale_range: [0.9, 1.1]

# One search with the draws from the hand-tuned trot (--variant record_drawn, σ 0.1): 1256 cm/min,
# against record_robust's 2127 at the end of the chain above (a negative result, kept so that the
# README's figure has its command).
QuadGait-Speed-v0-record_drawn:
  n_trials: 300
  episodes: 3
  episode_steps: 625
  preset: trot
  objective: speed
  sigma0: 0.1
  fields: [beta, cycle_time_s, step_height_m, spread_m, body_height_m, body_pitch_rad, air_ramp, neutral_front_x_m, neutral_hind_x_m, neutral_front_y_m, neutral_hind_y_m, lift_velocity_mps, touchdown_velocity_mps, neutral_phase]
  walker_fields: [swing_speed_margin]
  env_kwargs: {walker_overrides: {air_path: held, retarget_swing: true}, friction_range: [0.6, 1.2], trunk_mass_scale_range: [0.9, 1.1]}

# The speed record's trials bar (--method tpe --variant record_tpe): record_more's space and
# walker in one search of 300 trials with Optuna's TPE instead of CMA-ES (TPE samples the whole
# box, apart from its first trial, the preset): past 1746 cm/min at trial 151 and 2101 at trial
# 292 on its training episodes, where CMA-ES from the trot reached 1539 and from trot_fast 1221.
QuadGait-Speed-v0-record_tpe:
  n_trials: 300
  episodes: 3
  episode_steps: 625
  preset: trot_fast
  objective: speed
  sigma0: 0.1
  fields: [beta, cycle_time_s, step_height_m, spread_m, body_height_m, body_pitch_rad, air_ramp, neutral_front_x_m, neutral_hind_x_m, neutral_front_y_m, neutral_hind_y_m, lift_velocity_mps, touchdown_velocity_mps, neutral_phase]
  walker_fields: [swing_speed_margin]
  env_kwargs: {walker_overrides: {air_path: held, retarget_swing: true}}

# The record in 300 trials, steadied (--variant record_tpe_robust): record_tpe's first 200 trials
# (train.py --method tpe --variant record_tpe --n-trials 200: best trial 194, 1919 cm/min; its
# fields rounded to 4 decimals as gait_overrides, its swing margin 1.120) searched on for 100 trials
# by CMA-ES with each episode's paw and floor friction drawn from 0.6-1.2 and its trunk mass from
# +-10 %, as record_robust: 300 trials in all. Its best (trial 67, 2164 cm/min) is the presets'
# record_trot.
QuadGait-Speed-v0-record_tpe_robust:
  n_trials: 100
  episodes: 3
  episode_steps: 625
  preset: trot_fast
  objective: speed
  sigma0: 0.05
  fields: [beta, cycle_time_s, step_height_m, spread_m, body_height_m, body_pitch_rad, air_ramp, neutral_front_x_m, neutral_hind_x_m, neutral_front_y_m, neutral_hind_y_m, lift_velocity_mps, touchdown_velocity_mps, neutral_phase]
  walker_fields: [swing_speed_margin]
  env_kwargs:
    walker_overrides: {air_path: held, retarget_swing: true, swing_speed_margin: 1.120}
    gait_overrides: {beta: 0.5254, cycle_time_s: 0.3245, step_height_m: 0.0022, spread_m: 0.0028, body_height_m: 0.1152, body_pitch_rad: -0.0544, air_ramp: 0.1946, neutral_front_x_m: 0.0535, neutral_hind_x_m: -0.0336, neutral_front_y_m: 0.0448, neutral_hind_y_m: 0.0886, lift_velocity_mps: 0.2213, touchdown_velocity_mps: 0.5703, neutral_phase: 0.3642}
    friction_range: [0.6, 1.2]
    trunk_mass_scale_range: [0.9, 1.1]

# The crawl's record (--variant record_crawl): the same space from the fastest hand-tuned crawl
# (the seed's air path: the held one falls from crawl_fast), β kept at 0.75 or more so that the
# plan has one foot at a time in the air, scored by the speed the walker plans and walks
# (followed_speed: less what an episode walks beyond its plan): scored by speed alone, the
# search found a crawl of a 0.37 s cycle that hops forward at 3.4 times its plan (1135 against
# 335 cm/min); with each episode counted at most at its plan, one measured at 1.6 times it.
QuadGait-Speed-v0-record_crawl:
  n_trials: 300
  episodes: 3
  episode_steps: 625
  preset: crawl_fast
  objective: followed_speed
  sigma0: 0.1
  fields: [beta, cycle_time_s, step_height_m, spread_m, body_height_m, body_pitch_rad, neutral_front_x_m, neutral_hind_x_m, neutral_front_y_m, neutral_hind_y_m, lift_velocity_mps, touchdown_velocity_mps, neutral_phase]
  walker_fields: [swing_speed_margin]
  bounds: {beta: [0.75, 1.0]}

# The crawl's record with the held air path (--variant record_crawl_held; the presets'
# record_crawl): the first record crawl (above, found with the seed's air path, the presets'
# record_crawl_first) walks 616 cm/min with the held one as it is; this search goes on from it
# under the held path (the same space, σ 0.05).
QuadGait-Speed-v0-record_crawl_held:
  n_trials: 150
  episodes: 3
  episode_steps: 625
  preset: record_crawl_first
  objective: followed_speed
  sigma0: 0.05
  fields: [beta, cycle_time_s, step_height_m, spread_m, body_height_m, body_pitch_rad, neutral_front_x_m, neutral_hind_x_m, neutral_front_y_m, neutral_hind_y_m, lift_velocity_mps, touchdown_velocity_mps, neutral_phase]
  walker_fields: [swing_speed_margin]
  bounds: {beta: [0.75, 1.0]}
  env_kwargs: {walker_overrides: {air_path: held}}

# The crawl with its cycle kept at 0.8 s or more, scored by speed (--variant record_crawl_walk):
# the search before followed_speed, bounded to the cycles at which the hand-tuned crawls keep
# their feet down (560 cm/min in the search, 422 +- 38 over benchmarks/robustness.py's draws).
QuadGait-Speed-v0-record_crawl_walk:
  n_trials: 300
  episodes: 3
  episode_steps: 625
  preset: crawl_fast
  objective: speed
  sigma0: 0.1
  fields: [beta, cycle_time_s, step_height_m, spread_m, body_height_m, body_pitch_rad, neutral_front_x_m, neutral_hind_x_m, neutral_front_y_m, neutral_hind_y_m, lift_velocity_mps, touchdown_velocity_mps, neutral_phase]
  walker_fields: [swing_speed_margin]
  bounds: {beta: [0.75, 1.0], cycle_time_s: [0.8, 2.5]}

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

# The Go1's robust trot (--variant go1_robust; presets/go1.yaml's trot_robust): from the trot
# (body path capped at 1.2 m/s) over the record's wider space, each episode drawing its paw and
# floor friction from 0.5-1.2 (around the Go1's 0.6 and up to the ERS-210's range) and its
# trunk mass from +-10 %: the Go1's trots tuned on its model's friction fell in 9-29 of
# benchmarks/robustness.py's 30 draws.
QuadGait-Speed-v0-go1_robust:
  n_trials: 300
  episodes: 5
  episode_steps: 625
  preset: trot
  objective: speed
  sigma0: 0.1
  fields: [beta, cycle_time_s, step_height_m, spread_m, body_height_m, body_pitch_rad, neutral_front_x_m, neutral_hind_x_m, neutral_front_y_m, neutral_hind_y_m, lift_velocity_mps, touchdown_velocity_mps, neutral_phase]
  walker_fields: [swing_speed_margin]
  env_kwargs: {robot: go1, friction_range: [0.5, 1.2], trunk_mass_scale_range: [0.9, 1.1]}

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
