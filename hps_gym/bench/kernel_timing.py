"""Kernel and env step timing of the hps_gym that is imported, as one line of JSON.

Compare two checkouts of hps-gym on the same machine by running this for each in
turn, several rounds, alternating (docs/benchmarks-kernels.md)::

    for r in 1 2 3; do for tree in OLD NEW; do
        PYTHONPATH=$tree NUMBA_NUM_THREADS=1 python scripts/kernel_timing.py; done; done

Figures: one ``gym.make`` step (ISO 8608 D road with a fixed seed, so the passive
reference is cached), and ``Core.step_all`` per car-step for N = 1 and N = 4096 cars
(best of five rounds each).

This module imports nothing of hps_gym but the env and the vector env, so that
``scripts/kernel_timing.py`` can run this file against an older checkout on
``PYTHONPATH`` that has no ``hps_gym.bench``.
"""

from __future__ import annotations

import argparse
import json
import time
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

__all__ = ["ROAD", "core_step_ns", "kernel_timing", "main", "single_step_us"]

ROAD = {"type": "iso8608", "class": "D", "speed": 10.0, "seed": 3}
"""The road of every figure (a fixed seed, so the passive reference is cached)."""


def single_step_us(road: Mapping[str, Any] = ROAD, steps: int = 20000, rounds: int = 5,
                   warm_up: int = 2000) -> float:
    """Best wall microseconds per ``env.step`` of ``gym.make`` over ``rounds`` rounds.

    Args:
        road: Road of the env.
        steps: Steps per round (zero action; resets when an episode ends).
        rounds: Timed rounds.
        warm_up: Untimed steps first.

    Returns:
        Microseconds per step.
    """
    import gymnasium as gym

    import hps_gym  # noqa: F401

    env = gym.make("HPSQuarterCar-v0", road=dict(road))
    env.reset(seed=0)
    a = np.zeros(1, np.float32)

    def run(n: int) -> None:
        for _ in range(n):
            _, _, te, tr, _ = env.step(a)
            if te or tr:
                env.reset()

    run(warm_up)
    best = 1e9
    for _ in range(rounds):
        t0 = time.perf_counter()
        run(steps)
        best = min(best, (time.perf_counter() - t0) / steps)
    return best * 1e6


def core_step_ns(n: int, road: Mapping[str, Any] = ROAD, steps: int | None = None,
                 rounds: int = 5, warm_up: int = 50) -> float:
    """Best wall nanoseconds per car-step of the vector env's ``Core.step_all``.

    Args:
        n: Number of cars.
        road: Road of every car.
        steps: Calls per round (default 3000 for one car, else 100).
        rounds: Timed rounds.
        warm_up: Untimed ``env.step`` calls first.

    Returns:
        Nanoseconds per car-step.
    """
    from hps_gym.envs.vector import HPSQuarterCarVectorEnv

    v = HPSQuarterCarVectorEnv(num_envs=n, road=dict(road))
    v.reset(seed=0)
    actions = np.zeros((n, 1), np.float32)
    core = v._core
    for _ in range(warm_up):
        v.step(actions)
    steps = (3000 if n == 1 else 100) if steps is None else steps
    best = 1e9
    for _ in range(rounds):
        t0 = time.perf_counter()
        for _ in range(steps):
            core.step_all()
        best = min(best, (time.perf_counter() - t0) / steps / n)
    return best * 1e9


def kernel_timing(sizes: Sequence[int] = (1, 4096)) -> dict[str, float]:
    """``single_us`` and ``kernel_ns_per_car_step_N{n}`` for each number of cars."""
    out = {"single_us": single_step_us()}
    for n in sizes:
        out[f"kernel_ns_per_car_step_N{n}"] = core_step_ns(n)
    return out


def main(argv: Sequence[str] | None = None) -> int:
    """Print :func:`kernel_timing` as one line of JSON.

    Args:
        argv: Command-line arguments (only ``--help``; default ``sys.argv[1:]``).

    Returns:
        0.
    """
    argparse.ArgumentParser(description=__doc__.split("\n\n")[0]).parse_args(argv)
    print(json.dumps(kernel_timing()))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
