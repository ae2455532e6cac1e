"""Step cost of the field plant against the paper plant, measured in the same process."""

from __future__ import annotations

from typing import Any

import numpy as np

from hps_gym.bench.kernel import BOUND_ROADS, bench_physics_one_car
from hps_gym.bench.timing import time_steps

__all__ = ["ENV_ROAD", "PLANTS", "PLANT_ROADS", "bench_env_plants", "bench_plants"]

PLANTS = ("paper", "field")
"""The plants compared, the reference first."""

PLANT_ROADS: dict[str, dict[str, Any]] = {
    **BOUND_ROADS,
    "sine by wavelength 2.5 m, 10 m/s": {"type": "sine", "wavelength": 2.5, "speed": 10.0,
                                         "amplitude": 0.05},
    "ISO 8608 class E, 15 m/s": {"type": "iso8608", "class": "E", "speed": 15.0},
}
"""Roads of the plant comparison: every road type, enveloped or not."""

ENV_ROAD = {"type": "iso8608", "class": "D", "speed": 10.0}
"""Road of the env-step comparison of :func:`bench_env_plants`."""


def bench_env_plants(n: int, rounds: int) -> dict[str, float]:
    """Median microseconds per ``env.step`` of each plant on :data:`ENV_ROAD`.

    The plants are timed in interleaved rounds after 1000 untimed steps each.

    Args:
        n: Steps per plant and round.
        rounds: Timed rounds.

    Returns:
        Plant name -> median wall microseconds per step.
    """
    import gymnasium as gym

    import hps_gym  # noqa: F401

    envs = {p: gym.make("HPSQuarterCar-v0", plant=p, road=ENV_ROAD) for p in PLANTS}
    rng = np.random.default_rng(0)
    actions = list(rng.uniform(-1, 1, (1000, 1)).astype(np.float32))
    times: dict[str, list[float]] = {p: [] for p in envs}
    for env in envs.values():
        time_steps(env, actions, 1000)  # warm-up
    for _ in range(rounds):
        for p, env in envs.items():
            wall, _ = time_steps(env, actions, n)
            times[p].append(wall * 1e6)
    return {p: float(np.median(v)) for p, v in times.items()}


def bench_plants(quick: bool = False) -> tuple[dict[str, float], dict[str, float]]:
    """The physics and env-step figures of both plants (``--plants``).

    Args:
        quick: Fewer steps and rounds (a check, not a measurement).

    Returns:
        ``(physics_us, env_us)``: :func:`~hps_gym.bench.kernel.bench_physics_one_car`
        over :data:`PLANT_ROADS` keyed ``"road [plant]"``, and :func:`bench_env_plants`.
    """
    phys = bench_physics_one_car(steps=300 if quick else 1000, repeats=10 if quick else 30,
                                 plants=PLANTS, road_specs=PLANT_ROADS)
    env_us = bench_env_plants(n=5_000 if quick else 30_000, rounds=3 if quick else 7)
    return phys, env_us
