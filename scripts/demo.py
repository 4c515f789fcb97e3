"""Demo of the walk engine's planning: a body path stitched through a program of requests.

Prints the stitches as a table and saves a plot of the path with its stitch points and of the
planned velocity (continuous at every stitch).

    python scripts/demo.py --out runs/demo
"""

from __future__ import annotations

import argparse
import os
import tempfile
from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from quadgait_env.gait import BodyPath, BodyPathLimits, PathOrder

TICK_S = 0.008


@dataclass(frozen=True)
class Args:
    out: Path
    order: PathOrder


def _parse() -> Args:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--out", type=Path, default=Path("runs/demo"), help="output directory")
    parser.add_argument(
        "--order", choices=[o.value for o in PathOrder], default="cubic", help="body path order"
    )
    ns = parser.parse_args()
    return Args(out=ns.out, order=PathOrder(ns.order))


#: (time s, vx m/s, vy m/s, ω rad/s): forward, arc, sideways, turn in place, a burst of requests
#: at every tick, stop.
PROGRAM = [
    (0.00, 0.10, 0.00, 0.0),
    (1.50, 0.08, 0.00, 0.6),
    (3.10, 0.00, 0.06, 0.0),
    (4.30, 0.00, 0.00, 1.2),
    (5.70, 0.12, -0.03, -0.4),
    *[(6.50 + i * TICK_S, 0.12 - 0.002 * i, 0.0, 0.02 * i) for i in range(25)],
    (8.00, 0.0, 0.0, 0.0),
]


def _save_atomic(fig: plt.Figure, path: Path) -> None:
    fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=path.suffix)
    os.close(fd)
    fig.savefig(tmp, dpi=110)
    os.replace(tmp, path)


def main() -> None:
    args = _parse()
    args.out.mkdir(parents=True, exist_ok=True)
    path = BodyPath(BodyPathLimits(order=args.order))
    times = np.arange(0.0, 9.5, TICK_S)
    pending = list(PROGRAM)
    poses, vels, stitches = [], [], []
    max_jump = 0.0
    print(
        f"{'t [s]':>7} {'vx':>7} {'vy':>7} {'omega':>7} {'ramp [s]':>9} {'clamped':>8}"
        f" {'|dv| at stitch':>15}"
    )
    for t in times:
        while pending and pending[0][0] <= t + 1e-12:
            _, vx, vy, w = pending.pop(0)
            before = path.evaluate(t, 1)
            report = path.request_velocity(t, (vx, vy, w))
            jump = float(np.max(np.abs(path.evaluate(t, 1) - before)))
            max_jump = max(max_jump, jump)
            stitches.append(path.evaluate(t))
            print(
                f"{t:7.3f} {vx:7.3f} {vy:7.3f} {w:7.3f} {report.duration_s:9.3f}"
                f" {report.clamped!s:>8} {jump:15.2e}"
            )
        poses.append(path.evaluate(t))
        vels.append(path.state(t).velocity_b)
    poses_a, vels_a, st = np.array(poses), np.array(vels), np.array(stitches)
    print(f"{path.stitch_count} stitches, largest velocity jump at a stitch {max_jump:.2e}")

    fig, (ax0, ax1) = plt.subplots(1, 2, figsize=(11, 4.5))
    ax0.plot(poses_a[:, 0], poses_a[:, 1], lw=1.5, label="body path B(t)")
    ax0.plot(st[:, 0], st[:, 1], "o", ms=4, color="tab:red", label="stitch points")
    ax0.set_aspect("equal")
    ax0.set_xlabel("x [m]")
    ax0.set_ylabel("y [m]")
    ax0.set_title(f"stitched body path ({args.order.value})")
    ax0.legend()
    for i, name in enumerate(("vx [m/s]", "vy [m/s]", "ω [rad/s]")):
        ax1.plot(times, vels_a[:, i], label=name)
    ax1.set_xlabel("t [s]")
    ax1.set_title("planned body-frame velocity")
    ax1.legend()
    fig.tight_layout()
    out = args.out / "body_path.png"
    _save_atomic(fig, out)
    print(f"plot written to {out}")


if __name__ == "__main__":
    main()
