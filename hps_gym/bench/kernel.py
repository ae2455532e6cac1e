"""The physics kernel alone: microseconds of one control step of one car, per plant."""

from __future__ import annotations

import math
import time
from collections.abc import Mapping
from typing import Any

import numpy as np

__all__ = ["BOUND_ROADS", "bench_physics_one_car"]

BOUND_ROADS: dict[str, dict[str, Any]] = {
    "sine 2 Hz, 0.05 m": {"type": "sine", "frequency": 2.0, "amplitude": 0.05},
    "paper half-sine bump, 5 m/s": {"type": "half_sine", "height": 0.065, "length": 0.64,
                                    "speed": 5.0},
    "ISO 8608 class D, 10 m/s": {"type": "iso8608", "class": "D", "speed": 10.0},
}
"""Roads of :func:`bench_physics_one_car` by default (a paper sine and bump, a haul road)."""


def bench_physics_one_car(steps: int = 1000, repeats: int = 20,
                          plants: tuple[str, ...] = ("paper",),
                          road_specs: Mapping[str, Mapping[str, Any]] | None = None
                          ) -> dict[str, float]:
    """Microseconds of ``physics.advance`` per control step for one car, no call overhead.

    One front/full car of each plant, the env's default step (10 RK4 substeps of
    1 ms), advanced ``steps`` control steps inside one compiled loop (best of
    ``repeats``, the plants interleaved round by round, after one untimed run that
    compiles the loop), so the figure is the arithmetic alone: the least physics
    any single-env step with this integrator must pay.

    Args:
        steps: Control steps per timed run.
        repeats: Timed runs per road and plant (the best is kept).
        plants: Plants timed (``params.PLANTS`` names).
        road_specs: Road name -> road spec (default :data:`BOUND_ROADS`).

    Returns:
        Microseconds per control step, keyed by road name, suffixed ``" [plant]"``
        when more than one plant is timed.
    """
    from numba import njit

    from hps_gym import physics
    from hps_gym.envs.config import EnvConfig
    from hps_gym.params import preset
    from hps_gym.roads import as_road, pack_roads

    config = EnvConfig()
    dt, nsub = config.dt, config.substeps
    cars = {plant: preset("front", "full", plant=plant) for plant in plants}

    @njit(cache=False)
    def run(pv, s, t, area, cmd, kinds, rps, prof, n, h, nsub, dt):
        for k in range(n):
            physics.advance(pv, s, t, h, nsub, area, cmd, 1.0, np.inf, kinds, rps, prof)
            t[0] = (k + 1) * dt

    out = {}
    for name, spec in (road_specs or BOUND_ROADS).items():
        packed = {plant: pack_roads([as_road(spec)], steps * dt + 1.0, car.contact_length)
                  for plant, car in cars.items()}
        best = dict.fromkeys(plants, math.inf)
        for r in range(repeats + 1):
            for plant, car in cars.items():
                kinds, rps, prof = packed[plant]
                area = np.full(1, car.strut.orifice_area)
                s, t = np.zeros((1, 4)), np.zeros(1)
                t0 = time.perf_counter()
                run(car.to_vector()[None], s, t, area, area.copy(), kinds, rps, prof, steps,
                    dt / nsub, nsub, dt)
                if r:  # the first run compiles
                    best[plant] = min(best[plant], time.perf_counter() - t0)
        for plant in plants:
            key = name if len(plants) == 1 else f"{name} [{plant}]"
            out[key] = best[plant] / steps * 1e6
    return out
