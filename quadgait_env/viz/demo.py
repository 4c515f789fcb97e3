"""The walk-engine demo: the walker and the motion state machine driving the simulated robot.

`walk_demo` walks forward, sideways, turns in place, walks an arc, stops, then runs a program of
random transitions (velocity requests at random ticks, one second of requests at every tick, β
and cycle-time changes, a crawl -> trot -> crawl switch), and records an mp4, the footfall
diagram from the measured paw switches, the body path with its stitch points and planned vs
measured velocity. `motion_demo` knocks the walking robot over with a push, lets it get up and
walk on, then plays a head kick and a dive kick of a ball. ``scripts/demo.py`` runs both.

MuJoCo's renderer needs a GL backend chosen before MuJoCo loads: call
`quadgait_env.viz.video.ensure_gl_backend` first (the script does).
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

import numpy as np

from quadgait_env.envs.metrics import FootSlipMeter
from quadgait_env.envs.robot import SimOptions
from quadgait_env.envs.runner import MotionSim, WalkerSim, WalkerSimOptions
from quadgait_env.frames import to_world
from quadgait_env.gait.motion import BALL_SPOTS, MotionState
from quadgait_env.gait.program import ProgramPlayer, walker_program
from quadgait_env.presets import load_gait_presets
from quadgait_env.robots.mjcf import MjcfOptions
from quadgait_env.viz.plots import plot_body_path, plot_footfalls, plot_velocity_tracking
from quadgait_env.viz.recording import Recorder
from quadgait_env.viz.video import VideoWriter

__all__ = ["motion_demo", "walk_demo"]


def walk_demo(
    out: Path, seed: int = 0, program_s: float = 60.0, video: bool = True, robot: str = "ers210"
) -> dict[str, Any]:
    """The walker's tour and random transition program in MuJoCo on ``robot`` (its ``crawl``
    preset); writes ``walk.mp4`` (with ``video``), ``footfalls.png``, ``body_path.png`` and
    ``velocity.png`` into ``out`` and returns the summary (falls, slip, counters)."""
    out.mkdir(parents=True, exist_ok=True)
    crawl = load_gait_presets(robot)["crawl"]
    ws = WalkerSim(crawl.params, WalkerSimOptions(walker=crawl.walker), robot=robot)
    base = ws.walker.params
    t0 = ws.walker.t
    tour, program = walker_program(ws.walker, np.random.default_rng(seed), program_s)
    player = ProgramPlayer(tour + program)
    recorder = Recorder()
    meter = FootSlipMeter()
    end = t0 + 20.0 + program_s + 2.0
    frame_every = 5  # ticks: 25 frames per second of simulated time
    writer = (
        VideoWriter(ws.sim.model, out / "walk.mp4", fps=1.0 / (frame_every * ws.control_dt))
        if video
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
                    accepted = ws.walker.target_twist()
                    req = np.array(ev.velocity)
                    clamped = (
                        bool(np.any(np.abs(accepted - req) > 1e-9)) if ev.params is None else False
                    )
                    what = "params" if ev.params is not None else np.array2string(req, precision=3)
                    shown = np.array2string(accepted, precision=3)
                    print(f"{ev.t:7.2f}  {ev.label:<14} {what:>26} {shown:>26} {clamped!s:>8}")
            recorder(ws, ws.tick(meter))
            if writer is not None and tick % frame_every == 0:
                writer.add(ws.sim.data)
            tick += 1
    finally:
        if writer is not None:
            writer.close()
    wall = time.perf_counter() - wall
    log = recorder.log
    arrays = log.arrays()
    upright = arrays["upright"]
    prog_t0 = t0 + 20.0
    third = program_s / 3
    plot_footfalls(
        log,
        [
            (
                t0 + 1.5,
                t0 + 4.5,
                f"crawl, straight (β = {base.beta:g}, cycle {base.cycle_time_s:g} s)",
            ),
            (prog_t0 + third + 4.0, prog_t0 + third + 6.0, "trot after the crawl -> trot switch"),
        ],
        out / "footfalls.png",
    )
    plot_body_path(log, out / "body_path.png")
    plot_velocity_tracking(log, out / "velocity.png")
    summary = {
        "robot": robot,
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
    return summary


def motion_demo(out: Path, video: bool = True) -> dict[str, Any]:
    """The motion state machine: a push knocks the walking robot over, it gets up and walks on;
    then a head kick and a dive kick of a ball. Writes ``motions.mp4``; returns what happened."""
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
        spot_w = to_world(BALL_SPOTS[kick], ms.sim.torso_yaw())
        ms.sim.place_ball(ms.sim.torso_position()[:2] + spot_w)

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
