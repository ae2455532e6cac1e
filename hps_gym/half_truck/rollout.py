"""Episodes of a policy on the half-truck and their per-term costs (numbers, no I/O).

:func:`episode_costs` runs one episode of an SB3-style policy on a fixed road and sums
the reward terms, overall and per axle; :func:`compare` runs several policies on the
same roads. ``scripts/half_truck_preview.py`` prints the wheelbase-preview comparison.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from hps_gym.half_truck.env import HPSHalfTruckEnv

TERMS = ("reward", "reward_comfort", "reward_travel", "reward_tire_load", "reward_chatter",
         "reward_travel_front", "reward_travel_rear", "reward_tire_load_front",
         "reward_tire_load_rear")
"""The per-step values :func:`episode_costs` sums (negated: costs)."""


def episode_costs(env: HPSHalfTruckEnv, policy: Any, road: Any, seed: int = 0
                  ) -> dict[str, float]:
    """Costs of one episode: minus the sum of each of :data:`TERMS`, per step on average,
    and the RMS of the rear body point's acceleration [m/s^2] at the control rate.

    Args:
        env: The half-truck env (unwrapped).
        policy: Anything with SB3's ``predict(obs)``.
        road: This episode's road (``reset(options={"road": road})``).
        seed: The reset's seed.
    """
    obs, _ = env.reset(seed=seed, options={"road": road})
    sums = dict.fromkeys(TERMS, 0.0)
    rear2 = 0.0
    n = 0
    while True:
        action, _ = policy.predict(obs)
        obs, reward, terminated, truncated, info = env.step(action)
        info["reward"] = reward
        for k in TERMS:
            sums[k] += info[k]
        rear2 += info["body_acc_rear"] ** 2
        n += 1
        if terminated or truncated:
            break
    out = {k.replace("reward_", "cost_").replace("reward", "cost"): -v / n
           for k, v in sums.items()}
    out["rear_body_acc_rms"] = float(np.sqrt(rear2 / n))
    return out


def compare(env: HPSHalfTruckEnv, policies: Mapping[str, Any], roads: Sequence[Any]
            ) -> dict[str, dict[str, float]]:
    """Mean costs of each policy over the same roads (:func:`episode_costs`)."""
    out = {}
    for name, policy in policies.items():
        rows = [episode_costs(env, policy, road) for road in roads]
        out[name] = {k: float(np.mean([r[k] for r in rows])) for k in rows[0]}
    return out
