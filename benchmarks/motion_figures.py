"""The motion state machine's figures, measured in MuJoCo (run outside CI; about a minute).

    python benchmarks/motion_figures.py [--trials 100] [--out runs/benchmarks/motion_figures.json]

1. Knock-overs: the robot stands or walks, then a horizontal push of random direction and
   strength (25-50 N for 0.1 s, enough to topple it) knocks it over; after the fall is detected
   the action selection asks to walk on. Measured: the fall's onset (the trunk tilted past 60°,
   the environments' fall criterion, from the true orientation), its detection by the G-sensor
   fall detector, and when the robot is walking again (walk state, and upright for the next
   second). A trial succeeds when the fall is detected within 0.3 s of its onset and the robot
   walks within 5 s of the detection. A push that does not topple the robot is drawn again.
   To bound what any get-up could do, each push is played once more on a robot left lying as
   it falls (no get-up): its last touchdown (the last tick after the detection touching
   nothing), and the share of trials in which the shortest get-up, played from that instant,
   return and hold included, would end within 5 s of the detection (``bound_within_5_s``; the
   get-up of the side the robot comes to lie on: ``bound_own_getup_within_5_s``). A
   hard shove throws the robot: a get-up cannot finish before it is down for good.
2. Kicks: a ball placed at each kick's spot (± 1 cm), ten trials per kick: how far it went along
   the kick's direction, and how far off that direction; from a stand (``kicks``) and from a
   walk, the kick then requested once more (``kicks_from_walk``: kicks in a row, where a kick
   leaning near the detector's allowance is read as a fall).
3. False falls: the walker issue's transition program (scripted tour + 60 s of random
   transitions) run under the motion state machine, three seeds: falls detected.
"""

from __future__ import annotations

import argparse
import math
import time
from pathlib import Path
from typing import Any

import numpy as np

from quadgait_env.constants import GRAVITY
from quadgait_env.envs.robot import SimOptions
from quadgait_env.envs.runner import MotionSim, WalkerSimOptions
from quadgait_env.gait.motion import BALL_SPOTS, KICK_DIRECTIONS_DEG, MotionConfig, MotionState
from quadgait_env.gait.motion.graph import FALLEN_STATE, GETUP_STATE, GETUP_STATES
from quadgait_env.gait.program import ProgramPlayer, walker_program
from quadgait_env.io import write_json_atomic
from quadgait_env.robots.mjcf import MjcfOptions

#: The environments' fall criterion: the trunk's z axis tilted past 60°.
ONSET_UPRIGHT = 0.5


#: The pushes: (force range as multiples of the robot's weight, duration s, upward elevation
#: range in degrees). ``standard``: 25-50 N (1.6-3.1 × weight) for 0.1 s, horizontal; ``hard``:
#: 4-7 × weight for 0.25 s, 10-40° upward, any direction (the real-world issue's shove).
PUSHES: dict[str, tuple[tuple[float, float], float, tuple[float, float]]] = {
    "standard": ((25.0 / 16.0, 50.0 / 16.0), 0.1, (0.0, 0.0)),
    "hard": ((4.0, 7.0), 0.25, (10.0, 40.0)),
}


def knock_over(
    ms: MotionSim,
    rng: np.random.Generator,
    horizon_s: float = 8.0,
    push: str = "standard",
    held: MotionSim | None = None,
) -> dict[str, Any]:
    """One randomised knock-over; returns its times (s, from the push) and outcome.

    ``held``: a `MotionSim` whose get-ups never start (`HOLD_FALLEN`); the same push played
    there gives the last touchdown of the robot left lying as it fell (``airborne_until_s``).
    """
    for redraws in range(20):
        draw = _draw_push(ms, rng, push)
        trial = _play_push(ms, draw, horizon_s)
        if trial is not None:
            if held is not None:
                trial["airborne_until_s"], trial["lies_on"] = _last_touchdown(held, draw, horizon_s)
            return {**trial, "redraws": redraws}
    raise RuntimeError("20 pushes in a row did not topple the robot")


#: Motion settings under which a fallen robot lies as it fell: the get-up never starts.
HOLD_FALLEN = MotionConfig(fallen_settle_s=10.0, fallen_wait_max_s=30.0)


def _draw_push(ms: MotionSim, rng: np.random.Generator, push: str) -> dict[str, Any]:
    """The random parts of one knock-over: walking or standing, when, and the push."""
    walking = bool(rng.random() < 0.5)
    speed = float(rng.uniform(0.0, 0.06)) if walking else None
    lead_s = float(rng.uniform(0.8, 1.6))
    angle = float(rng.uniform(0.0, 2.0 * math.pi))
    (low, high), duration, (up_low, up_high) = PUSHES[push]
    weight = float(ms.sim.model.body_subtreemass[ms.sim.model.body("torso").id]) * GRAVITY
    if push == "standard":
        force = float(rng.uniform(25.0, 50.0))  # the historical draw, in N
    else:
        force = weight * float(rng.uniform(low, high))
    elevation = math.radians(float(rng.uniform(up_low, up_high)))
    horizontal = force * math.cos(elevation)
    vector = (
        horizontal * math.cos(angle),
        horizontal * math.sin(angle),
        force * math.sin(elevation),
    )
    return {
        "walking": walking,
        "speed": speed,
        "lead_s": lead_s,
        "angle": angle,
        "force": force,
        "weight": weight,
        "elevation": elevation,
        "vector": vector,
        "duration": duration,
    }


def _start_push(ms: MotionSim, draw: dict[str, Any]) -> float:
    """Resets, walks or stands for the draw's lead time; returns the push's start time."""
    ms.reset()
    if draw["walking"]:
        ms.engine.request("walk", (draw["speed"], 0.0, 0.0))
    ms.run(draw["lead_s"])
    return float(ms.sim.time)


def _last_touchdown(
    held: MotionSim, draw: dict[str, Any], horizon_s: float
) -> tuple[float | None, str | None]:
    """The push played on ``held``: the last tick touching nothing, s after the detection,
    and the get-up of the side the robot lies on at the end (None, None if this robot's fall
    was not detected)."""
    t_push = _start_push(held, draw)
    detected: float | None = None
    last = 0.0

    def watch(out: Any) -> None:
        nonlocal detected, last
        t = held.sim.time - t_push
        if detected is None and out.counters.falls > 0:
            detected = t
        if detected is not None and held.sim.data.ncon == 0:
            last = t - detected

    held.push(draw["vector"], draw["duration"], watch)
    while held.sim.time - t_push < horizon_s:
        watch(held.tick())
    side = held.engine.detector.side
    if detected is None or side is None:
        return None, None
    return last, GETUP_STATE[FALLEN_STATE[side]].value


def _play_push(ms: MotionSim, draw: dict[str, Any], horizon_s: float) -> dict[str, Any] | None:
    t_push = _start_push(ms, draw)
    onset = detected = walking_again = None
    states: list[str] = []

    def watch(out: Any) -> None:
        nonlocal onset, detected, walking_again
        t = ms.sim.time - t_push
        upright = ms.sim.torso_upright()
        if onset is None and upright < ONSET_UPRIGHT:
            onset = t
        if detected is None and out.counters.falls > 0:
            detected = t
            ms.engine.request("walk", (0.05, 0.0, 0.0))
        if detected is not None and out.state is MotionState.WALK and walking_again is None:
            walking_again = t
        if walking_again is not None and upright < 0.85:
            walking_again = None  # not walking steadily yet
        if not states or states[-1] != out.state.value:
            states.append(out.state.value)

    ms.push(draw["vector"], draw["duration"], watch)
    while ms.sim.time - t_push < horizon_s:
        watch(ms.tick())
        if walking_again is not None and ms.sim.time - t_push - walking_again > 1.0:
            break
    if onset is None and detected is None:
        return None  # not toppled: draw again
    delay = None if onset is None or detected is None else detected - onset
    recovery = None if walking_again is None or detected is None else walking_again - detected
    in_time = delay is not None and delay <= 0.3
    recovered = recovery is not None and recovery <= 5.0
    return {
        "walking_before": draw["walking"],
        "force_n": draw["force"],
        "force_body_weights": draw["force"] / draw["weight"],
        "elevation_deg": math.degrees(draw["elevation"]),
        "direction_deg": math.degrees(draw["angle"]),
        "onset_s": onset,
        "detected_s": detected,
        "walking_s": walking_again,
        "detection_delay_s": delay,
        "recovery_s": recovery,
        "detected_in_time": in_time,
        "recovered_in_time": recovered,
        "success": in_time and recovered,
        "states": states,
    }


#: A kick from a walk: the walk before it (s, forward m/s), and the most time the engine may
#: take from the request to the kick's start (stopping through stand).
WALK_BEFORE_KICK_S, WALK_BEFORE_KICK_MPS, KICK_START_WITHIN_S = 1.0, 0.05, 3.0


def kick_trial(
    ms: MotionSim, kick: MotionState, rng: np.random.Generator, from_walk: bool = False
) -> dict[str, Any]:
    """The ball at the kick's spot (± 1 cm), the kick requested: where the ball went. From a
    stand, or ``from_walk``: the robot walks first and the kick is requested while it walks
    (the engine stops it through stand), the ball placed at the spot of the pose the kick
    starts from; then the same kick once more (kicks in a row, the ball gone), its falls
    counted too. ``max_tilt_deg``: the fall detector's largest (filtered G-sensor) tilt."""
    ms.reset()
    tilt = [0.0]

    def watch(out: Any) -> None:
        tilt[0] = max(tilt[0], out.tilt_deg)

    if from_walk:
        ms.engine.request("walk", (WALK_BEFORE_KICK_MPS, 0.0, 0.0))
        ms.run(WALK_BEFORE_KICK_S, watch)
        ms.engine.request(kick)
        for _ in range(round(KICK_START_WITHIN_S / ms.control_dt)):
            watch(ms.tick())
            if ms.last.state == kick:
                break
        else:
            raise RuntimeError(f"{kick.value} did not start within {KICK_START_WITHIN_S} s")
    position, yaw = ms.sim.torso_position()[:2], ms.sim.torso_yaw()
    c, s = math.cos(yaw), math.sin(yaw)
    spot = np.array(BALL_SPOTS[kick]) + rng.uniform(-0.01, 0.01, 2)
    ball0 = position + np.array([c * spot[0] - s * spot[1], s * spot[0] + c * spot[1]])
    ms.sim.place_ball(ball0)
    if not from_walk:
        ms.engine.request(kick)
    ms.run(4.0, watch)
    moved = ms.sim.ball_position()[:2] - ball0
    if from_walk:
        ms.engine.request(kick)
        ms.run(4.0, watch)
    direction = yaw + math.radians(KICK_DIRECTIONS_DEG[kick])
    u = np.array([math.cos(direction), math.sin(direction)])
    along = float(moved @ u)
    across = float(moved[0] * u[1] - moved[1] * u[0])
    off = math.degrees(math.atan2(abs(across), along))
    out = ms.last
    return {
        "distance_m": along,
        "off_direction_deg": off,
        "success": along >= 0.3 and off <= 30.0,
        "falls_detected": out.counters.falls,
        "max_tilt_deg": tilt[0],
        "ended": out.state.value,
        "upright": ms.sim.torso_upright(),
    }


def false_falls(seed: int, program_s: float = 60.0) -> dict[str, Any]:
    """The transition program under the motion state machine: falls the detector reports."""
    ms = MotionSim()
    ms.engine.request("walk", (0.0, 0.0, 0.0))
    ms.tick()
    walker = ms.engine.walker
    t0 = walker.t
    tour, program = walker_program(walker, np.random.default_rng(seed), program_s)
    player = ProgramPlayer(tour + program)
    upright = 1.0
    max_tilt = 0.0
    while walker.t < t0 + 20.0 + program_s + 1.0:
        player(walker)
        out = ms.tick()
        upright = min(upright, ms.sim.torso_upright())
        max_tilt = max(max_tilt, out.tilt_deg)
    return {
        "seed": seed,
        "transitions": len(program) + len(tour),
        "falls_detected": ms.last.counters.falls,
        "truly_fell": upright < ONSET_UPRIGHT,
        "max_filtered_tilt_deg": max_tilt,
        "state": ms.last.state.value,
    }


def _median(values: list[float]) -> float | None:
    return float(np.median(values)) if values else None


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--trials", type=int, default=100, help="knock-overs")
    parser.add_argument("--kick-trials", type=int, default=10, help="trials per kick")
    parser.add_argument("--seed", type=int, default=2026)
    parser.add_argument("--out", type=Path, default=Path("runs/benchmarks/motion_figures.json"))
    parser.add_argument(
        "--push",
        choices=sorted(PUSHES),
        default="standard",
        help="knock-over pushes: standard (25-50 N, 0.1 s) or hard (4-7 x weight, 0.25 s, upward)",
    )
    parser.add_argument(
        "--smoke", action="store_true", help="seconds: 2 knock-overs, 1 kick each, 1 program"
    )
    args = parser.parse_args()
    if args.smoke:
        args.trials, args.kick_trials = 2, 1
    if args.trials < 1 or args.kick_trials < 1:
        parser.error("--trials and --kick-trials must be >= 1")
    wall = time.perf_counter()
    rng = np.random.default_rng(args.seed)
    ms, held = MotionSim(), MotionSim(motion=HOLD_FALLEN)
    trials = [knock_over(ms, rng, push=args.push, held=held) for _ in range(args.trials)]
    delays = [t["detection_delay_s"] for t in trials if t["detection_delay_s"] is not None]
    recoveries = [t["recovery_s"] for t in trials if t["recovery_s"] is not None]
    landed = [t for t in trials if t["airborne_until_s"] is not None]
    landings = [t["airborne_until_s"] for t in landed]
    # Get-ups' durations, return to the stand pose and hold included.
    getup_s = {s.value: ms.engine.motions[s].duration_s for s in GETUP_STATES}
    shortest = min(getup_s.values())
    knock = {
        "push": args.push,
        "trials": len(trials),
        "success_rate": float(np.mean([t["success"] for t in trials])),
        "detected_within_0_3_s": float(np.mean([t["detected_in_time"] for t in trials])),
        "walking_within_5_s": float(np.mean([t["recovered_in_time"] for t in trials])),
        "median_detection_delay_s": _median(delays),
        "max_detection_delay_s": max(delays) if delays else None,
        "median_recovery_s": _median(recoveries),
        "max_recovery_s": max(recoveries) if recoveries else None,
        "median_airborne_until_s": _median(landings),
        "shortest_getup_s": shortest,
        "bound_within_5_s": float(np.mean([a + shortest <= 5.0 for a in landings])),
        "bound_own_getup_within_5_s": float(
            np.mean([t["airborne_until_s"] + getup_s[t["lies_on"]] <= 5.0 for t in landed])
        ),
        "redraws": int(sum(t["redraws"] for t in trials)),
    }
    print(
        f"knock-overs: {knock['trials']}, success {100 * knock['success_rate']:.0f} %"
        f" (detected <= 0.3 s: {100 * knock['detected_within_0_3_s']:.0f} %,"
        f" walking <= 5 s: {100 * knock['walking_within_5_s']:.0f} %);"
        f" median detection delay {knock['median_detection_delay_s']:.3f} s,"
        f" median recovery {knock['median_recovery_s']:.2f} s"
        f" (max {knock['max_recovery_s']:.2f} s); left lying, the robot last touches down a"
        f" median {knock['median_airborne_until_s']:.2f} s after the detection: the shortest"
        f" get-up ({shortest:.2f} s) played from then ends within 5 s in"
        f" {100 * knock['bound_within_5_s']:.0f} %, the get-up of the side it comes to lie on"
        f" in {100 * knock['bound_own_getup_within_5_s']:.0f} %"
    )
    ball = MotionSim(options=WalkerSimOptions(sim=SimOptions(mjcf=MjcfOptions(ball=True))))
    kicks: dict[str, Any] = {}
    kicks_from_walk: dict[str, Any] = {}
    for start, table in (("stand", kicks), ("walk", kicks_from_walk)):
        for kick in (
            MotionState.HEAD_KICK_LEFT,
            MotionState.HEAD_KICK_RIGHT,
            MotionState.DIVE_KICK,
        ):
            rows = [
                kick_trial(ball, kick, rng, from_walk=start == "walk")
                for _ in range(args.kick_trials)
            ]
            k = table[kick.value] = {
                "successes": int(sum(r["success"] for r in rows)),
                "trials": len(rows),
                "median_distance_m": _median([r["distance_m"] for r in rows]),
                "max_off_direction_deg": max(r["off_direction_deg"] for r in rows),
                "falls_detected": int(sum(r["falls_detected"] for r in rows)),
                "rows": rows,
            }
            print(
                f"{kick.value} from a {start}: {k['successes']}/{k['trials']} moved >= 30 cm"
                f" within 30 deg; median {100 * k['median_distance_m']:.0f} cm, worst"
                f" {k['max_off_direction_deg']:.1f} deg off; falls detected {k['falls_detected']}"
            )
    programs = [false_falls(0, 4.0)] if args.smoke else [false_falls(s) for s in (0, 1, 2)]
    for p in programs:
        print(
            f"program seed {p['seed']}: {p['transitions']} transitions, falls detected"
            f" {p['falls_detected']}, max filtered tilt {p['max_filtered_tilt_deg']:.1f} deg"
        )
    results = {
        "knock_overs": knock,
        "knock_over_trials": trials,
        "kicks": kicks,
        "kicks_from_walk": kicks_from_walk,
        "false_falls": programs,
        "wall_s": time.perf_counter() - wall,
    }
    write_json_atomic(args.out, results, default=float)
    print(f"written {args.out} ({results['wall_s']:.0f} s)")


if __name__ == "__main__":
    main()
