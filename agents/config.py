"""Training configurations: zoo-style YAML, strictly validated, no ``eval``.

A config file is keyed by env id, in the manner of rl-baselines3-zoo::

    HPSQuarterCar-v0:
      algo: ppo
      n_timesteps: 2000000
      n_envs: 64
      normalize: {norm_obs: true, norm_reward: false}
      env_kwargs: {observation: sensors, reward: {tire_load: 0.5}}
      env_variants: [{axle: front, load: full}, {axle: rear, load: empty}]
      policy: MlpPolicy
      policy_kwargs: {net_arch: [64, 64], activation_fn: tanh}
      hyperparameters: {learning_rate: {schedule: linear, initial: 3.0e-4}, n_steps: 128}
      eval: {freq: 100000}
      checkpoint_freq: 200000

Everything is plain data. Names that stand for Python objects are looked up in
whitelists (:data:`ACTIVATIONS`, :data:`SCHEDULES`, :data:`ACTION_NOISES`),
never evaluated. Every unknown key is an error that names it, at any depth:
the top-level keys here, ``env_kwargs`` by the env's own validation
(:class:`hps_gym.envs.config.EnvConfig`), ``hyperparameters`` and
``policy_kwargs`` against the SB3 constructors' signatures.

A config is given by path or by name: a bare name (``"ppo"``, ``"search/ppo"``)
is a file shipped in the repository's ``configs/`` folder, installed as the
package ``hps_gym_agents.configs`` (:func:`config_root`, :func:`config_path`,
:func:`config_names`).

Command-line overrides (``--set key=value``) address one key with a dotted path
(``hyperparameters.learning_rate=1.0e-4``, ``env_kwargs.reward.tire_load=0.5``);
the value is parsed with ``yaml.safe_load`` and the result validated again.
Strings that look like numbers (``3e-4``, which YAML 1.1 reads as a string)
are read as numbers.
"""

from __future__ import annotations

import copy
import dataclasses
import inspect
import math
import re
from collections.abc import Mapping
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

import yaml

__all__ = [
    "ACTIVATIONS",
    "ALGOS",
    "ConfigError",
    "ENV_ID",
    "TrainConfig",
    "apply_override",
    "config_names",
    "config_path",
    "config_root",
    "load_config",
    "parse_override",
]

ENV_ID = "HPSQuarterCar-v0"
"""The env id the configs are keyed by."""

ALGOS: dict[str, str] = {"ppo": "PPO", "a2c": "A2C", "sac": "SAC", "td3": "TD3", "ddpg": "DDPG"}
"""Supported algorithms: config name -> stable_baselines3 class name."""
ON_POLICY = ("ppo", "a2c")

ACTIVATIONS: dict[str, str] = {
    "tanh": "Tanh", "relu": "ReLU", "elu": "ELU", "leaky_relu": "LeakyReLU",
    "gelu": "GELU", "silu": "SiLU",
}
"""Activation names accepted in ``policy_kwargs.activation_fn`` -> ``torch.nn`` class."""

SCHEDULES = ("constant", "linear")
"""Schedules of ``learning_rate`` / ``clip_range``: ``{schedule: linear, initial: x,
final: y}`` (final defaults to 0) or the zoo's string ``lin_<x>``."""
SCHEDULED = ("learning_rate", "clip_range", "clip_range_vf")

ACTION_NOISES = ("normal", "ornstein_uhlenbeck")
"""``hyperparameters.action_noise: {type: normal, sigma: 0.1}`` (off-policy algos)."""

FORBIDDEN_HYPER = {
    "policy": "the top-level key 'policy'",
    "env": "env_kwargs",
    "policy_kwargs": "the top-level key 'policy_kwargs'",
    "seed": "--seed or the top-level key 'seed'",
    "tensorboard_log": "(set automatically when tensorboard is installed)",
    "verbose": "the top-level key 'verbose'",
    "device": "(CPU only)",
    "rollout_buffer_class": "(not configurable)",
    "replay_buffer_class": "(not configurable)",
    "_init_setup_model": "(not configurable)",
}

POLICY_KWARGS = ("net_arch", "activation_fn", "ortho_init", "log_std_init", "full_std",
                 "use_expln", "squash_output", "n_critics", "share_features_extractor",
                 "clip_mean", "optimizer_kwargs", "use_sde")
"""Plain-data policy keywords accepted (also checked against the policy's signature)."""

NORMALIZE_KEYS = ("norm_obs", "norm_reward", "clip_obs", "clip_reward", "gamma", "epsilon")

EVAL_KEYS = ("freq", "n_episodes_per_scenario", "deterministic", "scenarios")

EVAL_SCENARIOS = ("validation", "validation_small", "suite")
"""Validation sets (:func:`agents.callbacks.validation_scenarios`)."""

RANDOMIZE_KEYS = ("n_plants", "seed", "plant", "axle", "load", "tire_stiffness", "gas_volume",
                  "valve_tau")
"""Keys of ``randomize``: how many plants to draw, their seed, and a distribution per
parameter (:func:`randomized_variants`)."""
RANDOMIZE_DEFAULTS: dict[str, Any] = {
    "n_plants": 32, "seed": None, "plant": ["paper", "field"], "axle": ["front", "rear"],
    "load": {"uniform": [0.0, 1.0]}, "tire_stiffness": {"uniform": [0.7, 1.3]},
    "gas_volume": {"uniform": [0.85, 1.15]}, "valve_tau": {"uniform": [0.005, 0.03]},
}
"""The defaults of ``randomize`` (docs/agents.md gives the reason for each range)."""

VEC_ENVS = ("batched", "dummy")

_NUMBER = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$")


class ConfigError(ValueError):
    """An invalid training config: the message names the offending key."""


@dataclass
class TrainConfig:
    """A resolved training configuration (one env id entry of a config file)."""

    algo: str
    """Algorithm name, one of :data:`ALGOS`."""
    n_timesteps: int = 1_000_000
    """Total environment steps (summed over the parallel envs)."""
    n_envs: int = 16
    """Number of parallel cars (split evenly over ``env_variants``)."""
    vec_env: str = "batched"
    """``"batched"``: the native vector env through ``agents.vec_adapter`` (falls back
    to ``"dummy"`` when the adapter is missing); ``"dummy"``: SB3 DummyVecEnv."""
    normalize: Any = True
    """``true``/``false`` or a mapping of VecNormalize keywords (:data:`NORMALIZE_KEYS`)."""
    env_kwargs: dict[str, Any] = field(default_factory=dict)
    """Keywords of ``gym.make("HPSQuarterCar-v0", ...)`` common to every env."""
    env_variants: list[dict[str, Any]] = field(default_factory=list)
    """Optional list of env keyword sets (e.g. axle and load) merged over ``env_kwargs``;
    the parallel envs are split evenly between them. Empty: one variant."""
    frame_stack: int = 1
    """Observation history: the policy sees the last ``frame_stack`` observations side
    by side (SB3's VecFrameStack, oldest first; zeros before the episode's first step);
    the exported policy stacks them itself. 1 = the current observation only."""
    randomize: dict[str, Any] = field(default_factory=dict)
    """Domain randomisation (:data:`RANDOMIZE_KEYS`): ``n_plants`` plants drawn once per
    run (seed ``randomize.seed``, default the run's seed) from the given distributions,
    each an env variant with ``n_envs / n_plants`` cars. Empty: off. Excludes
    ``env_variants``."""
    policy: str = "MlpPolicy"
    """SB3 policy name (only ``MlpPolicy``: the observation is a flat Box)."""
    policy_kwargs: dict[str, Any] = field(default_factory=dict)
    """Policy keywords (:data:`POLICY_KWARGS`); ``activation_fn`` by name."""
    hyperparameters: dict[str, Any] = field(default_factory=dict)
    """Keywords of the SB3 algorithm's constructor."""
    eval: dict[str, Any] = field(default_factory=dict)
    """Evaluation during training (:data:`EVAL_KEYS`): ``freq`` [steps], episodes per
    validation scenario, ``deterministic``, and ``scenarios`` (``"validation"``, the
    set in :mod:`agents.callbacks`, disjoint from the evaluation suite)."""
    checkpoint_freq: int = 200_000
    """Steps between checkpoints (the last one is kept, for ``--resume``)."""
    seed: int = 0
    """Seed of the run (env resets, network init, SB3)."""
    torch_threads: int = 1
    """``torch.set_num_threads`` of the training process."""
    verbose: int = 0
    """SB3 verbosity."""
    progress_bar: Any = "auto"
    """``"auto"`` (on for runs of >= 100k steps on a terminal), ``true`` or ``false``."""

    @property
    def algo_class_name(self) -> str:
        """The stable_baselines3 class name of ``algo``."""
        return ALGOS[self.algo]

    @property
    def on_policy(self) -> bool:
        """Whether the algorithm collects rollouts (PPO, A2C) rather than a replay buffer."""
        return self.algo in ON_POLICY

    def to_dict(self) -> dict[str, Any]:
        """Plain data, as written to the run folder's ``config.yml``."""
        return copy.deepcopy(dataclasses.asdict(self))

    def to_file_dict(self) -> dict[str, Any]:
        """The config as a file keyed by env id (loadable by :func:`load_config`)."""
        return {ENV_ID: self.to_dict()}


# --- loading --------------------------------------------------------------------------


def coerce_numbers(value: Any) -> Any:
    """Turn number-like strings (``"3e-4"``) into floats, recursively."""
    if isinstance(value, str) and _NUMBER.match(value.strip()):
        return float(value)
    if isinstance(value, list):
        return [coerce_numbers(v) for v in value]
    if isinstance(value, dict):
        return {k: coerce_numbers(v) for k, v in value.items()}
    return value


INSTALLED_NAME = "hps_gym_agents"
"""The import name of the ``agents/`` folder in an install (wheel or editable, setup.py)."""

CONFIG_PACKAGE = f"{INSTALLED_NAME}.configs"
"""The package of the shipped config files (the repository's ``configs/``) in an install."""

CONFIG_SUFFIXES = (".yml", ".yaml")
"""Suffixes that mark a ``--config`` value as a file path rather than a name."""


def config_root() -> Path:
    """The folder of the shipped config files (the repository's ``configs/``).

    Imported as ``hps_gym_agents`` (an install), it is the package
    :data:`CONFIG_PACKAGE`, found with :mod:`importlib.resources`; imported as
    ``agents`` from a checkout, it is the folder ``configs/`` beside ``agents/`` at
    the repository root.

    Raises:
        ConfigError: the install is zipped (the files cannot be listed).
    """
    if __package__.partition(".")[0] != INSTALLED_NAME:
        return Path(__file__).resolve().parents[1] / "configs"
    root = resources.files(CONFIG_PACKAGE)
    if not isinstance(root, Path):
        raise ConfigError(f"{CONFIG_PACKAGE} is not installed as files ({root!r}); config "
                          "names need an unzipped install")
    return root


def config_names(folder: str = "") -> list[str]:
    """Names of the shipped config files in ``configs/`` (or its subfolder ``folder``).

    Args:
        folder: A subfolder of ``configs/`` (``"search"``), or ``""`` for the top level.

    Returns:
        The file stems, sorted (``["ppo", "sac", "td3"]``).
    """
    root = config_root() / folder
    return sorted(p.stem for p in root.glob("*.yml")) if root.is_dir() else []


def config_path(config: str | Path, folder: str = "") -> Path:
    """The YAML file of a config given by path or by name.

    A :class:`~pathlib.Path`, a string ending in ``.yml``/``.yaml`` or naming an
    existing file is a path. Any other string is the name of a shipped file:
    ``"ppo"`` is ``configs/ppo.yml``; with ``folder="search"``, ``"ppo"`` is
    ``configs/search/ppo.yml``; a name may hold a subfolder (``"search/ppo"``).

    Args:
        config: A path or a name.
        folder: The subfolder of ``configs/`` names are looked up in.

    Returns:
        The file (not read).

    Raises:
        ConfigError: a path that does not exist, or an unknown name (listing the
            available names).
    """
    path = Path(config)
    if isinstance(config, Path) or path.suffix in CONFIG_SUFFIXES or path.is_file():
        if not path.is_file():
            raise ConfigError(f"config file {str(config)!r} does not exist; shipped configs "
                              f"by name: {config_names(folder)}")
        return path
    name = f"{folder}/{config}" if folder else str(config)
    file = config_root() / f"{name}.yml"
    if not file.is_file():
        parent = name.rpartition("/")[0]
        raise ConfigError(f"unknown config name {str(config)!r}; available: "
                          f"{config_names(parent)} (or give a YAML file path)")
    return file


def read_yaml(path: str | Path) -> dict[str, Any]:
    """Read a config file and return its ``HPSQuarterCar-v0`` entry (plain data).

    Raises:
        ConfigError: the file has no entry for the env id or is not a mapping.
    """
    with open(path, encoding="utf-8") as fh:
        data = yaml.safe_load(fh)
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: a config file must be a mapping keyed by env id")
    unknown = sorted(set(data) - {ENV_ID})
    if unknown:
        raise ConfigError(f"{path}: unknown env id key(s) {unknown}; expected {ENV_ID!r}")
    if ENV_ID not in data or not isinstance(data[ENV_ID], dict):
        raise ConfigError(f"{path}: no mapping under {ENV_ID!r}")
    return coerce_numbers(data[ENV_ID])


def parse_override(text: str) -> tuple[list[str], Any]:
    """Split ``"a.b.c=value"`` into the key path and the value (``yaml.safe_load``).

    Raises:
        ConfigError: no ``=`` or an empty key.
    """
    if "=" not in text:
        raise ConfigError(f"--set {text!r}: expected key=value")
    key, raw = text.split("=", 1)
    path = [p for p in key.strip().split(".")]
    if not key.strip() or any(not p for p in path):
        raise ConfigError(f"--set {text!r}: empty key")
    try:
        value = yaml.safe_load(raw) if raw.strip() else None
    except yaml.YAMLError as err:
        raise ConfigError(f"--set {key}: cannot parse value {raw!r}: {err}") from None
    return path, coerce_numbers(value)


def apply_override(data: dict[str, Any], path: list[str], value: Any) -> None:
    """Set ``data[path[0]][path[1]]... = value`` in place (intermediate mappings created).

    The top-level key must be a :class:`TrainConfig` field; deeper keys are checked by
    :func:`validate` afterwards.

    Raises:
        ConfigError: unknown top-level key, or a path through a non-mapping.
    """
    top = {f.name for f in dataclasses.fields(TrainConfig)}
    if path[0] not in top:
        raise ConfigError(f"--set: unknown config key {path[0]!r}; valid: {sorted(top)}")
    node = data
    for k, part in enumerate(path[:-1]):
        nxt = node.get(part)
        if nxt is None:
            nxt = node[part] = {}
        if not isinstance(nxt, dict):
            raise ConfigError(f"--set {'.'.join(path)}: {'.'.join(path[:k + 1])} is not a "
                              "mapping")
        node = nxt
    node[path[-1]] = value


def load_config(path: str | Path | None = None, overrides: list[str] | tuple[str, ...] = (),
                data: Mapping[str, Any] | None = None, **changes: Any) -> TrainConfig:
    """Load, override and validate a training config.

    Args:
        path: A YAML file keyed by env id, or the name of a shipped config
            (``"ppo"``: see :func:`config_path`); None with ``data``.
        overrides: ``key=value`` strings (dotted keys), applied in order.
        data: The env id entry as a mapping (instead of a file).
        **changes: Top-level keys to set last (e.g. ``seed=3``).

    Returns:
        The validated config.

    Raises:
        ConfigError: an unknown key (named) or an invalid value.
    """
    if data is None:
        if path is None:
            raise ConfigError("give a config file or data")
        data = read_yaml(config_path(path))
    entry = copy.deepcopy(dict(data))
    for text in overrides:
        apply_override(entry, *parse_override(text))
    for key, value in changes.items():
        if value is not None:
            apply_override(entry, [key], value)
    return validate(entry)


# --- validation -----------------------------------------------------------------------


def _int(name: str, value: Any, lo: int) -> int:
    if isinstance(value, float) and value.is_integer():
        value = int(value)
    if isinstance(value, bool) or not isinstance(value, int) or value < lo:
        raise ConfigError(f"{name}={value!r} must be an integer >= {lo}")
    return value


def _mapping(name: str, value: Any) -> dict[str, Any]:
    if value is None:
        return {}
    if not isinstance(value, Mapping):
        raise ConfigError(f"{name}={value!r} must be a mapping")
    return dict(value)


def validate(entry: Mapping[str, Any]) -> TrainConfig:
    """Validate one env id entry and return the :class:`TrainConfig`.

    Raises:
        ConfigError: naming the first bad key.
    """
    entry = dict(entry)
    names = [f.name for f in dataclasses.fields(TrainConfig)]
    unknown = sorted(set(entry) - set(names))
    if unknown:
        raise ConfigError(f"unknown config key(s) {unknown}; valid: {sorted(names)}")
    if "algo" not in entry:
        raise ConfigError(f"missing key 'algo' (one of {sorted(ALGOS)})")
    algo = str(entry["algo"]).lower()
    if algo not in ALGOS:
        raise ConfigError(f"algo={entry['algo']!r} is not one of {sorted(ALGOS)}")
    cfg = TrainConfig(algo=algo, **{k: v for k, v in entry.items() if k != "algo"})
    cfg.n_timesteps = _int("n_timesteps", cfg.n_timesteps, 1)
    cfg.n_envs = _int("n_envs", cfg.n_envs, 1)
    cfg.checkpoint_freq = _int("checkpoint_freq", cfg.checkpoint_freq, 1)
    cfg.seed = _int("seed", cfg.seed, 0)
    cfg.torch_threads = _int("torch_threads", cfg.torch_threads, 1)
    cfg.frame_stack = _int("frame_stack", cfg.frame_stack, 1)
    cfg.verbose = _int("verbose", cfg.verbose, 0)
    if cfg.vec_env not in VEC_ENVS:
        raise ConfigError(f"vec_env={cfg.vec_env!r} is not one of {list(VEC_ENVS)}")
    if cfg.progress_bar not in ("auto", True, False):
        raise ConfigError(f"progress_bar={cfg.progress_bar!r} must be auto, true or false")
    if cfg.policy != "MlpPolicy":
        raise ConfigError(f"policy={cfg.policy!r}: only 'MlpPolicy' (flat Box observations)")
    cfg.normalize = _check_normalize(cfg.normalize)
    cfg.env_kwargs = _mapping("env_kwargs", cfg.env_kwargs)
    cfg.env_variants = _check_variants(cfg.env_variants, cfg.n_envs)
    cfg.randomize = _check_randomize(cfg.randomize, cfg)
    _check_env_kwargs(cfg)
    cfg.eval = _check_eval(_mapping("eval", cfg.eval))
    cfg.policy_kwargs = _check_policy_kwargs(algo, _mapping("policy_kwargs", cfg.policy_kwargs))
    cfg.hyperparameters = _check_hyper(algo, _mapping("hyperparameters", cfg.hyperparameters))
    return cfg


def _check_normalize(value: Any) -> dict[str, Any] | bool:
    if isinstance(value, bool):
        return value
    spec = _mapping("normalize", value)
    unknown = sorted(set(spec) - set(NORMALIZE_KEYS))
    if unknown:
        raise ConfigError(f"unknown normalize key(s) {unknown}; valid: {list(NORMALIZE_KEYS)}")
    for k in ("norm_obs", "norm_reward"):
        if k in spec and not isinstance(spec[k], bool):
            raise ConfigError(f"normalize.{k}={spec[k]!r} must be true or false")
    for k in ("clip_obs", "clip_reward", "gamma", "epsilon"):
        if k in spec and (isinstance(spec[k], bool) or not isinstance(spec[k], (int, float))
                          or not spec[k] > 0):
            raise ConfigError(f"normalize.{k}={spec[k]!r} must be a positive number")
    return spec


def _check_variants(value: Any, n_envs: int) -> list[dict[str, Any]]:
    if value is None:
        return []
    if not isinstance(value, list) or not all(isinstance(v, Mapping) for v in value):
        raise ConfigError(f"env_variants={value!r} must be a list of mappings")
    if value and n_envs % len(value):
        raise ConfigError(f"n_envs={n_envs} must be a multiple of the {len(value)} env_variants")
    return [dict(v) for v in value]


def _check_distribution(key: str, value: Any) -> None:
    """A fixed value, a list (uniform choice) or ``{uniform|loguniform: [lo, hi]}``."""
    if isinstance(value, list):
        if not value:
            raise ConfigError(f"randomize.{key}=[] must list at least one value")
        return
    if isinstance(value, Mapping):
        if len(value) != 1 or next(iter(value)) not in ("uniform", "loguniform"):
            raise ConfigError(f"randomize.{key}={dict(value)!r}: a distribution is "
                              "{uniform: [lo, hi]} or {loguniform: [lo, hi]}")
        (kind, bounds), = value.items()
        ok = isinstance(bounds, list) and len(bounds) == 2 and all(
            isinstance(b, (int, float)) and not isinstance(b, bool) and math.isfinite(b)
            for b in bounds)
        if not ok or bounds[0] > bounds[1] or (kind == "loguniform" and bounds[0] <= 0):
            raise ConfigError(f"randomize.{key}.{kind}={bounds!r} must be [lo, hi] with "
                              f"lo <= hi{' and lo > 0' if kind == 'loguniform' else ''}")


def _check_randomize(value: Any, cfg: TrainConfig) -> dict[str, Any]:
    if not value:
        return {}
    spec = _mapping("randomize", value)
    unknown = sorted(set(spec) - set(RANDOMIZE_KEYS))
    if unknown:
        raise ConfigError(f"unknown randomize key(s) {unknown}; valid: {list(RANDOMIZE_KEYS)}")
    if cfg.env_variants:
        raise ConfigError("randomize and env_variants exclude each other: randomize draws "
                          "the variants")
    out = {**copy.deepcopy(RANDOMIZE_DEFAULTS), **spec}
    out["n_plants"] = _int("randomize.n_plants", out["n_plants"], 1)
    if cfg.n_envs % out["n_plants"]:
        raise ConfigError(f"n_envs={cfg.n_envs} must be a multiple of "
                          f"randomize.n_plants={out['n_plants']}")
    if out["seed"] is not None:
        out["seed"] = _int("randomize.seed", out["seed"], 0)
    for key in RANDOMIZE_KEYS[2:]:
        _check_distribution(key, out[key])
    from hps_gym import params

    for key, options in (("plant", params.PLANTS), ("axle", params.AXLES)):
        if isinstance(out[key], Mapping) or any(v not in options for v in _values(out[key])):
            raise ConfigError(f"randomize.{key}={out[key]!r}: choose from {list(options)}")
    for key, closed in (("load", True), ("tire_stiffness", False), ("gas_volume", False),
                        ("valve_tau", True)):
        hi = 1.0 if key == "load" else math.inf
        ok = all(isinstance(v, (int, float)) and not isinstance(v, bool)
                 and (0.0 <= v <= hi if closed else 0.0 < v < hi) for v in _values(out[key]))
        if not ok:
            raise ConfigError(f"randomize.{key}={out[key]!r} must lie in "
                              f"{'[0, 1]' if key == 'load' else '(0, inf)'}")
    return out


def _values(spec: Any) -> list[Any]:
    """The values a distribution spec can take at its ends: a list's items, a range's
    bounds, or the fixed value."""
    if isinstance(spec, list):
        return spec
    if isinstance(spec, Mapping):
        return list(next(iter(spec.values())))
    return [spec]


def _draw(rng: Any, value: Any) -> Any:
    if isinstance(value, list):
        return value[int(rng.integers(len(value)))]
    if isinstance(value, Mapping):
        (kind, (lo, hi)), = value.items()
        if kind == "loguniform":
            return float(math.exp(rng.uniform(math.log(lo), math.log(hi))))
        return float(rng.uniform(lo, hi))
    return value


def randomized_variants(spec: Mapping[str, Any], seed: int) -> list[dict[str, Any]]:
    """The env keywords of the plants a ``randomize`` spec draws.

    Each plant draws, in this order: ``plant``, ``axle``, ``load`` (payload fraction),
    ``tire_stiffness`` and ``gas_volume`` (factors on the preset's k_t and V_0, passed
    as ``car_overrides``), and ``valve_tau`` [s].

    Args:
        spec: A validated ``randomize`` mapping.
        seed: The seed used when ``spec["seed"]`` is None (the run's seed).

    Returns:
        ``spec["n_plants"]`` env keyword mappings (rounded to 4 significant digits).
    """
    import numpy as np

    from hps_gym import params

    rng = np.random.default_rng(seed if spec.get("seed") is None else spec["seed"])
    out = []
    for _ in range(spec["n_plants"]):
        plant, axle = _draw(rng, spec["plant"]), _draw(rng, spec["axle"])
        load = round(float(_draw(rng, spec["load"])), 4)
        kt, gv = _draw(rng, spec["tire_stiffness"]), _draw(rng, spec["gas_volume"])
        tau = float(f"{_draw(rng, spec['valve_tau']):.4g}")
        car = params.preset(axle, load, plant=plant)
        overrides = {"tire_stiffness": float(f"{car.tire_stiffness * kt:.4g}"),
                     "v_static": float(f"{car.strut.v_static * gv:.4g}")}
        out.append({"plant": plant, "axle": axle, "load": load, "car_overrides": overrides,
                    "valve_tau": tau})
    return out


def _check_env_kwargs(cfg: TrainConfig) -> None:
    """Validate every env variant with the env's own config class."""
    from hps_gym.envs.config import EnvConfig

    for k, kwargs in enumerate(variant_kwargs(cfg)):
        where = "env_kwargs" if not (cfg.env_variants or cfg.randomize) else \
            f"env_kwargs + {'randomize plant' if cfg.randomize else 'env_variants'}[{k}]"
        try:
            EnvConfig.coerce(kwargs)
        except ValueError as err:
            raise ConfigError(f"{where}: {err}") from None


def variant_kwargs(cfg: TrainConfig) -> list[dict[str, Any]]:
    """The env keywords of each variant (``env_kwargs`` merged with each ``env_variants``,
    or with each plant that ``randomize`` draws)."""
    variants = randomized_variants(cfg.randomize, cfg.seed) if cfg.randomize \
        else cfg.env_variants
    if not variants:
        return [copy.deepcopy(cfg.env_kwargs)]
    return [{**copy.deepcopy(cfg.env_kwargs), **copy.deepcopy(v)} for v in variants]


def _check_eval(spec: dict[str, Any]) -> dict[str, Any]:
    unknown = sorted(set(spec) - set(EVAL_KEYS))
    if unknown:
        raise ConfigError(f"unknown eval key(s) {unknown}; valid: {list(EVAL_KEYS)}")
    out = {"freq": 100_000, "n_episodes_per_scenario": 1, "deterministic": True,
           "scenarios": "validation"}
    out.update(spec)
    out["freq"] = _int("eval.freq", out["freq"], 0)
    out["n_episodes_per_scenario"] = _int("eval.n_episodes_per_scenario",
                                          out["n_episodes_per_scenario"], 1)
    if not isinstance(out["deterministic"], bool):
        raise ConfigError(f"eval.deterministic={out['deterministic']!r} must be true or false")
    if out["scenarios"] not in EVAL_SCENARIOS:
        raise ConfigError(f"eval.scenarios={out['scenarios']!r} is not one of "
                          f"{list(EVAL_SCENARIOS)}")
    return out


def _check_policy_kwargs(algo: str, spec: dict[str, Any]) -> dict[str, Any]:
    unknown = sorted(set(spec) - set(POLICY_KWARGS))
    if unknown:
        raise ConfigError(f"unknown policy_kwargs key(s) {unknown}; valid: {list(POLICY_KWARGS)}")
    accepted = set(_signature(_policy_class(algo)))
    wrong = sorted(set(spec) - accepted)
    if wrong:
        raise ConfigError(f"policy_kwargs key(s) {wrong} not accepted by the {ALGOS[algo]} policy")
    if "activation_fn" in spec and spec["activation_fn"] not in ACTIVATIONS:
        raise ConfigError(f"policy_kwargs.activation_fn={spec['activation_fn']!r} is not one of "
                          f"{sorted(ACTIVATIONS)}")
    if "net_arch" in spec:
        _check_net_arch(spec["net_arch"])
    return spec


def _check_net_arch(arch: Any) -> None:
    def layers(x: Any) -> bool:
        return isinstance(x, list) and all(isinstance(n, int) and not isinstance(n, bool)
                                           and n > 0 for n in x)

    if layers(arch):
        return
    if isinstance(arch, Mapping) and set(arch) <= {"pi", "vf", "qf"} and all(
            layers(v) for v in arch.values()):
        return
    raise ConfigError(f"policy_kwargs.net_arch={arch!r} must be a list of layer sizes or "
                      "{pi: [...], vf: [...]} / {pi: [...], qf: [...]}")


def _check_hyper(algo: str, spec: dict[str, Any]) -> dict[str, Any]:
    for k in spec:
        if k in FORBIDDEN_HYPER:
            raise ConfigError(f"hyperparameters.{k} is not allowed here: use "
                              f"{FORBIDDEN_HYPER[k]}")
    accepted = set(_signature(_algo_class(algo))) - set(FORBIDDEN_HYPER)
    unknown = sorted(set(spec) - accepted)
    if unknown:
        raise ConfigError(f"unknown hyperparameters key(s) {unknown} for {ALGOS[algo]}; valid: "
                          f"{sorted(accepted)}")
    for k in SCHEDULED:
        if k in spec:
            _check_schedule(f"hyperparameters.{k}", spec[k])
    if "train_freq" in spec:
        _check_train_freq(spec["train_freq"])
    if "action_noise" in spec and spec["action_noise"] is not None:
        _check_noise(spec["action_noise"])
    return spec


def _check_schedule(name: str, value: Any) -> None:
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        if not (math.isfinite(value) and value > 0):
            raise ConfigError(f"{name}={value!r} must be > 0")
        return
    if isinstance(value, str) and value.startswith("lin_") and _NUMBER.match(value[4:]):
        return
    if isinstance(value, Mapping):
        unknown = sorted(set(value) - {"schedule", "initial", "final"})
        if unknown:
            raise ConfigError(f"unknown {name} key(s) {unknown}; valid: schedule, initial, final")
        if value.get("schedule") not in SCHEDULES:
            raise ConfigError(f"{name}.schedule={value.get('schedule')!r} is not one of "
                              f"{list(SCHEDULES)}")
        for k in ("initial", "final"):
            v = value.get(k, 0.0 if k == "final" else None)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or v < 0:
                raise ConfigError(f"{name}.{k}={v!r} must be a number >= 0")
        return
    raise ConfigError(f"{name}={value!r} must be a number, 'lin_<number>' or "
                      "{schedule: linear, initial: x, final: y}")


def _check_train_freq(value: Any) -> None:
    if isinstance(value, int) and not isinstance(value, bool) and value > 0:
        return
    if isinstance(value, list) and len(value) == 2 and isinstance(value[0], int) \
            and value[0] > 0 and value[1] in ("step", "episode"):
        return
    raise ConfigError(f"hyperparameters.train_freq={value!r} must be a positive integer or "
                      "[n, step|episode]")


def _check_noise(value: Any) -> None:
    if not isinstance(value, Mapping) or value.get("type") not in ACTION_NOISES:
        raise ConfigError(f"hyperparameters.action_noise={value!r} must be {{type: one of "
                          f"{list(ACTION_NOISES)}, sigma: s}}")
    unknown = sorted(set(value) - {"type", "sigma", "theta"})
    if unknown:
        raise ConfigError(f"unknown hyperparameters.action_noise key(s) {unknown}")
    sigma = value.get("sigma", 0.1)
    if isinstance(sigma, bool) or not isinstance(sigma, (int, float)) or sigma < 0:
        raise ConfigError(f"hyperparameters.action_noise.sigma={sigma!r} must be >= 0")


def _signature(cls: type) -> list[str]:
    return [p for p in inspect.signature(cls.__init__).parameters if p != "self"]


def _algo_class(algo: str) -> type:
    import stable_baselines3

    return getattr(stable_baselines3, ALGOS[algo])


def _policy_class(algo: str) -> type:
    return _algo_class(algo).policy_aliases["MlpPolicy"]
