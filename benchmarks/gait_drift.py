"""Lateral drift and yaw of a gait walking straight: alone, and after taking over from another.

    python benchmarks/gait_drift.py [--library FILE] [--speed 0.08] [--fast-speed 0.2] [--reps 4]
        [--warm-up 5] [--seconds 2.5] [--smoke] [--out FILE]

Why a gait library's switch tracks y and ω over a cycle worse than the fixed trot
(`track_library.py`): the two gaits of a ``track_library`` result file (``--library``, default
`benchmarks/results/track_library_slow_eval12_150k.json`: ``fixed`` on the trot's walker,
``specialist`` on its own walker settings) walk ``--speed`` m/s straight ahead in `WalkerSim`
(the walker alone on the simulated robot, no env). After ``--warm-up`` seconds on the fixed gait
(plus 0.13 s per repetition, so that the change falls at another phase each time) the
specialist takes over (`Walker.set_params` with its settings); over the ``--seconds`` after
that instant: the rms of the trunk's lateral velocity (heading frame) and of its yaw rate,
each averaged over 0.5 s windows (about the cycle window of Track's tracking terms). Cases:
``fixed`` (no change), ``specialist`` (alone from the start), ``takes_over``, and the take-over
with one part of the specialist replaced by the fixed gait's: its neutral stance, its β and
cycle time, its trunk pose (height and pitch), or its walker settings. And as on Track's fast
commands, the request raised to ``--fast-speed`` at that instant: ``takes_over_to_fast`` (the
change with it), ``specialist_to_fast`` and ``fixed_to_fast`` (no change, either gait alone).
Each case also keeps each repetition's figures and the heading turned over the seconds
measured: how much the instant of the change within the cycle matters. Writes ``FILE`` (default
``runs/benchmarks/gait_drift.json``).
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from quadgait_env.envs.runner import WalkerSim, WalkerSimOptions
from quadgait_env.gait.params import GaitParams
from quadgait_env.gait.walker_types import WalkerConfig
from quadgait_env.io import write_json_atomic
from quadgait_env.presets import load_gait_presets

#: The library gaits' base preset (`track_library.FIXED_PRESET`).
BASE_PRESET = "trot"
#: The window over which velocities are averaged, s.
WINDOW_S = 0.5
#: The parts of the specialist the take-over cases replace by the fixed gait's.
PARTS = {
    "fixed_stance": (
        "neutral_front_x_m",
        "neutral_hind_x_m",
        "neutral_front_y_m",
        "neutral_hind_y_m",
    ),
    "fixed_beta_cycle": ("beta", "cycle_time_s"),
    "fixed_pose": ("body_height_m", "body_pitch_rad"),
}
DEFAULT_LIBRARY = (
    Path(__file__).resolve().parent / "results" / "track_library_slow_eval12_150k.json"
)


def _shown(path: Path) -> str:
    """``path`` relative to the repository when it lies in it (a result file is machine-free)."""
    root = DEFAULT_LIBRARY.parents[2]
    resolved = path.resolve()
    return str(resolved.relative_to(root)) if resolved.is_relative_to(root) else str(path)


def library_gaits(path: Path) -> dict[str, tuple[GaitParams, WalkerConfig]]:
    """The ``fixed`` and ``specialist`` gaits of a track_library result, each on its walker."""
    try:
        gaits = json.loads(path.read_text())["gaits"]
        fixed, specialist = dict(gaits["fixed"]), dict(gaits["specialist"])
    except (OSError, ValueError, KeyError, TypeError) as err:
        raise SystemExit(f"--library {path}: not a track_library result file ({err})") from err
    base = load_gait_presets("ers210")[BASE_PRESET]
    settings = specialist.pop("walker", {})
    specialist = {k: tuple(v) if isinstance(v, list) else v for k, v in specialist.items()}
    return {
        "fixed": (base.params.replace(**fixed), base.walker),
        "specialist": (base.params.replace(**specialist), base.walker.updated(settings)),
    }


def drift(
    start: tuple[GaitParams, WalkerConfig],
    then: tuple[GaitParams, WalkerConfig] | None,
    speed: float,
    change_s: float,
    seconds: float,
    dt: float,
    then_speed: float | None = None,
) -> tuple[float, float, float]:
    """The windowed lateral velocity and yaw rate rms over ``seconds`` after ``change_s``, and
    the heading turned over them (rad), on ``start``'s gait, ``then``'s from ``change_s`` (None:
    no change), the request raised to ``then_speed`` then (None: kept)."""
    sim = WalkerSim(start[0], WalkerSimOptions(walker=start[1]))
    sim.walker.request(velocity=(speed, 0.0, 0.0))
    ticks, changed = round((change_s + seconds) / dt), round(change_s / dt)
    positions, yaws = np.zeros((ticks, 2)), np.zeros(ticks)
    for k in range(ticks):
        if then is not None and k == changed:
            sim.walker.set_params(*then)
        if then_speed is not None and k == changed:
            sim.walker.request(velocity=(then_speed, 0.0, 0.0))
        sim.tick()
        positions[k], yaws[k] = sim.sim.torso_position()[:2], sim.sim.torso_yaw()
    yaws = np.unwrap(yaws)
    w = round(WINDOW_S / dt)
    lateral, turning = [], []
    for i in range(changed, ticks - w):
        dx, dy = (positions[i + w] - positions[i]).tolist()
        heading = float(yaws[i])
        lateral.append((-math.sin(heading) * dx + math.cos(heading) * dy) / WINDOW_S)
        turning.append(float(yaws[i + w] - yaws[i]) / WINDOW_S)
    lateral_rms = float(np.sqrt(np.mean(np.square(lateral))))
    return lateral_rms, float(np.sqrt(np.mean(np.square(turning)))), float(yaws[-1] - yaws[changed])


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--library", type=Path, default=DEFAULT_LIBRARY)
    parser.add_argument("--speed", type=float, default=0.08, help="forward, m/s")
    parser.add_argument("--fast-speed", type=float, default=0.2, help="the fast request, m/s")
    parser.add_argument("--reps", type=int, default=4)
    parser.add_argument("--warm-up", type=float, default=5.0, help="s on the fixed gait")
    parser.add_argument("--seconds", type=float, default=2.5, help="measured after the change")
    parser.add_argument("--smoke", action="store_true", help="seconds: one short repetition")
    parser.add_argument("--out", type=Path, default=Path("runs/benchmarks/gait_drift.json"))
    args = parser.parse_args()
    if args.smoke:
        args.reps, args.warm_up, args.seconds = 1, 0.3, 0.8
    if args.reps < 1 or args.warm_up < 0.0 or args.seconds <= WINDOW_S:
        parser.error(f"--reps must be >= 1, --warm-up >= 0, --seconds > {WINDOW_S}")
    for name, value in (("--speed", args.speed), ("--fast-speed", args.fast_speed)):
        if not 0.0 < value <= 0.35:
            parser.error(f"{name} must be in (0, 0.35] m/s, got {value}")
    gaits = library_gaits(args.library)
    fixed, (specialist, settings) = gaits["fixed"], gaits["specialist"]
    fast = args.fast_speed
    cases: dict[str, tuple[tuple[GaitParams, WalkerConfig], Any, float | None]] = {
        "fixed": (fixed, None, None),
        "specialist": ((specialist, settings), None, None),
        "takes_over": (fixed, (specialist, settings), None),
        **{
            name: (
                fixed,
                (specialist.replace(**{f: getattr(fixed[0], f) for f in part}), settings),
                None,
            )
            for name, part in PARTS.items()
        },
        "fixed_settings": (fixed, (specialist, fixed[1]), None),
        "takes_over_to_fast": (fixed, (specialist, settings), fast),
        "specialist_to_fast": ((specialist, settings), None, fast),
        "fixed_to_fast": (fixed, None, fast),
    }
    dt = WalkerSimOptions().control_dt_s
    results: dict[str, Any] = {
        "library": _shown(args.library),
        "speed_mps": args.speed,
        "fast_speed_mps": fast,
        "window_s": WINDOW_S,
        "reps": args.reps,
        "cases": {},
    }
    for name, (start, then, then_speed) in cases.items():
        runs = [
            drift(start, then, args.speed, args.warm_up + 0.13 * rep, args.seconds, dt, then_speed)
            for rep in range(args.reps)
        ]
        lateral, turning, _ = np.mean(runs, axis=0).tolist()
        turned = [abs(run[2]) for run in runs]
        results["cases"][name] = {
            "lateral_mps_rms": lateral,
            "yaw_rate_rms": turning,
            "yaw_rate_rms_reps": [run[1] for run in runs],
            "heading_turned_rad_reps": [run[2] for run in runs],
        }
        print(f"{name:<19} lateral {lateral:.4f} m/s  yaw rate {turning:.3f} rad/s "
              f"(repetitions {min(r[1] for r in runs):.3f}-{max(r[1] for r in runs):.3f}), "
              f"heading turned up to {max(turned):.3f} rad", flush=True)  # fmt: skip
    write_json_atomic(args.out, results)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
