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


ENV_DOC = r"""
    ## Description

    A 2-DOF quarter car of a Caterpillar 773E-class mining dump truck with the
    hydro-pneumatic suspension (HPS) strut of Long et al. (Eqs. 1-15, with the
    errata of ``shared/paper/ERRATA.md`` resolved, physics in
    :mod:`hps_gym.physics`). The strut's gas spring and check valve are
    passive; its main orifice A_1 is a semi-active valve that the agent opens
    and closes to improve ride comfort. The paper's fixed 7.5 mm orifice is the
    action 0 of the valve's range. Gravity is balanced at static equilibrium;
    the state is measured from there. The tire can lift off; the strut has bump
    and rebound stops.

    Two plants (``plant=``): ``"paper"`` (default) is the printed model, with
    Table II's stiff point-contact tire; ``"field"`` is the machine as built:
    the 24.00R35 earthmover tires' stiffness, the road averaged over their
    contact patch (enveloping), and the rebound chamber's cavitation limit on
    compression damping (``docs/parameters.md``, ``docs/field-plant.md``). The
    payload ``load`` is ``"full"``, ``"empty"`` or a fraction in [0, 1].

    Time: the agent acts every ``dt`` = 0.01 s (100 Hz); each control step
    integrates ``substeps`` = 10 fixed RK4 steps (h = 1 ms; < 0.1 % RMS
    acceleration error against a tight solve_ivp reference). The valve
    command is held over the control step and filtered by the valve model.

    ## Action Space

    ``Box(-1, 1, (1,), float32)``: the commanded normalised opening a. It maps
    log-linearly to the orifice area between the smallest and largest opening,

        A(a) = sqrt(A_min A_max) (A_max / A_min)^(a / 2),

    with d_min = 3.75 mm (a = -1, A_min = 11.0 mm^2) and d_max = 15 mm (a = +1,
    A_max = 176.7 mm^2), so a = 0 is exactly the paper's passive 7.5 mm orifice
    (44.2 mm^2) and equal action steps are equal factors in damping force
    (F ~ 1/A^2). Finite actions outside [-1, 1] are clipped to it; a NaN or
    infinite action raises ValueError. The check valve (A_2) stays passive.

    Valve model: the area follows the command with a first-order lag
    (``valve_tau`` = 15 ms) and a rate limit (``valve_rate`` = 20 full ranges per
    second, i.e. A_min to A_max in 50 ms), applied at every RK4 substep; both can
    be switched off (``valve_tau=0``, ``valve_rate=math.inf``).

    ``action_type="discrete"`` gives ``Discrete(n)`` over ``discrete_levels``
    normalised openings (default 5: -1, -0.5, 0, 0.5, 1; index 2 is passive).

    ## Observation Space

    ``Box(-bound, bound, (n,), float32)``. Default (``observation="sensors"``),
    what a truck's sensors give:

    | Num | Observation | Unit | Bound |
    |-----|-------------|------|-------|
    | 0 | strut deflection x = z_b - z_a (compression < 0) | m | 0.5 |
    | 1 | deflection rate dx/dt | m/s | 20 |
    | 2 | body (sprung mass) acceleration | m/s^2 | 500 |
    | 3 | axle (unsprung mass) acceleration | m/s^2 | 5000 |
    | 4 | current valve opening (actual area, normalised like the action) | - | 1 |
    | 5 | estimated body velocity (leaky integral of entry 2, tau = 1 s) | m/s | 20 |

    ``observation="full"`` appends the physical state and the road:

    | Num | Observation | Unit | Bound |
    |-----|-------------|------|-------|
    | 6 | body displacement z_b | m | 2 |
    | 7 | axle displacement z_a | m | 2 |
    | 8 | body velocity | m/s | 20 |
    | 9 | axle velocity | m/s | 20 |
    | 10 | road height q | m | 2 |
    | 11 | road rate dq/dt | m/s | 50 |

    ``preview=(tau_1, ...)`` appends the road height q(t + tau_k) [m] (bound 2
    m) for each preview time tau_k [s]. ``strut_pressure=True`` appends, last,
    the strut's gas pressure p = p_0 (V_0 / V)^n [MPa] (bound 200 MPa): the
    transducer a haul truck's payload monitor reads, so a policy can see the load
    (p_0 is 2.1-10.8 MPa from empty to full; noise-free).

    Why the bounds hold: the stroke is 0.15 m to the bump stop and 0.10 m to the
    rebound stop, and the stiff stops (10 MN/m) keep the deflection within a few
    centimetres beyond them (largest seen: 0.20 m). The other bounds are at least
    2.5x the largest values seen in a random-action soak with the valve held
    closed, open and switched bang-bang, over both axles and loads, on the
    default roads, sines up to 6 Hz and 6 cm, 10 cm bumps up to 15 m/s and ISO
    8608 class C-E roads at 5-15 m/s (largest: 7.3 m/s, 200 m/s^2 body, 1070
    m/s^2 axle, 4.4 m/s; ``tests/test_env_soak.py`` checks that nothing is clipped
    there). A value beyond its bound (only on rougher custom roads) is clipped to
    it, so an observation is always inside the Box.

    Sensor noise (``sensor_noise``): Gaussian noise on entries 0-3, drawn from the
    env's ``np_random``; the velocity estimate integrates the noisy
    acceleration. Entries 4 and 6+ are noise-free.

    ## Rewards

    Ride comfort first (see :mod:`hps_gym.rewards`). The default weights are the
    benchmark objective; their rationale is in ``docs/objective.md``. Per step,

        reward = comfort + travel + tire_load + chatter + termination

    * comfort = -1.0 mean(a_w^2) / a_ref^2: a_w is the ISO 2631-1 Wk-weighted
      body acceleration from a streaming filter at the integration rate
      (coefficients from ``hps_gym.comfort.weighting_sos("Wk", substeps/dt)``,
      1 kHz by default) sampled at every RK4 step, the mean is over the control
      step's RK4 steps, and a_ref is the Wk-weighted RMS (at the same rate) of
      the *passive* strut (action 0) on the same road over a full episode.
      The passive strut therefore scores -1 per step on average on every road
      and the mean comfort term of a controller is minus its squared RMS ratio
      to passive.
    * tire_load = -0.5 (F_t / F_ref)^2: dynamic tire load (road friendliness),
      F_ref the passive RMS on the same road.
    * travel = -10.0 max(0, (u - 0.7) / 0.3)^2, u the fraction of the travel to
      the stop on that side: zero in the middle 70 % of each stroke, 1 at a stop.
    * chatter = -0.1 du^2, du the change of the commanded opening (a + 1) / 2.
    * termination = -2.0 x (steps left) on a terminating step (only with
      ``terminate_on``).

    Each term is in ``info["reward_<term>"]``; they sum to the reward. Weights,
    floors and a fixed normalisation are set by ``reward={...}``.

    ## Starting State

    Static equilibrium at rest (x = 0, all velocities 0) at t = 0, valve at the
    passive opening (a = 0), comfort filter and velocity estimate at zero. The
    randomness of an episode is its road.

    ## Episode End

    Truncation at ``duration`` = 10 s (1000 steps), by the env itself. The
    registration has no fixed ``max_episode_steps`` (``gym.spec`` shows None
    before any ``make``), so ``gym.make`` adds no ``TimeLimit``; the made env's
    ``spec.max_episode_steps`` is its own length, ``duration / dt`` of the
    keywords (1000 by default), which spec-based wrappers such as
    ``TimeAwareObservation`` read. Termination only if asked for
    with ``terminate_on``: ``"stop_hit"`` (stop force above ``stop_hit_load`` x
    m_b g) and/or ``"lift_off"`` (the tire load reaches zero).

    Roads: by default each reset draws from the paper's roads (``DEFAULT_ROADS``:
    sine roads 0.5-5 Hz, 1-5 cm, and series of half-sine bumps q0 = 0.065 m,
    L_E = 0.64 m at 2-12 m/s); ``road=...`` sets another road or distribution
    and ``reset(options={"road": ...})`` fixes the road of one episode, e.g.
    ``{"type": "sine", "frequency": 2.0, "amplitude": 0.05}``,
    ``{"type": "half_sine", "height": 0.065, "length": 0.64, "speed": 5.0}``,
    ``{"type": "iso8608", "class": "D", "speed": 10.0}`` (SI units). All
    randomness comes from ``self.np_random``.

    ## Information

    ``info`` of every step (floats, SI units): ``deflection``, ``deflection_rate``,
    ``orifice_area``, ``elastic_force``, ``damping_force``, ``stop_force``,
    ``suspension_force``, ``tire_force`` (dynamic part), ``body_acc``,
    ``axle_acc``, ``body_acc_weighted`` (the Wk-weighted body acceleration at the
    step's last RK4 step [m/s^2]), ``body_acc_weighted_ms`` (its mean square over
    the step's RK4 steps [m^2/s^4], what the comfort term scores), ``road_height``,
    ``time``, and the
    reward terms ``reward_comfort``, ``reward_travel``, ``reward_tire_load``,
    ``reward_chatter``, ``reward_termination``. ``reset`` returns the same keys
    (reward terms 0) plus ``road`` (the road as a mapping),
    ``reference_acceleration`` [m/s^2] and ``reference_tire_load`` [N].

    ``env.unwrapped.plant_state()`` returns the exact state (a frozen
    :class:`PlantState`: positions, velocities, actual and commanded orifice area,
    time, step, last action, Wk filter state and the episode's reward scales), for
    full-state controllers and analysis; the observation is what a controller on
    the truck would see.

    ## Arguments

    ``gym.make("HPSQuarterCar-v0", **kwargs)``: every field of
    :class:`hps_gym.envs.config.EnvConfig` (``axle``, ``load``, ``gas``, ``plant``,
    ``car_overrides``, ``road``, ``dt``, ``substeps``, ``duration``, ``reward``,
    ``observation``, ``preview``, ``strut_pressure``, ``velocity_filter_tau``, ``sensor_noise``,
    ``action_type``, ``discrete_levels``, ``valve_min_diameter``,
    ``valve_max_diameter``, ``valve_tau``, ``valve_rate``, ``terminate_on``,
    ``stop_hit_load``), or ``config=EnvConfig(...)`` / a mapping; plus
    ``render_mode`` (``"rgb_array"`` or ``"human"``). Unknown keys and bad values
    raise ``ConfigError`` (a ValueError) naming them.

    ## Version History

    * v0: initial version (``plant``, ``strut_pressure`` added as keywords
      whose defaults keep the original env).
"""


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
        self._core = core.Core(self.config, 1)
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
        if self.render_mode == "human":
            self.render()
        return obs, info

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
