"""One env through ``gym.make``: HPSQuarterCar-v0 against CartPole-v1 and the API floor.

The API floor is an env with HPSQuarterCar-v0's spaces, wrappers and step API but
no physics; its rate bounds what any env with this API can reach through
``gym.make`` on the machine.
"""

from __future__ import annotations

import statistics
from typing import Any

import numpy as np

from hps_gym.bench.timing import time_steps

__all__ = ["FLOOR_ID", "bench_single", "make_floor_env"]

FLOOR_ID = "HPSApiFloor-v0"
"""Gymnasium id the API-floor env of :func:`make_floor_env` is registered under."""

WARM_UP_STEPS = 2000
"""Untimed steps of each env before the timed rounds of :func:`bench_single`."""


def make_floor_env() -> Any:
    """``gym.make`` of an env with HPSQuarterCar-v0's spaces and API but no physics.

    Its step does what the real step does around the physics and nothing else:
    the action check, one compiled call returning a fresh float32 observation,
    and the same fresh info dict of 18 floats (built by the env's own
    ``_unpack`` from a row like the env's). It is registered once as
    :data:`FLOOR_ID` with the real env's episode length, so ``gym.make`` gives it
    the real env's wrappers.

    Returns:
        The wrapped API-floor env.
    """
    import gymnasium as gym
    from numba import njit

    import hps_gym  # noqa: F401  (registers HPSQuarterCar-v0)
    from hps_gym.envs.quarter_car import _unpack

    real = gym.make("HPSQuarterCar-v0").unwrapped
    real.reset(seed=0)
    row = real._row.copy()
    obs_space, act_space = real.observation_space, real.action_space

    @njit(cache=False)
    def kernel(buf, a):
        buf[0] = a
        obs = np.empty(buf.shape[0], dtype=np.float32)
        for j in range(buf.shape[0]):
            obs[j] = buf[j]
        return obs

    buf = np.zeros(obs_space.shape[0])
    call = kernel  # the dispatcher, as the env calls its kernel

    class ApiFloorEnv(gym.Env):
        """HPSQuarterCar-v0's spaces and step API around no physics."""

        observation_space, action_space = obs_space, act_space

        def reset(self, *, seed: int | None = None, options: dict | None = None
                  ) -> tuple[np.ndarray, dict]:
            super().reset(seed=seed)
            return np.zeros(obs_space.shape, dtype=np.float32), {}

        def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict]:
            a = action.item()
            if a - a != 0.0:
                raise ValueError(f"action={action!r} is not finite")
            obs = call(buf, a)
            reward, terminated, truncated, info = _unpack(row.tolist())
            return obs, reward, terminated, truncated, info

    if FLOOR_ID not in gym.registry:  # the real env's wrappers, TimeLimit included
        gym.register(FLOOR_ID, entry_point=ApiFloorEnv,
                     max_episode_steps=gym.spec("HPSQuarterCar-v0").max_episode_steps)
    return gym.make(FLOOR_ID)


def bench_single(rounds: int, n: int) -> dict[str, Any]:
    """Steps/s through ``gym.make`` of CartPole-v1, HPSQuarterCar-v0 and the API floor.

    The three are timed in interleaved rounds (medians over the rounds) so that
    they see the same machine state, after :data:`WARM_UP_STEPS` untimed steps each.

    Args:
        rounds: Timed rounds over the three envs.
        n: Steps per env and round.

    Returns:
        ``cartpole_sps``, ``hps_sps``, ``ratio`` (HPS steps/s over CartPole's),
        ``cartpole_us``, ``hps_us``, ``floor_us`` (wall microseconds per step),
        ``cartpole_cpu_us``, ``hps_cpu_us``, ``ratio_cpu`` (the same in CPU time),
        ``floor_ratio`` (floor steps/s over CartPole's) and ``wrappers`` (the
        HPSQuarterCar-v0 env's repr).
    """
    import gymnasium as gym

    import hps_gym  # noqa: F401

    cart = gym.make("CartPole-v1")
    hps = gym.make("HPSQuarterCar-v0")
    floor = make_floor_env()
    rng = np.random.default_rng(0)
    cart_actions = [int(a) for a in rng.integers(0, 2, 4096)]
    hps_actions = [a.astype(np.float32) for a in rng.uniform(-1, 1, (4096, 1))]
    envs = {"cartpole": (cart, cart_actions), "hps": (hps, hps_actions),
            "floor": (floor, hps_actions)}
    for env, actions in envs.values():
        time_steps(env, actions, WARM_UP_STEPS)
    times: dict[str, list[tuple[float, float]]] = {k: [] for k in envs}
    for _ in range(rounds):
        for key, (env, actions) in envs.items():
            times[key].append(time_steps(env, actions, n))
    wall = {k: statistics.median(w for w, _ in v) for k, v in times.items()}
    cpu = {k: statistics.median(u for _, u in v) for k, v in times.items()}
    c, h, f = wall["cartpole"], wall["hps"], wall["floor"]
    return {"cartpole_sps": 1.0 / c, "hps_sps": 1.0 / h, "ratio": c / h,
            "cartpole_us": c * 1e6, "hps_us": h * 1e6, "ratio_cpu": cpu["cartpole"] / cpu["hps"],
            "cartpole_cpu_us": cpu["cartpole"] * 1e6, "hps_cpu_us": cpu["hps"] * 1e6,
            "floor_us": f * 1e6, "floor_ratio": c / f, "wrappers": str(hps)}
