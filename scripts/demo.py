"""The walk engine driving the simulated ERS-210-like robot, headless.

Walks forward, sideways, turns in place, walks an arc, stops, then runs a program of random
transitions (velocity requests at random ticks, one second of requests at every tick, β and
cycle-time changes, a crawl -> trot -> crawl switch). Writes to ``--out``: an mp4, the footfall
diagram from the measured paw switches, the body path with its stitch points, planned vs
measured velocity, and ``summary.json``.

    python scripts/demo.py --out runs/demo
"""

from __future__ import annotations

import argparse
import json
import math
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from quadgait_env.io import write_json_atomic
from quadgait_env.viz.video import ensure_gl_backend


@dataclass(frozen=True)
class Args:
    out: Path
    seed: int
    program_s: float
    video: bool


def _parse() -> Args:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--out", type=Path, default=Path("runs/demo"), help="output directory")
    parser.add_argument("--seed", type=int, default=0, help="seed of the random transition program")
    parser.add_argument(
        "--program-s", type=float, default=60.0, help="length of the random program, s"
    )
    parser.add_argument("--no-video", action="store_true", help="skip the mp4")
    ns = parser.parse_args()
    if not ns.program_s > 0:
        parser.error(f"--program-s must be > 0, got {ns.program_s}")
    return Args(out=ns.out, seed=ns.seed, program_s=ns.program_s, video=not ns.no_video)


def main() -> None:
    args = _parse()
    if args.video:
        print(f"rendering with MUJOCO_GL={ensure_gl_backend()}")
    # MuJoCo is imported only now, once the GL backend is chosen.
    from quadgait_env.envs.metrics import FootSlipMeter
    from quadgait_env.envs.runner import WalkerSim
    from quadgait_env.gait.program import ProgramPlayer, random_transition_program, scripted_tour
    from quadgait_env.viz.plots import plot_body_path, plot_footfalls, plot_velocity_tracking
    from quadgait_env.viz.recording import Recorder
    from quadgait_env.viz.video import VideoWriter

    args.out.mkdir(parents=True, exist_ok=True)
    ws = WalkerSim()
    base = ws.walker.params
    t0 = ws.walker.t
    tour = scripted_tour(base, t0)
    program = random_transition_program(
        np.random.default_rng(args.seed), base, args.program_s, t0 + 20.0
    )
    player = ProgramPlayer(tour + program)
    recorder = Recorder()
    meter = FootSlipMeter()
    end = t0 + 20.0 + args.program_s + 2.0
    frame_every = 5  # ticks: 25 frames per second of simulated time
    video = (
        VideoWriter(ws.sim.model, args.out / "walk.mp4", fps=1.0 / (frame_every * ws.control_dt))
        if args.video
        else None
    )
    wall = time.perf_counter()
    print(f"{'t [s]':>7}  {'event':<14} {'request':>26} {'accepted':>26} {'clamped':>8}")
    tick = 0
    try:
        while ws.walker.t < end - 1e-9:
            for ev in player(ws.walker):
                recorder.log.labels.append((ev.t, ev.label))
                if ev.label not in ("random", "every tick", "timing"):
                    accepted = ws.walker.body_path.target_twist_b
                    req = np.array(ev.velocity)
                    clamped = (
                        bool(np.any(np.abs(accepted - req) > 1e-9)) if ev.params is None else False
                    )
                    what = "params" if ev.params is not None else np.array2string(req, precision=3)
                    shown = np.array2string(accepted, precision=3)
                    print(f"{ev.t:7.2f}  {ev.label:<14} {what:>26} {shown:>26} {clamped!s:>8}")
            out = ws.tick(meter)
            recorder(ws, out)
            if video is not None and tick % frame_every == 0:
                video.add(ws.sim.data)
            tick += 1
    finally:
        if video is not None:
            video.close()
    wall = time.perf_counter() - wall
    log = recorder.log
    arrays = log.arrays()
    upright = arrays["upright"]
    prog_t0 = t0 + 20.0
    third = args.program_s / 3
    plot_footfalls(
        log,
        [
            (t0 + 1.5, t0 + 4.5, "crawl, straight (β = 0.75, cycle 1.2 s)"),
            (prog_t0 + third + 4.0, prog_t0 + third + 6.0, "trot after the crawl -> trot switch"),
        ],
        args.out / "footfalls.png",
    )
    plot_body_path(log, args.out / "body_path.png")
    plot_velocity_tracking(log, args.out / "velocity.png")
    summary = {
        "simulated_s": float(arrays["t"][-1] - t0),
        "wall_s": wall,
        "events": len(player.played),
        "program_transitions": len(program),
        "stitches": ws.last.counters.stitches,
        "fell": bool(upright.min() < 0.5),
        "min_upright": float(upright.min()),
        "foot_slip_mm_per_stance": meter.mean_slip_mm(),
        "stances": len(meter.stances),
        "counters": ws.last.counters._asdict(),
    }
    summary["motions"] = motion_demo(args.out, args.video)
    write_json_atomic(args.out / "summary.json", summary)
    print(json.dumps(summary, indent=2))
    names = "walk.mp4, motions.mp4, footfalls.png, body_path.png, velocity.png, summary.json"
    print(f"outputs in {args.out}/: {names}")


def motion_demo(out: Path, video: bool) -> dict[str, object]:
    """The motion state machine: a push knocks the walking robot over, it gets up and walks on;
    then a head kick and a dive kick of a ball. Writes ``motions.mp4``; returns what happened."""
    from quadgait_env.envs.robot import SimOptions
    from quadgait_env.envs.runner import MotionSim, WalkerSimOptions
    from quadgait_env.gait.motion import MotionState
    from quadgait_env.gait.motion_library import BALL_SPOTS
    from quadgait_env.robots.mjcf import MjcfOptions
    from quadgait_env.viz.video import VideoWriter

    ms = MotionSim(options=WalkerSimOptions(sim=SimOptions(mjcf=MjcfOptions(ball=True))))
    frame_every = 5
    writer = (
        VideoWriter(ms.sim.model, out / "motions.mp4", fps=1.0 / (frame_every * ms.control_dt))
        if video
        else None
    )
    ticks = 0

    def frame(_: object = None) -> None:
        nonlocal ticks
        if writer is not None and ticks % frame_every == 0:
            writer.add(ms.sim.data)
        ticks += 1

    def place_ball(kick: MotionState) -> None:
        yaw = ms.sim.torso_yaw()
        c, s = math.cos(yaw), math.sin(yaw)
        bx, by = BALL_SPOTS[kick]
        ms.sim.place_ball(
            ms.sim.torso_position()[:2] + np.array([c * bx - s * by, s * bx + c * by])
        )

    try:
        ms.sim.place_ball((3.0, 3.0))  # out of the way
        ms.engine.request("walk", (0.05, 0.0, 0.0))
        ms.run(2.5, frame)
        ms.push((0.0, 40.0), 0.1, frame)  # knocked over sideways
        ms.run(6.0, frame)
        recovered = ms.last.state.value
        ms.engine.request("stand")
        ms.run(3.0, frame)
        kicks = {}
        for kick in (MotionState.HEAD_KICK_LEFT, MotionState.DIVE_KICK):
            place_ball(kick)
            start = ms.sim.ball_position()[:2]
            ms.engine.request(kick)
            ms.run(3.0, frame)
            kicks[kick.value] = float(np.linalg.norm(ms.sim.ball_position()[:2] - start))
    finally:
        if writer is not None:
            writer.close()
    c = ms.last.counters
    return {
        "falls": c.falls,
        "recoveries": c.recoveries,
        "state_after_recovery": recovered,
        "ball_moved_m": kicks,
        "history": [(round(t, 3), state.value) for t, state in ms.engine.history],
    }


if __name__ == "__main__":
    main()
