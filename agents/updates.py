"""Gradient updates of an SB3 model so far, from its public hyperparameters.

A run's wall time is spent in gradient updates at least as much as in env steps, so every
throughput is stated with them: the updates so far, per second, and per env step (the
update-to-data ratio). SB3 keeps its own count in a private attribute; this counts them
from the public settings instead:

* off-policy (SAC, TD3, DDPG, and sb3-contrib's TQC, CrossQ): after ``learning_starts``
  env steps, ``gradient_steps`` updates per rollout of ``train_freq`` steps of every env
  (``gradient_steps = -1``: as many as env steps collected);
* on-policy (PPO): ``n_epochs`` passes of ``ceil(n_steps n_envs / batch_size)`` minibatch
  updates per rollout; A2C one update per rollout.
"""

from __future__ import annotations

import math
from typing import Any

__all__ = ["gradient_updates"]


def gradient_updates(model: Any, num_timesteps: int) -> int:
    """Gradient updates of ``model`` after ``num_timesteps`` env steps (summed over envs)."""
    n_envs = int(getattr(model, "n_envs", 1) or 1)
    if hasattr(model, "gradient_steps"):  # off-policy
        freq = model.train_freq
        per = int(freq.frequency) if hasattr(freq, "frequency") else int(freq)
        steps = max(0, int(num_timesteps) - int(model.learning_starts))
        rollouts = steps // max(1, per * n_envs)
        g = int(model.gradient_steps)
        return rollouts * (per * n_envs if g < 0 else g)
    rollout = int(model.n_steps) * n_envs
    rollouts = int(num_timesteps) // max(1, rollout)
    if hasattr(model, "n_epochs"):
        return rollouts * int(model.n_epochs) * math.ceil(rollout / int(model.batch_size))
    return rollouts
