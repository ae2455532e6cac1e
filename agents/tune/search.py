"""Search files: validated YAML spaces, Optuna samplers and pruners, trial configs."""

from __future__ import annotations

import copy
import dataclasses
import inspect
import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import yaml

from ..config import (
    ConfigError,
    TrainConfig,
    apply_override,
    coerce_numbers,
    config_path,
    load_config,
    read_yaml,
)

METRICS = ("val_objective", "val_wk_ratio", "val_tire_ratio", "val_stop_time_s", "val_reward")
"""Validation figures (columns of a run's curves.csv) an objective can use; the default,
``val_objective``, is the benchmark objective on the validation split (maximised)."""
MAXIMISED = ("val_objective", "val_reward")
"""Metrics where higher is better (the study minimises their negative)."""


SEARCH_KEYS = ("base", "budget", "objective", "sampler", "pruner", "groups", "space")


DIST_KEYS = {"float": ("low", "high", "log", "step"), "int": ("low", "high", "log", "step"),
             "categorical": ("choices",)}


SAMPLERS = {"tpe": "TPESampler", "random": "RandomSampler", "cmaes": "CmaEsSampler",
            "qmc": "QMCSampler"}


PRUNERS = {"median": "MedianPruner", "percentile": "PercentilePruner",
           "hyperband": "HyperbandPruner", "successive_halving": "SuccessiveHalvingPruner",
           "threshold": "ThresholdPruner", "none": "NopPruner"}


@dataclasses.dataclass
class SearchSpec:
    """A validated search file (see :func:`load_search`)."""

    path: Path
    base_path: Path
    base: dict[str, Any]
    """The training config entry every trial starts from (plain data)."""
    budget: dict[str, Any]
    """Dotted keys set on every trial (its training budget, eval frequency...)."""
    objective: dict[str, Any]
    sampler: dict[str, Any]
    pruner: dict[str, Any]
    groups: list[str]
    """Groups searched unless ``--groups`` says otherwise."""
    space: dict[str, dict[str, dict[str, Any]]]
    """Group -> dotted config key -> distribution spec."""

    def to_dict(self) -> dict[str, Any]:
        """Plain data (stored with the study, so any worker can export its best trial)."""
        return {"base": self.base, "budget": self.budget, "objective": self.objective,
                "sampler": self.sampler, "pruner": self.pruner, "groups": self.groups,
                "space": self.space}


def _check_dist(where: str, spec: Any) -> dict[str, Any]:
    if not isinstance(spec, Mapping) or spec.get("type") not in DIST_KEYS:
        raise ConfigError(f"{where}: a distribution is a mapping with type one of "
                          f"{list(DIST_KEYS)}; got {spec!r}")
    spec = dict(spec)
    kind = spec["type"]
    unknown = sorted(set(spec) - {"type", *DIST_KEYS[kind]})
    if unknown:
        raise ConfigError(f"{where}: unknown key(s) {unknown} for type {kind}; valid: "
                          f"{list(DIST_KEYS[kind])}")
    if kind == "categorical":
        choices = spec.get("choices")
        if not isinstance(choices, list) or not choices:
            raise ConfigError(f"{where}.choices must be a non-empty list")
        return spec
    for k in ("low", "high"):
        v = spec.get(k)
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise ConfigError(f"{where}.{k}={v!r} must be a finite number")
        if kind == "int" and not float(v).is_integer():
            raise ConfigError(f"{where}.{k}={v!r} must be an integer")
    if spec["low"] > spec["high"]:
        raise ConfigError(f"{where}: low={spec['low']!r} > high={spec['high']!r}")
    if not isinstance(spec.get("log", False), bool):
        raise ConfigError(f"{where}.log must be true or false")
    if spec.get("log") and spec["low"] <= 0:
        raise ConfigError(f"{where}: log=true needs low > 0")
    if spec.get("log") and spec.get("step") is not None and kind == "float":
        raise ConfigError(f"{where}: step and log=true cannot be combined")
    return spec


def load_search(path: str | Path, overrides: list[str] | tuple[str, ...] = ()) -> SearchSpec:
    """Read and validate a search file (with ``--set`` overrides of its own keys).

    ``path`` is a file or the name of a shipped search file (``"ppo"`` is
    ``configs/search/ppo.yml``, see :func:`agents.config.config_path`).

    Format (every key but ``base`` and ``space`` optional)::

        base: ../ppo.yml              # training config the trials start from (relative)
        budget: {n_timesteps: 200000, eval.freq: 25000}   # dotted keys, every trial
        objective: {metric: val_wk_ratio,                 # METRICS, minimised
                    penalties: {val_tire_ratio: {max: 1.0, weight: 1.0}}}
        sampler: {type: tpe, n_startup_trials: 8, ...}    # SAMPLERS (+ their keywords)
        pruner: {type: median, n_warmup_steps: 50000}     # PRUNERS (+ their keywords)
        groups: [algo]                                    # searched by default
        space:
          algo:                                           # a group: dotted key -> dist
            hyperparameters.n_epochs: {type: int, low: 3, high: 15}
            hyperparameters.gamma: {type: float, low: 0.95, high: 0.999, log: false}
            policy_kwargs.net_arch: {type: categorical, choices: [[64, 64], [128, 128]]}

    Dotted keys are those of ``hps-gym train --set``; values are plain data (no eval).
    ``overrides`` (``hps-gym tune --set``) change the search file itself:
    ``budget.<dotted key>=v`` (e.g. ``budget.eval.freq=20000``), ``pruner.<key>=v``,
    ``sampler.<key>=v``, ``objective.metric=v``, ``groups=[algo,reward]``.
    A categorical choice may be any YAML value (lists, mappings): non-scalar choices
    are stored in Optuna as their flow-style YAML text.

    Raises:
        ConfigError: naming the offending key.
    """
    path = config_path(path, folder="search")
    with open(path, encoding="utf-8") as fh:
        data = coerce_numbers(yaml.safe_load(fh))
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: a search file must be a mapping")
    for text in overrides:
        _override_search(data, text)
    unknown = sorted(set(data) - set(SEARCH_KEYS))
    if unknown:
        raise ConfigError(f"{path}: unknown key(s) {unknown}; valid: {list(SEARCH_KEYS)}")
    if "base" not in data or not isinstance(data["base"], str):
        raise ConfigError(f"{path}: 'base' (the training config file, relative to the search "
                          "file) is required")
    base_path = (path.parent / data["base"]).resolve()
    base = read_yaml(base_path)
    budget = data.get("budget") or {}
    if not isinstance(budget, Mapping):
        raise ConfigError(f"{path}: budget must be a mapping of dotted keys")
    objective = {"metric": "val_wk_ratio", "penalties": {}}
    objective.update(data.get("objective") or {})
    unknown = sorted(set(objective) - {"metric", "penalties"})
    if unknown:
        raise ConfigError(f"{path}: unknown objective key(s) {unknown}; valid: metric, penalties")
    if objective["metric"] not in METRICS:
        raise ConfigError(f"{path}: objective.metric={objective['metric']!r} is not one of "
                          f"{list(METRICS)}")
    for name, pen in (objective["penalties"] or {}).items():
        if name not in METRICS or not isinstance(pen, Mapping) or set(pen) - {"max", "weight"}:
            raise ConfigError(f"{path}: objective.penalties.{name} must be a metric of "
                              f"{list(METRICS)} mapped to {{max: x, weight: w}}")
    sampler = dict(data.get("sampler") or {"type": "tpe"})
    pruner = dict(data.get("pruner") or {"type": "median"})
    if sampler.get("type") not in SAMPLERS:
        raise ConfigError(f"{path}: sampler.type={sampler.get('type')!r} is not one of "
                          f"{list(SAMPLERS)}")
    if pruner.get("type") not in PRUNERS:
        raise ConfigError(f"{path}: pruner.type={pruner.get('type')!r} is not one of "
                          f"{list(PRUNERS)}")
    space_in = data.get("space")
    if not isinstance(space_in, Mapping) or not space_in:
        raise ConfigError(f"{path}: 'space' must map group names to {{dotted key: distribution}}")
    space: dict[str, dict[str, dict[str, Any]]] = {}
    for group, dists in space_in.items():
        if not isinstance(dists, Mapping) or not dists:
            raise ConfigError(f"{path}: space.{group} must be a non-empty mapping")
        space[str(group)] = {str(k): _check_dist(f"{path}: space.{group}.{k}", v)
                             for k, v in dists.items()}
    groups = data.get("groups") or list(space)[:1]
    spec = SearchSpec(path, base_path, base, dict(budget), objective, sampler, pruner,
                      list(groups), space)
    check_groups(spec, spec.groups)
    # The base with the budget must already be a valid training config.
    base_entry(spec)
    return spec


def _override_search(data: dict[str, Any], text: str) -> None:
    """Apply one ``--set`` to a search file's data (see :func:`load_search`)."""
    from ..config import parse_override

    path, value = parse_override(text)
    top = path[0]
    if top not in SEARCH_KEYS or top in ("base", "space") or (top != "groups" and len(path) < 2):
        raise ConfigError(f"--set {text!r}: settable are budget.<key>, pruner.<key>, "
                          "sampler.<key>, objective.<key> and groups")
    if top == "groups":
        data["groups"] = value
        return
    node = data.get(top)
    if node is None:
        node = data[top] = {}
    if top == "budget":  # the rest is one dotted training-config key
        node[".".join(path[1:])] = value
        return
    for part in path[1:-1]:
        node = node.setdefault(part, {})
    node[path[-1]] = value


def check_groups(spec: SearchSpec, groups: list[str]) -> None:
    """Raise ConfigError for a group name the search file does not define."""
    bad = [g for g in groups if g not in spec.space]
    if bad:
        raise ConfigError(f"{spec.path}: unknown group(s) {bad}; defined: {list(spec.space)}")


def base_entry(spec: SearchSpec, budget: bool = True) -> dict[str, Any]:
    """The base config entry (with the tuning budget applied), validated."""
    entry = copy.deepcopy(spec.base)
    if budget:
        for key, value in spec.budget.items():
            apply_override(entry, str(key).split("."), copy.deepcopy(value))
    load_config(data=entry)
    return entry


def _encode_choice(value: Any) -> Any:
    if value is None or isinstance(value, (bool, int, float, str)):
        return value
    return yaml.safe_dump(value, default_flow_style=True).strip()


def _decode(spec: dict[str, Any], value: Any) -> Any:
    """A stored parameter value back to its config value."""
    if spec["type"] == "categorical" and any(_encode_choice(c) != c for c in spec["choices"]):
        for c in spec["choices"]:
            if _encode_choice(c) == value:
                return copy.deepcopy(c)
    return value


def suggest(trial: Any, name: str, spec: Mapping[str, Any]) -> Any:
    """Draw one value of a distribution spec from an Optuna trial (its config value)."""
    kind = spec["type"]
    if kind == "float":
        return trial.suggest_float(name, float(spec["low"]), float(spec["high"]),
                                   log=bool(spec.get("log", False)), step=spec.get("step"))
    if kind == "int":
        return trial.suggest_int(name, int(spec["low"]), int(spec["high"]),
                                 log=bool(spec.get("log", False)), step=int(spec.get("step", 1)))
    encoded = [_encode_choice(c) for c in spec["choices"]]
    return _decode(dict(spec), trial.suggest_categorical(name, encoded))


def config_with_params(base: Mapping[str, Any], space: Mapping[str, Mapping[str, Any]],
                       params: Mapping[str, Any], seed: int | None = None) -> TrainConfig:
    """A validated TrainConfig: ``base`` with the (stored) parameter values set."""
    entry = copy.deepcopy(dict(base))
    flat = {k: v for dists in space.values() for k, v in dists.items()}
    for key, value in params.items():
        if key in flat:
            apply_override(entry, key.split("."), _decode(dict(flat[key]), value))
    return load_config(data=entry, seed=seed)


def _build(module: Any, table: Mapping[str, str], spec: Mapping[str, Any], what: str,
           **extra: Any) -> Any:
    cls = getattr(module, table[spec["type"]])
    kwargs = {k: v for k, v in spec.items() if k != "type"}
    accepted = set(inspect.signature(cls.__init__).parameters) - {"self"}
    unknown = sorted(set(kwargs) - accepted)
    if unknown:
        raise ConfigError(f"{what}.{spec['type']}: unknown key(s) {unknown}; valid: "
                          f"{sorted(accepted)}")
    kwargs.update({k: v for k, v in extra.items() if k in accepted and k not in kwargs})
    return cls(**kwargs)


def make_sampler(spec: Mapping[str, Any]) -> Any:
    """The sampler of a search file (TPE with ``constant_liar`` for parallel workers)."""
    import optuna

    return _build(optuna.samplers, SAMPLERS, spec, "sampler", constant_liar=True)


def make_pruner(spec: Mapping[str, Any]) -> Any:
    """The pruner of a search file."""
    import optuna

    return _build(optuna.pruners, PRUNERS, spec, "pruner")
