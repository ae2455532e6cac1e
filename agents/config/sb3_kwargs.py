"""The Stable-Baselines3 keywords of a config: ``policy_kwargs`` and ``hyperparameters``.

Names that stand for Python objects are looked up in whitelists
(:data:`ACTIVATIONS`, :data:`SCHEDULES`, :data:`ACTION_NOISES`), never
evaluated; every key is checked against the signature of the SB3 algorithm's
or policy's constructor, and keys that the training code sets itself are
refused with the place to set them (:data:`FORBIDDEN_HYPER`).
"""

from __future__ import annotations

import importlib
import inspect
import math
from collections.abc import Mapping
from typing import Any

from .schema import ALGO_PACKAGES, ALGOS, ConfigError
from .values import NUMBER

ACTIVATIONS: dict[str, str] = {
    "tanh": "Tanh", "relu": "ReLU", "elu": "ELU", "leaky_relu": "LeakyReLU",
    "gelu": "GELU", "silu": "SiLU",
}
"""Activation names accepted in ``policy_kwargs.activation_fn`` -> ``torch.nn`` class
(an SBX algorithm's network takes the ``flax.linen`` function of the same name)."""

SCHEDULES = ("constant", "linear")
"""Schedules of ``learning_rate`` / ``clip_range``: ``{schedule: linear, initial: x,
final: y}`` (final defaults to 0) or the zoo's string ``lin_<x>``."""

SCHEDULED = ("learning_rate", "clip_range", "clip_range_vf")
"""The ``hyperparameters`` that take a schedule (:data:`SCHEDULES`) as well as a number."""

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
"""Constructor keywords refused in ``hyperparameters`` -> where they are set instead."""

POLICY_KWARGS = ("net_arch", "activation_fn", "ortho_init", "log_std_init", "full_std",
                 "use_expln", "squash_output", "n_critics", "share_features_extractor",
                 "clip_mean", "optimizer_kwargs", "use_sde")
"""Plain-data policy keywords accepted (also checked against the policy's signature)."""


def check_policy_kwargs(algo: str, spec: dict[str, Any]) -> dict[str, Any]:
    """Check ``policy_kwargs`` against :data:`POLICY_KWARGS` and the policy's signature.

    Args:
        algo: The algorithm, one of :data:`~agents.config.schema.ALGOS`.
        spec: The ``policy_kwargs`` given.

    Returns:
        ``spec``, unchanged.

    Raises:
        ConfigError: an unknown or unaccepted key, an activation not in
            :data:`ACTIVATIONS`, or a malformed ``net_arch``.
    """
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


def check_hyper(algo: str, spec: dict[str, Any]) -> dict[str, Any]:
    """Check ``hyperparameters`` against the algorithm's constructor.

    Args:
        algo: The algorithm, one of :data:`~agents.config.schema.ALGOS`.
        spec: The ``hyperparameters`` given.

    Returns:
        ``spec``, unchanged.

    Raises:
        ConfigError: a key of :data:`FORBIDDEN_HYPER`, a key the constructor does not
            accept, or a malformed schedule, ``train_freq`` or ``action_noise``.
    """
    for k in spec:
        if k in FORBIDDEN_HYPER:
            raise ConfigError(f"hyperparameters.{k} is not allowed here: use "
                              f"{FORBIDDEN_HYPER[k]}")
    accepted = set(_signature(algorithm_class(algo))) - set(FORBIDDEN_HYPER)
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
    if isinstance(value, str) and value.startswith("lin_") and NUMBER.match(value[4:]):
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


def algorithm_class(algo: str) -> type:
    """The class of a config's algorithm: SB3's, or SBX's for the ``sbx_*`` names.

    Args:
        algo: One of :data:`~agents.config.schema.ALGOS`.

    Raises:
        ConfigError: the algorithm's package is not installed (the message names the
            extra that installs it: ``sbx`` for SBX, ``agents`` for SB3 and sb3-contrib).
    """
    package = ALGO_PACKAGES.get(algo, "stable_baselines3")
    try:
        module = importlib.import_module(package)
    except ImportError as err:
        extra = "sbx" if package == "sbx" else "agents"
        raise ConfigError(f"algo={algo!r} needs the {package!r} package: "
                          f"pip install -c constraints.txt -e '.[{extra}]'") from err
    return getattr(module, ALGOS[algo])


def _policy_class(algo: str) -> type:
    return algorithm_class(algo).policy_aliases["MlpPolicy"]
