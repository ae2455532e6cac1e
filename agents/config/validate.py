"""Validation of one env id entry into a :class:`~agents.config.schema.TrainConfig`.

Every unknown key is an error that names it, at any depth: the top-level keys
and ``normalize`` / ``eval`` here, the variants and ``randomize`` in
:mod:`~agents.config.variants`, ``env_kwargs`` by the env's own validation
(:class:`hps_gym.envs.config.EnvConfig`), ``hyperparameters`` and
``policy_kwargs`` against the SB3 constructors' signatures
(:mod:`~agents.config.sb3_kwargs`).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import Any

from .sb3_kwargs import check_hyper, check_policy_kwargs
from .schema import (
    ALGOS,
    ENV_ID,
    HALF_TRUCK_ENV_ID,
    VEC_ENVS,
    ConfigError,
    HalfTruckTrainConfig,
    TrainConfig,
)
from .values import integer, mapping
from .variants import check_env_kwargs, check_randomize, check_variants

NORMALIZE_KEYS = ("norm_obs", "norm_reward", "clip_obs", "clip_reward", "gamma", "epsilon")
"""Keys of a ``normalize`` mapping (VecNormalize keywords)."""

EVAL_KEYS = ("freq", "n_episodes_per_scenario", "deterministic", "scenarios")
"""Keys of ``eval`` (:attr:`~agents.config.schema.TrainConfig.eval`)."""

EVAL_SCENARIOS = ("validation", "validation_small", "suite", "suite_paper", "suite_field")
"""Validation sets (:func:`agents.callbacks.validation_scenarios`)."""

HALF_TRUCK_EVAL_SCENARIOS = ("suite", "suite_paper", "suite_field")
"""The validation sets of a half-truck config: the half-truck's validation roads
(:func:`hps_gym.analysis.half_truck.scenarios.validation`), both plants or one."""

HALF_TRUCK_EXCLUDED = ("randomize",)
"""Keys a half-truck config may not set (quarter-car only)."""


def validate(entry: Mapping[str, Any], env_id: str = ENV_ID) -> TrainConfig:
    """Validate one env id entry and return the :class:`TrainConfig`.

    Args:
        entry: The entry's keys (plain data, as read from a file and overridden).
        env_id: The entry's env: ``HPSQuarterCar-v0`` or ``HPSHalfTruck-v0`` (a
            :class:`~agents.config.schema.HalfTruckTrainConfig`).

    Returns:
        The config, every field checked and completed with its defaults.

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
    half = env_id == HALF_TRUCK_ENV_ID
    if not half and env_id != ENV_ID:
        raise ConfigError(f"env id {env_id!r} is not one of {[ENV_ID, HALF_TRUCK_ENV_ID]}")
    if half:
        taken = [k for k in HALF_TRUCK_EXCLUDED if entry.get(k)]
        if taken:
            raise ConfigError(f"{taken} are quarter-car only: not allowed in a "
                              f"{HALF_TRUCK_ENV_ID} config")
    cls = HalfTruckTrainConfig if half else TrainConfig
    cfg = cls(algo=algo, **{k: v for k, v in entry.items() if k != "algo"})
    cfg.n_timesteps = integer("n_timesteps", cfg.n_timesteps, 1)
    cfg.n_envs = integer("n_envs", cfg.n_envs, 1)
    cfg.checkpoint_freq = integer("checkpoint_freq", cfg.checkpoint_freq, 1)
    cfg.seed = integer("seed", cfg.seed, 0)
    cfg.torch_threads = integer("torch_threads", cfg.torch_threads, 1)
    cfg.frame_stack = integer("frame_stack", cfg.frame_stack, 1)
    cfg.verbose = integer("verbose", cfg.verbose, 0)
    if cfg.vec_env not in VEC_ENVS:
        raise ConfigError(f"vec_env={cfg.vec_env!r} is not one of {list(VEC_ENVS)}")
    if cfg.progress_bar not in ("auto", True, False):
        raise ConfigError(f"progress_bar={cfg.progress_bar!r} must be auto, true or false")
    if cfg.policy != "MlpPolicy":
        raise ConfigError(f"policy={cfg.policy!r}: only 'MlpPolicy' (flat Box observations)")
    cfg.normalize = _check_normalize(cfg.normalize)
    cfg.env_kwargs = mapping("env_kwargs", cfg.env_kwargs)
    _expand_benchmark_env(cfg)
    cfg.env_variants = check_variants(cfg.env_variants, cfg.n_envs)
    cfg.randomize = check_randomize(cfg.randomize, cfg)
    check_env_kwargs(cfg)
    cfg.eval = _check_eval(mapping("eval", cfg.eval), half)
    cfg.policy_kwargs = check_policy_kwargs(algo, mapping("policy_kwargs", cfg.policy_kwargs))
    cfg.hyperparameters = check_hyper(algo, mapping("hyperparameters", cfg.hyperparameters))
    cfg.residual = _check_residual(cfg)
    return cfg


def _check_residual(cfg: TrainConfig) -> dict[str, Any]:
    """``residual``: checked, its law's gains resolved (:func:`agents.residual.check_residual`)."""
    if not cfg.residual:
        return {}
    from ..residual import check_residual
    from .variants import variant_kwargs

    variants = variant_kwargs(cfg)
    plants = {v.get("plant", "paper") for v in variants}
    try:
        return check_residual(cfg.residual, cfg.algo, plants, variants[0], cfg.env_id)
    except ValueError as err:
        raise ConfigError(str(err)) from None


def _expand_benchmark_env(cfg: TrainConfig) -> None:
    """``benchmark_env: true``: the benchmark's training roads and variants, filled in."""
    plant = None
    if isinstance(cfg.benchmark_env, str):
        from hps_gym import params

        if cfg.benchmark_env not in params.PLANTS:
            raise ConfigError(f"benchmark_env={cfg.benchmark_env!r} must be true, false or a "
                              f"plant ({sorted(params.PLANTS)})")
        plant = cfg.benchmark_env
    elif not isinstance(cfg.benchmark_env, bool):
        raise ConfigError(f"benchmark_env={cfg.benchmark_env!r} must be true or false")
    elif not cfg.benchmark_env:
        return
    taken = [k for k, v in (("env_kwargs.road", "road" in cfg.env_kwargs),
                            ("env_kwargs.variants", "variants" in cfg.env_kwargs),
                            ("env_variants", bool(cfg.env_variants)),
                            ("randomize", bool(cfg.randomize))) if v]
    if taken:
        raise ConfigError(f"benchmark_env: true sets the roads and the variants; remove {taken}")
    if cfg.env_id == HALF_TRUCK_ENV_ID:
        from hps_gym.analysis.half_truck.scenarios import training_env_kwargs as benchmark
    else:
        from hps_gym.analysis import benchmark_env_kwargs as benchmark

    bench = benchmark()
    cfg.env_kwargs = {**cfg.env_kwargs, "road": bench["road"]}
    cfg.env_variants = [dict(v) for v in bench["variants"]
                        if plant is None or v["plant"] == plant]
    cfg.benchmark_env = False


def _check_normalize(value: Any) -> dict[str, Any] | bool:
    if isinstance(value, bool):
        return value
    spec = mapping("normalize", value)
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


def _check_eval(spec: dict[str, Any], half_truck: bool = False) -> dict[str, Any]:
    unknown = sorted(set(spec) - set(EVAL_KEYS))
    if unknown:
        raise ConfigError(f"unknown eval key(s) {unknown}; valid: {list(EVAL_KEYS)}")
    out = {"freq": 100_000, "n_episodes_per_scenario": 1, "deterministic": True,
           "scenarios": "suite" if half_truck else "validation"}
    out.update(spec)
    out["freq"] = integer("eval.freq", out["freq"], 0)
    out["n_episodes_per_scenario"] = integer("eval.n_episodes_per_scenario",
                                             out["n_episodes_per_scenario"], 1)
    if not isinstance(out["deterministic"], bool):
        raise ConfigError(f"eval.deterministic={out['deterministic']!r} must be true or false")
    valid = HALF_TRUCK_EVAL_SCENARIOS if half_truck else EVAL_SCENARIOS
    if out["scenarios"] not in valid:
        raise ConfigError(f"eval.scenarios={out['scenarios']!r} is not one of {list(valid)}")
    return out
