"""What a controller knows about the strut, and where it finds it in an env.

:class:`StrutModel` is the valve map and the orifice law a law inverts; :func:`strut_model`
builds it from any env, wrapper, vector env, SB3 VecEnv, EnvConfig or mapping of env
keywords; :func:`observation_indices` finds the sensor entries the laws read by name;
:class:`Sensors` is a batch of those readings.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, NamedTuple

import numpy as np

from hps_gym.valve import action_of_area, area_of_action

__all__ = ["SENSOR_NAMES", "Sensors", "StrutModel", "find_attr", "find_config",
           "observation_indices", "strut_model"]

SENSOR_NAMES: tuple[str, ...] = (
    "deflection", "deflection_rate", "body_acc", "axle_acc", "valve_opening", "body_vel_est",
)
"""Observation entries the laws read, by the env's names (its default order)."""

@dataclass(frozen=True)
class StrutModel:
    """What a controller knows about the strut: the valve map and the orifice law.

    Attributes are SI: areas [m^2], ``damping_constant`` K_d [kg m^3]
    (force = K_d v^2 / A^2), ``friction`` c_f [N s/m], ``relief_force`` [N],
    ``c_body`` = 2 sqrt(k_gas m_b) and ``c_wheel`` = 2 sqrt((k_t + k_gas) m_a) [N s/m].
    """

    a_min: float
    a_max: float
    check_area: float
    damping_constant: float
    friction: float
    relief_force: float
    c_body: float
    c_wheel: float
    discrete_levels: tuple[float, ...] | None = None
    car_vector: np.ndarray = field(default_factory=lambda: np.zeros(0), compare=False,
                                   repr=False)
    center: float = 0.0
    """Area of action 0 as the env computes it (:func:`hps_gym.valve.center_area`) [m^2];
    0 = sqrt(A_min A_max)."""
    scale: float = 0.0
    """ln(d_max / d_min) as the env computes it (:func:`hps_gym.valve.log_ratio`); 0 = from
    the areas."""
    """The packed car parameters (``physics.pack_params``) the force law reads."""

    @property
    def a_center(self) -> float:
        """Area of action 0, sqrt(A_min A_max) [m^2] (:func:`hps_gym.valve.center_area`)."""
        return self.center if self.center > 0 else math.sqrt(self.a_min * self.a_max)

    @property
    def half_log_ratio(self) -> float:
        """ln(A_max / A_min) / 2 = ln(d_max / d_min): the action's scale."""
        return self.scale if self.scale > 0 else 0.5 * math.log(self.a_max / self.a_min)

    def area(self, action: Any) -> np.ndarray:
        """Orifice area [m^2] of a normalised action (clipped to [-1, 1])."""
        return area_of_action(np.asarray(action, dtype=np.float64), self.a_center,
                              self.half_log_ratio)

    def action(self, area: Any) -> np.ndarray:
        """Normalised action of an orifice area [m^2] (clipped to [-1, 1])."""
        a = action_of_area(np.asarray(area, dtype=np.float64), self.a_center,
                           self.half_log_ratio)
        return np.clip(a, -1.0, 1.0)

    def area_for_force(self, force: Any, v_rel: Any) -> np.ndarray:
        """Orifice area A_1 [m^2] whose damper force magnitude at v_rel is ``force``.

        Inverts |F| = K_d v^2 / A_eff^2 + c_f |v| with A_eff = A_1 + A_2 in
        compression (v < 0) and A_1 in rebound, then clips into [A_min, A_max]:
        a force the valve cannot reach gives the nearest end of the range; zero
        force (or a wanted force below the seal friction) gives A_max.

        Args:
            force: Wanted force magnitude [N], >= 0.
            v_rel: Deflection rate [m/s].
        """
        f = np.asarray(force, dtype=np.float64)
        v = np.asarray(v_rel, dtype=np.float64)
        f_orifice = np.minimum(f - self.friction * np.abs(v), self.relief_force)
        with np.errstate(divide="ignore", invalid="ignore"):
            a_eff = np.abs(v) * np.sqrt(self.damping_constant / f_orifice)
        a_eff = np.where(f_orifice > 0.0, a_eff, np.inf)
        a1 = a_eff - np.where(v < 0.0, self.check_area, 0.0)
        return np.clip(a1, self.a_min, self.a_max)

    def damping_force(self, area: Any, v_rel: Any, x_rel: Any = 0.0) -> np.ndarray:
        """Damper force on the body [N] at orifice area A_1 [m^2], rate v_rel [m/s] and
        deflection x_rel [m]: :func:`hps_gym.physics.damping_force` itself (relief cap,
        and the cavitation limit of the field plant)."""
        from hps_gym import physics

        a, v, x = np.broadcast_arrays(np.asarray(area, dtype=np.float64),
                                      np.asarray(v_rel, dtype=np.float64),
                                      np.asarray(x_rel, dtype=np.float64))
        out = np.empty(a.size)
        physics.damping_force_many(self.car_vector[None], np.ascontiguousarray(x).ravel(),
                                   np.ascontiguousarray(v).ravel(),
                                   np.ascontiguousarray(a).ravel(), out)
        return out.reshape(a.shape)

    def to_env_action(self, action: np.ndarray) -> np.ndarray:
        """(N,) normalised actions -> what the env's ``step`` takes, batched.

        Continuous: float32 (N, 1). Discrete: int64 (N,) indices of the nearest level.
        """
        a = np.clip(np.asarray(action, dtype=np.float64), -1.0, 1.0)
        if self.discrete_levels is None:
            return a.astype(np.float32).reshape(-1, 1)
        levels = np.asarray(self.discrete_levels)
        return np.argmin(np.abs(a[:, None] - levels[None, :]), axis=1).astype(np.int64)


def _walk(env: Any):
    """Yield env and the objects it wraps (wrappers, vector envs, SB3 VecEnvs), breadth first."""
    seen: list[Any] = []
    todo = [env]
    while todo and len(seen) < 20:
        obj = todo.pop(0)
        if obj is None or any(obj is s for s in seen):
            continue
        seen.append(obj)
        yield obj
        for attr in ("unwrapped", "venv", "env", "envs"):
            try:
                child = getattr(obj, attr, None)
            except Exception:  # noqa: BLE001 - some wrappers raise on attribute access
                child = None
            todo.extend(child[:1] if isinstance(child, (list, tuple)) else [child])


def find_config(env: Any) -> Any:
    """The EnvConfig behind env (a gym env, wrapper, vector env, SB3 VecEnv, config, mapping)."""
    from hps_gym.envs.config import EnvConfig

    if env is None:
        return EnvConfig()
    if isinstance(env, EnvConfig):
        return env
    if isinstance(env, Mapping):
        return EnvConfig.coerce(env)
    for obj in _walk(env):
        config = getattr(obj, "config", None)
        if isinstance(config, EnvConfig):
            return config
    raise TypeError(f"cannot find an HPSQuarterCar-v0 EnvConfig in {env!r}; pass the env, "
                    "its config or a mapping of its keywords")


def find_attr(env: Any, name: str) -> Any:
    """The first non-None attribute ``name`` of env or of what it wraps (None if absent)."""
    if env is None or isinstance(env, Mapping):
        return None
    for obj in _walk(env):
        value = getattr(obj, name, None)
        if value is not None:
            return value
    return None


def strut_model(env: Any = None) -> StrutModel:
    """The :class:`StrutModel` of an env (or EnvConfig, mapping, None = defaults)."""
    config = find_config(env)
    car = config.car()
    valve = config.valve(car)
    s = car.strut
    k = s.gas_stiffness
    levels = tuple(config.discrete_levels) if config.action_type == "discrete" else None
    return StrutModel(
        a_min=valve.a_min, a_max=valve.a_max, check_area=s.check_valve_area,
        damping_constant=s.damping_constant, friction=s.friction_coeff,
        relief_force=s.relief_force, c_body=2.0 * math.sqrt(k * car.sprung_mass),
        c_wheel=2.0 * math.sqrt((car.tire_stiffness + k) * car.unsprung_mass),
        discrete_levels=levels, car_vector=car.to_vector(), center=valve.a_center,
        scale=valve.log_ratio)


def observation_indices(env: Any = None) -> dict[str, int]:
    """Index of each :data:`SENSOR_NAMES` entry in the env's observation vector.

    Uses the env's ``observation_names`` when it has them, else the env's
    observation table for its config (``hps_gym.envs.core.observation_table``).

    Raises:
        KeyError: The observation lacks an entry the laws need.
    """
    names = find_attr(env, "observation_names")
    if names is None:
        from hps_gym.envs.core import observation_table

        names = [row[0] for row in observation_table(find_config(env))]
    names = list(names)
    missing = [n for n in SENSOR_NAMES if n not in names]
    if missing:
        raise KeyError(f"observation lacks {missing}; it has {names}")
    return {n: names.index(n) for n in SENSOR_NAMES}


class Sensors(NamedTuple):
    """Measured signals of a batch of cars, each (N,) float64."""

    deflection: np.ndarray
    """x = z_b - z_a [m]."""
    v_rel: np.ndarray
    """Deflection rate dx/dt [m/s]."""
    body_acc: np.ndarray
    """Body acceleration [m/s^2]."""
    v_body: np.ndarray
    """Estimated body velocity [m/s]."""

    @property
    def v_axle(self) -> np.ndarray:
        """Axle velocity v_b - v_rel [m/s]."""
        return self.v_body - self.v_rel


