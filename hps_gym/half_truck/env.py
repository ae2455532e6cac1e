"""HPSHalfTruck-v0: semi-active control of both hydro-pneumatic struts of a mining truck.

The truck in the pitch plane (:mod:`hps_gym.half_truck.physics`): the body's bounce and
pitch on a lumped front and a lumped rear strut, each axle its own unsprung mass and
tire, the rear tire on the front's road L / v later.

## Action space
``Box(-1, 1, (2,), float32)``: the front and the rear valve's normalised opening (the
quarter car's log-linear map, :mod:`hps_gym.valve`; 0 = the passive 7.5 mm orifice).

## Observation space
Each strut's sensors as the quarter car's ``observation="sensors"`` (deflection,
deflection rate, body acceleration at the strut, axle acceleration, valve opening,
body velocity estimate; ``_front`` then ``_rear``), the pitch rate (a gyro on the
frame), then the options: ``preview`` (the road ahead of the front axle),
``wheelbase_preview`` (what the front strut measured where the rear will be),
``strut_pressure`` (both gas pressures). ``env.observation_names`` lists them.

## Rewards
The quarter car's named terms (:mod:`hps_gym.rewards`): comfort is ISO 2631-1 Wk on the
vertical acceleration of the operator's seat point (bounce plus pitch lever arm), travel,
tire load and chatter are the mean of the two axles' (each in ``info``), termination as
the quarter car's. ``info["pitch_acc_ms"]`` is the step's mean square pitch acceleration.

## Episode
From rest on a road drawn from ``road`` at each reset; truncated after ``duration``.
"""

from __future__ import annotations

from typing import Any, SupportsFloat

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.envs.registration import EnvSpec

from hps_gym.envs.quarter_car import episode_spec
from hps_gym.envs.road_dist import road_sampler
from hps_gym.half_truck import kernels
from hps_gym.half_truck import physics as hphys
from hps_gym.half_truck.config import HalfTruckConfig
from hps_gym.half_truck.core import HalfCore, HalfTruckPlantState
from hps_gym.valve import ValveMap

__all__ = ["ENV_ID", "HPSHalfTruckEnv", "HalfTruckPlantState", "half_truck_spaces"]

ENV_ID = "HPSHalfTruck-v0"
_INFO_SKIP = {"reward", "terminated", "truncated"}


def half_truck_spaces(core: HalfCore) -> tuple[tuple[str, ...], spaces.Box, spaces.Box]:
    """Observation names, observation space and action space of one truck."""
    names = tuple(name for name, _, _ in core.obs_table)
    bound = core.bounds.astype(np.float32)
    return names, spaces.Box(-bound, bound, dtype=np.float32), \
        spaces.Box(-1.0, 1.0, (2,), dtype=np.float32)


class HPSHalfTruckEnv(gym.Env[np.ndarray, np.ndarray]):
    __doc__ = __doc__

    metadata = {"render_modes": [], "render_fps": 100}

    def __init__(self, config: HalfTruckConfig | dict[str, Any] | None = None,
                 render_mode: str | None = None, **kwargs: Any) -> None:
        if render_mode is not None:
            raise ValueError(f"render_mode={render_mode!r}: HPSHalfTruck-v0 does not render")
        self.config = HalfTruckConfig.coerce(config, **kwargs)
        self.render_mode = None
        self._core = HalfCore(self.config, 1)
        self.truck = self._core.truck
        self.observation_names, self.observation_space, self.action_space = \
            half_truck_spaces(self._core)
        self.road = None

    @property
    def spec(self) -> EnvSpec | None:
        """The spec ``gym.make`` set, with ``max_episode_steps`` = steps per episode."""
        return self.__dict__.get("_spec")

    @spec.setter
    def spec(self, value: EnvSpec | None) -> None:
        self.__dict__["_spec"] = episode_spec(value, self.config.n_steps)

    @property
    def dt(self) -> float:
        """Control interval [s]."""
        return self.config.dt

    @property
    def valve(self) -> ValveMap:
        """Both valves' map, lag and rate limit (:class:`~hps_gym.valve.ValveMap`)."""
        return self._core.valve

    @property
    def wheelbase_delay(self) -> float:
        """This episode's wheelbase time L / v [s] (0 on a road without a speed)."""
        return float(self._core.hp[0, hphys.DELAY])

    def plant_state(self) -> HalfTruckPlantState:
        """The truck's exact state now (a copy): what a full-state controller reads.

        Raises:
            RuntimeError: before the first reset.
        """
        if self.road is None:
            raise RuntimeError("plant_state() before reset()")
        return self._core.plant_state(0)

    def tire_roads(self, times: Any) -> np.ndarray:
        """(len(times), 4): height [m] and rate [m/s] of the road the front tire, then the
        rear tire feels at each of ``times`` [s] of this episode (the rear's a wheelbase
        later, each enveloped by its own contact patch), as the RK4 steps evaluate it.

        Raises:
            RuntimeError: before the first reset.
        """
        if self.road is None:
            raise RuntimeError("tire_roads() before reset()")
        return self._core.tire_roads(0, times)

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None
              ) -> tuple[np.ndarray, dict[str, Any]]:
        """Start an episode at rest on a new road.

        Args:
            seed: Seed of ``np_random`` (None: keep the current generator).
            options: ``{"road": spec}`` fixes this episode's road.

        Raises:
            ValueError: An unknown option or an invalid road.
        """
        super().reset(seed=seed)
        sampler = self.config.sampler
        if options:
            unknown = sorted(set(options) - {"road"})
            if unknown:
                raise ValueError(f"unknown reset option(s) {unknown}; valid: ['road']")
            if options.get("road") is not None:
                sampler = road_sampler(options["road"], self.config.duration)
        roads, obs = self._core.reset([0], [self.np_random], sampler)
        self.road = roads[0]
        info = self._info()
        info["road"] = self.road.to_dict()
        info["reference_acceleration"] = 1.0 / float(self._core.scale[0, 0])
        info["reference_tire_load_front"] = 1.0 / float(self._core.scale[0, 1])
        info["reference_tire_load_rear"] = 1.0 / float(self._core.scale[0, 2])
        info["wheelbase_delay"] = self.wheelbase_delay
        return obs[0], info

    def step(self, action: Any) -> tuple[np.ndarray, SupportsFloat, bool, bool, dict[str, Any]]:
        """Advance one control interval with the two commanded openings.

        Raises:
            RuntimeError: before the first reset.
            ValueError: an action that is not two finite real numbers.
        """
        if self.road is None:
            raise RuntimeError("step() before reset()")
        a = _as_actions(action)
        obs = self._core.step(a[None])
        r = self._core.res[0]
        return obs[0], float(r[kernels.R_REWARD]), bool(r[kernels.R_TERMINATED]), \
            bool(r[kernels.R_TRUNCATED]), self._info()

    def _info(self) -> dict[str, Any]:
        info = self._core.info(0)
        for k in _INFO_SKIP:
            del info[k]
        return info


def _as_actions(action: Any) -> np.ndarray:
    """The action as a float64 array (2,); raises ValueError naming a bad one."""
    try:
        arr = np.asarray(action)
        if arr.dtype.kind not in "fiu":
            raise TypeError(arr.dtype)
        arr = arr.astype(np.float64).reshape(-1)
    except (TypeError, ValueError, OverflowError):
        raise ValueError(f"action={action!r} must be two real numbers (front, rear)") from None
    if arr.shape != (2,):
        raise ValueError(f"action={action!r} has {arr.size} entries: an action is the front "
                         "and the rear valve's opening, shape (2,)")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"action={action!r} is not finite (NaN or inf)")
    return arr
