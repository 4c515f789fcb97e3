"""Where a gait library's switch tracks worse than its fixed gait: by command and after a change.

    python benchmarks/switch_tracking.py [--library FILE] [--seeds 20] [--seed-base 100]
        [--smoke] [--out FILE]

The two gaits of a ``track_library`` result file (``--library``, default
`benchmarks/results/track_library_slow_eval12_150k.json`: ``fixed`` on the trot's walker,
``specialist`` on its own walker settings, the file's ``slow_down_before_change``) on the
widened Track's held-out programs (seeds ``--seed-base`` on), through the library action, as
three policies: ``switch`` (the file's ``command_switch``: the specialist while the command asks
more than the fastest straight command), ``specialist`` and ``fixed`` (one gait throughout). For
each: the return per episode, the falls, and the rms of Track's windowed twist error (vx, vy in
m/s, ω in rad/s: the mean error over the tracking window, what `contextual_gait.evaluate`'s
``tracking_rmse_*_window`` figures are made of) over all steps, by command kind, and, for the
switch, by command kind within a second of a gait change and otherwise. Writes ``FILE`` (default
``runs/benchmarks/switch_tracking.json``).
"""

from __future__ import annotations

import argparse
import collections
import json
import math
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
from gait_drift import _shown
from track_library import LIBRARY, library_kwargs

from quadgait_env.io import write_json_atomic

ENV_ID = "QuadGait-Track-v0"
DEFAULT_LIBRARY = (
    Path(__file__).resolve().parent / "results" / "track_library_slow_eval12_150k.json"
)
#: How long after a gait change a step counts as "just after" it, s.
AFTER_CHANGE_S = 1.0


def _policy(name: str, fastest_straight: float) -> Any:
    """The gait (a `LIBRARY` name) a policy walks for a commanded forward speed."""
    if name == "switch":
        return lambda vx: "specialist" if vx > fastest_straight else "fixed"
    return lambda vx: name


def play(
    kwargs: dict[str, Any], policy: str, seeds: list[int], steps: int | None
) -> dict[str, Any]:
    """``policy`` on the programs of ``seeds``: returns, falls, windowed error rms by part."""
    env = gym.make(ENV_ID, **kwargs, **({"max_episode_steps": steps} if steps else {}))
    unwrapped: Any = env.unwrapped
    command = unwrapped.observation_structure["command"][0]
    fastest = float(unwrapped.config.command_ranges.vx_mps)
    choose = _policy(policy, fastest)
    dt = unwrapped.config.agent_step_ticks * unwrapped.config.control_dt_s
    bins = {name: np.array([-0.5 if name == LIBRARY[0] else 0.5], np.float32) for name in LIBRARY}
    sums: dict[str, np.ndarray] = collections.defaultdict(lambda: np.zeros(4))
    returns, falls = [], 0
    for seed in seeds:
        obs, _ = env.reset(seed=seed)
        gait, since, total = None, math.inf, 0.0
        while True:
            chosen = choose(float(obs[command]))
            if gait is not None and chosen != gait:
                since = 0.0
            gait = chosen
            obs, reward, terminated, truncated, info = env.step(bins[chosen])
            total, since = total + float(reward), since + dt
            ex, ey, ew = info["window_error"]
            kind = info["command_kind"]
            parts = ["all", kind]
            if policy == "switch":
                near = since <= AFTER_CHANGE_S
                where = f"within {AFTER_CHANGE_S:g} s of a change" if near else "otherwise"
                parts.append(f"{kind}, {where}")
            for part in parts:
                sums[part] += (1.0, ex * ex, ey * ey, ew * ew)
            if terminated or truncated:
                falls += int(terminated)
                break
        returns.append(total)
    env.close()
    rms = {
        part: {
            "steps": int(n),
            "vx": math.sqrt(x / n),
            "vy": math.sqrt(y / n),
            "omega": math.sqrt(w / n),
        }
        for part, (n, x, y, w) in sorted(sums.items())
    }
    return {"return_mean": float(np.mean(returns)), "returns": returns, "falls": falls, "rms": rms}


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--library", type=Path, default=DEFAULT_LIBRARY)
    parser.add_argument("--seeds", type=int, default=20, help="held-out programs")
    parser.add_argument("--seed-base", type=int, default=100)
    parser.add_argument("--smoke", action="store_true", help="seconds: one short program")
    parser.add_argument("--out", type=Path, default=Path("runs/benchmarks/switch_tracking.json"))
    args = parser.parse_args()
    if args.seeds < 1 or args.seed_base < 0:
        parser.error(f"--seeds must be >= 1 and --seed-base >= 0, got {args.seeds}, "
                     f"{args.seed_base}")  # fmt: skip
    try:
        source = json.loads(args.library.read_text())
        gaits = {name: dict(source["gaits"][name]) for name in LIBRARY}
        ranges, slow_down = source["command_ranges"], bool(source["slow_down_before_change"])
    except (OSError, ValueError, KeyError, TypeError) as err:
        parser.error(f"--library {args.library}: not a track_library result file ({err})")
    kwargs = library_kwargs(gaits, ranges, ["command"], slow_down)
    seeds = list(range(args.seed_base, args.seed_base + (1 if args.smoke else args.seeds)))
    steps = 60 if args.smoke else None
    results: dict[str, Any] = {
        "library": _shown(args.library),
        "command_ranges": ranges,
        "slow_down_before_change": slow_down,
        "seeds": seeds,
        "after_change_s": AFTER_CHANGE_S,
        "policies": {},
    }
    for policy in ("switch", "specialist", "fixed"):
        entry = play(kwargs, policy, seeds, steps)
        results["policies"][policy] = entry
        print(f"{policy:<10} return {entry['return_mean']:.1f}, falls {entry['falls']}", flush=True)
        for part, e in entry["rms"].items():
            print(f"    {part:<28} {e['steps']:>6} steps  vx {e['vx']:.4f}  vy {e['vy']:.4f}  "
                  f"ω {e['omega']:.3f}")  # fmt: skip
    write_json_atomic(args.out, results)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
