"""The native vector environment of HPSHalfTruck-v0: N half-trucks in one compiled call.

``gym.make_vec("HPSHalfTruck-v0", num_envs=N, vectorization_mode="vector_entry_point")``
or ``HPSHalfTruckVectorEnv(num_envs=N, **kwargs)``. Every truck runs the single env's
step (:class:`hps_gym.half_truck.core.HalfCore` with N trucks), so truck i of a vector
env seeded with ``seed`` follows the trajectory of a single env seeded with ``seed + i``
given the same actions (``tests/test_half_truck_env.py``).

Autoreset: ``AutoresetMode.SAME_STEP``, as the quarter car's vector env: a truck whose
episode ends is reset in the same step; ``infos["final_obs"]`` and
``infos["final_info"]`` hold its last observation and info.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from gymnasium.envs.registration import EnvSpec
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from hps_gym.envs.config import ConfigError
from hps_gym.envs.quarter_car import episode_spec
from hps_gym.envs.road_dist import road_sampler
from hps_gym.half_truck import kernels
from hps_gym.half_truck import physics as hphys
from hps_gym.half_truck.config import HalfTruckConfig
from hps_gym.half_truck.core import HalfCore
from hps_gym.half_truck.env import half_truck_spaces

__all__ = ["HPSHalfTruckVectorEnv"]

_INFO_KEYS = tuple(hphys.SIGNALS) + tuple(k for k in kernels.RESULTS
                                          if k not in ("reward", "terminated", "truncated"))


class HPSHalfTruckVectorEnv(VectorEnv):
    __doc__ = __doc__

    metadata = {"autoreset_mode": AutoresetMode.SAME_STEP, "render_modes": [],
                "render_fps": 100}

    def __init__(self, num_envs: int = 1, config: HalfTruckConfig | dict[str, Any] | None = None,
                 render_mode: str | None = None, max_episode_steps: int | None = None,
                 **kwargs: Any) -> None:
        if isinstance(num_envs, bool) or int(num_envs) != num_envs or num_envs < 1:
            raise ValueError(f"num_envs={num_envs!r} must be a positive integer")
        if render_mode is not None:
            raise ValueError(f"render_mode={render_mode!r}: HPSHalfTruck-v0 does not render")
        self.config = HalfTruckConfig.coerce(config, **kwargs)
        if max_episode_steps is not None and max_episode_steps != self.config.n_steps:
            raise ConfigError(f"max_episode_steps={max_episode_steps!r} disagrees with the "
                              f"episode's {self.config.n_steps} steps; set duration instead")
        self.num_envs = int(num_envs)
        self.render_mode = None
        self._core = HalfCore(self.config, self.num_envs)
        self.truck = self._core.truck
        self.valve = self._core.valve
        self.observation_names, self.single_observation_space, self.single_action_space = \
            half_truck_spaces(self._core)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self._rngs: list[np.random.Generator] | None = None
        self.roads: list[Any] = [None] * self.num_envs

    @property
    def spec(self) -> EnvSpec | None:
        """The spec ``gym.make_vec`` set, with ``max_episode_steps`` = steps per episode."""
        return self.__dict__.get("_spec")

    @spec.setter
    def spec(self, value: EnvSpec | None) -> None:
        self.__dict__["_spec"] = episode_spec(value, self.config.n_steps)

    def _seed(self, seed: int | Sequence[int | None] | None) -> None:
        if seed is None:
            if self._rngs is None:
                self._rngs = [seeding.np_random()[0] for _ in range(self.num_envs)]
            return
        if isinstance(seed, (int, np.integer)) and not isinstance(seed, bool):
            seeds: list[int | None] = [int(seed) + i for i in range(self.num_envs)]
        else:
            seeds = list(seed)
            if len(seeds) != self.num_envs:
                raise ValueError(f"{len(seeds)} seeds for {self.num_envs} trucks")
        self._np_random, self._np_random_seed = seeding.np_random(seeds[0])
        self._rngs = [seeding.np_random(s)[0] for s in seeds]

    def reset(self, *, seed: int | Sequence[int | None] | None = None,
              options: dict[str, Any] | None = None) -> tuple[np.ndarray, dict[str, Any]]:
        """Reset every truck (truck i draws from ``np_random(seed + i)``).

        Args:
            seed: An int, a list of one seed per truck, or None.
            options: ``{"road": spec}`` fixes the road of this reset for every truck.

        Raises:
            ValueError: An unknown option, an invalid road or a bad seed list.
        """
        self._seed(seed)
        sampler = self.config.sampler
        if options:
            unknown = sorted(set(options) - {"road"})
            if unknown:
                raise ValueError(f"unknown reset option(s) {unknown}; valid: ['road']")
            if options.get("road") is not None:
                sampler = road_sampler(options["road"], self.config.duration)
        assert self._rngs is not None
        idx = list(range(self.num_envs))
        roads, obs = self._core.reset(idx, self._rngs, sampler)
        self.roads = list(roads)
        infos = self._infos()
        infos["road"] = np.array([r.to_dict() for r in roads], dtype=object)
        return obs, infos

    def step(self, actions: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray,
                                          dict[str, Any]]:
        """Step every truck; trucks whose episode ends are reset in the same step.

        Args:
            actions: (N, 2) normalised openings (front, rear).

        Raises:
            ValueError: before reset, a wrong shape or non-finite actions.
        """
        if self._rngs is None:
            raise ValueError("call reset() before step()")
        a = np.asarray(actions, dtype=np.float64)
        if a.shape != (self.num_envs, 2):
            raise ValueError(f"actions have shape {a.shape}; expected ({self.num_envs}, 2)")
        if not np.all(np.isfinite(a)):
            bad = int(np.flatnonzero(~np.isfinite(a).all(axis=1))[0])
            raise ValueError(f"actions of truck {bad} are not finite: {a[bad]!r}")
        c = self._core
        obs = c.step(a)
        rewards = c.res[:, kernels.R_REWARD].copy()
        terminated = c.res[:, kernels.R_TERMINATED] != 0.0
        truncated = c.res[:, kernels.R_TRUNCATED] != 0.0
        infos = self._infos()
        done = terminated | truncated
        if done.any():
            idx = np.flatnonzero(done)
            infos["final_obs"] = np.array([obs[i].copy() if d else None
                                           for i, d in enumerate(done)], dtype=object)
            infos["_final_obs"] = done.copy()
            infos["final_info"] = {k: v.copy() for k, v in infos.items() if "final" not in k}
            infos["_final_info"] = done.copy()
            roads, new_obs = c.reset(idx, [self._rngs[i] for i in idx], self.config.sampler)
            for i, road, o in zip(idx, roads, new_obs):
                self.roads[i] = road
                obs[i] = o
        return obs, rewards, terminated, truncated, infos

    def _infos(self) -> dict[str, Any]:
        c = self._core
        infos: dict[str, Any] = {}
        cols = {name: k for k, name in enumerate(hphys.SIGNALS)}
        res = {name: k for k, name in enumerate(kernels.RESULTS)}
        mask = np.ones(self.num_envs, dtype=bool)
        for key in _INFO_KEYS:
            infos[key] = c.sig[:, cols[key]].copy() if key in cols else c.res[:, res[key]].copy()
            infos["_" + key] = mask
        infos["time"] = c.t.copy()
        infos["_time"] = mask
        return infos
