"""Videos: `VideoWriter`'s file and options, and evaluate.py's video of the evaluated episode."""

from __future__ import annotations

import json
from pathlib import Path

import gymnasium as gym
import imageio.v2 as imageio
import pytest

import quadgait_env  # noqa: F401  (registers the ids)
from agents.compare import EvaluationRequest, evaluate
from quadgait_env.errors import QuadGaitError
from quadgait_env.viz.video import VideoWriter, ensure_gl_backend


@pytest.fixture(scope="module", autouse=True)
def gl_backend() -> None:
    ensure_gl_backend()


def test_video_writer_writes_every_frame_and_leaves_the_model_as_it_was(tmp_path: Path) -> None:
    env = gym.make("QuadGait-Speed-v0")
    u = env.unwrapped
    env.reset(seed=0)
    model = u.sim.model  # type: ignore[attr-defined]
    before = model.vis.quality.offsamples
    path = tmp_path / "walk.mp4"
    with VideoWriter(model, path, fps=31.25, size=(160, 120)) as video:
        assert model.vis.quality.offsamples == before
        first = video.add(u.sim.data)  # type: ignore[attr-defined]
        for _ in range(9):
            env.step(env.action_space.sample())
            video.add(u.sim.data)  # type: ignore[attr-defined]
    env.close()
    assert first.shape == (120, 160, 3) and first.std() > 1.0  # a scene, not a blank frame
    assert not list(tmp_path.glob(".*part*"))  # the temporary file was moved into place
    reader = imageio.get_reader(path)
    assert reader.count_frames() == 10
    reader.close()


def test_video_writer_rejects_negative_samples_and_writes_nothing(tmp_path: Path) -> None:
    env = gym.make("QuadGait-Speed-v0")
    with pytest.raises(QuadGaitError, match="samples must be >= 0"):
        VideoWriter(env.unwrapped.sim.model, tmp_path / "x.mp4", fps=30.0, samples=-1)  # type: ignore[attr-defined]
    env.close()
    assert not list(tmp_path.iterdir())


def test_evaluation_video_is_the_evaluated_episode_and_changes_no_metric(tmp_path: Path) -> None:
    """The video is rendered while seed 0's episode is evaluated (not a replay of it), one frame
    after the reset and one per agent step, and rendering moves nothing in the simulation."""
    steps = 30
    reports = {}
    for video in (True, False):
        out = tmp_path / f"video_{video}"
        request = EvaluationRequest(
            runs=(), presets=("trot",), out=out, seeds=2, episode_steps=steps, video=video
        )
        evaluate(request)
        reports[video] = json.loads((out / "report.json").read_text())
    assert reports[True]["videos"] == ["hand_tuned_trot.mp4"] and reports[False]["videos"] == []
    reader = imageio.get_reader(tmp_path / "video_True" / "hand_tuned_trot.mp4")
    assert reader.count_frames() == steps + 1
    reader.close()
    with_video = reports[True]["policies"]["hand-tuned trot"]["metrics"]
    without = reports[False]["policies"]["hand-tuned trot"]["metrics"]
    assert with_video == without  # bit for bit (NaN is written as null)
    assert with_video["speed_cm_per_min"]["mean"] > 100.0
