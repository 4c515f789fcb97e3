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
