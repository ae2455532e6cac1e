"""Env variants and domain randomisation: the env keywords of each group of cars.

The parallel envs are split evenly between variants: the listed ``env_variants``
(e.g. axle and load), or the plants that ``randomize`` draws once per run from
a distribution per parameter. Each variant's keywords (``env_kwargs`` merged
with the variant) are validated by the env's own config class.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Mapping
from typing import Any

from .schema import ConfigError, TrainConfig
from .values import integer, mapping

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


def check_variants(value: Any, n_envs: int) -> list[dict[str, Any]]:
    """Check ``env_variants``: a list of keyword mappings that divides ``n_envs`` evenly.

    Args:
        value: The ``env_variants`` given (None: none).
        n_envs: The number of parallel envs.

    Returns:
        The variants as a list of dicts (empty: one variant, ``env_kwargs`` alone).

    Raises:
        ConfigError: not a list of mappings, or ``n_envs`` not a multiple of its length.
    """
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


def check_randomize(value: Any, cfg: TrainConfig) -> dict[str, Any]:
    """Check ``randomize`` and complete it with :data:`RANDOMIZE_DEFAULTS`.

    Args:
        value: The ``randomize`` given (empty or None: off).
        cfg: The config, for ``n_envs`` and ``env_variants``.

    Returns:
        The full spec (every key of :data:`RANDOMIZE_KEYS`), or ``{}`` when off.

    Raises:
        ConfigError: an unknown key, ``env_variants`` given too, ``n_envs`` not a
            multiple of ``n_plants``, or a distribution out of its parameter's range.
    """
    if not value:
        return {}
    spec = mapping("randomize", value)
    unknown = sorted(set(spec) - set(RANDOMIZE_KEYS))
    if unknown:
        raise ConfigError(f"unknown randomize key(s) {unknown}; valid: {list(RANDOMIZE_KEYS)}")
    if cfg.env_variants:
        raise ConfigError("randomize and env_variants exclude each other: randomize draws "
                          "the variants")
    out = {**copy.deepcopy(RANDOMIZE_DEFAULTS), **spec}
    out["n_plants"] = integer("randomize.n_plants", out["n_plants"], 1)
    if cfg.n_envs % out["n_plants"]:
        raise ConfigError(f"n_envs={cfg.n_envs} must be a multiple of "
                          f"randomize.n_plants={out['n_plants']}")
    if out["seed"] is not None:
        out["seed"] = integer("randomize.seed", out["seed"], 0)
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


def variant_kwargs(cfg: TrainConfig) -> list[dict[str, Any]]:
    """The env keywords of each variant (``env_kwargs`` merged with each ``env_variants``,
    or with each plant that ``randomize`` draws)."""
    variants = randomized_variants(cfg.randomize, cfg.seed) if cfg.randomize \
        else cfg.env_variants
    if not variants:
        return [copy.deepcopy(cfg.env_kwargs)]
    return [{**copy.deepcopy(cfg.env_kwargs), **copy.deepcopy(v)} for v in variants]


def check_env_kwargs(cfg: TrainConfig) -> None:
    """Validate every env variant with the env's own config class
    (:class:`~hps_gym.envs.config.EnvConfig`, or a half-truck config's
    :class:`~hps_gym.half_truck.config.HalfTruckConfig`).

    Args:
        cfg: The config, with ``env_variants`` and ``randomize`` already checked.

    Raises:
        ConfigError: the env refuses a variant's keywords (the variant named).
    """
    from hps_gym.envs.config import EnvConfig
    from hps_gym.half_truck.config import HalfTruckConfig

    from .schema import HALF_TRUCK_ENV_ID

    config_class = HalfTruckConfig if cfg.env_id == HALF_TRUCK_ENV_ID else EnvConfig
    for k, kwargs in enumerate(variant_kwargs(cfg)):
        where = "env_kwargs" if not (cfg.env_variants or cfg.randomize) else \
            f"env_kwargs + {'randomize plant' if cfg.randomize else 'env_variants'}[{k}]"
        try:
            config_class.coerce(kwargs)
        except ValueError as err:
            raise ConfigError(f"{where}: {err}") from None
