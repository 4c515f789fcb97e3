"""The demo script end to end, on a short program (the full one runs in `make run`)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_demo_writes_plots_and_summary(tmp_path: Path) -> None:
    out = tmp_path / "demo"
    proc = subprocess.run(
        [
            sys.executable,
            str(ROOT / "scripts" / "demo.py"),
            "--out",
            str(out),
            "--program-s",
            "6",
            "--no-video",
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    for name in ("footfalls.png", "body_path.png", "velocity.png", "summary.json"):
        assert (out / name).stat().st_size > 1000 or name == "summary.json"
    summary = json.loads((out / "summary.json").read_text())
    assert summary["fell"] is False
    assert summary["stitches"] >= 5
    assert summary["foot_slip_mm_per_stance"] < 3.0


def test_demo_rejects_a_bad_argument() -> None:
    proc = subprocess.run(
        [sys.executable, str(ROOT / "scripts" / "demo.py"), "--program-s", "-1"],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 2
    assert "--program-s must be > 0" in proc.stderr
