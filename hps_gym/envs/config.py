"""Validated configuration of HPSQuarterCar-v0 (single and vector env).

Every keyword of the environments is a field of the frozen :class:`EnvConfig`;
``HPSQuarterCarEnv(config=..., **kwargs)`` accepts an EnvConfig, a mapping of
its fields, or plain keywords (keywords override the config). An unknown key
or an impossible value raises :class:`ConfigError` (a ValueError) naming it.
Validation happens here, once, never in the step.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from hps_gym import params as hps_params
from hps_gym import physics
from hps_gym.envs.road_dist import RoadSampler, road_sampler
from hps_gym.rewards import RewardConfig
from hps_gym.roads import Road
from hps_gym.validate import is_real, positive
from hps_gym.valve import ValveMap

__all__ = ["ConfigError", "EnvConfig", "NOISE_SENSORS", "NOISE_SCALES", "TERMINATIONS",
           "VARIANT_KEYS"]


class ConfigError(ValueError):
    """An unknown configuration key or an invalid value (the message names it)."""


NOISE_SENSORS: tuple[str, ...] = ("deflection", "deflection_rate", "body_acc", "axle_acc")
"""The measured signals that sensor noise can be added to."""
NOISE_SCALES: tuple[float, ...] = (0.01, 0.1, 1.0, 10.0)
"""Typical scale of each noisy sensor [m, m/s, m/s^2, m/s^2]; a scalar ``sensor_noise``
is the noise standard deviation as a fraction of these."""
VARIANT_KEYS: tuple[str, ...] = ("plant", "axle", "load", "gas", "car_overrides")
"""The keys a car variant may set (``EnvConfig.variants``)."""
TERMINATIONS: tuple[str, ...] = ("stop_hit", "lift_off")
"""Events that can end an episode (``terminate_on``)."""
OBSERVATIONS: tuple[str, ...] = ("sensors", "full")
ACTION_TYPES: tuple[str, ...] = ("continuous", "discrete")
RoadSpec = Road | RoadSampler | Mapping[str, Any] | Sequence[Any] | None
"""What ``road`` accepts: a road, a mapping spec or distribution, a list of them, or None."""
MAX_SUBSTEP = 0.005
"""Largest RK4 step dt / substeps [s] accepted (stability on the stop contacts)."""


@dataclass(frozen=True)
class EnvConfig:
    """All keywords of HPSQuarterCar-v0, with units. Defaults are the documented env."""

    axle: str = "front"
    """Which strut: ``"front"`` (i = 1) or ``"rear"`` (i = 2) of Table II."""
    load: str | float = "full"
    """``"full"`` (the paper's case), ``"empty"``, or the payload as a fraction in
    [0, 1] (0 = empty, 1 = full)."""
    gas: str = "balanced"
    """Gas model of :func:`hps_gym.params.preset`: ``"balanced"`` or ``"paper"``."""
    plant: str = "paper"
    """Which model of the machine (:data:`hps_gym.params.PLANTS`): ``"paper"`` (the
    printed model, Table II's point-contact tire) or ``"field"`` (the 24.00R35 tires'
    stiffness, contact-patch enveloping and the rebound chamber's cavitation limit)."""
    car_overrides: Mapping[str, float] | tuple[tuple[str, float], ...] = ()
    """Mapping of car or strut parameter overrides passed to ``preset`` (SI units),
    e.g. ``{"bump_travel": 0.12}``; stored as a sorted tuple of pairs."""
    road: RoadSpec = None
    """Road spec or distribution (see :mod:`hps_gym.envs.road_dist`); None = the
    paper's sine roads and half-sine bumps (``DEFAULT_ROADS``)."""
    dt: float = 0.01
    """Control interval [s] (100 Hz); the reward's Wk filter runs at the RK4 rate,
    substeps / dt."""
    substeps: int = 10
    """RK4 substeps per control interval (h = dt / substeps = 1 ms by default)."""
    duration: float = 10.0
    """Episode length [s]; a multiple of dt (truncation at the time limit)."""
    reward: RewardConfig | Mapping[str, Any] = RewardConfig()
    """Reward weights and normalisation: a :class:`hps_gym.rewards.RewardConfig`
    or a mapping of its fields."""
    observation: str = "sensors"
    """``"sensors"`` (what the truck can measure) or ``"full"`` (plus the physical
    state and the road height and rate)."""
    preview: float | Sequence[float] = ()
    """Road preview: times ahead [s] at which the road height is appended to the
    observation, e.g. ``(0.05, 0.1, 0.2)``; empty = no preview."""
    strut_pressure: bool = False
    """Append the strut's gas pressure p = p_0 (V_0 / V)^n [MPa] to the observation
    (last entry): the pressure transducer a haul truck's payload monitor reads. It
    carries the static load (p_0 scales with the sprung weight) and is noise-free."""
    velocity_filter_tau: float = 1.0
    """Leak time constant of the body velocity estimate [s] (leaky integration of
    the measured body acceleration)."""
    sensor_noise: float | Mapping[str, float] | tuple[float, float, float, float] = 0.0
    """Gaussian sensor noise: a scalar (std as a fraction of ``NOISE_SCALES``) or a
    mapping ``{sensor: std}`` in SI units over ``NOISE_SENSORS``; stored as a
    tuple of the four standard deviations."""
    action_type: str = "continuous"
    """``"continuous"`` (Box(-1, 1, (1,))) or ``"discrete"`` (Discrete(n))."""
    discrete_levels: int | Sequence[float] = 5
    """For ``action_type="discrete"``: the number n >= 2 of openings (evenly spaced
    in the normalised action, -1 ... 1) or an explicit sequence of normalised
    actions in [-1, 1]; stored as a tuple of floats."""
    valve_min_diameter: float = 3.75e-3
    """Smallest orifice diameter (action -1) [m]."""
    valve_max_diameter: float = 15.0e-3
    """Largest orifice diameter (action +1) [m]; action 0 is the geometric mean,
    sqrt(3.75 x 15) = 7.5 mm, the paper's passive orifice."""
    valve_tau: float = 0.015
    """First-order lag time constant of the valve [s]; 0 = no lag."""
    valve_rate: float = 20.0
    """Rate limit of the valve [full A_min..A_max ranges per second] (20 = the full
    range in 50 ms); ``math.inf`` = no rate limit."""
    terminate_on: str | Sequence[str] = ()
    """Events that terminate an episode, any of ``"stop_hit"`` (a stop force above
    ``stop_hit_load`` x m_b g) and ``"lift_off"`` (zero tire load); default none."""
    stop_hit_load: float = 1.0
    """Stop force that counts as a hard stop hit, in units of the static sprung
    weight m_b g [-]."""
    variants: Sequence[Mapping[str, Any]] = ()
    """Car models to draw from at each reset of the single env (one, uniformly, from its
    ``np_random``): mappings of :data:`VARIANT_KEYS` (``plant``, ``axle``, ``load``,
    ``gas``, ``car_overrides``) over this config, e.g. ``[{"plant": "field", "axle":
    "rear", "load": "empty"}, ...]``; stored as a tuple of sorted pairs. Empty: this
    config's car in every episode. The native vector env takes none (its cars share one
    model); ``gym.make_vec(..., vectorization_mode="sync")`` runs single envs that do."""
    _sampler: RoadSampler | None = field(default=None, init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        for name, value in self._normalised().items():
            object.__setattr__(self, name, value)  # frozen: the one place fields are set
        self._check_timing()
        self.variant_configs()  # every variant builds (its car, its RK4 stability)
        try:
            object.__setattr__(self, "_sampler", road_sampler(self.road, self.duration))
        except (TypeError, ValueError) as err:
            raise ConfigError(f"road: {err}") from None

    def _normalised(self) -> dict[str, Any]:
        """Each field checked on its own, in its stored form (``load`` a fraction, ...)."""
        for name, options in (("axle", hps_params.AXLES), ("gas", hps_params.GAS_MODELS),
                              ("plant", hps_params.PLANTS), ("observation", OBSERVATIONS),
                              ("action_type", ACTION_TYPES)):
            if getattr(self, name) not in options:
                raise ConfigError(f"{name}={getattr(self, name)!r} is not one of {list(options)}")
        try:
            frac = hps_params.load_fraction(self.load)
            reward = RewardConfig.coerce(self.reward)
        except ValueError as err:
            raise ConfigError(str(err)) from None
        for name in ("dt", "duration", "velocity_filter_tau", "valve_min_diameter",
                     "valve_max_diameter", "stop_hit_load"):
            positive(name, getattr(self, name), error=ConfigError)
        positive("valve_tau", self.valve_tau, allow_zero=True, error=ConfigError)
        if not isinstance(self.strut_pressure, (bool, np.bool_)):
            raise ConfigError(f"strut_pressure={self.strut_pressure!r} must be True or False")
        if isinstance(self.substeps, bool) or not isinstance(self.substeps, (int, np.integer)) \
                or self.substeps < 1:
            raise ConfigError(f"substeps={self.substeps!r} must be a positive integer")
        if not self.valve_max_diameter > self.valve_min_diameter:
            raise ConfigError(f"valve_max_diameter={self.valve_max_diameter!r} must be > "
                              f"valve_min_diameter={self.valve_min_diameter!r}")
        if not (is_real(self.valve_rate) and self.valve_rate > 0 and not
                math.isnan(self.valve_rate)):
            raise ConfigError(f"valve_rate={self.valve_rate!r} must be > 0 (math.inf = off)")
        return {"load": self.load if isinstance(self.load, str) else frac,
                "variants": self._variants(),
                "car_overrides": _overrides(self.car_overrides), "reward": reward,
                "substeps": int(self.substeps), "preview": _preview(self.preview),
                "sensor_noise": _noise(self.sensor_noise),
                "discrete_levels": _levels(self.discrete_levels),
                "terminate_on": _terminations(self.terminate_on),
                "strut_pressure": bool(self.strut_pressure)}

    def _variants(self) -> tuple[tuple[tuple[str, Any], ...], ...]:
        """``variants`` checked (each a car this config can build) and stored as sorted
        pairs."""
        value = self.variants
        if isinstance(value, (str, Mapping)) or not isinstance(value, Sequence):
            raise ConfigError(f"variants={value!r} must be a list of mappings of "
                              f"{list(VARIANT_KEYS)}")
        out = []
        for k, v in enumerate(value):
            items = dict(v) if isinstance(v, Mapping) else (
                dict(v) if isinstance(v, (tuple, list)) and all(
                    isinstance(x, (tuple, list)) and len(x) == 2 for x in v) else None)
            if not items:
                raise ConfigError(f"variants[{k}]={v!r} must be a non-empty mapping of "
                                  f"{list(VARIANT_KEYS)}")
            unknown = sorted(set(items) - set(VARIANT_KEYS))
            if unknown:
                raise ConfigError(f"variants[{k}]: unknown key(s) {unknown}; valid: "
                                  f"{list(VARIANT_KEYS)}")
            if "car_overrides" in items:
                items["car_overrides"] = _overrides(items["car_overrides"])
            out.append(tuple(sorted(items.items())))
        return tuple(out)

    def variant_configs(self) -> list[EnvConfig]:
        """One config per entry of ``variants`` (this config with the variant's car and no
        variants); empty without variants."""
        out = []
        for k, items in enumerate(self.variants):
            try:
                out.append(EnvConfig.coerce(self, variants=(), **dict(items)))
            except ConfigError as err:
                raise ConfigError(f"variants[{k}]: {err}") from None
        return out

    def _check_timing(self) -> None:
        """dt, substeps and duration together, and RK4's stability limit on this car."""
        if self.dt > 0.05:
            raise ConfigError(f"dt={self.dt!r} s is too coarse: the control rate 1/dt must be "
                              ">= 20 Hz for the Wk comfort filter")
        n = round(self.duration / self.dt)
        if n < 1 or abs(n * self.dt - self.duration) > 1e-9 * max(1.0, self.duration):
            raise ConfigError(f"duration={self.duration!r} s must be a positive multiple of "
                              f"dt={self.dt!r} s")
        try:
            car = self.car()
        except (KeyError, ValueError) as err:
            message = err.args[0] if isinstance(err, KeyError) and err.args else err
            raise ConfigError(f"car_overrides: {message}") from None
        h_max = physics.max_stable_step(car, hps_params.circle_area(self.valve_min_diameter))
        if self.dt / self.substeps > MAX_SUBSTEP * (1 + 1e-12):
            need = max(math.ceil(self.dt / MAX_SUBSTEP * (1 - 1e-12)), math.ceil(self.dt / h_max))
            raise ConfigError(f"dt / substeps = {self.dt / self.substeps:.4g} s exceeds "
                              f"{MAX_SUBSTEP} s (RK4 on the stiff stop contacts): raise "
                              f"substeps={self.substeps!r} to >= {need}")
        if self.dt / self.substeps > h_max:
            raise ConfigError(
                f"dt / substeps = {self.dt / self.substeps:.3g} s is above the RK4 stability "
                f"limit {h_max:.3g} s of {car.name} with the valve at valve_min_diameter="
                f"{self.valve_min_diameter!r} m (physics.max_stable_step): use substeps >= "
                f"{math.ceil(self.dt / h_max)}")

    # ----------------------------------------------------------------------------------

    @classmethod
    def coerce(cls, config: EnvConfig | Mapping[str, Any] | None = None,
               **kwargs: Any) -> EnvConfig:
        """An EnvConfig from a config or mapping, with keyword overrides.

        Raises:
            ConfigError: an unknown key (named, with the valid keys) or a bad value.
        """
        return coerce_config(cls, config, kwargs, "an EnvConfig", "HPSQuarterCar-v0")

    def replace(self, **changes: Any) -> EnvConfig:
        """A validated copy with some fields changed."""
        return EnvConfig.coerce(self, **changes)

    def car(self) -> hps_params.QuarterCarParams:
        """The quarter-car parameters of this config (``params.preset`` + overrides)."""
        return hps_params.preset(self.axle, self.load, self.gas, self.plant,
                                 **dict(self.car_overrides))

    def valve(self, car: hps_params.QuarterCarParams | None = None) -> ValveMap:
        """The valve of this config (its range around the car's passive orifice, its lag and
        rate limit at the RK4 step); ``car``: :meth:`car`, when already built."""
        car = self.car() if car is None else car
        return ValveMap.of(self.valve_min_diameter, self.valve_max_diameter,
                           car.strut.orifice_area, self.valve_tau, self.valve_rate,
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

    @property
    def n_actions(self) -> int:
        """Number of discrete actions (``len(discrete_levels)``)."""
        return len(self.discrete_levels)

    def to_dict(self) -> dict[str, Any]:
        """Plain-data form (for logs and saved runs); ``road`` is kept as given."""
        out = {f.name: getattr(self, f.name) for f in dataclasses.fields(self) if f.init}
        out["car_overrides"] = dict(self.car_overrides)
        out["reward"] = dataclasses.asdict(self.reward)
        out["sensor_noise"] = dict(zip(NOISE_SENSORS, self.sensor_noise))
        return out


# --- helpers ---------------------------------------------------------------------------


def _preview(spec: Any) -> tuple[float, ...]:
    prev = (spec,) if is_real(spec) else spec
    if not isinstance(prev, (tuple, list)) or not all(
            is_real(p) and math.isfinite(p) and 0.0 <= p <= 10.0 for p in prev):
        raise ConfigError(f"preview={spec!r} must be a sequence of times ahead in [0, 10] s")
    return tuple(float(p) for p in prev)


def _terminations(spec: Any) -> tuple[str, ...]:
    term = (spec,) if isinstance(spec, str) else spec
    if not isinstance(term, (tuple, list)) or not all(t in TERMINATIONS for t in term):
        raise ConfigError(f"terminate_on={spec!r}: each entry must be one of "
                          f"{list(TERMINATIONS)}")
    return tuple(t for t in TERMINATIONS if t in term)


def _overrides(spec: Any) -> tuple[tuple[str, Any], ...]:
    if isinstance(spec, Mapping):
        items = spec.items()
    elif isinstance(spec, (tuple, list)) and all(
            isinstance(p, (tuple, list)) and len(p) == 2 for p in spec):
        items = spec
    else:
        raise ConfigError(f"car_overrides={spec!r} must be a mapping of parameter names to "
                          "values")
    for k, _ in items:
        if k in ("axle", "load", "gas", "plant"):
            raise ConfigError(f"car_overrides: give {k!r} as its own keyword")
    return tuple(sorted((str(k), v) for k, v in items))


def _noise(spec: Any) -> tuple[float, float, float, float]:
    if is_real(spec):
        positive("sensor_noise", spec, allow_zero=True, error=ConfigError)
        return tuple(float(spec) * s for s in NOISE_SCALES)  # type: ignore[return-value]
    if isinstance(spec, (tuple, list)) and len(spec) == len(NOISE_SENSORS):
        spec = dict(zip(NOISE_SENSORS, spec))
    if not isinstance(spec, Mapping):
        raise ConfigError(f"sensor_noise={spec!r} must be a number or a mapping over "
                          f"{list(NOISE_SENSORS)}")
    unknown = sorted(set(spec) - set(NOISE_SENSORS))
    if unknown:
        raise ConfigError(f"unknown sensor_noise key(s) {unknown}; valid: {list(NOISE_SENSORS)}")
    out = []
    for name in NOISE_SENSORS:
        v = spec.get(name, 0.0)
        positive(f"sensor_noise[{name!r}]", v, allow_zero=True, error=ConfigError)
        out.append(float(v))
    return tuple(out)  # type: ignore[return-value]


def _levels(spec: Any) -> tuple[float, ...]:
    if isinstance(spec, (int, np.integer)) and not isinstance(spec, bool):
        if spec < 2:
            raise ConfigError(f"discrete_levels={spec!r} must be >= 2")
        return tuple(float(v) for v in np.linspace(-1.0, 1.0, int(spec)))
    if isinstance(spec, (tuple, list)) and len(spec) >= 2 and all(
            is_real(v) and -1.0 <= v <= 1.0 for v in spec) and len(set(spec)) == len(spec):
        return tuple(float(v) for v in spec)
    raise ConfigError(f"discrete_levels={spec!r} must be an integer >= 2 or a sequence of "
                      "at least two distinct normalised actions in [-1, 1]")


def coerce_config(cls: type, config: Any, kwargs: Mapping[str, Any], what: str,
                  env_id: str) -> Any:
    """An instance of the config dataclass ``cls`` from an instance, a mapping or None,
    with keyword overrides (every env's ``coerce``).

    Args:
        cls: The frozen config dataclass.
        config: An instance of ``cls``, a mapping of its fields, or None (the defaults).
        kwargs: Overrides.
        what: The class named in the error (``"an EnvConfig"``).
        env_id: The env named in the error.

    Raises:
        ConfigError: an unknown key (named, with the valid keys) or a bad value.
    """
    if config is None:
        base: dict[str, Any] = {}
    elif isinstance(config, cls):
        base = {f.name: getattr(config, f.name) for f in dataclasses.fields(cls) if f.init}
    elif isinstance(config, Mapping):
        base = dict(config)
    else:
        raise ConfigError(f"config must be {what} or a mapping; got {config!r}")
    base.update(kwargs)
    valid = sorted(f.name for f in dataclasses.fields(cls) if f.init)
    unknown = sorted(set(base) - set(valid))
    if unknown:
        raise ConfigError(f"unknown keyword(s) {unknown} for {env_id}; valid: {valid}")
    return cls(**base)
