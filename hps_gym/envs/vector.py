"""The native vector environment of HPSQuarterCar-v0: N cars in one compiled call."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from gymnasium.envs.registration import EnvSpec
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from hps_gym.envs import core
from hps_gym.envs.config import ConfigError, EnvConfig
from hps_gym.envs.doc import ENV_DOC
from hps_gym.envs.quarter_car import car_spaces, control_rate, episode_spec
from hps_gym.envs.road_dist import road_sampler

__all__ = ["HPSQuarterCarVectorEnv"]

VECTOR_DOC = r"""
    N independent quarter cars of HPSQuarterCar-v0 stepped together.

    ``gym.make_vec("HPSQuarterCar-v0", num_envs=N, vectorization_mode="vector_entry_point",
    **kwargs)`` or ``HPSQuarterCarVectorEnv(num_envs=N, **kwargs)``. Every car runs
    the same compiled step as the single env (one numba call per step for the
    whole batch, split over ``n_threads`` threads for N >= 64), so car i of a
    vector env seeded with ``seed`` follows bit for bit the trajectory of a
    single env seeded with ``seed + i`` given the same actions and resets
    (``tests/test_vector_env.py``).

    Autoreset: ``AutoresetMode.SAME_STEP`` (``metadata["autoreset_mode"]``). When
    car i terminates or truncates, ``step`` resets it at once: the returned
    observation is the first one of its new episode, ``infos["final_obs"][i]``
    the last one of the old episode and ``infos["final_info"]`` (with masks
    ``infos["_final_obs"]``, ``infos["_final_info"]``) its last info; the
    returned reward, terminated and truncated belong to the old episode, the
    other ``infos`` keys to the new one (as Gymnasium's SyncVectorEnv does in
    this mode). Same-step reset wastes no step and is what Stable-Baselines3
    expects (``agents.vec_adapter``).

    Seeding: ``reset(seed=s)`` gives car i the generator ``np_random(s + i)``
    (a list gives one seed per car); each car draws its roads and sensor noise
    from its own generator.

    ``infos`` of ``step``: the per-step keys of the single env, each an array
    (N,) with an all-True mask ``"_<key>"``. ``reset``, and ``step`` when it
    autoresets cars, add the single env's reset keys ``road`` (an object array
    of mappings), ``reference_acceleration`` and ``reference_tire_load``, masked
    to the cars just reset.

    Arguments: ``num_envs``, ``n_threads`` (None: numba's thread count),
    ``max_episode_steps`` (``gym.make_vec`` passes it when asked to: it must equal
    ``duration / dt``, the episode length the cars truncate at; the env's ``spec``
    says that length),
    ``render_mode`` (``"rgb_array"``: frame of car 0), and every keyword of
    the single env.

    ## The single environment
""" + ENV_DOC


class HPSQuarterCarVectorEnv(VectorEnv):
    __doc__ = VECTOR_DOC

    metadata = {"autoreset_mode": AutoresetMode.SAME_STEP, "render_modes": ["rgb_array"],
                "render_fps": 100}

    def __init__(self, num_envs: int = 1, config: EnvConfig | dict[str, Any] | None = None,
                 n_threads: int | None = None, render_mode: str | None = None,
                 max_episode_steps: int | None = None, **kwargs: Any) -> None:
        if isinstance(num_envs, bool) or int(num_envs) != num_envs or num_envs < 1:
            raise ValueError(f"num_envs={num_envs!r} must be a positive integer")
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode={render_mode!r} is not one of "
                             f"{self.metadata['render_modes']}")
        self.config = EnvConfig.coerce(config, **kwargs)
        if self.config.variants:
            raise ConfigError(
                "variants: the native vector env runs one car model for all its cars; use "
                "gym.make_vec(..., vectorization_mode='sync') (single envs, each drawing a "
                "variant per episode) or one vector env per variant")
        if max_episode_steps is not None and max_episode_steps != self.config.n_steps:
            raise ConfigError(
                f"max_episode_steps={max_episode_steps!r} disagrees with the episode of "
                f"duration={self.config.duration!r} s at dt={self.config.dt!r} s "
                f"({self.config.n_steps} steps): the vector env truncates at duration; set "
                "duration instead")
        self.num_envs = int(num_envs)
        self.render_mode = render_mode
        self._core = core.Core(self.config, self.num_envs, n_threads)
        self.car = self._core.car
        self.valve = self._core.valve
        """The valve of every car: action map, lag and rate limit (a frozen
        :class:`~hps_gym.valve.ValveMap`)."""
        self.observation_names, self.single_observation_space, self.single_action_space = \
            car_spaces(self.config, self._core.obs_table)
        self._discrete = self.config.action_type == "discrete"
        self._levels = np.asarray(self.config.discrete_levels, dtype=np.float64)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self._sampler = self.config.sampler
        self._rngs: list[np.random.Generator] | None = None
        self.roads: list[Any] = [None] * self.num_envs
        self.metadata = dict(self.metadata, render_fps=control_rate(self.config.dt))

    # -- seeding ---------------------------------------------------------------------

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
                raise ValueError(f"{len(seeds)} seeds for {self.num_envs} cars")
        self._np_random, self._np_random_seed = seeding.np_random(seeds[0])
        self._rngs = [seeding.np_random(s)[0] for s in seeds]

    @property
    def spec(self) -> EnvSpec | None:
        """The spec ``gym.make_vec`` set, with ``max_episode_steps`` = steps per episode."""
        return self.__dict__.get("_spec")

    @spec.setter
    def spec(self, value: EnvSpec | None) -> None:
        self.__dict__["_spec"] = episode_spec(value, self.config.n_steps)

    @property
    def np_randoms(self) -> list[np.random.Generator]:
        """The per-car generators (car i draws its roads and noise from entry i)."""
        self._seed(None)
        assert self._rngs is not None
        return self._rngs

    # -- gymnasium API ---------------------------------------------------------------

    def reset(self, *, seed: int | Sequence[int | None] | None = None,
              options: dict[str, Any] | None = None) -> tuple[np.ndarray, dict[str, Any]]:
        """Reset all cars (or those in ``options["reset_mask"]``).

        Args:
            seed: An int (car i gets ``seed + i``), a list of one seed per car, or None.
            options: ``{"road": spec}`` fixes the road of this reset for every car
                (random specs are drawn per car); ``{"reset_mask": mask}`` resets only
                the cars where the boolean mask (N,) is True.

        Returns:
            Observations (N, n_obs) and the infos dict of arrays.

        Raises:
            ValueError: An unknown option, an invalid road or a bad seed list.
        """
        self._seed(seed)
        sampler = self._sampler
        mask = None
        if options:
            unknown = sorted(set(options) - {"road", "reset_mask"})
            if unknown:
                raise ValueError(f"unknown reset option(s) {unknown}; valid: "
                                 "['reset_mask', 'road']")
            if options.get("road") is not None:
                sampler = road_sampler(options["road"], self.config.duration)
            if options.get("reset_mask") is not None:
                mask = np.asarray(options["reset_mask"], dtype=bool)
                if mask.shape != (self.num_envs,):
                    raise ValueError(f"reset_mask must have shape ({self.num_envs},)")
        idx = np.arange(self.num_envs) if mask is None else np.flatnonzero(mask)
        c = self._core
        if mask is None:
            obs = np.empty(self.num_envs * c.n_obs, dtype=np.float32)
        else:
            if not hasattr(self, "_last_obs"):
                raise ValueError("reset_mask needs a full reset first")
            obs = self._last_obs.reshape(-1).copy()
        rngs = self.np_randoms
        c.out = c.out.copy()  # infos handed out by the last step keep their values
        roads = c.reset(idx, [rngs[i] for i in idx], sampler, obs)
        for i, road in zip(idx, roads):
            self.roads[i] = road
        obs = obs.reshape(self.num_envs, c.n_obs)
        self._last_obs = obs
        infos = self._infos()
        self._add_reset_infos(infos, idx, roads)
        return obs, infos

    def _add_reset_infos(self, infos: dict[str, Any], idx: np.ndarray, roads: list) -> None:
        """The single env's reset keys (road, reference scales) for the cars idx just reset."""
        c = self._core
        reset = np.zeros(self.num_envs, dtype=bool)
        reset[idx] = True
        infos["reference_acceleration"] = 1.0 / c.work[:, core.Work.INV_AREF]
        infos["reference_tire_load"] = 1.0 / c.work[:, core.Work.INV_FREF]
        road_dicts = np.full(self.num_envs, None, dtype=object)
        for i, road in zip(idx, roads):
            road_dicts[i] = road.to_dict()
        infos["road"] = road_dicts
        for key in ("reference_acceleration", "reference_tire_load", "road"):
            infos["_" + key] = reset.copy()

    def step(self, actions: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray,
                                          dict[str, Any]]:
        """Step every car; cars whose episode ends are reset in the same step.

        Args:
            actions: (N, 1) or (N,) normalised openings (continuous) or (N,) indices
                (discrete).

        Raises:
            ValueError: Non-finite actions (naming the first car), a wrong shape or an
                invalid discrete index.
        """
        c = self._core
        if self._rngs is None:
            raise ValueError("call reset() before step()")
        c.work[:, core.Work.ACT] = self._actions(actions)
        obs = c.step_all()
        out = c.out
        rewards = out[core.Out.REWARD].copy()
        terminated = out[core.Out.TERMINATED] != 0.0
        truncated = out[core.Out.TRUNCATED] != 0.0
        if c.noise:
            for i in np.flatnonzero(c.work[:, core.Work.NPTR] >= core.NOISE_BLOCK):
                c.draw_noise(int(i), self._rngs[i])
        done = terminated | truncated
        if done.any():
            idx = np.flatnonzero(done)
            final_info = self._infos(copy=True)
            for key in list(final_info):
                if key.startswith("_"):
                    final_info[key] = done
            final_obs = np.full(self.num_envs, None, dtype=object)
            for i in idx:
                final_obs[i] = obs[i].copy()
            roads = c.reset(idx, [self._rngs[i] for i in idx], self._sampler, obs.reshape(-1))
            for i, road in zip(idx, roads):
                self.roads[i] = road
            infos = self._infos()
            self._add_reset_infos(infos, idx, roads)
            infos["final_obs"], infos["_final_obs"] = final_obs, done
            infos["final_info"], infos["_final_info"] = final_info, done.copy()
        else:
            infos = self._infos()
        self._last_obs = obs
        return obs, rewards, terminated, truncated, infos

    def _actions(self, actions: Any) -> np.ndarray:
        a = np.asarray(actions)
        n = self.num_envs
        if self._discrete:
            if a.shape not in ((n,), (n, 1)) or not np.issubdtype(a.dtype, np.integer):
                raise ValueError(f"discrete actions must be {n} integers; got shape {a.shape} "
                                 f"dtype {a.dtype}")
            a = a.reshape(n)
            bad = np.flatnonzero((a < 0) | (a >= len(self._levels)))
            if bad.size:
                raise ValueError(f"action of car {bad[0]} = {a[bad[0]]!r} is not a valid index "
                                 f"in [0, {len(self._levels)})")
            return self._levels[a]
        if a.shape not in ((n, 1), (n,)):
            raise ValueError(f"actions must have shape ({n}, 1) or ({n},); got {a.shape}")
        if a.dtype.kind not in "fiu":
            raise ValueError(f"actions must be real numbers in [-1, 1]; got dtype {a.dtype}")
        a = a.reshape(n).astype(np.float64, copy=False)
        finite = np.isfinite(a)
        if not finite.all():
            i = int(np.flatnonzero(~finite)[0])
            raise ValueError(f"action of car {i} = {a[i]!r} is not finite (NaN or inf); "
                             "actions must be finite numbers in [-1, 1]")
        return a

    def _infos(self, copy: bool = False) -> dict[str, Any]:
        """The info keys as rows of the step's fresh ``out`` array (copies if asked)."""
        out = self._core.out
        mask = np.ones(self.num_envs, dtype=bool)
        infos: dict[str, Any] = {}
        for key, col in zip(core.INFO_KEYS, core.INFO_COLS):
            infos[key] = out[col].copy() if copy else out[col]
            infos["_" + key] = mask
        return infos

    def render(self) -> tuple[np.ndarray, ...] | None:
        """A one-frame tuple with car 0 (``render_mode="rgb_array"``)."""
        if self.render_mode is None:
            return None
        from hps_gym.envs.render import draw_frame

        c = self._core
        s = self.car.strut
        frame = draw_frame(self.roads[0], float(c.t[0]), float(c.state[0, 0]),
                           float(c.state[0, 1]), float(c.opening(c.area[0])), s.bump_travel,
                           s.rebound_travel)
        return (frame,)
