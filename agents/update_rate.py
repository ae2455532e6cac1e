"""Gradient updates per second of the v3 recipes: SB3's TD3, SBX's TD3 and CrossQ.

The configs are built as ``hps-gym train`` builds them: ``configs/v3/fast_paper`` (SB3
TD3, torch) and ``configs/v3/sbx_paper`` (SBX TD3, JAX), the same residual recipe, and
``configs/v3/crossq_paper`` (sb3-contrib's CrossQ, torch): the same env, 64-64 networks,
batch 256 and update-to-data ratio 1. Each model first runs past its ``learning_starts``
and its first updates (SBX compiles its update there); then ``model.learn`` is timed over
the same env steps in interleaved rounds, CartPole-v1 through ``gym.make`` timed in the
same rounds as the machine's figure (medians over the rounds). Validation is off: the
figure is the training loop's own (env steps, the policy's actions, the updates).

``python scripts/update_rate.py --out docs/agents/v3/update_rate.json``
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Sequence
from typing import Any

import numpy as np

from hps_gym.bench.machine import loadavg, machine_meta
from hps_gym.bench.timing import time_steps

from .build import build_model, make_vec_env, wrap_normalize
from .config import load_config
from .updates import gradient_updates

__all__ = ["CONFIGS", "bench_update_rate", "build", "time_learn"]

CONFIGS = ("v3/fast_paper", "v3/sbx_paper", "v3/crossq_paper")
"""The configs compared: SB3's TD3 and SBX's TD3 of the same residual recipe, and
sb3-contrib's CrossQ from scratch at the same networks and update-to-data ratio."""


def build(config: str, seed: int = 0, sets: Sequence[str] = ()) -> Any:
    """The config's model on its training env, as ``hps-gym train`` builds it (``sets``:
    ``--set`` overrides)."""
    import torch

    cfg = load_config(config, list(sets))
    torch.set_num_threads(cfg.torch_threads)
    venv = wrap_normalize(make_vec_env(cfg, seed=seed), cfg)
    return build_model(cfg, venv, seed=seed)


def time_learn(model: Any, steps: int) -> dict[str, float]:
    """Wall seconds, env steps and gradient updates of ``model.learn(steps)`` (continued)."""
    from stable_baselines3.common.logger import configure

    model.set_logger(configure(None, []))
    n0 = int(model.num_timesteps)
    t = time.perf_counter()
    model.learn(steps, reset_num_timesteps=False)
    wall = time.perf_counter() - t
    n1 = int(model.num_timesteps)
    updates = gradient_updates(model, n1) - gradient_updates(model, n0)
    return {"wall_s": wall, "env_steps": n1 - n0, "updates": updates}


def bench_update_rate(rounds: int = 3, steps: int = 4000,
                      configs: Sequence[str] = CONFIGS) -> dict[str, Any]:
    """Updates/s and env steps/s of each config's training loop, and CartPole-v1's steps/s.

    Args:
        rounds: Timed rounds (each config and CartPole once per round).
        steps: Env steps (summed over the cars) per config and round.
        configs: Config names.

    Returns:
        ``{"machine", "load_after", "rounds", "steps", "cartpole_sps", "rows"}``; each row
        ``{"config", "algo", "updates_per_s", "env_steps_per_s", "update_to_data",
        "rounds_updates_per_s"}`` (medians over the rounds, the rounds' figures beside).
    """
    import gymnasium as gym

    meta = machine_meta()
    models = {c: build(c) for c in configs}
    for model in models.values():  # past learning_starts, and SBX's compile
        time_learn(model, int(model.learning_starts) + 2 * int(model.n_envs))
    cart = gym.make("CartPole-v1")
    actions = [int(a) for a in np.random.default_rng(0).integers(0, 2, 4096)]
    time_steps(cart, actions, 20_000)
    runs: dict[str, list[dict[str, float]]] = {c: [] for c in configs}
    cart_sps = []
    for _ in range(rounds):
        cart_sps.append(1.0 / time_steps(cart, actions, 100_000)[0])
        for c, model in models.items():
            runs[c].append(time_learn(model, steps))
    rows = []
    for c in configs:
        ups = [r["updates"] / r["wall_s"] for r in runs[c]]
        rows.append({"config": c, "algo": load_config(c, []).algo,
                     "updates_per_s": statistics.median(ups),
                     "env_steps_per_s": statistics.median(r["env_steps"] / r["wall_s"]
                                                          for r in runs[c]),
                     "update_to_data": sum(r["updates"] for r in runs[c])
                     / sum(r["env_steps"] for r in runs[c]),
                     "rounds_updates_per_s": ups})
    return {"machine": meta, "load_after": loadavg(), "rounds": rounds, "steps": steps,
            "cartpole_sps": statistics.median(cart_sps), "rows": rows}
