"""Test-session set-up: a headless OpenGL backend before any test module imports MuJoCo."""

from __future__ import annotations

from pathlib import Path

import pytest

from quadgait_env.gl import select_gl_backend

select_gl_backend()


@pytest.fixture(autouse=True)
def _sb3_logs_in_tmp_path(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """SB3 models built by a test itself (or by rl-zoo3 in its subprocesses) log to a folder of
    the test's own: SB3's default is a new ``SB3-<date>`` folder in the system's temp directory."""
    monkeypatch.setenv("SB3_LOGDIR", str(tmp_path / "sb3_logs"))
