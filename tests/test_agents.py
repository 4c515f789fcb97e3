"""train.py and evaluate.py: every method on tiny budgets, resumable studies, reports, bad input."""

from __future__ import annotations

import dataclasses
import json
import signal
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import optuna
import pytest

from agents.config import TRAINING_SEED_BASE, RLConfig, SearchConfig, load_method_config
from agents.evaluation import METRICS
from agents.search import evaluate_params
from quadgait_env.errors import ConfigError, QuadGaitError
from quadgait_env.gait.params import TUNABLE_FIELDS, GaitParams
from quadgait_env.presets import load_gait_presets

ROOT = Path(__file__).resolve().parents[1]
TRAIN = str(ROOT / "scripts" / "train.py")
EVALUATE = str(ROOT / "scripts" / "evaluate.py")


def _run(*args: str, timeout: int = 600) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, *args], capture_output=True, text=True, timeout=timeout)


@pytest.fixture(scope="module")
def trained(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """One run of every method, trained two at a time (one per core: each is a process)."""
    base = tmp_path_factory.mktemp("runs")
    budgets = {"ppo": "512", "sac": "600", "td3": "600", "tqc": "600", "ars": "600"}
    methods = ("cmaes", "tpe", "random", "ppo", "sac", "td3", "tqc", "ars")
    runs = {method: base / method for method in methods}

    def train(method: str) -> subprocess.CompletedProcess[str]:
        budget = budgets.get(method)
        flags = ["--n-trials", "3"] if budget is None else ["--total-timesteps", budget]
        return _run(TRAIN, "--method", method, *flags, "--out", str(runs[method]))

    with ThreadPoolExecutor(max_workers=2) as pool:
        done = dict(zip(methods, pool.map(train, methods), strict=True))
    for method, proc in done.items():
        assert proc.returncode == 0, f"{method}: {proc.stderr[-3000:]}"
        assert (runs[method] / "config.json").exists() and (runs[method] / "result.json").exists()
    return runs


def test_every_method_trains_and_evaluates(trained: dict[str, Path], tmp_path: Path) -> None:
    for method in ("cmaes", "tpe", "random"):
        best = json.loads((trained[method] / "best_params.json").read_text())
        assert best["n_trials"] == 3 and best["fall_rate"] is not None
    for method in ("ppo", "sac", "td3", "tqc", "ars"):
        assert (trained[method] / "model.zip").stat().st_size > 1000
    assert (trained["ppo"] / "vecnormalize.pkl").exists()
    report_dir = tmp_path / "report"
    runs = [str(p) for p in trained.values()]
    flags = ["--seeds", "2", "--episode-steps", "40", "--no-video", "--out", str(report_dir)]
    proc = _run(EVALUATE, "--runs", *runs, *flags)
    assert proc.returncode == 0, proc.stderr[-3000:]
    report = json.loads((report_dir / "report.json").read_text())
    presets = list(load_gait_presets())
    assert len(report["policies"]) == len(presets) + 8  # every hand-tuned preset, the eight runs
    for entry in report["policies"].values():
        assert set(entry["metrics"]) == set(METRICS)
        assert entry["metrics"]["speed_cm_per_min"]["n"] == 2
    text = (report_dir / "report.md").read_text()
    assert "`speed_cm_per_min`" in text
    assert all(f"hand-tuned {name}" in text for name in presets)
    for plot in ("footfalls.png", "body_paths.png", "tracking.png", "learning_curves.png"):
        assert (report_dir / plot).stat().st_size > 1000


def test_evaluation_in_several_processes_writes_the_same_report(
    trained: dict[str, Path], tmp_path: Path
) -> None:
    """Workers rebuild each policy (presets, a search's gait, SB3 models) from its source and
    play the same seeded episodes: the report's metrics are the same to the last bit."""
    runs = [str(trained[m]) for m in ("cmaes", "ppo", "sac", "ars")]
    reports = {}
    for processes in ("1", "2"):
        out = tmp_path / f"processes_{processes}"
        flags = ["--seeds", "2", "--episode-steps", "30", "--no-video", "--out", str(out)]
        proc = _run(
            EVALUATE,
            "--runs",
            *runs,
            "--presets",
            "crawl",
            "trot",
            "--processes",
            processes,
            *flags,
        )
        assert proc.returncode == 0, proc.stderr[-3000:]
        reports[processes] = json.loads((out / "report.json").read_text())
    one, two = reports["1"]["policies"], reports["2"]["policies"]
    assert list(one) == list(two) and len(one) == 6  # the same policies, in the same order
    for name in one:
        assert one[name]["metrics"] == two[name]["metrics"], name
    proc = _run(EVALUATE, "--presets", "crawl", "--processes", "0", "--out", str(tmp_path / "x"))
    assert proc.returncode == 2 and "--processes must be >= 1, got 0" in proc.stderr


def test_training_and_search_episodes_are_apart_from_the_evaluation_seeds(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from agents import search
    from agents.factory import make_vec_env

    seen: list[int] = []
    real = search.evaluate_params

    def spy(params, env_id, fields, seeds, *args, **kwargs):  # type: ignore[no-untyped-def]
        seen.extend(seeds)
        return real(params, env_id, fields, seeds, *args, **kwargs)

    monkeypatch.setattr(search, "evaluate_params", spy)
    config = SearchConfig("random", "QuadGait-Speed-v0", n_trials=1, episodes=2, episode_steps=5)
    search.run_search(config, tmp_path)
    assert seen == [TRAINING_SEED_BASE, TRAINING_SEED_BASE + 1]
    rl = RLConfig("ppo", "QuadGait-Speed-v0", n_timesteps=8, n_envs=2, normalize=False)
    venv = make_vec_env(rl, seed=3)
    assert venv._seeds == [TRAINING_SEED_BASE + 3, TRAINING_SEED_BASE + 4]
    # ... and so are the model's first training episodes (SB3 seeds its env with the model's
    # seed, 3 and 4 here: evaluation seeds).
    from agents.factory import make_model

    make_model(rl, venv, 3, None)
    assert venv._seeds == [TRAINING_SEED_BASE + 3, TRAINING_SEED_BASE + 4]
    venv.close()


def test_a_search_varies_walker_settings_beside_the_gait(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from agents import search
    from agents.evaluation import load_run
    from agents.runs import RunDir
    from quadgait_env.gait.walker_types import WALKER_SEARCH_BOUNDS

    seen: list[dict[str, object]] = []
    real = search.evaluate_params

    def spy(params, env_id, fields, seeds, steps, preset, env_kwargs, **kw):  # type: ignore[no-untyped-def]
        seen.append(dict(env_kwargs["walker_overrides"]))
        return real(params, env_id, fields, seeds, steps, preset, env_kwargs, **kw)

    monkeypatch.setattr(search, "evaluate_params", spy)
    fields = ("beta", "cycle_time_s")
    walker_fields = ("swing_speed_margin", "air_path")
    config = SearchConfig(
        "cmaes", "QuadGait-Speed-v0", n_trials=4, episodes=1, episode_steps=5, preset="trot",
        fields=fields, walker_fields=walker_fields,
        env_kwargs={"walker_overrides": {"retarget_swing": True}},
    )  # fmt: skip
    RunDir(tmp_path).write_config(config.to_dict())
    search.run_search(config, tmp_path)
    low, high = WALKER_SEARCH_BOUNDS["swing_speed_margin"]
    # The preset's own walker first (trot: margin 1.0, the seed's air path), then samples; the
    # study's overrides stay under every trial's settings.
    assert seen[0] == {"retarget_swing": True, "swing_speed_margin": pytest.approx(1.0),
                       "air_path": "seed"}  # fmt: skip
    assert len(seen) == 4 and len({s["swing_speed_margin"] for s in seen}) == 4
    for s in seen:
        assert low <= s["swing_speed_margin"] <= high and s["air_path"] in ("seed", "held")
        assert s["retarget_swing"] is True
    best = json.loads((tmp_path / "best_params.json").read_text())
    assert set(best["normalized"]) == set(fields)
    assert set(best["walker"]) == set(walker_fields) and best["walker"] in [
        {k: s[k] for k in walker_fields} for s in seen
    ]
    # The run's policy walks with the best trial's walker settings.
    env = load_run(tmp_path).make_env("QuadGait-Speed-v0", 5)
    walker = env.unwrapped.walker  # type: ignore[attr-defined]
    assert walker.config.swing_speed_margin == pytest.approx(best["walker"]["swing_speed_margin"])
    assert walker.config.air_path == best["walker"]["air_path"]
    assert walker.config.retarget_swing is True
    env.close()
    with pytest.raises(ConfigError, match=r"search walker field 'schedule'.*swing_speed_margin"):
        SearchConfig("cmaes", "QuadGait-Speed-v0", walker_fields=("schedule",))


def test_a_search_config_narrows_the_bounds_it_searches(tmp_path: Path) -> None:
    from agents import search

    config = SearchConfig(
        "random", "QuadGait-Speed-v0", n_trials=4, episodes=1, episode_steps=5, preset="crawl",
        fields=("beta", "cycle_time_s"), walker_fields=("swing_speed_margin",),
        bounds={"beta": [0.75, 0.9], "swing_speed_margin": [0.9, 1.1]},
    )  # fmt: skip
    study = search.run_search(config, tmp_path)
    best = json.loads((tmp_path / "best_params.json").read_text())
    assert 0.75 <= best["params"]["beta"] <= 0.9
    assert 0.9 <= best["walker"]["swing_speed_margin"] <= 1.1
    # The preset's point first: crawl's margin 0.8 lies below the narrowed bounds, so it starts
    # at the nearest one; its β 0.75 at the lower bound.
    first = study.trials[0].params
    assert first["beta"] == pytest.approx(-1.0) and first["walker.swing_speed_margin"] == -1.0
    bad = {
        "beta": ([0.4, 0.9], "0.5 <= low < high <= 1.0"),
        "sway_m": ([0.0, 0.01], "not a searched number"),
        "cycle_time_s": ([1.0, 0.5], "low < high"),
        "swing_speed_margin": ("wide", "must be \\[low, high\\]"),
    }
    for name, (value, message) in bad.items():
        with pytest.raises(ConfigError, match=f"bounds of '{name}'.*{message}"):
            dataclasses.replace(config, bounds={name: value})


def test_a_search_goes_on_from_the_gait_its_env_starts_in(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """``env_kwargs``' ``gait_overrides`` make an earlier search's best gait the start: CMA-ES's
    first point, and every trial's unsearched fields (the record's last search goes on so)."""
    from agents import search

    seen: list[GaitParams] = []
    real = search.evaluate_params

    def spy(params, env_id, fields, seeds, steps, preset, env_kwargs, **kw):  # type: ignore[no-untyped-def]
        seen.append(params)
        return real(params, env_id, fields, seeds, steps, preset, env_kwargs, **kw)

    monkeypatch.setattr(search, "evaluate_params", spy)
    overrides = {"beta": 0.55, "cycle_time_s": 0.5, "step_height_m": 0.004}
    config = SearchConfig(
        "cmaes", "QuadGait-Speed-v0", n_trials=3, episodes=1, episode_steps=5, preset="trot",
        fields=("beta", "cycle_time_s"), env_kwargs={"gait_overrides": overrides},
    )  # fmt: skip
    search.run_search(config, tmp_path)
    assert seen[0].beta == pytest.approx(0.55) and seen[0].cycle_time_s == pytest.approx(0.5)
    trot = load_gait_presets()["trot"].params
    for params in seen:
        assert params.step_height_m == 0.004  # unsearched: the override, not the trot's
        assert params.body_height_m == trot.body_height_m
    assert len({p.beta for p in seen}) == 3
    with pytest.raises(ConfigError, match="gait_overrides field 'bogus'"):
        bad = dataclasses.replace(config, env_kwargs={"gait_overrides": {"bogus": 1.0}})
        search.run_search(bad, tmp_path / "bad")


def test_rerun_continues_the_study_without_repeating_trials(tmp_path: Path) -> None:
    out = tmp_path / "cma"
    assert _run(TRAIN, "--method", "cmaes", "--n-trials", "3", "--out", str(out)).returncode == 0
    assert _run(TRAIN, "--method", "cmaes", "--n-trials", "6", "--out", str(out)).returncode == 0
    study = optuna.load_study(
        study_name="QuadGait-Speed-v0-cmaes", storage=f"sqlite:///{out / 'study.db'}"
    )
    complete = [t for t in study.trials if t.state == optuna.trial.TrialState.COMPLETE]
    assert len(complete) == 6
    points = {tuple(sorted(t.params.items())) for t in complete}
    assert len(points) == 6, "a trial was repeated"
    assert json.loads((out / "best_params.json").read_text())["n_trials"] == 6


def test_a_study_is_not_continued_with_other_scoring(tmp_path: Path) -> None:
    out = tmp_path / "cma"
    assert _run(TRAIN, "--method", "random", "--n-trials", "1", "--out", str(out)).returncode == 0
    other = tmp_path / "search.yml"
    other.write_text(
        "QuadGait-Speed-v0: {n_trials: 2, episodes: 3, episode_steps: 312, preset: trot,"
        " objective: return}\n"
    )
    proc = _run(TRAIN, "--method", "random", "--config", str(other), "--out", str(out))
    assert proc.returncode == 2
    assert "scored differently (objective: 'speed' -> 'return'" in proc.stderr
    study = optuna.load_study(
        study_name="QuadGait-Speed-v0-random", storage=f"sqlite:///{out / 'study.db'}"
    )
    assert len(study.trials) == 1  # nothing was added or lost
    study.set_user_attr("scoring", None)  # as a study of an older version, without the record
    proc = _run(TRAIN, "--method", "random", "--n-trials", "2", "--out", str(out))
    assert proc.returncode == 2 and "no record of how they were scored" in proc.stderr


def test_two_processes_share_one_sqlite_study(tmp_path: Path) -> None:
    url = f"sqlite:///{tmp_path / 'shared.db'}"
    procs = []
    for i in range(2):
        cmd = [sys.executable, TRAIN, "--method", "random", "--n-trials", "6", "--storage", url]
        cmd += ["--out", str(tmp_path / f"worker{i}"), "--seed", str(i)]
        procs.append(
            subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        )
    for proc in procs:
        _, err = proc.communicate(timeout=600)
        assert proc.returncode == 0, err[-3000:]
    study = optuna.load_study(study_name="QuadGait-Speed-v0-random", storage=url)
    complete = [t for t in study.trials if t.state == optuna.trial.TrialState.COMPLETE]
    assert 6 <= len(complete) <= 8  # MaxTrialsCallback: a worker may finish one in flight
    for i in range(2):
        assert (
            json.loads((tmp_path / f"worker{i}" / "best_params.json").read_text())["n_trials"] >= 6
        )


def test_interrupted_training_leaves_a_resumable_run(tmp_path: Path) -> None:
    out = tmp_path / "ppo"
    cmd = [
        sys.executable,
        TRAIN,
        "--method",
        "ppo",
        "--total-timesteps",
        "200000",
        "--out",
        str(out),
    ]
    # Ctrl-C's default action in the run even where the suite itself ignores SIGINT (a suite
    # started in the background by a shell inherits SIG_IGN, and so would the run).
    proc = subprocess.Popen(
        cmd,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    deadline = time.monotonic() + 240
    while not (out / "tb").exists() and time.monotonic() < deadline:
        time.sleep(0.5)
    time.sleep(8)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=240)
    assert proc.returncode == 130, err[-3000:]
    assert (out / "checkpoint.zip").exists()
    assert not list(out.glob(".*")), "a temporary file was left behind"
    resumed = _run(
        TRAIN, "--method", "ppo", "--total-timesteps", "1536", "--out", str(out), "--resume"
    )
    assert resumed.returncode == 0, resumed.stderr[-3000:]
    assert json.loads((out / "result.json").read_text())["env_steps"] >= 1536


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--method", "ppo", "--env-id", "QuadGait-Fly-v0"], "unknown env id 'QuadGait-Fly-v0'"),
        (["--method", "dqn"], "invalid choice: 'dqn'"),
        (["--method", "cmaes", "--n-trials", "0"], "--n-trials must be >= 1"),
    ],
)
def test_bad_arguments_exit_with_code_two(args: list[str], message: str, tmp_path: Path) -> None:
    proc = _run(TRAIN, *args, "--out", str(tmp_path / "x"))
    assert proc.returncode == 2
    assert message in proc.stderr


def test_unknown_config_keys_exit_with_code_two(tmp_path: Path) -> None:
    bad = tmp_path / "ppo.yml"
    bad.write_text("QuadGait-Speed-v0: {n_timesteps: 1000, learnin_rate: 0.001}\n")
    proc = _run(TRAIN, "--method", "ppo", "--config", str(bad), "--out", str(tmp_path / "x"))
    assert proc.returncode == 2
    assert "unknown ppo hyperparameter 'learnin_rate'" in proc.stderr
    proc = _run(
        EVALUATE, "--runs", str(tmp_path / "nothing"), "--no-video", "--out", str(tmp_path / "r")
    )
    assert proc.returncode == 2 and "not a training run" in proc.stderr


def test_config_loader_is_strict_and_coerces_numbers(tmp_path: Path) -> None:
    path = tmp_path / "ppo.yml"
    path.write_text(
        "E: {n_timesteps: 1e4, n_envs: '2', learning_rate: 3e-4,"
        " policy_kwargs: {net_arch: [8], activation_fn: relu}}\n"
    )
    config = load_method_config("ppo", "E", path)
    assert isinstance(config, RLConfig)
    assert (
        config.n_timesteps == 10_000
        and config.n_envs == 2
        and config.hyperparams["learning_rate"] == 3e-4
    )
    path.write_text("E: {n_timesteps: 100, policy_kwargs: {activation_fn: 'os.system'}}\n")
    with pytest.raises(ConfigError, match=r"unknown activation_fn 'os\.system'"):
        load_method_config("ppo", "E", path)
    # ARS's linear policy may have a bias (a bool), which no other algorithm's policy takes.
    path.write_text("E: {n_timesteps: 100, policy_kwargs: 'dict(with_bias=True)'}\n")
    assert load_method_config("ars", "E", path).policy_kwargs == {"with_bias": True}  # type: ignore[union-attr]
    path.write_text("E: {n_timesteps: 100, policy_kwargs: {with_bias: 1}}\n")
    with pytest.raises(ConfigError, match="with_bias must be true or false, got 1"):
        load_method_config("ars", "E", path)
    path.write_text("E: {n_timesteps: 100, policy_kwargs: {with_bias: true}}\n")
    with pytest.raises(ConfigError, match=r"with_bias is ARS's .*, not ppo's"):
        load_method_config("ppo", "E", path)
    path.write_text("E: {n_trials: 5, foo: 1}\n")
    with pytest.raises(ConfigError, match=r"unknown key\(s\) \['foo'\]"):
        load_method_config("cmaes", "E", path)
    path.write_text("E: {n_trials: 5}\n")
    assert isinstance(load_method_config("tpe", "E", path), SearchConfig)
    with pytest.raises(ConfigError, match="has no settings for 'F'"):
        load_method_config("tpe", "F", path)
    path.write_text("E: {n_trials: 5, objective: distance}\n")
    with pytest.raises(ConfigError, match=r"'E'.*unknown search objective 'distance'.*'speed'"):
        load_method_config("cmaes", "E", path)


def test_a_trials_episodes_in_several_processes_score_the_same(tmp_path: Path) -> None:
    """`EpisodePool`: each episode is its seed's alone, so a trial's episodes played side by side
    (each worker keeping its env across trials, in another order) score as one after another
    here, a falling episode and a walker setting included; a search with ``processes`` keeps
    every trial's value."""
    from agents.search import run_search
    from agents.trials import EpisodePool

    trot = load_gait_presets()["trot"].params
    dive = dataclasses.replace(trot, beta=0.5, cycle_time_s=1.8, body_pitch_rad=0.3)
    walker = {"walker_overrides": {"swing_speed_margin": 1.2}}
    cases = [(trot, None), (dive, None), (trot, walker), (trot, None)]
    with EpisodePool(2) as pool:
        for params, kwargs in cases:
            args = (params, "QuadGait-Speed-v0", TUNABLE_FIELDS, range(3), 80, "trot", kwargs)
            alone, side_by_side = evaluate_params(*args), evaluate_params(*args, pool=pool)
            assert side_by_side == alone
    with pytest.raises(QuadGaitError, match="needs >= 2 processes, got 1"):
        EpisodePool(1)
    values = {}
    for processes in (1, 2):
        config = SearchConfig(
            "cmaes", "QuadGait-Speed-v0", n_trials=4, episodes=2, episode_steps=40, preset="trot"
        )
        study = run_search(config, tmp_path / f"p{processes}", processes=processes)
        values[processes] = [t.value for t in study.trials]
    assert values[1] == values[2] and len(values[1]) == 4


def test_search_objective_speed_scores_a_fallen_episode_zero() -> None:
    from agents.search import TrialResult

    result = TrialResult(
        mean_return=-40.0,
        speed_cm_per_min=900.0,
        fall_rate=0.5,
        env_steps=20,
        standing_speed_cm_per_min=400.0,
        followed_speed_cm_per_min=350.0,
    )
    assert result.score("return") == -40.0 and result.score("speed") == 400.0
    assert result.score("followed_speed") == 350.0
    with pytest.raises(ConfigError, match="unknown search objective"):
        result.score("distance")
    preset = load_gait_presets()["trot"].params
    # A slow trot pitched nose down (β 0.5 of a 1.8 s cycle: two feet down for 0.9 s) tips
    # forward: fast for the second it lasts, faster than any crawl.
    dive = dataclasses.replace(
        preset, beta=0.5, cycle_time_s=1.8, step_height_m=0.016, spread_m=-0.02,
        body_height_m=0.125, body_pitch_rad=0.3,
    )  # fmt: skip
    walked = evaluate_params(preset, "QuadGait-Speed-v0", TUNABLE_FIELDS, range(2), 60, "trot")
    assert walked.fall_rate == 0.0
    assert walked.standing_speed_cm_per_min == pytest.approx(walked.speed_cm_per_min)
    assert walked.score("speed") > 300.0
    fallen = evaluate_params(dive, "QuadGait-Speed-v0", TUNABLE_FIELDS, range(2), 200, "trot")
    assert fallen.fall_rate == 1.0 and fallen.env_steps < 200
    assert fallen.speed_cm_per_min > 500.0  # the dive is "fast"...
    assert fallen.score("speed") == 0.0  # ... and scores nothing
    # A gait that walks its plan scores its speed; one measured faster than it plans (a crawl
    # at a 0.37 s cycle found by an unbounded search: it hops forward at 3.4 times its plan)
    # loses what it walked beyond it.
    crawl = load_gait_presets()["crawl"].params
    crawled = evaluate_params(crawl, "QuadGait-Speed-v0", TUNABLE_FIELDS, range(2), 60, "crawl")
    assert crawled.score("followed_speed") == pytest.approx(crawled.speed_cm_per_min, rel=0.02)
    hop = dataclasses.replace(
        load_gait_presets()["crawl_fast"].params, beta=0.7626, cycle_time_s=0.3665,
        step_height_m=0.0146, spread_m=-0.0075, body_height_m=0.1321, body_pitch_rad=-0.2234,
        neutral_front_x_m=0.0656, neutral_hind_x_m=-0.1022, neutral_front_y_m=0.0557,
        neutral_hind_y_m=0.1002, lift_velocity_mps=0.188, touchdown_velocity_mps=0.2336,
        neutral_phase=0.6532,
    )  # fmt: skip
    stance = ("neutral_front_x_m", "neutral_hind_x_m", "neutral_front_y_m", "neutral_hind_y_m")
    fields = (*TUNABLE_FIELDS, *stance, "lift_velocity_mps", "touchdown_velocity_mps")
    hopped = evaluate_params(
        hop, "QuadGait-Speed-v0", (*fields, "neutral_phase"), range(1), 312, "crawl_fast",
        {"walker_overrides": {"swing_speed_margin": 1.313}},
    )  # fmt: skip
    assert hopped.fall_rate == 0.0 and hopped.speed_cm_per_min > 800.0
    assert hopped.score("followed_speed") < 0.5 * hopped.score("speed")


def test_a_search_goes_on_when_another_worker_finished_its_trial(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Two workers on SQLite can both pop the same waiting trial (optuna/optuna#4002): the
    second to tell it finds it complete. The search must go on, not crash, and keep the other's
    result: here the other worker is played by a second handle on the study that completes the
    first trial while this worker still scores it."""
    from agents import search

    real = search.evaluate_params
    url = f"sqlite:///{tmp_path / 'study.db'}"
    calls = [0]

    def raced(*args, **kwargs):  # type: ignore[no-untyped-def]
        result = real(*args, **kwargs)
        calls[0] += 1
        if calls[0] == 1:
            other = optuna.load_study(study_name="QuadGait-Speed-v0-random", storage=url)
            (running,) = other.get_trials(states=(optuna.trial.TrialState.RUNNING,))
            other.tell(running.number, 1e6)
        return result

    monkeypatch.setattr(search, "evaluate_params", raced)
    config = SearchConfig("random", "QuadGait-Speed-v0", n_trials=3, episodes=1, episode_steps=5)
    study = search.run_search(config, tmp_path / "run", storage=url)
    complete = study.get_trials(states=(optuna.trial.TrialState.COMPLETE,))
    assert len(complete) == 3 and complete[0].value == 1e6
    assert calls[0] == 3  # the raced trial was not scored again
    assert json.loads((tmp_path / "run" / "best_params.json").read_text())["trial"] == 0


#: Values of the wrong kind or out of every range, for any setting of a config file.
_WRONG = ("x", float("nan"), -1.5, 1e9, [], [1, 2], {"a": 1}, None, True)


def test_any_wrong_config_entry_is_a_config_error_or_accepted_never_a_crash(
    tmp_path: Path,
) -> None:
    """Each `SearchConfig` field and each key of an RL or search config file, given each of
    `_WRONG`: the config loads or a `QuadGaitError` names what was wrong."""
    import yaml

    from quadgait_env.errors import QuadGaitError

    keys = {
        "ppo": ["n_timesteps", "n_envs", "normalize", "env_kwargs", "policy_kwargs", "gamma"],
        "cmaes": [f.name for f in dataclasses.fields(SearchConfig) if f.name != "method"],
    }
    crashed = []
    path = tmp_path / "config.yml"
    for method, names in keys.items():
        for name in names:
            for value in _WRONG:
                path.write_text(yaml.safe_dump({"QuadGait-Speed-v0": {name: value}}))
                try:
                    load_method_config(method, "QuadGait-Speed-v0", path)
                except QuadGaitError:
                    pass
                except Exception as exc:
                    crashed.append(f"{method} {name}={value!r}: {type(exc).__name__}: {exc}")
    for f in dataclasses.fields(SearchConfig):
        for value in _WRONG:
            try:
                SearchConfig(**{"method": "cmaes", "env_id": "QuadGait-Speed-v0", f.name: value})
            except QuadGaitError:
                pass
            except Exception as exc:
                crashed.append(f"SearchConfig.{f.name}={value!r}: {type(exc).__name__}: {exc}")
    assert not crashed, "\n".join(crashed)


def test_a_bad_or_unreachable_storage_says_so() -> None:
    from agents.search import _storage

    with pytest.raises(ConfigError, match="'notaurl' is not a database URL"):
        _storage("notaurl")
    # Nothing listens on port 1 of the loopback: refused at once.
    with pytest.raises(ConnectionError, match="cannot open the study storage after 2 attempts"):
        _storage("postgresql+psycopg://nobody@127.0.0.1:1/nothing", attempts=2)
