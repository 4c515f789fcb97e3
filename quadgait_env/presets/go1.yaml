# Hand-tuned walker set-ups for the Go1-scale robot (quadgait_env.robots.go1). Measured by
# benchmarks/walk_figures.py --robot go1 (see the README's figures).
#
#   params: GaitParams fields over the robot's defaults (GaitParams.for_robot: the crawl below)
#   walker: WalkerConfig fields over the robot's (WalkerConfig.for_robot: 2.5 m/s, 1.5 m/s²)
#
# The trots stand on the hips' own neutral stance (feet under the hip offsets, 0.1881 / 0.127 m).

crawl:
  description: >-
    The seed's crawl (β 0.75, cycle 0.61 s) found by benchmarks/tune_program_preset.py (the
    stance, cycle, sway and swing that survive the transition program: 10 of 10 held-out
    programs; results/tune_program_preset_go1.json). The default of the walker on this robot.
  params:
    pattern: crawl
    beta: 0.75
    cycle_time_s: 0.611
    step_height_m: 0.054
    body_height_m: 0.285
    neutral_front_x_m: 0.192
    neutral_hind_x_m: -0.179
    neutral_front_y_m: 0.171
    neutral_hind_y_m: 0.152
    sway_m: 0.009
    lift_velocity_mps: 0.198
    touchdown_velocity_mps: 0.152
  walker: {swing_speed_margin: 0.8}

trot:
  description: >-
    A trot found by hand (β 0.55, cycle 0.4 s, 8 cm steps, trunk 0.05 rad nose down): walks
    1.5 m/s straight.
  params:
    pattern: trot
    beta: 0.55
    cycle_time_s: 0.4
    step_height_m: 0.08
    body_height_m: 0.29
    body_pitch_rad: 0.05
    sway_m: 0.0
    neutral_front_x_m: 0.1881
    neutral_hind_x_m: -0.1881
    neutral_front_y_m: 0.127
    neutral_hind_y_m: 0.127
    lift_velocity_mps: 0.25
    touchdown_velocity_mps: 0.25
  walker:
    swing_speed_margin: 0.8
    path: {max_velocity: [1.5, 0.6, 2.0]}

trot_fast:
  description: >-
    The trot with the body path opened to 2 m/s: by hand it falls within a second of reaching
    it (the hand-tuned trot walks 1.5 m/s). The start of the CMA-ES search of
    configs/search.yml's QuadGait-Speed-v0-go1, whose result is trot_tuned.
  params:
    pattern: trot
    beta: 0.55
    cycle_time_s: 0.4
    step_height_m: 0.08
    body_height_m: 0.29
    body_pitch_rad: 0.05
    sway_m: 0.0
    neutral_front_x_m: 0.1881
    neutral_hind_x_m: -0.1881
    neutral_front_y_m: 0.127
    neutral_hind_y_m: 0.127
    lift_velocity_mps: 0.25
    touchdown_velocity_mps: 0.25
  walker:
    swing_speed_margin: 0.8
    path: {max_velocity: [2.0, 0.6, 2.0]}

trot_tuned:
  description: >-
    CMA-ES from trot_fast on QuadGait-Speed-v0 (60 trials of three 20 s episodes:
    python scripts/train.py --method cmaes --variant go1), rounded to 4 decimals: a quicker,
    flatter trot (β 0.51, cycle 0.28 s) that walks 2 m/s.
  params:
    pattern: trot
    beta: 0.5073
    cycle_time_s: 0.279
    step_height_m: 0.0623
    spread_m: -0.0258
    body_height_m: 0.2729
    body_pitch_rad: 0.0388
    sway_m: 0.0
    neutral_front_x_m: 0.1881
    neutral_hind_x_m: -0.1881
    neutral_front_y_m: 0.127
    neutral_hind_y_m: 0.127
    lift_velocity_mps: 0.25
    touchdown_velocity_mps: 0.25
  walker:
    swing_speed_margin: 0.8
    path: {max_velocity: [2.0, 0.6, 2.0]}
