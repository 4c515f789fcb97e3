# Hand-tuned walker set-ups for the ERS-210-like robot: the baseline that learning and search
# must beat. Measured by benchmarks/walk_figures.py (see the README's figures).
#
#   params: GaitParams fields (SI units; `pattern` names the phase offsets)
#   walker: WalkerConfig fields (engine settings)

crawl:
  description: >-
    The seed's crawl (β 0.75, cycle 1.2 s), tuned for robustness: the default of the walker,
    used by the transition program.
  params: {pattern: crawl, beta: 0.75, cycle_time_s: 1.2}
  walker: {swing_speed_margin: 0.8}

crawl_fast:
  description: >-
    The fastest straight crawl at β 0.75, cycle 1.2 s found by hand: the air paths are planned
    up to 1.2 times the servo-speed estimate (the rate limit trims the peaks in the air).
  params: {pattern: crawl, beta: 0.75, cycle_time_s: 1.2, body_height_m: 0.115, step_height_m: 0.012}
  walker: {swing_speed_margin: 1.2}

trot:
  description: A trot with four-foot overlap (β 0.6, cycle 0.4 s), straight and steady.
  params: {pattern: trot, beta: 0.6, cycle_time_s: 0.4, body_height_m: 0.115, sway_m: 0.0}
  walker: {swing_speed_margin: 1.0}

trot_fast:
  description: The fastest trot found by hand (β 0.5, cycle 0.4 s, lower trunk).
  params: {pattern: trot, beta: 0.5, cycle_time_s: 0.4, body_height_m: 0.105, sway_m: 0.0}
  walker: {swing_speed_margin: 1.0}

crawl_seed:
  description: >-
    The seed's own schedule on its crawl (§2.3): the cycle time from 1.5 s at the slowest walk to
    1.2 s at the fastest, by the request's speed and turning rate; β 0.75 walking, 1 (all feet
    down) when stopped. The hand-designed baseline for learned parameter schedules.
  params: {pattern: crawl, beta: 0.75, cycle_time_s: 1.2}
  walker: {swing_speed_margin: 0.8, schedule: seed}

record_trot:
  description: >-
    The walker's speed record, found in 300 search trials: `train.py --method tpe --variant
    record_tpe --n-trials 200` (Optuna's TPE over the wide space from `trot_fast` with the held
    air path, best at trial 194), then `--method cmaes --variant record_tpe_robust` (100 trials
    from that gait with paw and floor friction drawn from 0.6-1.2 and trunk mass from ±10 %,
    σ 0.05, best at trial 67). A quick trot (β 0.52, cycle 0.31 s) that barely lifts its feet
    (step 3.1 mm), its swings re-planned at every request; it plans the body path's own limit
    (0.35 m/s).
  params: {pattern: trot, sway_m: 0.0, beta: 0.5164, cycle_time_s: 0.3076, step_height_m: 0.0031, spread_m: 0.0039, body_height_m: 0.1157, body_pitch_rad: -0.0806, air_ramp: 0.1551, neutral_front_x_m: 0.0487, neutral_hind_x_m: -0.0303, neutral_front_y_m: 0.0483, neutral_hind_y_m: 0.0908, lift_velocity_mps: 0.2607, touchdown_velocity_mps: 0.596, neutral_phase: 0.3632}
  walker: {air_path: held, swing_speed_margin: 1.185, retarget_swing: true}

record_trot_900:
  description: >-
    The speed record of 900 CMA-ES trials (the shipped `record_trot` until 2026-12-22): `train.py
    --method cmaes --variant record_robust` (300 trials of three 20 s episodes, paw and floor
    friction drawn from 0.6-1.2 and trunk mass from ±10 %, σ 0.05, best at trial 293), after
    `--variant record_more` (300 trials from `record_trot_first` on the model's friction) in the
    same space (the first 300, `--variant record`, found `record_trot_first`). A quick trot (β 0.50,
    cycle 0.32 s) that barely lifts its feet (step 3.3 mm) on a tall trunk, its swings
    re-planned at every request; it plans the body path's own limit (0.35 m/s).
  params: {pattern: trot, sway_m: 0.0, beta: 0.5041, cycle_time_s: 0.3221, step_height_m: 0.0033, spread_m: -0.0022, body_height_m: 0.1307, body_pitch_rad: -0.0213, air_ramp: 0.0573, neutral_front_x_m: 0.0523, neutral_hind_x_m: -0.0639, neutral_front_y_m: 0.0519, neutral_hind_y_m: 0.0882, lift_velocity_mps: 0.2198, touchdown_velocity_mps: 0.3665, neutral_phase: 0.3904}
  walker: {air_path: held, swing_speed_margin: 1.233, retarget_swing: true}

record_trot_first:
  description: >-
    The first speed record: `train.py --method cmaes --variant record` (300 trials of three
    20 s episodes from `trot` with the held air path, searching the air path's ramp, the
    neutral stance, the lift and touchdown speeds, the neutral phase and the swing margin;
    best at trial 264). A low, quick trot (step 5.5 mm, cycle 0.45 s) on a tall trunk. Its
    swings re-planned at every request (retarget_swing: straight walks are unchanged; without
    it random requests fell it in 430 of 437 episodes, with it in none).
  params: {pattern: trot, sway_m: 0.0, beta: 0.5149, cycle_time_s: 0.4484, step_height_m: 0.0055, spread_m: 0.0045, body_height_m: 0.1356, body_pitch_rad: 0.067, air_ramp: 0.0687, neutral_front_x_m: 0.0605, neutral_hind_x_m: -0.0837, neutral_front_y_m: 0.0574, neutral_hind_y_m: 0.0946, lift_velocity_mps: 0.1546, touchdown_velocity_mps: 0.3103, neutral_phase: 0.3792}
  walker: {air_path: held, swing_speed_margin: 1.334, retarget_swing: true}

record_crawl:
  description: >-
    The crawl's speed record, one foot at a time in the air in the plan (β 0.75) and the held
    air path (the foot speed held through the apex): `train.py --method cmaes --variant
    record_crawl_held` (150 trials of three 20 s episodes from `record_crawl_first`, the same
    space, σ 0.05, scored by the speed the walker plans and walks; best at trial 144). A crawl
    of a 0.53 s cycle with its swings planned up to 1.59 times the servos.
  params: {pattern: crawl, beta: 0.7506, cycle_time_s: 0.5337, step_height_m: 0.0109, spread_m: 0.0027, body_height_m: 0.1243, body_pitch_rad: -0.0118, neutral_front_x_m: 0.0685, neutral_hind_x_m: -0.0697, neutral_front_y_m: 0.0679, neutral_hind_y_m: 0.0661, lift_velocity_mps: 0.2712, touchdown_velocity_mps: 0.06, neutral_phase: 0.3288}
  walker: {air_path: held, swing_speed_margin: 1.587}

record_crawl_first:
  description: >-
    The first crawl record, with the seed's air path (β 0.75): `train.py --method cmaes
    --variant record_crawl` (300 trials of three 20 s episodes from `crawl_fast`, the record's
    space with β bounded to [0.75, 1], scored by the speed the walker plans and walks; best at
    trial 291). A crawl of a 0.74 s cycle with its swings planned up to 1.53 times the servos;
    where `record_crawl`'s search starts.
  params: {pattern: crawl, beta: 0.7508, cycle_time_s: 0.7401, step_height_m: 0.0111, spread_m: 0.004, body_height_m: 0.1229, body_pitch_rad: 0.0069, neutral_front_x_m: 0.0671, neutral_hind_x_m: -0.0722, neutral_front_y_m: 0.07, neutral_hind_y_m: 0.0647, lift_velocity_mps: 0.2605, touchdown_velocity_mps: 0.0336, neutral_phase: 0.344}
  walker: {swing_speed_margin: 1.527}
