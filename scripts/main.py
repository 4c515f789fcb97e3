"""The main job on its defaults (``make run``): walker demo, parameter search, PPO, evaluation.

    python scripts/main.py --out runs/main

1. the walk-engine demo (video, footfall diagram, body path, velocities) in ``<out>/demo``;
2. a CMA-ES search of the walker's gait parameters on QuadGait-Speed-v0 (``<out>/cmaes``), each
   trial's episodes played side by side, a process per core;
3. a short PPO run on the same parameters (``<out>/ppo``) and, as long, the end-to-end baseline:
   PPO on raw joint targets (``<out>/ppo_joints``), their two envs in two processes;
4. ``scripts/evaluate.py`` of the three against the hand-tuned walker (``<out>/report``), in a
   process per core.

A rerun continues: the search's study and the PPO runs resume where they stopped.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time
from pathlib import Path

SCRIPTS = Path(__file__).resolve().parent


def _run(*args: str) -> None:
    started = time.perf_counter()
    print(f"\n$ {' '.join(args)}", flush=True)
    subprocess.run([sys.executable, *args], check=True)
    print(f"  ({time.perf_counter() - started:.0f} s)", flush=True)


def main() -> int:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--out", type=Path, default=Path("runs/main"))
    parser.add_argument(
        "--n-trials", type=int, default=None, help="CMA-ES trials (default: configs/search.yml)"
    )
    parser.add_argument(
        "--ppo-steps", type=int, default=20_000, help="environment steps of each PPO run"
    )
    parser.add_argument("--seeds", type=int, default=5, help="evaluation seeds")
    args = parser.parse_args()
    started = time.perf_counter()
    out = args.out
    try:
        _run(str(SCRIPTS / "demo.py"), "--out", str(out / "demo"))
        trials = [] if args.n_trials is None else ["--n-trials", str(args.n_trials)]
        cores = min(os.cpu_count() or 1, 8)
        search = ["--method", "cmaes", *trials, "--processes", str(cores)]  # episodes side by side
        _run(str(SCRIPTS / "train.py"), *search, "--out", str(out / "cmaes"))
        for name, variant in (("ppo", []), ("ppo_joints", ["--variant", "joints"])):
            ppo = ["--method", "ppo", *variant, "--total-timesteps", str(args.ppo_steps)]
            # The config's two envs stepped in two processes: the same model, sooner.
            ppo += ["--processes", str(min(cores, 2))]
            if (out / name / "checkpoint.zip").exists():
                ppo.append("--resume")
            _run(str(SCRIPTS / "train.py"), *ppo, "--out", str(out / name))
        runs = [str(out / "cmaes"), str(out / "ppo"), str(out / "ppo_joints")]
        _run(
            str(SCRIPTS / "evaluate.py"),
            "--runs",
            *runs,
            "--seeds",
            str(args.seeds),
            "--processes",
            str(cores),  # the policies evaluated side by side
            "--out",
            str(out / "report"),
        )
    except subprocess.CalledProcessError as exc:
        print(f"error: step failed with exit code {exc.returncode}", file=sys.stderr)
        return exc.returncode
    report = out / "report" / "report.md"
    print(f"\nmain job done in {time.perf_counter() - started:.0f} s; report: {report}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
