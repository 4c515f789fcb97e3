"""The walk engine driving the simulated ERS-210-like robot (or ``--robot go1``), headless.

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
from pathlib import Path

from agents.parallel import spawn_pool
from quadgait_env.io import write_json_atomic
from quadgait_env.viz.video import ensure_gl_backend


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--out", type=Path, default=Path("runs/demo"), help="output directory")
    parser.add_argument("--seed", type=int, default=0, help="seed of the random transition program")
    parser.add_argument(
        "--program-s", type=float, default=60.0, help="length of the random program, s"
    )
    parser.add_argument("--no-video", action="store_true", help="skip the mp4")
    parser.add_argument(
        "--robot", default="ers210", help="robot name (ers210, go1; motions: ers210 only)"
    )
    ns = parser.parse_args()
    if not ns.program_s > 0:
        parser.error(f"--program-s must be > 0, got {ns.program_s}")
    video = not ns.no_video
    if video:
        print(f"rendering with MUJOCO_GL={ensure_gl_backend()}")
    # MuJoCo is imported only now, once the GL backend is chosen.
    from quadgait_env.viz.demo import motion_demo, walk_demo

    ns.out.mkdir(parents=True, exist_ok=True)
    # The motion demo plays in a second process beside the walk demo (each renders its video):
    # nothing of one depends on the other.
    with spawn_pool(1) as pool:
        # The keyframe motions (kicks, get-ups) are the ERS-210's.
        motions = pool.submit(motion_demo, ns.out, video) if ns.robot == "ers210" else None
        summary = walk_demo(ns.out, ns.seed, ns.program_s, video, ns.robot)
        if motions is not None:
            summary["motions"] = motions.result()
    write_json_atomic(ns.out / "summary.json", summary)
    print(json.dumps(summary, indent=2))
    motions = "motions.mp4, " if ns.robot == "ers210" else ""
    names = f"walk.mp4, {motions}footfalls.png, body_path.png, velocity.png, summary.json"
    print(f"outputs in {ns.out}/: {names}")


if __name__ == "__main__":
    main()
