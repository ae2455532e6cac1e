"""Config -> vectorised env and SB3 model.

The training env is the native batched env through ``agents.vec_adapter`` when
``vec_env: batched`` and the adapter is importable (one numba call steps all
cars), otherwise SB3's DummyVecEnv over ``gym.make`` (always for an
``HPSHalfTruck-v0`` config: the adapter is the quarter car's). With ``env_variants``
(e.g. both axles and both loads) one vector env is built per variant and they
are concatenated (:class:`ConcatVecEnv`). Then VecMonitor (episode returns) and
VecNormalize (as configured).
"""

from __future__ import annotations

import copy
import importlib.util
from collections.abc import Callable
from typing import Any

import gymnasium as gym
import numpy as np
from stable_baselines3.common.vec_env import (
    DummyVecEnv,
    VecEnv,
    VecFrameStack,
    VecMonitor,
    VecNormalize,
)

from .config import ACTIVATIONS, ENV_ID, TrainConfig, variant_kwargs

__all__ = ["ConcatVecEnv", "build_model", "make_vec_env", "normalize_kwargs",
           "resolve_hyperparameters", "resolve_policy_kwargs"]


# --- envs -----------------------------------------------------------------------------


def _env_fn(kwargs: dict[str, Any], env_id: str = ENV_ID) -> Callable[[], gym.Env]:
    def make() -> gym.Env:
        import hps_gym  # noqa: F401  (registers the env)

        return gym.make(env_id, **copy.deepcopy(kwargs))

    return make


def _batched(kwargs: dict[str, Any], n: int) -> VecEnv | None:
    """The native vector env wrapped as an SB3 VecEnv, or None if unavailable."""
    if importlib.util.find_spec(f"{__package__}.vec_adapter") is None:
        return None
    from . import vec_adapter

    return vec_adapter.make_sb3_vec_env(n, n_threads=1, **copy.deepcopy(kwargs))


def _one_vec_env(kwargs: dict[str, Any], n: int, kind: str, env_id: str = ENV_ID) -> VecEnv:
    if env_id != ENV_ID:  # the batched adapter is the quarter car's
        return DummyVecEnv([_env_fn(kwargs, env_id) for _ in range(n)])
    if kind == "batched":
        venv = _batched(kwargs, n)
        if venv is not None:
            return venv
    return DummyVecEnv([_env_fn(kwargs) for _ in range(n)])


def make_vec_env(cfg: TrainConfig, seed: int, n_envs: int | None = None,
                 kind: str | None = None) -> VecEnv:
    """The raw (un-normalised, monitored) training vector env of a config.

    Args:
        cfg: The training config.
        seed: Seed of the env resets (car k of the whole batch is seeded ``seed + k``).
        n_envs: Number of cars (default ``cfg.n_envs``).
        kind: ``"batched"`` or ``"dummy"`` (default ``cfg.vec_env``).

    Returns:
        A VecMonitor-wrapped VecEnv (in a VecFrameStack when ``cfg.frame_stack`` > 1),
        seeded.
    """
    n = cfg.n_envs if n_envs is None else n_envs
    variants = variant_kwargs(cfg)
    per = max(1, n // len(variants))
    parts = [_one_vec_env(kw, per, kind or cfg.vec_env, cfg.env_id) for kw in variants]
    if cfg.residual:  # the law runs inside each variant's env, on its raw observations
        from .residual import ResidualVecEnv
        from .residual_policy import residual_law

        parts = [ResidualVecEnv(p, residual_law(cfg.residual, kw, cfg.env_id))
                 for p, kw in zip(parts, variants)]
    venv = parts[0] if len(parts) == 1 else ConcatVecEnv(parts)
    venv = VecMonitor(venv)
    if cfg.frame_stack > 1:
        venv = VecFrameStack(venv, cfg.frame_stack)
    venv.seed(seed)
    return venv


def normalize_kwargs(cfg: TrainConfig) -> dict[str, Any] | None:
    """VecNormalize keywords of a config (None: no normalisation)."""
    if cfg.normalize is False:
        return None
    spec = {} if cfg.normalize is True else dict(cfg.normalize)
    spec.setdefault("norm_obs", True)
    spec.setdefault("norm_reward", False)
    if "gamma" not in spec and "gamma" in cfg.hyperparameters:
        spec["gamma"] = cfg.hyperparameters["gamma"]
    return spec


def wrap_normalize(venv: VecEnv, cfg: TrainConfig) -> VecEnv:
    """Wrap in VecNormalize as configured (no-op when normalisation is off)."""
    spec = normalize_kwargs(cfg)
    return venv if spec is None else VecNormalize(venv, **spec)


class ConcatVecEnv(VecEnv):
    """Several VecEnvs with the same spaces side by side, as one VecEnv.

    Args:
        venvs: The parts; their envs are numbered in order.
    """

    def __init__(self, venvs: list[VecEnv]) -> None:
        self.venvs = venvs
        self.bounds = np.cumsum([0] + [v.num_envs for v in venvs])
        first = venvs[0]
        super().__init__(int(self.bounds[-1]), first.observation_space, first.action_space)

    def _split(self, indices: Any) -> list[tuple[VecEnv, list[int]]]:
        idx = self._get_indices(indices)
        out = []
        for k, v in enumerate(self.venvs):
            lo, hi = self.bounds[k], self.bounds[k + 1]
            local = [int(i - lo) for i in idx if lo <= i < hi]
            if local:
                out.append((v, local))
        return out

    def reset(self) -> np.ndarray:
        """Reset every part (seeds and options forwarded)."""
        for k, v in enumerate(self.venvs):
            lo, hi = self.bounds[k], self.bounds[k + 1]
            if any(s is not None for s in self._seeds[lo:hi]):
                v.seed(self._seeds[lo])
            v.set_options(self._options[lo:hi])
        self._reset_seeds()
        self._reset_options()
        return np.concatenate([v.reset() for v in self.venvs])

    def step_async(self, actions: np.ndarray) -> None:
        """Send each part its slice of the actions."""
        for k, v in enumerate(self.venvs):
            v.step_async(actions[self.bounds[k]:self.bounds[k + 1]])

    def step_wait(self) -> Any:
        """Concatenate the parts' results."""
        results = [v.step_wait() for v in self.venvs]
        obs = np.concatenate([r[0] for r in results])
        rew = np.concatenate([r[1] for r in results])
        done = np.concatenate([r[2] for r in results])
        infos = [info for r in results for info in r[3]]
        return obs, rew, done, infos

    def seed(self, seed: int | None = None) -> list[int | None]:
        """Seed part k's env j with ``seed + offset_k + j``."""
        if seed is None:
            return [None] * self.num_envs
        out: list[int | None] = []
        for k, v in enumerate(self.venvs):
            out += list(v.seed(int(seed + self.bounds[k])))
        return out

    def close(self) -> None:
        """Close every part."""
        for v in self.venvs:
            v.close()

    def get_attr(self, attr_name: str, indices: Any = None) -> list[Any]:
        """Attribute from the selected envs."""
        return [x for v, loc in self._split(indices) for x in v.get_attr(attr_name, loc)]

    def set_attr(self, attr_name: str, value: Any, indices: Any = None) -> None:
        """Set an attribute on the selected envs."""
        for v, loc in self._split(indices):
            v.set_attr(attr_name, value, loc)

    def env_method(self, method_name: str, *method_args: Any, indices: Any = None,
                   **method_kwargs: Any) -> list[Any]:
        """Call a method on the selected envs."""
        return [x for v, loc in self._split(indices)
                for x in v.env_method(method_name, *method_args, indices=loc, **method_kwargs)]

    def env_is_wrapped(self, wrapper_class: type, indices: Any = None) -> list[bool]:
        """Whether the selected envs are wrapped."""
        return [x for v, loc in self._split(indices)
                for x in v.env_is_wrapped(wrapper_class, loc)]

    def get_images(self) -> list[Any]:
        """Images of every part."""
        return [x for v in self.venvs for x in v.get_images()]


# --- models ---------------------------------------------------------------------------


def _schedule(value: Any) -> Any:
    """A number, or a callable progress_remaining -> value for a schedule spec."""
    if isinstance(value, str) and value.startswith("lin_"):
        value = {"schedule": "linear", "initial": float(value[4:]), "final": 0.0}
    if not isinstance(value, dict):
        return float(value)
    initial = float(value["initial"])
    if value["schedule"] == "constant":
        return initial
    final = float(value.get("final", 0.0))
    return LinearSchedule(initial, final)


class LinearSchedule:
    """Linear from ``initial`` (progress_remaining 1) to ``final`` (0); picklable."""

    def __init__(self, initial: float, final: float) -> None:
        self.initial, self.final = initial, final

    def __call__(self, progress_remaining: float) -> float:
        """The value at this point of training."""
        return self.final + progress_remaining * (self.initial - self.final)


def resolve_hyperparameters(cfg: TrainConfig, n_actions: int = 1) -> dict[str, Any]:
    """SB3 constructor keywords from the plain-data hyperparameters."""
    from stable_baselines3.common.noise import NormalActionNoise, OrnsteinUhlenbeckActionNoise

    hp = copy.deepcopy(cfg.hyperparameters)
    for key in ("learning_rate", "clip_range", "clip_range_vf"):
        if key in hp and hp[key] is not None:
            hp[key] = _schedule(hp[key])
    if isinstance(hp.get("train_freq"), list):
        hp["train_freq"] = (int(hp["train_freq"][0]), str(hp["train_freq"][1]))
    noise = hp.get("action_noise")
    if isinstance(noise, dict):
        sigma = float(noise.get("sigma", 0.1)) * np.ones(n_actions)
        if noise["type"] == "normal":
            hp["action_noise"] = NormalActionNoise(np.zeros(n_actions), sigma)
        else:
            hp["action_noise"] = OrnsteinUhlenbeckActionNoise(
                np.zeros(n_actions), sigma, theta=float(noise.get("theta", 0.15)))
    return hp


def resolve_policy_kwargs(cfg: TrainConfig) -> dict[str, Any]:
    """Policy keywords with ``activation_fn`` mapped to its torch class (an SBX
    algorithm's: the ``flax.linen`` function of that name)."""
    pk = copy.deepcopy(cfg.policy_kwargs)
    if "activation_fn" in pk and cfg.jax:
        import flax.linen

        pk["activation_fn"] = getattr(flax.linen, pk["activation_fn"])
    elif "activation_fn" in pk:
        import torch.nn as nn

        pk["activation_fn"] = getattr(nn, ACTIVATIONS[pk["activation_fn"]])
    if isinstance(pk.get("net_arch"), dict):
        pk["net_arch"] = dict(pk["net_arch"])
    return pk


def algo_class(cfg: TrainConfig) -> type:
    """The algorithm class of a config (a residual config: :class:`ResidualTD3`, or
    :class:`~agents.residual_sbx.ResidualSbxTD3` of its ``actor_l2`` for ``sbx_td3``)."""
    from .config.sb3_kwargs import algorithm_class

    if cfg.residual and cfg.jax:
        from .residual_sbx import residual_sbx_td3

        return residual_sbx_td3(float(cfg.residual.get("actor_l2", 0.0)))
    if cfg.residual:
        from .residual import ResidualTD3

        return ResidualTD3
    return algorithm_class(cfg.algo)


def build_model(cfg: TrainConfig, env: VecEnv, seed: int,
                tensorboard_log: str | None = None) -> Any:
    """A new SB3 model for a config on an (already normalised) env."""
    cls = algo_class(cfg)
    n_actions = int(np.prod(env.action_space.shape or (1,)))
    extra = {k: cfg.residual[k] for k in ("critic_warmup", "actor_l2", "actor_lr_factor")
             if k in cfg.residual}
    return cls(cfg.policy, env, seed=seed, verbose=cfg.verbose, device="cpu",
               tensorboard_log=tensorboard_log, policy_kwargs=resolve_policy_kwargs(cfg),
               **resolve_hyperparameters(cfg, n_actions), **extra)
