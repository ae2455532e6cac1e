"""Residual RL over a tuned classical law: the env wrapper, the TD3 variant, the spec.

A config with a ``residual`` section (``{law, scale, critic_warmup, gains}``) trains a
correction to the law instead of a policy from scratch:

* :class:`ResidualVecEnv` runs the law batched inside the training env: the agent's action
  ``r`` in [-1, 1] becomes the env action ``clip(law(obs) + scale r, -1, 1)``
  (:func:`hps_gym.controllers.residual.residual_action`), the law reading the raw
  observation of each car;
* :class:`ResidualTD3` is SB3's TD3 whose actor's last layer starts at zero (so the
  untrained agent *is* the law), whose exploration before ``learning_starts`` is the
  law plus the action noise (not uniform random corrections), and whose first
  ``critic_warmup`` gradient updates train the critics only, on the law's own
  transitions, before the actor moves;
* the export (``agents.pretrained``) stores the spec beside the network, so a shipped
  residual agent computes the law itself.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
import torch as th
import torch.nn.functional as F
from stable_baselines3 import TD3
from stable_baselines3.common.utils import polyak_update
from stable_baselines3.common.vec_env import VecEnv, VecEnvWrapper

from hps_gym import HALF_TRUCK_ENV_ID
from hps_gym.controllers.residual import ResidualLaw, base_actions, residual_action

__all__ = ["RESIDUAL_KEYS", "ResidualTD3", "ResidualVecEnv", "ScenarioLaws", "zero_last_layer"]

RESIDUAL_KEYS = ("law", "scale", "critic_warmup", "gains", "actor_l2", "actor_lr_factor")
"""Keys of a config's ``residual`` section."""


class ResidualVecEnv(VecEnvWrapper):
    """The law plus the agent's scaled correction as the env action.

    Args:
        venv: The raw (un-normalised) vector env of one plant variant.
        law: The residual spec's law (a :class:`ResidualLaw`; its own residual unused).
    """

    def __init__(self, venv: VecEnv, law: ResidualLaw) -> None:
        super().__init__(venv)
        self.law = law
        self._obs: np.ndarray | None = None

    def reset(self) -> np.ndarray:
        """Reset, keeping the observations the law reads next."""
        obs = self.venv.reset()
        self._obs = np.asarray(obs)
        return obs

    def step_async(self, actions: np.ndarray) -> None:
        """Send ``clip(law(obs) + scale * actions, -1, 1)``."""
        assert self._obs is not None, "reset before step"
        env_actions = residual_action(base_actions(self.law.base, self._obs), actions,
                                      self.law.scale)
        self.venv.step_async(env_actions)

    def step_wait(self) -> Any:
        """Step, keeping the new observations (already reset where an episode ended)."""
        obs, rew, done, infos = self.venv.step_wait()
        self._obs = np.asarray(obs)
        return obs, rew, done, infos


def zero_last_layer(mu: th.nn.Module) -> None:
    """Set the last linear layer of an actor network to zero (weights and bias)."""
    last = [m for m in mu.modules() if isinstance(m, th.nn.Linear)][-1]
    with th.no_grad():
        last.weight.zero_()
        last.bias.zero_()


class ResidualTD3(TD3):
    """TD3 for a residual over a law: zero-initialised actor, critic warm-up.

    Args:
        *args: TD3's.
        critic_warmup: Gradient updates that train the critics only (the actor and its
            target stay at their initial, zero-output weights).
        actor_l2: Weight of the mean squared correction in the actor's loss; with it, the
            Q term is divided by the batch's mean |Q| (as TD3+BC, Fujimoto & Gu 2021), so
            the weight is scale-free: the correction leaves zero only where the critic
            sees a gain worth it. 0: TD3's loss.
        actor_lr_factor: The actor's learning rate as a multiple of the critic's.
        **kwargs: TD3's.
    """

    def __init__(self, *args: Any, critic_warmup: int = 0, actor_l2: float = 0.0,
                 actor_lr_factor: float = 1.0, **kwargs: Any) -> None:
        self.critic_warmup = int(critic_warmup)
        self.actor_l2 = float(actor_l2)
        self.actor_lr_factor = float(actor_lr_factor)
        super().__init__(*args, **kwargs)

    def _setup_model(self) -> None:
        super()._setup_model()
        zero_last_layer(self.actor.mu)
        zero_last_layer(self.actor_target.mu)

    def _sample_action(self, learning_starts: int, action_noise: Any = None,
                       n_envs: int = 1) -> tuple[np.ndarray, np.ndarray]:
        # never uniform random corrections: the policy (zero at first = the law) + noise
        return super()._sample_action(0, action_noise, n_envs)

    def train(self, gradient_steps: int, batch_size: int = 100) -> None:
        """TD3's update (SB3 2.x), the actor held still for the first ``critic_warmup``."""
        self.policy.set_training_mode(True)
        self._update_learning_rate([self.actor.optimizer, self.critic.optimizer])
        for group in self.actor.optimizer.param_groups:
            group["lr"] = group["lr"] * self.actor_lr_factor
        actor_losses, critic_losses = [], []
        for _ in range(gradient_steps):
            self._n_updates += 1
            data = self.replay_buffer.sample(batch_size, env=self._vec_normalize_env)
            discounts = data.discounts if data.discounts is not None else self.gamma
            with th.no_grad():
                noise = data.actions.clone().data.normal_(0, self.target_policy_noise)
                noise = noise.clamp(-self.target_noise_clip, self.target_noise_clip)
                next_actions = (self.actor_target(data.next_observations) + noise).clamp(-1, 1)
                next_q = th.cat(self.critic_target(data.next_observations, next_actions), dim=1)
                next_q, _ = th.min(next_q, dim=1, keepdim=True)
                target_q = data.rewards + (1 - data.dones) * discounts * next_q
            current_q = self.critic(data.observations, data.actions)
            critic_loss = sum(F.mse_loss(q, target_q) for q in current_q)
            critic_losses.append(float(critic_loss.item()))
            self.critic.optimizer.zero_grad()
            critic_loss.backward()
            self.critic.optimizer.step()
            if self._n_updates % self.policy_delay == 0:
                warm = self._n_updates <= self.critic_warmup
                if not warm:
                    pi = self.actor(data.observations)
                    q = self.critic.q1_forward(data.observations, pi)
                    if self.actor_l2 > 0.0:
                        actor_loss = -q.mean() / q.abs().mean().detach().clamp_min(1e-6) \
                            + self.actor_l2 * (pi ** 2).mean()
                    else:
                        actor_loss = -q.mean()
                    actor_losses.append(float(actor_loss.item()))
                    self.actor.optimizer.zero_grad()
                    actor_loss.backward()
                    self.actor.optimizer.step()
                polyak_update(self.critic.parameters(), self.critic_target.parameters(), self.tau)
                polyak_update(self.critic_batch_norm_stats, self.critic_batch_norm_stats_target,
                              1.0)
                if not warm:
                    polyak_update(self.actor.parameters(), self.actor_target.parameters(),
                                  self.tau)
                    polyak_update(self.actor_batch_norm_stats,
                                  self.actor_batch_norm_stats_target, 1.0)
        self.logger.record("train/n_updates", self._n_updates, exclude="tensorboard")
        if actor_losses:
            self.logger.record("train/actor_loss", float(np.mean(actor_losses)))
        self.logger.record("train/critic_loss", float(np.mean(critic_losses)))


def check_residual(value: Any, algo: str, plants: set[str], env_kwargs: Mapping[str, Any],
                   env_id: str = "HPSQuarterCar-v0") -> dict[str, Any]:
    """Check a config's ``residual`` section and resolve the law's gains into it.

    Args:
        value: The section given (empty or None: no residual).
        algo: The config's algorithm (``td3`` or ``sbx_td3``).
        plants: The plants trained on (exactly one: the gains are per plant).
        env_kwargs: Env keywords of one variant (the plant and observation).
        env_id: The config's env; ``HPSHalfTruck-v0``: the law runs on each strut, its
            gains (one set for both struts, as the half-truck's tuning has them) resolved
            over the plant's quarter-car file.

    Returns:
        ``{law, scale, critic_warmup, gains}``, every gain of the law given explicitly (the
        plant's tuned file, then the section's ``gains``), or ``{}``.

    Raises:
        ValueError: an unknown key, a bad value, an unknown law, another algorithm than
            TD3 (SB3's or SBX's), or several plants.
    """
    from hps_gym.controllers.residual import check_base, resolved_gains

    if not value:
        return {}
    if not isinstance(value, Mapping):
        raise ValueError(f"residual={value!r} must be a mapping")
    unknown = sorted(set(value) - set(RESIDUAL_KEYS))
    if unknown:
        raise ValueError(f"unknown residual key(s) {unknown}; valid: {list(RESIDUAL_KEYS)}")
    if algo not in ("td3", "sbx_td3"):
        raise ValueError(f"residual: algo={algo!r}; only td3 (ResidualTD3) or sbx_td3 "
                         "(ResidualSbxTD3)")
    if len(plants) != 1:
        raise ValueError(f"residual: train on one plant (the law's gains are per plant); "
                         f"got {sorted(plants)}")
    if "law" not in value:
        raise ValueError("residual.law is missing")
    law = str(value["law"])
    check_base(law)
    scale = value.get("scale", 0.5)
    if isinstance(scale, bool) or not isinstance(scale, (int, float)) \
            or not (math.isfinite(scale) and 0.0 < scale <= 2.0):
        raise ValueError(f"residual.scale={scale!r} must be a number in (0, 2]")
    warm = value.get("critic_warmup", 0)
    if isinstance(warm, bool) or not isinstance(warm, int) or warm < 0:
        raise ValueError(f"residual.critic_warmup={warm!r} must be an integer >= 0")
    extra = {}
    for key, default in (("actor_l2", 0.0), ("actor_lr_factor", 1.0)):
        v = value.get(key, default)
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not (
                math.isfinite(v) and v >= 0.0):
            raise ValueError(f"residual.{key}={v!r} must be a number >= 0")
        extra[key] = float(v)
    gains = value.get("gains") or {}
    if not isinstance(gains, Mapping):
        raise ValueError(f"residual.gains={gains!r} must be a mapping")
    env = {"plant": next(iter(plants))} if env_id == HALF_TRUCK_ENV_ID else dict(env_kwargs)
    return {"law": law, "scale": float(scale), "critic_warmup": int(warm), **extra,
            "gains": resolved_gains(law, env, gains)}


class ScenarioLaws:
    """A residual law on a batch whose rows are different cars (one per scenario).

    A law bound to the car (:attr:`ResidualLaw.bound`) is built once per distinct car of
    ``scenarios`` (:meth:`ResidualLaw.for_env`); each row's base action is its own car's
    law. An on-off law acts on the whole batch at once.

    Args:
        law: The run's residual law (its correction unused).
        scenarios: Env keywords of each row, in order.
    """

    def __init__(self, law: ResidualLaw, scenarios: list[Mapping[str, Any]]) -> None:
        self.law = law
        self.groups: list[tuple[ResidualLaw, np.ndarray]] = []
        if law.bound:
            cars: dict[Any, list[int]] = {}
            kws: dict[Any, Mapping[str, Any]] = {}
            for i, kw in enumerate(scenarios):
                car = law.car(dict(kw))
                cars.setdefault(car, []).append(i)
                kws.setdefault(car, kw)
            self.groups = [(law.for_env(dict(kws[car])), np.asarray(rows))
                           for car, rows in cars.items()]

    def actions(self, raw: np.ndarray, corrections: np.ndarray) -> np.ndarray:
        """``clip(law(raw) + scale * corrections, -1, 1)`` (n, n_valves), row by row's car."""
        if not self.groups:
            base = base_actions(self.law.base, raw)
        else:
            parts = [(rows, base_actions(law.base, raw[rows])) for law, rows in self.groups]
            base = np.empty((len(raw), *parts[0][1].shape[1:]))
            for rows, b in parts:
                base[rows] = b
        return residual_action(base, corrections, self.law.scale)
