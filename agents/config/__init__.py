"""Training configurations: zoo-style YAML, strictly validated, no ``eval``.

A config file is keyed by env id (``HPSQuarterCar-v0``, or ``HPSHalfTruck-v0``: a
:class:`HalfTruckTrainConfig`, its env keywords the half-truck's), in the manner of
rl-baselines3-zoo::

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
never evaluated. Every unknown key is an error (:class:`ConfigError`) that
names it, at any depth.

A config is given by path or by name: a bare name (``"ppo"``, ``"search/ppo"``)
is a file shipped in the repository's ``configs/`` folder, installed as the
package ``hps_gym_agents.configs``. Command-line overrides (``--set key=value``)
address one key with a dotted path (``hyperparameters.learning_rate=1.0e-4``);
the value is parsed with ``yaml.safe_load`` and the result validated again.

Every name is importable from this package; the modules, each importing only
those before it: :mod:`~agents.config.schema` (:class:`TrainConfig`,
:class:`ConfigError`, the algorithms), :mod:`~agents.config.values` (number-like
strings, single-value checks), :mod:`~agents.config.files` (the shipped folder,
names to paths, reading a file), :mod:`~agents.config.overrides` (``--set``),
:mod:`~agents.config.variants` (env variants and domain randomisation),
:mod:`~agents.config.sb3_kwargs` (``policy_kwargs`` and ``hyperparameters``
against SB3), :mod:`~agents.config.validate` (one entry into a
:class:`TrainConfig`) and :mod:`~agents.config.loading` (:func:`load_config`:
file, overrides, validation).
"""

from __future__ import annotations

from .files import (
    CONFIG_PACKAGE,
    CONFIG_SUFFIXES,
    INSTALLED_NAME,
    config_names,
    config_path,
    config_root,
    read_config,
    read_yaml,
)
from .loading import load_config
from .overrides import apply_override, parse_override
from .sb3_kwargs import (
    ACTION_NOISES,
    ACTIVATIONS,
    FORBIDDEN_HYPER,
    POLICY_KWARGS,
    SCHEDULED,
    SCHEDULES,
)
from .schema import (
    ALGOS,
    ENV_ID,
    ENV_IDS,
    HALF_TRUCK_ENV_ID,
    ON_POLICY,
    VEC_ENVS,
    ConfigError,
    HalfTruckTrainConfig,
    TrainConfig,
)
from .validate import (
    EVAL_KEYS,
    EVAL_SCENARIOS,
    HALF_TRUCK_EVAL_SCENARIOS,
    NORMALIZE_KEYS,
    validate,
)
from .values import coerce_numbers
from .variants import RANDOMIZE_DEFAULTS, RANDOMIZE_KEYS, randomized_variants, variant_kwargs

__all__ = [
    "ACTION_NOISES",
    "ACTIVATIONS",
    "ALGOS",
    "CONFIG_PACKAGE",
    "CONFIG_SUFFIXES",
    "ConfigError",
    "ENV_ID",
    "ENV_IDS",
    "EVAL_KEYS",
    "EVAL_SCENARIOS",
    "FORBIDDEN_HYPER",
    "HALF_TRUCK_ENV_ID",
    "HALF_TRUCK_EVAL_SCENARIOS",
    "HalfTruckTrainConfig",
    "INSTALLED_NAME",
    "NORMALIZE_KEYS",
    "ON_POLICY",
    "POLICY_KWARGS",
    "RANDOMIZE_DEFAULTS",
    "RANDOMIZE_KEYS",
    "SCHEDULED",
    "SCHEDULES",
    "TrainConfig",
    "VEC_ENVS",
    "apply_override",
    "coerce_numbers",
    "config_names",
    "config_path",
    "config_root",
    "load_config",
    "parse_override",
    "randomized_variants",
    "read_config",
    "read_yaml",
    "validate",
    "variant_kwargs",
]
