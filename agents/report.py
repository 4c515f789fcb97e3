"""The evaluation report: ``report.json`` (fixed metric names), ``report.md`` and plots."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from agents.evaluation import METRICS, EpisodeLog
from quadgait_env.constants import LEGS
from quadgait_env.io import write_json_atomic, write_text_atomic
from quadgait_env.viz.plots import save_figure

__all__ = ["write_plots", "write_report"]


def _fmt(entry: dict[str, Any]) -> str:
    if entry["mean"] is None:
        return "n/a"
    mean, half = entry["mean"], entry["ci95"]
    if 0.0 < abs(mean) < 1e-3:
        return f"{mean:.1e} ± {half:.1e}"
    digits = 0 if abs(mean) >= 100 else 3 if abs(mean) < 1 else 2
    return f"{mean:.{digits}f} ± {half:.{digits}f}"


def write_report(out: Path, payload: dict[str, Any]) -> tuple[Path, Path]:
    """Writes ``report.json`` and ``report.md`` atomically; returns their paths."""
    out.mkdir(parents=True, exist_ok=True)
    json_path, md_path = out / "report.json", out / "report.md"
    write_json_atomic(json_path, payload, default=lambda v: None if v != v else v)
    names = list(payload["policies"])
    lines = [
        f"# Evaluation on {payload['env_id']}",
        "",
        f"{len(payload['seeds'])} seeds ({payload['seeds']}), {payload['episode_steps']} steps "
        f"per episode ({payload['episode_s']:.1f} s); mean ± 95 % interval over seeds.",
        "",
        "| metric | " + " | ".join(names) + " |",
        "|---|" + "---|" * len(names),
    ]
    for metric in METRICS:
        row = [_fmt(payload["policies"][n]["metrics"][metric]) for n in names]
        lines.append(f"| `{metric}` | " + " | ".join(row) + " |")
    lines += ["", "Plots: " + ", ".join(f"`{p}`" for p in payload.get("plots", [])), ""]
    if payload.get("videos"):
        lines += ["Videos: " + ", ".join(f"`{v}`" for v in payload["videos"]), ""]
    write_text_atomic(md_path, "\n".join(lines))
    return json_path, md_path


def write_plots(
    out: Path, logs: dict[str, EpisodeLog], curves: dict[str, list[tuple[float, float]]]
) -> list[str]:
    """Learning curves, footfalls, body paths with stitches, tracking traces, chosen gait
    parameters; returns the file names."""
    written = []
    if any(curves.values()):
        fig, ax = plt.subplots(figsize=(8, 4))
        for name, curve in curves.items():
            if curve:
                steps, score = zip(*curve, strict=True)
                ax.plot(steps, score, ".-" if len(curve) < 60 else "-", ms=3, label=name)
        ax.set_xlabel("environment steps")
        ax.set_ylabel("episode return (search: best so far)")
        ax.set_title("learning curves")
        ax.legend()
        fig.tight_layout()
        save_figure(fig, out / "learning_curves.png")
        written.append("learning_curves.png")

    fig, axes = plt.subplots(len(logs), 1, figsize=(9, 1.9 * len(logs)), squeeze=False)
    for ax, (name, log) in zip(axes[:, 0], logs.items(), strict=True):
        t = np.array(log.t)
        contacts = np.array(log.contacts)
        window = t <= min(t[-1], 4.0)
        for i, leg in enumerate(LEGS):
            base = (len(LEGS) - 1 - i) * 1.5
            ax.fill_between(
                t[window], base, base + 0.8 * (~contacts[window, i]), step="post", label=leg
            )
        ax.set_yticks([(len(LEGS) - 1 - i) * 1.5 + 0.4 for i in range(len(LEGS))], LEGS)
        ax.set_title(f"{name}: footfalls (raised = paw in the air)", fontsize=9)
    axes[-1, 0].set_xlabel("t [s]")
    fig.tight_layout()
    save_figure(fig, out / "footfalls.png")
    written.append("footfalls.png")

    fig, ax = plt.subplots(figsize=(7, 6))
    for name, log in logs.items():
        pos = np.array(log.position)
        line = ax.plot(pos[:, 0], pos[:, 1], lw=1.2, label=f"{name} (measured)")[0]
        if log.planned:
            planned = np.array(log.planned)
            ax.plot(planned[:, 0], planned[:, 1], lw=0.8, ls="--", color=line.get_color())
        if log.stitch_positions:
            st = np.array(log.stitch_positions)
            ax.plot(st[:, 0], st[:, 1], ".", ms=3, color=line.get_color())
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title("body paths (dashed: planned; dots: stitches)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    save_figure(fig, out / "body_paths.png")
    written.append("body_paths.png")

    # One row per policy (a shared panel of seven noisy traces is unreadable): the per-step
    # velocity that the RMSE scores, thin, and its mean over 0.5 s, bold.
    fig, axes = plt.subplots(
        len(logs), 3, figsize=(13, 1.7 * len(logs) + 0.6), sharex=True, squeeze=False
    )
    labels = ("vx [m/s]", "vy [m/s]", "ω [rad/s]")
    for row, (name, log) in zip(axes, logs.items(), strict=True):
        t = np.array(log.t)
        velocity, command = np.array(log.velocity), np.array(log.command)
        width = max(1, round(0.5 / max(float(np.median(np.diff(t))), 1e-9))) if len(t) > 1 else 1
        kernel = np.ones(min(width, len(t)))
        counts = np.convolve(np.ones(len(t)), kernel, mode="same")  # fewer samples at the ends
        for i, ax in enumerate(row):
            line = ax.plot(t, velocity[:, i], lw=0.5, alpha=0.45)[0]
            mean = np.convolve(velocity[:, i], kernel, mode="same") / counts
            ax.plot(t, mean, lw=1.4, color=line.get_color(), label="measured (0.5 s mean)")
            ax.plot(t, command[:, i], color="k", lw=1.0, label="command")
            ax.set_title(f"{name}: {labels[i]}", fontsize=8)
            ax.tick_params(labelsize=7)
    axes[0, 0].legend(fontsize=7, loc="upper right")
    for ax in axes[-1]:
        ax.set_xlabel("t [s]")
    fig.suptitle("tracking: measured trunk velocity (thin: per step, as scored) vs command")
    fig.tight_layout()
    save_figure(fig, out / "tracking.png")
    written.append("tracking.png")

    with_params = {n: log for n, log in logs.items() if log.gait_params}
    if with_params:
        fig, axes = plt.subplots(
            len(with_params), 1, figsize=(10, 2.4 * len(with_params)), squeeze=False
        )
        for ax, (name, log) in zip(axes[:, 0], with_params.items(), strict=True):
            params = np.array(log.gait_params)
            for j in range(params.shape[1]):
                label = log.gait_fields[j] if j < len(log.gait_fields) else f"param {j}"
                ax.plot(log.t, params[:, j], lw=1.0, label=label)
            ax.set_ylim(-1.05, 1.05)
            ax.set_title(f"{name}: gait parameters over time (normalised)", fontsize=9)
        axes[0, 0].legend(fontsize=7, ncol=3)
        axes[-1, 0].set_xlabel("t [s]")
        fig.tight_layout()
        save_figure(fig, out / "gait_params.png")
        written.append("gait_params.png")
    return written
