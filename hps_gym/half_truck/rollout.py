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


TRAIN_ROADS: tuple[dict[str, Any], ...] = (
    {"type": "iso8608", "class": "C", "speed": 10.0, "seed": 0},
    {"type": "iso8608", "class": "C", "speed": 10.0, "seed": 1},
    {"type": "half_sine", "height": 0.065, "length": 0.64, "speed": 4.0, "start_time": 1.0,
     "period": 3.0},
    {"type": "half_sine", "height": 0.065, "length": 0.64, "speed": 8.0, "start_time": 1.0,
     "period": 3.0},
)
"""Roads the preview law's gain and look-ahead are chosen on."""
TEST_ROADS: tuple[dict[str, Any], ...] = (
    {"type": "iso8608", "class": "C", "speed": 10.0, "seed": 100},
    {"type": "iso8608", "class": "C", "speed": 10.0, "seed": 101},
    {"type": "iso8608", "class": "D", "speed": 8.0, "seed": 102},
    {"type": "half_sine", "height": 0.065, "length": 0.64, "speed": 3.0, "start_time": 1.0,
     "period": 3.0},
    {"type": "half_sine", "height": 0.065, "length": 0.64, "speed": 6.0, "start_time": 1.0,
     "period": 3.0},
    {"type": "half_sine", "height": 0.065, "length": 0.64, "speed": 10.0, "start_time": 1.0,
     "period": 3.0},
)
"""Roads the comparison is reported on (none of them used for the choice)."""
GAINS = (0.25, 0.5, 1.0, 2.0)
OPENINGS = (-1.0, -0.5, 0.0, 0.5, 1.0)
"""Grid of each valve's fixed opening for :func:`best_fixed`."""
LOOKAHEADS = (0.03, 0.1)


def best_fixed(env: HPSHalfTruckEnv, train=TRAIN_ROADS) -> tuple[float, float]:
    """The (front, rear) fixed openings of :data:`OPENINGS` x :data:`OPENINGS` with the
    lowest mean episode cost on ``train``."""
    from hps_gym.half_truck.controllers import FixedOpenings

    costs = {(f, r): compare(env, {"x": FixedOpenings(f, r)}, train)["x"]["cost"]
             for f in OPENINGS for r in OPENINGS}
    return min(costs, key=costs.get)


def preview_study(plant: str, bases: Sequence[str] = ("passive", "skyhook_continuous"),
                  train=TRAIN_ROADS, test=TEST_ROADS) -> list[dict[str, Any]]:
    """What the wheelbase preview buys: the best fixed openings (:func:`best_fixed`), then
    each base law per strut, without and with the rear feed-forward (its gain and
    look-ahead chosen on ``train`` by the mean episode cost), on ``test``. Rows: base,
    preview (bool), gain, lookahead, and the mean costs of :func:`episode_costs`."""
    from hps_gym.half_truck.controllers import FixedOpenings, PerStrut, WheelbasePreview

    env = HPSHalfTruckEnv(plant=plant, wheelbase_preview=LOOKAHEADS)
    f, r = best_fixed(env, train)
    rows = [{"plant": plant, "base": f"best fixed ({f:g}, {r:g})", "preview": False,
             "gain": 0.0, "lookahead": 0.0,
             **compare(env, {"x": FixedOpenings(f, r)}, test)["x"]}]
    for base in bases:
        plain = PerStrut(base, env)
        best = None
        for g in GAINS:
            for d in LOOKAHEADS:
                law = WheelbasePreview(base, env, gain=g, lookahead=d)
                cost = compare(env, {"x": law}, train)["x"]["cost"]
                if best is None or cost < best[0]:
                    best = (cost, g, d)
        assert best is not None
        _, g, d = best
        chosen = WheelbasePreview(base, env, gain=g, lookahead=d)
        res = compare(env, {"plain": plain, "preview": chosen}, test)
        rows.append({"plant": plant, "base": base, "preview": False, "gain": 0.0,
                     "lookahead": 0.0, **res["plain"]})
        rows.append({"plant": plant, "base": base, "preview": True, "gain": g, "lookahead": d,
                     **res["preview"]})
    return rows
