"""Validated configuration of HPSHalfTruck-v0 (single and vector env).

Every keyword of the half-truck envs is a field of the frozen :class:`HalfTruckConfig`;
an unknown key or an impossible value raises :class:`hps_gym.envs.config.ConfigError`
naming it (and, for an unknown key, listing the valid ones), once, at construction.
The quarter car's pieces are reused: the reward's :class:`~hps_gym.rewards.RewardConfig`,
the road sampler (:func:`hps_gym.envs.road_dist.road_sampler`) and the valve's
:class:`~hps_gym.valve.ValveMap`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from hps_gym import params as qc
from hps_gym import physics
from hps_gym.envs.config import MAX_SUBSTEP, TERMINATIONS, ConfigError, coerce_config
from hps_gym.envs.road_dist import RoadSampler, road_sampler
from hps_gym.half_truck import kernels
from hps_gym.half_truck import params as hparams
from hps_gym.rewards import RewardConfig
from hps_gym.validate import is_real, positive, real
from hps_gym.valve import ValveMap

__all__ = ["DEFAULT_ROADS", "HalfTruckConfig"]

DEFAULT_ROADS: dict[str, Any] = {
    "type": "mixture",
    "roads": [
        {
            "type": "sine",
            "wavelength": [2.0, 4.0, 8.0, 16.0],
            "speed": [4.0, 8.0, 12.0],
            "amplitude": [0.01, 0.03, 0.05],
        },
        {
            "type": "half_sine",
            "height": 0.065,
            "length": 0.64,
            "speed": [float(v) for v in range(2, 13)],
            "start_time": 1.0,
            "period": 3.0,
        },
    ],
    "weights": [0.5, 0.5],
}
"""The default road distribution of the half-truck, each half with probability 1/2:
sine roads by wavelength (2 ... 16 m, passed at 4, 8 or 12 m/s, 1 ... 5 cm), and the
quarter car's half-sine bump series (0.065 m, 0.64 m, 2 ... 12 m/s, a bump every 3 s
from t = 1 s). Every road has a speed, so the rear axle meets the front's road L / v
later (the quarter car's sines by frequency are rig inputs with no speed)."""

TRUCK_KEYS = ("pitch_inertia", "wheelbase", "seat_behind_front_axle")
"""The half-truck fields ``truck_overrides`` may set."""


@dataclass(frozen=True)
class HalfTruckConfig:
    """All keywords of HPSHalfTruck-v0, with units. Defaults are the documented env."""

    load: str | float = "full"
    """``"full"``, ``"empty"`` or the payload as a fraction in [0, 1]."""
    gas: str = "balanced"
    """Gas model of the struts (:func:`hps_gym.params.preset`)."""
    plant: str = "paper"
    """``"paper"`` or ``"field"`` (:data:`hps_gym.params.PLANTS`)."""
    truck_overrides: Mapping[str, float] | tuple[tuple[str, float], ...] = ()
    """Overrides of :data:`TRUCK_KEYS` (SI units), e.g. ``{"pitch_inertia": 3e5}``."""
    road: Any = None
    """Road spec or distribution of the front tire (:mod:`hps_gym.envs.road_dist`); None
    = :data:`DEFAULT_ROADS`."""
    dt: float = 0.01
    """Control interval [s]."""
    substeps: int = 10
    """RK4 substeps per control interval (1 ms by default)."""
    duration: float = 10.0
    """Episode length [s]; a multiple of dt."""
    reward: RewardConfig | Mapping[str, Any] = RewardConfig()
    """Reward weights and normalisation (:class:`hps_gym.rewards.RewardConfig`)."""
    preview: float | Sequence[float] = ()
    """Road preview: times ahead [s] at which the road height at the front axle is
    appended to the observation; empty = none."""
    wheelbase_preview: float | Sequence[float] = ()
    """Wheelbase preview: look-ahead times d [s] of the rear axle; for each, what the front
    strut measured at t - L / v + d (its deflection rate and axle acceleration), i.e.
    where the rear axle will be at t + d. A d beyond L / v gives the latest measurement;
    before the episode's start the truck was at rest (zeros). Empty = none."""
    strut_pressure: bool = False
    """Append both struts' gas pressures [MPa] (front, rear) to the observation."""
    velocity_filter_tau: float = 1.0
    """Leak time constant of each strut point's body velocity estimate [s]."""
    valve_min_diameter: float = 3.75e-3
    """Smallest orifice diameter (action -1) [m], both valves."""
    valve_max_diameter: float = 15.0e-3
    """Largest orifice diameter (action +1) [m], both valves."""
    valve_tau: float = 0.015
    """First-order lag time constant of each valve [s]; 0 = no lag."""
    valve_rate: float = 20.0
    """Rate limit of each valve [full ranges per second]; ``math.inf`` = none."""
    terminate_on: str | Sequence[str] = ()
    """Events that end an episode, any of ``"stop_hit"`` and ``"lift_off"`` (either
    axle); default none."""
    stop_hit_load: float = 1.0
    """Stop force of an axle that counts as a hard hit, in units of that axle's static
    sprung weight [-]."""
    _sampler: RoadSampler | None = field(default=None, init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        for name, options in (("gas", qc.GAS_MODELS), ("plant", qc.PLANTS)):
            if getattr(self, name) not in options:
                raise ConfigError(f"{name}={getattr(self, name)!r} is not one of {list(options)}")
        try:
            load = self.load if isinstance(self.load, str) else qc.load_fraction(self.load)
            qc.load_fraction(load)
            reward = RewardConfig.coerce(self.reward)
        except ValueError as err:
            raise ConfigError(str(err)) from None
        for name in ("dt", "duration", "velocity_filter_tau", "valve_min_diameter",
                     "valve_max_diameter", "stop_hit_load"):
            positive(name, getattr(self, name), error=ConfigError)
        positive("valve_tau", self.valve_tau, allow_zero=True, error=ConfigError)
        if not (is_real(self.valve_rate) and self.valve_rate > 0):
            raise ConfigError(f"valve_rate={self.valve_rate!r} must be > 0 (math.inf = off)")
        if not self.valve_max_diameter > self.valve_min_diameter:
            raise ConfigError(f"valve_max_diameter={self.valve_max_diameter!r} must be > "
                              f"valve_min_diameter={self.valve_min_diameter!r}")
        if not isinstance(self.strut_pressure, (bool, np.bool_)):
            raise ConfigError(f"strut_pressure={self.strut_pressure!r} must be True or False")
        if isinstance(self.substeps, bool) or not isinstance(self.substeps, (int, np.integer)) \
                or self.substeps < 1:
            raise ConfigError(f"substeps={self.substeps!r} must be a positive integer")
        term = (self.terminate_on,) if isinstance(self.terminate_on, str) else self.terminate_on
        if not isinstance(term, (tuple, list)) or not all(x in TERMINATIONS for x in term):
            raise ConfigError(f"terminate_on={self.terminate_on!r}: each entry must be one of "
                              f"{list(TERMINATIONS)}")
        values = {"load": load, "reward": reward, "substeps": int(self.substeps),
                  "preview": _times("preview", self.preview),
                  "wheelbase_preview": _times("wheelbase_preview", self.wheelbase_preview),
                  "truck_overrides": _truck_overrides(self.truck_overrides),
                  "terminate_on": tuple(x for x in TERMINATIONS if x in term),
                  "strut_pressure": bool(self.strut_pressure)}
        for name, value in values.items():
            object.__setattr__(self, name, value)  # frozen: the one place fields are set
        self._check_timing()
        try:
            object.__setattr__(self, "_sampler", road_sampler(self.road, self.duration))
        except (TypeError, ValueError) as err:
            raise ConfigError(f"road: {err}") from None

    def _check_timing(self) -> None:
        if self.dt > 0.05:
            raise ConfigError(f"dt={self.dt!r} s is too coarse: the control rate 1/dt must be "
                              ">= 20 Hz for the Wk comfort filter")
        n = round(self.duration / self.dt)
        if n < 1 or abs(n * self.dt - self.duration) > 1e-9 * max(1.0, self.duration):
            raise ConfigError(f"duration={self.duration!r} s must be a positive multiple of "
                              f"dt={self.dt!r} s")
        truck = self.truck()
        h = self.dt / self.substeps
        a_min = qc.circle_area(self.valve_min_diameter)
        h_max = min(physics.max_stable_step(c, a_min) for c in (truck.front, truck.rear))
        if h > min(MAX_SUBSTEP * (1 + 1e-12), h_max):
            need = max(math.ceil(self.dt / MAX_SUBSTEP * (1 - 1e-12)), math.ceil(self.dt / h_max))
            raise ConfigError(f"dt / substeps = {h:.4g} s is above the RK4 stability limit "
                              f"{min(MAX_SUBSTEP, h_max):.3g} s of {truck.name}: use substeps "
                              f">= {need}")

    @classmethod
    def coerce(cls, config: HalfTruckConfig | Mapping[str, Any] | None = None,
               **kwargs: Any) -> HalfTruckConfig:
        """A HalfTruckConfig from a config or mapping, with keyword overrides.

        Raises:
            ConfigError: an unknown key (named, with the valid keys) or a bad value.
        """
        return coerce_config(cls, config, kwargs, "a HalfTruckConfig", "HPSHalfTruck-v0")

    def truck(self) -> hparams.HalfTruckParams:
        """The half-truck of this config (:func:`hps_gym.half_truck.params.preset`)."""
        return hparams.preset(self.load, self.gas, self.plant, **dict(self.truck_overrides))

    def valve(self, truck: hparams.HalfTruckParams | None = None) -> ValveMap:
        """Both struts' valve (they share the passive orifice, hence one map)."""
        truck = self.truck() if truck is None else truck
        return ValveMap.of(self.valve_min_diameter, self.valve_max_diameter,
                           truck.front.strut.orifice_area, self.valve_tau, self.valve_rate,
                           self.dt / self.substeps)

    @property
    def sampler(self) -> RoadSampler:
        """The road sampler built from ``road``."""
        assert self._sampler is not None
        return self._sampler

    @property
    def n_steps(self) -> int:
        """Control steps per episode."""
        return round(self.duration / self.dt)

    def kernel_cfg(self, truck: hparams.HalfTruckParams | None = None) -> np.ndarray:
        """The constants (len(kernels.CFG),) the compiled step reads."""
        valve = self.valve(truck)
        r = self.reward
        values = {"DT": self.dt, "H": self.dt / self.substeps, "NSUB": self.substeps,
                  "ALPHA": valve.alpha, "MAXDA": valve.max_da, "AC": valve.a_center,
                  "LOGR": valve.log_ratio, "WC": r.comfort, "WT": r.travel,
                  "WTIRE": r.tire_load, "WCH": r.chatter, "WTERM": r.termination,
                  "ONSET": r.travel_onset, "TSTOP": float("stop_hit" in self.terminate_on),
                  "TLIFT": float("lift_off" in self.terminate_on),
                  "STOPHIT": self.stop_hit_load, "NSTEPS": self.n_steps}
        return np.array([values[k] for k in kernels.CFG], dtype=np.float64)


def _times(name: str, spec: Any) -> tuple[float, ...]:
    times = (spec,) if is_real(spec) else spec
    if not isinstance(times, (tuple, list)) or not all(
            is_real(p) and math.isfinite(p) and 0.0 <= p <= 10.0 for p in times):
        raise ConfigError(f"{name}={spec!r} must be a sequence of times ahead in [0, 10] s")
    return tuple(float(p) for p in times)


def _truck_overrides(spec: Any) -> tuple[tuple[str, float], ...]:
    if isinstance(spec, Mapping):
        items = list(spec.items())
    elif isinstance(spec, (tuple, list)) and all(
            isinstance(p, (tuple, list)) and len(p) == 2 for p in spec):
        items = [tuple(p) for p in spec]
    else:
        raise ConfigError(f"truck_overrides={spec!r} must be a mapping of {list(TRUCK_KEYS)} "
                          "to values")
    unknown = sorted(str(k) for k, _ in items if k not in TRUCK_KEYS)
    if unknown:
        raise ConfigError(f"unknown truck_overrides key(s) {unknown}; valid: {list(TRUCK_KEYS)}")
    for k, v in items:
        if k == "seat_behind_front_axle":  # ahead of the front axle is negative
            real(f"truck_overrides[{k!r}]", v, error=ConfigError)
        else:
            positive(f"truck_overrides[{k!r}]", v, error=ConfigError)
    return tuple(sorted((str(k), float(v)) for k, v in items))
