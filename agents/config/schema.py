"""What a training config is: the :class:`TrainConfig` dataclass and its one error.

A :class:`TrainConfig` is one env id entry of a config file, resolved: every field
holds plain data. :func:`~agents.config.validate.validate` builds it, checks and
completes each field, and is the only code that sets them; the training code
reads them. :class:`ConfigError` is the error of every part of the config (files,
overrides, validation), its message naming the offending key.
"""

from __future__ import annotations

import copy
import dataclasses
from dataclasses import dataclass, field
from typing import Any, ClassVar

ENV_ID = "HPSQuarterCar-v0"
"""The env id the configs are keyed by (the quarter car's, the default)."""

HALF_TRUCK_ENV_ID = "HPSHalfTruck-v0"
"""The half-truck's env id: a config keyed by it is a :class:`HalfTruckTrainConfig`."""

ENV_IDS = (ENV_ID, HALF_TRUCK_ENV_ID)
"""Every env id a config file may be keyed by."""

ALGOS: dict[str, str] = {"ppo": "PPO", "a2c": "A2C", "sac": "SAC", "td3": "TD3", "ddpg": "DDPG",
                         "crossq": "CrossQ", "sbx_td3": "TD3"}
"""Supported algorithms: config name -> class name in its package (:data:`ALGO_PACKAGES`)."""

ALGO_PACKAGES: dict[str, str] = {"crossq": "sb3_contrib", "sbx_td3": "sbx"}
"""The package of an algorithm that is not stable_baselines3's: ``sb3_contrib`` (CrossQ:
batch-normalised critics, no target networks) or ``sbx`` (SBX, the JAX implementation of
SB3's algorithms; the ``sbx`` extra)."""

ON_POLICY = ("ppo", "a2c")
"""The algorithms of :data:`ALGOS` that collect rollouts rather than a replay buffer."""

VEC_ENVS = ("batched", "dummy")
"""Values of ``vec_env`` (:attr:`TrainConfig.vec_env`)."""


class ConfigError(ValueError):
    """An invalid training config: the message names the offending key."""


@dataclass
class TrainConfig:
    """A resolved training configuration (one env id entry of a config file)."""

    env_id: ClassVar[str] = ENV_ID
    """The env trained on (not a field: the entry's key in a file)."""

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
    benchmark_env: Any = False
    """Train on the benchmark's training env (:func:`hps_gym.analysis.benchmark_env_kwargs`):
    its roads (``env_kwargs.road``) and its plants, struts and payloads (``env_variants``),
    filled in at validation (the resolved config lists them and says false). A plant name
    (``paper``, ``field``) instead of ``true``: that plant's variants only (a specialist).
    Excludes ``env_kwargs.road``, ``env_variants`` and ``randomize``."""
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
    residual: dict[str, Any] = field(default_factory=dict)
    """Residual policy over a classical law (:mod:`agents.residual`): ``law`` (an
    observation-only law key), ``scale`` (the correction's full scale), ``critic_warmup``
    (gradient updates of the critics only before the actor moves) and ``gains`` (resolved
    at validation from the plant's tuned file). Empty: a policy from scratch."""
    verbose: int = 0
    """SB3 verbosity."""
    progress_bar: Any = "auto"
    """``"auto"`` (on for runs of >= 100k steps on a terminal), ``true`` or ``false``."""

    @property
    def algo_class_name(self) -> str:
        """The class name of ``algo`` in its package (:data:`ALGO_PACKAGES`)."""
        return ALGOS[self.algo]

    @property
    def jax(self) -> bool:
        """Whether the algorithm is SBX's (JAX networks) rather than SB3's (torch)."""
        return ALGO_PACKAGES.get(self.algo) == "sbx"

    @property
    def on_policy(self) -> bool:
        """Whether the algorithm collects rollouts (PPO, A2C) rather than a replay buffer."""
        return self.algo in ON_POLICY

    def to_dict(self) -> dict[str, Any]:
        """Plain data, as written to the run folder's ``config.yml``."""
        return copy.deepcopy(dataclasses.asdict(self))

    def to_file_dict(self) -> dict[str, Any]:
        """The config as a file keyed by env id (loadable by :func:`load_config`)."""
        return {self.env_id: self.to_dict()}


@dataclass
class HalfTruckTrainConfig(TrainConfig):
    """A training config of HPSHalfTruck-v0: the same fields, ``env_kwargs`` and
    ``env_variants`` being keywords of :class:`hps_gym.half_truck.config.HalfTruckConfig`
    (``benchmark_env``: :func:`hps_gym.analysis.half_truck.scenarios.training_env_kwargs`;
    ``eval.scenarios``: the half-truck's validation roads; ``residual``: a correction per
    valve to a quarter-car law run on each strut). No ``randomize`` (quarter-car only)."""

    env_id: ClassVar[str] = HALF_TRUCK_ENV_ID
