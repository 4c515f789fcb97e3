"""Typed training configs read from ``configs/`` YAML in rl-baselines3-zoo's layout.

One file per algorithm (``configs/ppo.yml``, ``sac.yml``, ``td3.yml``) and one for the black-box
search (``configs/search.yml``), each keyed by env id. The loader is strict: an unknown key is
rejected by name with the allowed ones, numbers written as strings (YAML reads ``1e6`` as a
string) are coerced by the type of the field's default, and nothing is evaluated: an activation
function is named (``tanh``), never imported from a string. ``policy_kwargs`` may be a mapping or
rl-baselines3-zoo's own string form (``"dict(net_arch=[64, 64], activation_fn=nn.Tanh)"``, read
through a whitelist of its syntax by `parse_policy_kwargs`), so rl-zoo3 reads the same files.
"""

from __future__ import annotations

import ast
import dataclasses
import inspect
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Final

from agents.search_space import check_walker_fields, config_bounds
from quadgait_env.errors import ConfigError, check_choice, check_in_range
from quadgait_env.gait.params import PARAM_BOUNDS, TUNABLE_FIELDS
from quadgait_env.schema import check_keys, from_mapping, load_yaml, to_number

__all__ = [
    "ACTIVATIONS",
    "CONFIG_DIR",
    "METHODS",
    "RL_METHODS",
    "SEARCH_METHODS",
    "SEARCH_OBJECTIVES",
    "TRAINING_SEED_BASE",
    "ZOO_ACTIVATIONS",
    "RLConfig",
    "SearchConfig",
    "algorithm_class",
    "load_method_config",
    "parse_policy_kwargs",
]

#: Agent and search settings by env id: package data (the repository's ``configs/`` links here,
#: so ``--conf-file configs/ppo.yml`` works for rl-zoo3 too).
CONFIG_DIR: Final = Path(__file__).resolve().parent / "configs"

#: Stable-Baselines3's PPO, SAC, TD3 and sb3-contrib's TQC and ARS (ARS with a linear policy
#: is how PMTG-style work learns on top of a structured gait).
RL_METHODS: Final = ("ppo", "sac", "td3", "tqc", "ars")
SEARCH_METHODS: Final = ("cmaes", "tpe", "random")
METHODS: Final = RL_METHODS + SEARCH_METHODS
#: What a search trial maximises (`SearchConfig.objective`).
SEARCH_OBJECTIVES: Final = ("return", "speed", "followed_speed")

#: Training environments and search trials draw their episodes (start noise, command programs)
#: from seeds at and above this; `scripts/evaluate.py` uses seeds 0 .. N-1, so no evaluation
#: episode has been seen in training or search.
TRAINING_SEED_BASE: Final = 1_000_000

#: Activation functions a ``policy_kwargs.activation_fn`` may name.
ACTIVATIONS: Final = ("tanh", "relu", "elu", "leaky_relu")

_RL_KEYS = (
    "n_timesteps",
    "n_envs",
    "policy",
    "normalize",
    "env_kwargs",
    "policy_kwargs",
    "checkpoint_freq",
)


def algorithm_class(algo: str) -> Any:
    """The Stable-Baselines3 class of an `RL_METHODS` name (the one algorithm table)."""
    check_choice("RL algorithm", algo, RL_METHODS)
    if algo == "ars":
        from agents.paired_ars import PairedARS  # sb3-contrib's ARS, + and − on one episode

        return PairedARS
    if algo == "tqc":
        from sb3_contrib import TQC

        return TQC
    from stable_baselines3 import PPO, SAC, TD3

    return {"ppo": PPO, "sac": SAC, "td3": TD3}[algo]


def _coerce_hyperparams(algo: str, values: Mapping[str, Any]) -> dict[str, Any]:
    signature = inspect.signature(algorithm_class(algo).__init__)
    reserved = {
        "self",
        "policy",
        "env",
        "policy_kwargs",
        "tensorboard_log",
        "verbose",
        "seed",
        "device",
        "_init_setup_model",
    }
    allowed = {k: p.default for k, p in signature.parameters.items() if k not in reserved}
    out: dict[str, Any] = {}
    for name, value in values.items():
        if name not in allowed:
            options = sorted(set(allowed) | set(_RL_KEYS))
            raise ConfigError(f"unknown {algo} hyperparameter {name!r}; allowed: {options}")
        default = allowed[name]
        if isinstance(default, bool):
            if not isinstance(value, bool):
                raise ConfigError(f"{name} must be true or false, got {value!r}")
            out[name] = value
        elif isinstance(default, int | float) and not (isinstance(value, str) and value == "auto"):
            out[name] = to_number(name, value, type(default))
        elif value is None or isinstance(value, int | float | str):
            out[name] = (
                to_number(name, value, float)
                if isinstance(value, str) and value != "auto"
                else value
            )
        else:
            raise ConfigError(f"{name} must be a number, 'auto' or null, got {value!r}")
    return out


#: rl-baselines3-zoo's activation classes (``nn.Tanh`` in a ``policy_kwargs`` string) by name.
ZOO_ACTIVATIONS: Final = {"Tanh": "tanh", "ReLU": "relu", "ELU": "elu", "LeakyReLU": "leaky_relu"}


def parse_policy_kwargs(text: str) -> dict[str, Any]:
    """rl-baselines3-zoo's ``policy_kwargs`` string, e.g.
    ``"dict(net_arch=[64, 64], activation_fn=nn.Tanh, log_std_init=-3.0)"``, read without
    ``eval``: the syntax tree may hold only ``dict(...)`` calls and literals (numbers, strings,
    booleans, lists, mappings) and the activations of `ZOO_ACTIVATIONS` (``nn.<name>``, given
    back by their names in `ACTIVATIONS`); anything else is a `ConfigError` naming it."""
    try:
        tree = ast.parse(text.strip(), mode="eval")
    except SyntaxError as exc:
        raise ConfigError(f"policy_kwargs {text!r} is not valid: {exc.msg}") from None
    value = _zoo_value(tree.body, text)
    if not isinstance(value, dict):
        raise ConfigError(f"policy_kwargs must be dict(...) or a mapping, got {text!r}")
    return value


def _zoo_value(node: ast.expr, text: str) -> Any:
    if isinstance(node, ast.Constant) and isinstance(node.value, int | float | str | bool):
        return node.value
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub):
        inner = _zoo_value(node.operand, text)
        if isinstance(inner, int | float) and not isinstance(inner, bool):
            return -inner
    if isinstance(node, ast.List | ast.Tuple):
        return [_zoo_value(e, text) for e in node.elts]
    if isinstance(node, ast.Dict) and all(isinstance(k, ast.Constant) for k in node.keys):
        return {k.value: _zoo_value(v, text) for k, v in zip(node.keys, node.values, strict=True)}  # type: ignore[union-attr]
    if (
        isinstance(node, ast.Call)
        and isinstance(node.func, ast.Name)
        and node.func.id == "dict"
        and not node.args
        and all(k.arg is not None for k in node.keywords)
    ):
        return {k.arg: _zoo_value(k.value, text) for k in node.keywords}
    if (
        isinstance(node, ast.Attribute)
        and isinstance(node.value, ast.Name)
        and node.value.id == "nn"
        and node.attr in ZOO_ACTIVATIONS
    ):
        return ZOO_ACTIVATIONS[node.attr]
    raise ConfigError(
        f"policy_kwargs {text!r}: {ast.unparse(node)!r} is not allowed; allowed: dict(...), "
        f"numbers, strings, lists and nn.{{{', '.join(ZOO_ACTIVATIONS)}}}"
    )


#: The ``policy_kwargs`` keys a config may set (``with_bias``: ARS's linear policy's bias).
POLICY_KWARGS: Final = ("net_arch", "activation_fn", "log_std_init", "ortho_init", "with_bias")


def _policy_kwargs(algo: str, values: Mapping[str, Any] | str) -> dict[str, Any]:
    if isinstance(values, str):
        values = parse_policy_kwargs(values)
    check_keys("policy_kwargs key", values, POLICY_KWARGS)
    out = dict(values)
    if "with_bias" in out and algo != "ars":
        raise ConfigError(f"policy_kwargs with_bias is ARS's (its linear policy), not {algo}'s")
    for key in ("ortho_init", "with_bias"):
        if key in out and not isinstance(out[key], bool):
            raise ConfigError(f"policy_kwargs {key} must be true or false, got {out[key]!r}")
    if "activation_fn" in out:
        check_choice("activation_fn", out["activation_fn"], ACTIVATIONS)
    if "net_arch" in out:
        arch = out["net_arch"]
        layers = arch if isinstance(arch, list) else None
        if isinstance(arch, Mapping):
            layers = [n for v in arch.values() for n in v]
        if not layers or not all(isinstance(n, int) and n > 0 for n in layers):
            raise ConfigError(
                f"net_arch must be a list of layer sizes (or pi/vf lists), got {arch!r}"
            )
    if "log_std_init" in out:
        out["log_std_init"] = to_number("log_std_init", out["log_std_init"], float)
    return out


@dataclass(frozen=True)
class RLConfig:
    """A Stable-Baselines3 run: algorithm, environment and hyperparameters.

    Attributes:
        algo: ``ppo``, ``sac`` or ``td3``.
        env_id: the Gymnasium id.
        n_timesteps: total environment steps.
        n_envs: parallel environments (DummyVecEnv).
        policy: SB3 policy name.
        normalize: wrap in `VecNormalize` (statistics saved with the model).
        env_kwargs: keyword arguments of ``gym.make``.
        policy_kwargs: network sizes and activation by name.
        checkpoint_freq: environment steps between checkpoints.
        hyperparams: the algorithm's constructor arguments.
    """

    algo: str
    env_id: str
    n_timesteps: int
    n_envs: int = 1
    policy: str = "MlpPolicy"
    normalize: bool = True
    env_kwargs: dict[str, Any] = field(default_factory=dict)
    policy_kwargs: dict[str, Any] = field(default_factory=dict)
    checkpoint_freq: int = 10_000
    hyperparams: dict[str, Any] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        """Plain mapping, the resolved config saved beside a run."""
        return dataclasses.asdict(self)


@dataclass(frozen=True)
class SearchConfig:
    """A black-box search over the walker's parameter vector.

    Attributes:
        method: ``cmaes``, ``tpe`` or ``random``.
        env_id: the Gymnasium id whose episodes score a parameter set.
        n_trials: total trials of the study (a rerun continues up to this number).
        episodes: episodes (seeds 0 .. episodes - 1) per trial.
        episode_steps: agent steps per episode.
        fields: the gait parameters searched (normalised to [-1, 1], like the gait action).
        sigma0: CMA-ES initial step size in the normalised space.
        population: the CMA-ES population size (None: CMA-ES's own, 4 + 3 ln n); with many
            workers on one study, at least the number of workers, so that a generation keeps
            them all busy.
        preset: the hand-tuned set-up the search starts from, under ``env_kwargs``'
            ``gait_overrides`` (`agents.search_space.with_gait_overrides`: the gait its env
            starts in; an earlier search's best gait given so goes on from there).
        objective: what a trial maximises: ``return`` (the task's mean episode return, what the
            RL agents maximise) or ``speed`` (the mean forward speed in cm/min, an episode that
            falls counting 0: the Speed task's headline figure, the objective of the seed's
            evolved gait [3]) or ``followed_speed`` (the same, less what each episode walked
            beyond the forward speed its body path planned: a gait that hops or slides faster
            than the walker plans is the simulation's, not the walker's).
        env_kwargs: keyword arguments of ``gym.make``.
        walker_fields: walker settings searched beside the gait fields
            (`agents.search_space`: ``WALKER_SEARCH_BOUNDS``' numeric ones normalised like
            them, ``WALKER_SEARCH_CHOICES``' as choices), over ``env_kwargs``'
            ``walker_overrides``; empty (default): the preset's walker.
        bounds: ``{field: (low, high)}`` narrowing the physical bounds a searched gait field
            (`param_bounds`) or numeric walker field maps [-1, 1] onto, e.g. a crawl's
            ``beta: [0.75, 1.0]`` (one foot in the air at a time); empty (default): those.
    """

    method: str
    env_id: str
    n_trials: int = 30
    episodes: int = 2
    episode_steps: int = 250
    fields: tuple[str, ...] = TUNABLE_FIELDS
    sigma0: float = 0.3
    population: int | None = None
    preset: str = "crawl"
    objective: str = "return"
    env_kwargs: dict[str, Any] = field(default_factory=dict)
    walker_fields: tuple[str, ...] = ()
    bounds: dict[str, tuple[float, float]] = field(default_factory=dict)

    def __post_init__(self) -> None:
        check_choice("search objective", self.objective, SEARCH_OBJECTIVES)
        if not isinstance(self.env_kwargs, Mapping):
            raise ConfigError(f"env_kwargs must map keywords to values, got {self.env_kwargs!r}")
        searched: Any = self.fields
        if isinstance(searched, str) or not isinstance(searched, tuple | list):
            raise ConfigError(f"fields must be a list of gait parameter names, got {searched!r}")
        object.__setattr__(self, "walker_fields", check_walker_fields(self.walker_fields))
        if not isinstance(self.bounds, Mapping):
            raise ConfigError(f"bounds must map fields to [low, high], got {self.bounds!r}")
        config_bounds(self)  # a bad bound raises, naming its field
        for name in self.fields:
            check_choice("search field", name, PARAM_BOUNDS)
        if self.population is not None:
            if isinstance(self.population, bool) or not isinstance(self.population, int):
                raise ConfigError(f"population must be a whole number, got {self.population!r}")
            check_in_range("population", self.population, 2, 10_000)

    def to_dict(self) -> dict[str, Any]:
        """Plain mapping, the resolved config saved beside a run."""
        out = dataclasses.asdict(self)
        out["fields"] = list(self.fields)
        out["walker_fields"] = list(self.walker_fields)
        out["bounds"] = {k: list(v) for k, v in self.bounds.items()}
        return out


def _entry(path: Path, env_id: str) -> dict[str, Any]:
    data = load_yaml(path)
    if not isinstance(data, Mapping):
        raise ConfigError(f"{path} must map env ids to settings")
    if env_id not in data:
        raise ConfigError(f"{path} has no settings for {env_id!r}; it has: {sorted(data)}")
    entry = data[env_id]
    if not isinstance(entry, Mapping):
        raise ConfigError(f"{path}: settings of {env_id!r} must be a mapping")
    return dict(entry)


def load_method_config(
    method: str, env_id: str, path: str | Path | None = None
) -> RLConfig | SearchConfig:
    """The config of ``method`` for ``env_id`` from ``path`` (default: ``configs/<algo>.yml`` or
    ``configs/search.yml``)."""
    check_choice("method", method, METHODS)
    if method in RL_METHODS:
        source = Path(path) if path is not None else CONFIG_DIR / f"{method}.yml"
        entry = _entry(source, env_id)
        try:
            base = {k: entry.pop(k) for k in list(entry) if k in _RL_KEYS}
            if "n_timesteps" not in base:
                raise ConfigError(f"{source}: {env_id!r} needs n_timesteps")
            return RLConfig(
                algo=method,
                env_id=env_id,
                n_timesteps=to_number("n_timesteps", base["n_timesteps"], int),
                n_envs=to_number("n_envs", base.get("n_envs", 1), int),
                policy=str(base.get("policy", "MlpPolicy")),
                normalize=bool(base.get("normalize", True)),
                env_kwargs=dict(base.get("env_kwargs") or {}),
                policy_kwargs=_policy_kwargs(method, base.get("policy_kwargs") or {}),
                checkpoint_freq=to_number(
                    "checkpoint_freq", base.get("checkpoint_freq", 10_000), int
                ),
                hyperparams=_coerce_hyperparams(method, entry),
            )
        except ConfigError as exc:
            raise ConfigError(f"{source}: {env_id!r}: {exc}") from None
    source = Path(path) if path is not None else CONFIG_DIR / "search.yml"
    entry = _entry(source, env_id)
    try:
        check_keys(
            "key",
            entry,
            [
                f.name
                for f in dataclasses.fields(SearchConfig)
                if f.name not in ("method", "env_id")
            ],
        )
        return from_mapping(SearchConfig, {**entry, "method": method, "env_id": env_id}, "key")
    except ConfigError as exc:
        raise ConfigError(f"{source}: {env_id!r}: {exc}") from None
