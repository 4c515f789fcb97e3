"""Plots of a walk: footfall timing (the seed's Fig. 1), body path with stitches, velocity."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from quadgait_env.constants import LEGS
from quadgait_env.io import atomic_path
from quadgait_env.viz.recording import WalkLog

__all__ = ["plot_body_path", "plot_footfalls", "plot_velocity_tracking", "save_figure"]


def save_figure(fig: Figure, path: Path, dpi: int = 110) -> Path:
    """Writes ``fig`` atomically (temporary file, then rename) and closes it."""
    path = Path(path)
    try:
        with atomic_path(path) as tmp:
            fig.savefig(tmp, dpi=dpi)
    finally:
        plt.close(fig)
    return path


def plot_footfalls(log: WalkLog, windows: list[tuple[float, float, str]], path: Path) -> Path:
    """Footfall timing diagrams from the *measured* paw switches, one panel per window.

    Like the seed's Fig. 1, each leg's trace is zero while its paw is on the ground and raised
    while it is in the air.
    """
    t = np.asarray(log.t)
    contacts = np.asarray(log.contacts)
    fig, axes = plt.subplots(len(windows), 1, figsize=(9, 2.3 * len(windows)), squeeze=False)
    for ax, (t0, t1, title) in zip(axes[:, 0], windows, strict=True):
        sel = (t >= t0) & (t <= t1)
        for i, leg in enumerate(LEGS):
            air = (~contacts[sel, i]).astype(float)
            base = (len(LEGS) - 1 - i) * 1.5
            ax.fill_between(t[sel], base, base + 0.8 * air, step="post", alpha=0.8, label=leg)
            ax.plot(t[sel], base + 0.8 * air, drawstyle="steps-post", color="k", lw=0.6)
        ax.set_yticks([(len(LEGS) - 1 - i) * 1.5 + 0.4 for i in range(len(LEGS))], LEGS)
        ax.set_xlim(t0, t1)
        ax.set_title(title)
        ax.set_xlabel("t [s]  (raised: paw in the air, measured by the paw switch)")
    fig.tight_layout()
    return save_figure(fig, path)


def plot_body_path(log: WalkLog, path: Path) -> Path:
    """Planned body path with its stitch points, and the measured trunk path."""
    t = np.asarray(log.t)
    planned = np.asarray(log.planned_pose)
    measured = np.asarray(log.measured_pose)
    fig, ax = plt.subplots(figsize=(7.5, 6.5))
    ax.plot(planned[:, 0], planned[:, 1], lw=1.4, label="planned body path B(t)")
    ax.plot(measured[:, 0], measured[:, 1], lw=1.0, alpha=0.8, label="measured trunk")
    if log.stitch_t:
        idx = np.clip(np.searchsorted(t, log.stitch_t), 0, len(t) - 1)
        ax.plot(
            planned[idx, 0],
            planned[idx, 1],
            ".",
            ms=4,
            color="tab:red",
            label=f"stitches ({len(idx)})",
        )
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.legend(loc="best")
    ax.set_title("body path (odometry frame)")
    fig.tight_layout()
    return save_figure(fig, path)


def plot_velocity_tracking(log: WalkLog, path: Path, smooth_s: float = 0.25) -> Path:
    """Planned vs measured trunk velocity (body frame); the measurement is averaged over
    ``smooth_s`` to show the walk's mean speed through the per-step oscillation."""
    t = np.asarray(log.t)
    planned = np.asarray(log.planned_velocity_b)
    measured = np.asarray(log.measured_velocity_b)
    n = max(1, round(float(smooth_s / max(np.median(np.diff(t)), 1e-9))))
    kernel = np.ones(n) / n
    smooth = np.stack([np.convolve(measured[:, i], kernel, mode="same") for i in range(3)], axis=1)
    fig, axes = plt.subplots(3, 1, figsize=(10, 7), sharex=True)
    for i, (ax, name) in enumerate(zip(axes, ("vx [m/s]", "vy [m/s]", "ω [rad/s]"), strict=True)):
        ax.plot(t, measured[:, i], color="0.8", lw=0.5, label="measured")
        ax.plot(t, smooth[:, i], color="tab:orange", lw=1.0, label=f"measured, {smooth_s:g} s mean")
        ax.plot(t, planned[:, i], color="tab:blue", lw=1.2, label="planned")
        ax.set_ylabel(name)
    for t_label, text in log.labels:
        if text not in ("random", "every tick", "timing"):
            for ax in axes:
                ax.axvline(t_label, color="k", lw=0.5, ls=":")
            axes[0].text(t_label, axes[0].get_ylim()[1], text, fontsize=7, rotation=90, va="top")
    axes[0].legend(loc="upper right", fontsize=8)
    axes[-1].set_xlabel("t [s]")
    fig.tight_layout()
    return save_figure(fig, path)
