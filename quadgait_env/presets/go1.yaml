# Hand-tuned walker set-ups for the Go1-scale robot (quadgait_env.robots.go1). Measured by
# benchmarks/walk_figures.py --robot go1 (see the README's figures).
#
#   params: GaitParams fields over the robot's defaults (GaitParams.for_robot: the crawl below)
#   walker: WalkerConfig fields over the robot's (WalkerConfig.for_robot: 2.5 m/s, 1.5 m/s²)
#
# The trots stand on the hips' own neutral stance (feet under the hip offsets, 0.1881 / 0.127 m).

crawl:
  description: >-
    The seed's crawl (β 0.75, cycle 0.6 s) found by benchmarks/tune_program_preset.py (the
    stance, cycle, sway and swing that survive the transition program: 10 of 10 held-out
    programs, and turn most accurately of those; results/tune_program_preset_go1.json). The
    default of the walker on this robot.
  params:
    pattern: crawl
    beta: 0.75
    cycle_time_s: 0.603
    step_height_m: 0.051
    body_height_m: 0.269
    neutral_front_x_m: 0.218
    neutral_hind_x_m: -0.203
    neutral_front_y_m: 0.147
    neutral_hind_y_m: 0.143
    sway_m: 0.016
    lift_velocity_mps: 0.224
    touchdown_velocity_mps: 0.096
  walker: {swing_speed_margin: 0.8}

trot:
  description: >-
    A trot found by hand (β 0.54, cycle 0.47 s, 7 cm steps, trunk 0.1 rad nose down, hips
    0.30 m up), its body path capped at 1.2 m/s: walks about 1 m/s without a fall.
  params:
    pattern: trot
    beta: 0.54
    cycle_time_s: 0.468
    step_height_m: 0.068
    body_height_m: 0.304
    body_pitch_rad: 0.105
    sway_m: 0.0
    neutral_front_x_m: 0.1881
    neutral_hind_x_m: -0.1881
    neutral_front_y_m: 0.127
    neutral_hind_y_m: 0.127
    lift_velocity_mps: 0.25
    touchdown_velocity_mps: 0.25
  walker:
    swing_speed_margin: 0.8
    path: {max_velocity: [1.2, 0.6, 2.0]}

trot_fast:
  description: >-
    The hand-tuned trot with its body path opened to 2.2 m/s: it walks 1.8 m/s from some
    starts and falls from others (2 of 10 seeds of QuadGait-Speed-v0). The start of the CMA-ES
    search of configs/search.yml's QuadGait-Speed-v0-go1, whose result is trot_tuned.
  params:
    pattern: trot
    beta: 0.54
    cycle_time_s: 0.468
    step_height_m: 0.068
    body_height_m: 0.304
    body_pitch_rad: 0.105
    sway_m: 0.0
    neutral_front_x_m: 0.1881
    neutral_hind_x_m: -0.1881
    neutral_front_y_m: 0.127
    neutral_hind_y_m: 0.127
    lift_velocity_mps: 0.25
    touchdown_velocity_mps: 0.25
  walker:
    swing_speed_margin: 0.8
    path: {max_velocity: [2.2, 0.6, 2.0]}

trot_tuned:
  description: >-
    CMA-ES from trot_fast on QuadGait-Speed-v0 (150 trials of ten 20 s episodes:
    python scripts/train.py --method cmaes --variant go1), unrounded, as best_params.json has
    it: walks 1.66 m/s without a fall on 10 held-out seeds.
  params:
    pattern: trot
    beta: 0.5343501085457166
    cycle_time_s: 0.4954497600915039
    step_height_m: 0.07623529580360074
    spread_m: -0.012078486565863317
    body_height_m: 0.3074960098148133
    body_pitch_rad: 0.049888727295900714
    sway_m: 0.0
    neutral_front_x_m: 0.1881
    neutral_hind_x_m: -0.1881
    neutral_front_y_m: 0.127
    neutral_hind_y_m: 0.127
    lift_velocity_mps: 0.25
    touchdown_velocity_mps: 0.25
  walker:
    swing_speed_margin: 0.8
    path: {max_velocity: [2.2, 0.6, 2.0]}

trot_robust:
  description: >-
    CMA-ES from trot (its body path capped at 1.2 m/s) over the wider space (the neutral
    stance, the lift and touchdown speeds, the neutral phase and the swing margin), each
    training episode drawing its paw and floor friction from 0.5-1.2 and its trunk mass from
    ±10 % (python scripts/train.py --method cmaes --variant go1_robust: 300 trials of five
    20 s episodes; best at trial 211): a quick trot (cycle 0.27 s) on a pitched trunk that walks
    the draws that fell the other trots.
  params:
    pattern: trot
    sway_m: 0.0
    beta: 0.5894
    cycle_time_s: 0.2717
    step_height_m: 0.0567
    spread_m: 0.0041
    body_height_m: 0.2851
    body_pitch_rad: 0.1716
    neutral_front_x_m: 0.1801
    neutral_hind_x_m: -0.1718
    neutral_front_y_m: 0.1188
    neutral_hind_y_m: 0.1251
    lift_velocity_mps: 0.4345
    touchdown_velocity_mps: 0.839
    neutral_phase: 0.4046
  walker:
    swing_speed_margin: 1.073
    path: {max_velocity: [1.2, 0.6, 2.0]}
