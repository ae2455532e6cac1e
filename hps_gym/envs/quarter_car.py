"""HPSQuarterCar-v0: semi-active control of a mining truck's hydro-pneumatic strut."""

from __future__ import annotations

import dataclasses
from typing import Any, SupportsFloat

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.envs.registration import EnvSpec

from hps_gym.envs import core
from hps_gym.envs.config import EnvConfig
from hps_gym.envs.doc import ENV_DOC
from hps_gym.envs.road_dist import road_sampler
from hps_gym.valve import ValveMap

__all__ = ["HPSQuarterCarEnv", "PlantState", "car_spaces", "control_rate"]


def control_rate(dt: float) -> float:
    """The control rate 1 / dt [Hz] (an int when whole): one rendered frame per step."""
    rate = 1.0 / dt
    return round(rate) if abs(rate - round(rate)) < 1e-9 * rate else rate


def car_spaces(config: EnvConfig, obs_table) -> tuple[tuple[str, ...], spaces.Box, spaces.Space]:
    """Observation names, observation space and action space of one car."""
    names = tuple(name for name, _, _ in obs_table)
    bound = np.array([b for _, _, b in obs_table], dtype=np.float32)
    obs_space = spaces.Box(-bound, bound, dtype=np.float32)
    if config.action_type == "discrete":
        return names, obs_space, spaces.Discrete(config.n_actions)
    return names, obs_space, spaces.Box(-1.0, 1.0, (1,), dtype=np.float32)

def episode_spec(spec: EnvSpec | None, n_steps: int) -> EnvSpec | None:
    """``spec`` with ``max_episode_steps`` = ``n_steps``, the env's own episode length
    (``gym.make`` and ``gym.make_vec`` hand an env a spec without one)."""
    if spec is not None and spec.max_episode_steps != n_steps:
        spec = dataclasses.replace(spec, max_episode_steps=n_steps)
    return spec


@dataclasses.dataclass(frozen=True)
class PlantState:
    """The plant's exact state after the last ``reset`` or ``step`` (a copy, SI units).

    What a full-state controller (e.g. :class:`hps_gym.optimal.mpc.MPC`) reads instead
    of the sensors. Positions are measured from static equilibrium, up positive.

    Attributes:
        time: Episode time [s].
        step: Control steps since the reset.
        z_b: Body (sprung mass) displacement [m].
        z_a: Axle (unsprung mass) displacement [m].
        dz_b: Body velocity [m/s].
        dz_a: Axle velocity [m/s].
        orifice_area: Actual (valve-filtered) orifice area [m^2].
        commanded_area: Orifice area commanded by the last action [m^2].
        last_action: The last action as played (clipped to [-1, 1]; 0 after a reset).
        comfort_filter: State of the streaming Wk comfort filter (2 values per
            second-order section, in section order).
        inv_a_ref: 1 / a_ref of this episode [s^2/m], the comfort term's scale as the
            reward applies it.
        inv_f_ref: 1 / F_ref of this episode [1/N], the tire-load term's scale.
    """

    time: float
    step: int
    z_b: float
    z_a: float
    dz_b: float
    dz_a: float
    orifice_area: float
    commanded_area: float
    last_action: float
    comfort_filter: tuple[float, ...]
    inv_a_ref: float
    inv_f_ref: float

    @property
    def deflection(self) -> float:
        """Strut deflection z_b - z_a [m] (compression < 0)."""
        return self.z_b - self.z_a

    @property
    def reference_acceleration(self) -> float:
        """This episode's comfort reference a_ref [m/s^2] (as in the reset ``info``)."""
        return 1.0 / self.inv_a_ref

    @property
    def reference_tire_load(self) -> float:
        """This episode's tire-load reference F_ref [N] (as in the reset ``info``)."""
        return 1.0 / self.inv_f_ref





_O = core.Out
(_DEFL, _RATE, _AREA, _FK, _FC, _FS, _FH, _FT, _AB, _AA, _AW, _AWMS, _Q, _T, _RC, _RT, _RTIRE,
 _RCH, _RTERM, _R, _TERM, _TRUNC) = (
    int(_O.DEFLECTION), int(_O.DEFLECTION_RATE), int(_O.ORIFICE_AREA), int(_O.ELASTIC_FORCE),
    int(_O.DAMPING_FORCE), int(_O.STOP_FORCE), int(_O.SUSPENSION_FORCE), int(_O.TIRE_FORCE),
    int(_O.BODY_ACC), int(_O.AXLE_ACC), int(_O.BODY_ACC_WEIGHTED),
    int(_O.BODY_ACC_WEIGHTED_MS), int(_O.ROAD_HEIGHT),
    int(_O.TIME), int(_O.REWARD_COMFORT), int(_O.REWARD_TRAVEL), int(_O.REWARD_TIRE_LOAD),
    int(_O.REWARD_CHATTER), int(_O.REWARD_TERMINATION), int(_O.REWARD), int(_O.TERMINATED),
    int(_O.TRUNCATED))


def _unpack(v: list[float]) -> tuple[float, bool, bool, dict[str, float]]:
    """(reward, terminated, truncated, info) of one car's ``out`` column as a list.

    A dict literal with constant keys is the cheapest way to give every step a fresh
    dict of Python floats; its keys are :data:`core.INFO_KEYS` in order (tested).
    """
    return v[_R], v[_TERM] != 0.0, v[_TRUNC] != 0.0, {
        "deflection": v[_DEFL], "deflection_rate": v[_RATE], "orifice_area": v[_AREA],
        "elastic_force": v[_FK], "damping_force": v[_FC], "stop_force": v[_FS],
        "suspension_force": v[_FH], "tire_force": v[_FT], "body_acc": v[_AB],
        "axle_acc": v[_AA], "body_acc_weighted": v[_AW], "body_acc_weighted_ms": v[_AWMS],
        "road_height": v[_Q], "time": v[_T],
        "reward_comfort": v[_RC], "reward_travel": v[_RT], "reward_tire_load": v[_RTIRE],
        "reward_chatter": v[_RCH], "reward_termination": v[_RTERM]}


class HPSQuarterCarEnv(gym.Env[np.ndarray, Any]):
    __doc__ = ENV_DOC

    metadata = {"render_modes": ["human", "rgb_array"], "render_fps": 100}

    def __init__(self, config: EnvConfig | dict[str, Any] | None = None,
                 render_mode: str | None = None, **kwargs: Any) -> None:
        self.config = EnvConfig.coerce(config, **kwargs)
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode={render_mode!r} is not one of "
                             f"{self.metadata['render_modes']}")
        self.render_mode = render_mode
        self.base_config = self.config
        """The config as made (with its ``variants``); ``config`` is the episode's car."""
        self._variants = self.config.variant_configs()
        self._cores: dict[int, core.Core] = {}
        self._core = core.Core(self.config, 1)
        if self._variants:
            self._use_variant(0)
        self.car = self._core.car
        self.observation_names, self.observation_space, self.action_space = \
            car_spaces(self.config, self._core.obs_table)
        self._discrete = self.config.action_type == "discrete"
        self._levels = self.config.discrete_levels
        self.road = None
        self._sampler = self.config.sampler
        self._row = self._core.out[:, 0]
        self._viewer = None
        self.metadata = dict(self.metadata, render_fps=control_rate(self.config.dt))

    # -- properties ------------------------------------------------------------------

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
        """The valve: its action map, lag and rate limit (a frozen
        :class:`~hps_gym.valve.ValveMap`)."""
        return self._core.valve

    @property
    def a_min(self) -> float:
        """Smallest orifice area (action -1) [m^2]."""
        return self._core.a_min

    @property
    def a_max(self) -> float:
        """Largest orifice area (action +1) [m^2]."""
        return self._core.a_max

    @property
    def a_passive(self) -> float:
        """Orifice area of action 0 [m^2] (the paper's 7.5 mm orifice by default)."""
        return self._core.a_center

    def action_to_area(self, action: float | np.ndarray) -> float | np.ndarray:
        """Orifice area [m^2] commanded by a normalised action (clipped to [-1, 1])."""
        return self._core.commanded_area(action)

    def area_to_action(self, area: float | np.ndarray) -> float | np.ndarray:
        """Normalised action that commands an orifice area [m^2]."""
        return self._core.opening(area)

    def plant_state(self) -> PlantState:
        """The plant's exact state now (after the last ``reset`` or ``step``), as a copy.

        Raises:
            RuntimeError: Before the first ``reset``.
        """
        if self.road is None:
            raise RuntimeError("plant_state() needs an episode: call reset() first")
        c = self._core
        w = c.work[0]
        z_b, z_a, dz_b, dz_a = (float(v) for v in c.state[0])
        filt = w[core.Work.FILT: core.Work.FILT + 2 * c.sos.shape[0]]
        return PlantState(
            time=float(c.t[0]), step=int(round(w[core.Work.STEP])), z_b=z_b, z_a=z_a,
            dz_b=dz_b, dz_a=dz_a, orifice_area=float(c.area[0]),
            commanded_area=float(c.cmd[0]), last_action=2.0 * float(w[core.Work.UPREV]) - 1.0,
            comfort_filter=tuple(float(v) for v in filt),
            inv_a_ref=float(w[core.Work.INV_AREF]), inv_f_ref=float(w[core.Work.INV_FREF]))

    # -- gymnasium API ---------------------------------------------------------------

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None
              ) -> tuple[np.ndarray, dict[str, Any]]:
        """Start an episode at rest on a new road.

        Args:
            seed: Seed of ``np_random`` (None: keep the current generator).
            options: ``{"road": spec}`` fixes this episode's road (a mapping, a Road
                or a distribution, see :mod:`hps_gym.envs.road_dist`).

        Returns:
            The first observation and the reset info.

        Raises:
            ValueError: An unknown option or an invalid road.
        """
        super().reset(seed=seed)
        if self._variants:
            self._use_variant(int(self.np_random.integers(len(self._variants))))
        sampler = self._sampler
        if options:
            unknown = sorted(set(options) - {"road"})
            if unknown:
                raise ValueError(f"unknown reset option(s) {unknown}; valid: ['road']")
            if options.get("road") is not None:
                sampler = road_sampler(options["road"], self.config.duration)
        obs = np.empty(self._core.n_obs, dtype=np.float32)
        self.road = self._core.reset([0], [self.np_random], sampler, obs)[0]
        _, _, _, info = _unpack(self._row.tolist())
        info["road"] = self.road.to_dict()
        info["reference_acceleration"] = 1.0 / float(self._core.work[0, core.Work.INV_AREF])
        info["reference_tire_load"] = 1.0 / float(self._core.work[0, core.Work.INV_FREF])
        if self._variants:
            info["variant"] = dict(self.base_config.variants[self._variant])
        if self.render_mode == "human":
            self.render()
        return obs, info

    def _use_variant(self, k: int) -> None:
        """Run the car of ``variants[k]`` from now on (its buffers kept for later episodes)."""
        if k not in self._cores:
            self._cores[k] = core.Core(self._variants[k], 1)
        self._variant = k
        self._core = self._cores[k]
        self.config = self._variants[k]
        self.car = self._core.car
        self._row = self._core.out[:, 0]

    def step(self, action: Any) -> tuple[np.ndarray, SupportsFloat, bool, bool, dict[str, Any]]:
        """Advance one control interval with the commanded opening ``action``.

        Raises:
            ValueError: A NaN or infinite action (or an invalid discrete index).
        """
        if self._discrete:
            a = self._level(action)
        elif type(action) is np.ndarray and action.shape == (1,) and action.dtype.kind in "fiu":
            a = action.item()
        else:
            a = self._as_float(action)
        if a - a != 0.0:
            raise ValueError(f"action={action!r} is not finite (NaN or inf); actions must be "
                             "finite numbers in [-1, 1]")
        c = self._core
        obs = core.step_one(c.pv, c.cfg, c.buf, c.kinds, c.rps, c.prof, c.out, a)
        if c.noise and c.work[0, core.Work.NPTR] >= core.NOISE_BLOCK:
            c.draw_noise(0, self.np_random)
        reward, terminated, truncated, info = _unpack(self._row.tolist())
        if self.render_mode == "human":
            self.render()
        return obs, reward, terminated, truncated, info

    def _as_float(self, action: Any) -> float:
        try:
            arr = np.asarray(action)
            if arr.dtype.kind not in "fiu":  # no bool, complex, string or object
                raise TypeError(arr.dtype)
            arr = arr.astype(np.float64)
        except (TypeError, ValueError, OverflowError):
            raise ValueError(f"action={action!r} must be a real number or an array of one "
                             "real number") from None
        if arr.shape not in ((), (1,)):
            raise ValueError(f"action={action!r} has shape {arr.shape}: an action is one number "
                             "or an array of shape (1,)")
        return float(arr.reshape(-1)[0])

    def _level(self, action: Any) -> float:
        try:
            k = int(action)
            ok = k == action and 0 <= k < len(self._levels)
        except (TypeError, ValueError, OverflowError):
            ok = False
        if not ok:
            raise ValueError(f"action={action!r} is not a valid index in "
                             f"[0, {len(self._levels)}) of the discrete openings")
        return self._levels[k]

    def render(self) -> np.ndarray | None:
        """An RGB frame (``"rgb_array"``) or a window update (``"human"``)."""
        if self.render_mode is None:
            gym.logger.warn("render() called without a render_mode; "
                            'use gym.make(..., render_mode="rgb_array")')
            return None
        from hps_gym.envs.render import HumanViewer, draw_frame

        c = self._core
        s = self.car.strut
        frame = draw_frame(self.road, float(c.t[0]), float(c.state[0, 0]), float(c.state[0, 1]),
                           float(c.opening(c.area[0])), s.bump_travel, s.rebound_travel)
        if self.render_mode == "rgb_array":
            return frame
        if self._viewer is None:
            self._viewer = HumanViewer(self.metadata["render_fps"])
        self._viewer.show(frame)
        return None

    def close(self) -> None:
        """Close the render window, if any."""
        if self._viewer is not None:
            self._viewer.close()
            self._viewer = None

    def __getstate__(self) -> dict[str, Any]:
        state = self.__dict__.copy()
        state["_viewer"] = None
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__dict__.update(state)
        self._row = self._core.out[:, 0]
