"""Classical laws on the half-truck: one quarter-car law per strut, and a wheelbase-preview
feed-forward for the rear strut.

:class:`PerStrut` drives each strut with the quarter car's law of the same key
(:func:`hps_gym.controllers.make_controller`), built for the quarter car that strut is
(:func:`quarter_car_config`: its axle, plant, payload share and valve) and fed that
strut's six sensors, which the half-truck observes in the quarter car's order. The gains
are the quarter car's (tuned on its training roads), not retuned on the half-truck.

:class:`WheelbasePreview` adds to the rear strut's law a feed-forward from what the front
strut measured where the rear axle is about to be (the env's ``wheelbase_preview``): it
opens the rear valve by ``gain`` x |front deflection rate| / ``v_ref`` (clipped at 1),
so the rear strut is soft when the rear tire meets what made the front strut move
fast, ``lookahead`` seconds ahead (the valve's lag and rate limit take about that long).
Both follow SB3's ``predict`` protocol (actions (2,) or (N, 2), float32).

:func:`residual_over` is a residual over a per-strut law
(:class:`hps_gym.controllers.residual.ResidualLaw`, one correction per valve), rebuilt for
each truck it drives (its plant and payload set each strut's quarter car).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from hps_gym.controllers import make_controller
from hps_gym.controllers.residual import LawFamily, ResidualLaw
from hps_gym.envs.config import EnvConfig
from hps_gym.half_truck.config import HalfTruckConfig

__all__ = ["PER_STRUT", "FixedOpenings", "PerStrut", "WheelbasePreview", "car_key",
           "find_half_config", "quarter_car_config", "residual_over"]

N_SENSORS = 6
"""Entries of one strut's sensor block in the half-truck's observation."""


def find_half_config(env: Any) -> HalfTruckConfig:
    """The HalfTruckConfig behind an env, wrapper, vector env, config or mapping."""
    if env is None:
        return HalfTruckConfig()
    if isinstance(env, HalfTruckConfig):
        return env
    if isinstance(env, dict):
        return HalfTruckConfig.coerce(env)
    for attr in ("config", "unwrapped"):
        obj = getattr(env, attr, None)
        if isinstance(obj, HalfTruckConfig):
            return obj
        if obj is not None and isinstance(getattr(obj, "config", None), HalfTruckConfig):
            return obj.config
    raise TypeError(f"cannot find a HPSHalfTruck-v0 config in {env!r}")


def quarter_car_config(config: HalfTruckConfig, axle: str) -> EnvConfig:
    """The HPSQuarterCar-v0 config of one strut of the half-truck: its axle and plant, the
    static load it carries, the same valve and timing."""
    truck = config.truck()
    car = truck.front if axle == "front" else truck.rear
    return EnvConfig(axle=axle, plant=config.plant, gas=config.gas, dt=config.dt,
                     substeps=config.substeps, duration=config.duration,
                     valve_min_diameter=config.valve_min_diameter,
                     valve_max_diameter=config.valve_max_diameter,
                     valve_tau=config.valve_tau, valve_rate=config.valve_rate,
                     car_overrides={"sprung_mass": car.sprung_mass,
                                    "p_static": car.strut.p_static,
                                    "contact_length": car.contact_length})


class PerStrut:
    """The quarter car's law ``key`` on each strut of the half-truck.

    Args:
        key: A key of :data:`hps_gym.controllers.CONTROLLERS` (``"skyhook_continuous"``...).
        env: The half-truck env (or its config, or a mapping of its keywords).
        **kwargs: Gains of the law (else the quarter car's tuned gains of the plant).
    """

    def __init__(self, key: str, env: Any = None, **kwargs: Any) -> None:
        self.key = key
        self.config = find_half_config(env)
        self.laws = tuple(make_controller(key, quarter_car_config(self.config, axle), **kwargs)
                          for axle in ("front", "rear"))

    @property
    def label(self) -> str:
        """The quarter-car law's label, "per strut"."""
        return f"{self.laws[0].label} per strut"

    def actions(self, obs: np.ndarray) -> np.ndarray:
        """Normalised actions (N, 2) for a batch of half-truck observations (N, n_obs)."""
        out = np.empty((obs.shape[0], 2))
        for k, law in enumerate(self.laws):
            block = obs[:, k * N_SENSORS:(k + 1) * N_SENSORS]
            out[:, k] = law.actions(law.sensors(block))
        return out

    def predict(self, observation: Any, state: Any = None, episode_start: Any = None,
                deterministic: bool = True) -> tuple[np.ndarray, Any]:
        """SB3-style: actions (2,) for one observation, (N, 2) for a batch."""
        obs = np.asarray(observation, dtype=np.float64)
        single = obs.ndim == 1
        a = np.clip(self.actions(obs.reshape(-1, obs.shape[-1])), -1.0, 1.0).astype(np.float32)
        return (a[0] if single else a), state


def car_key(env: Any) -> tuple[Any, Any]:
    """The two struts' quarter-car parameters of ``env`` (``EnvConfig.car()`` of each):
    what a per-strut law reads of the truck, equal for trucks whose laws are the same."""
    config = find_half_config(env)
    return tuple(quarter_car_config(config, axle).car() for axle in ("front", "rear"))


PER_STRUT = LawFamily(PerStrut, car_key, "the plant and payload", per_car=True)
"""The half-truck's per-strut laws as a residual's base (:func:`residual_over`): every
one is built for the truck it drives (each strut's law for that strut's car)."""


def residual_over(spec: Mapping[str, Any], env: Any,
                  residual: Callable[[np.ndarray], np.ndarray] | None = None) -> ResidualLaw:
    """A residual over the per-strut law ``spec["law"]`` on the half-truck of ``env``:
    ``clip(law(obs) + scale * r(obs), -1, 1)`` per valve, the law a :class:`PerStrut` with
    ``spec["gains"]``; ``for_env`` rebuilds it for another truck (plant, payload).

    Args:
        spec: ``{law, scale, gains}`` (:meth:`ResidualLaw.from_spec`).
        env: The half-truck env, its config or keywords.
        residual: Raw observations (N, n_obs) -> corrections (N, 2); None: the law.
    """
    return ResidualLaw.from_spec(spec, env, residual, PER_STRUT)


class WheelbasePreview(PerStrut):
    """:class:`PerStrut` plus a feed-forward from the front axle to the rear valve.

    Args:
        key: The law on both struts (the feed-forward adds to the rear's).
        env: The half-truck env; its ``wheelbase_preview`` must include ``lookahead``.
        gain: Opening added at full feed-forward [-] (action units, 0 = the law alone).
        lookahead: Look-ahead d of the preview entry used [s].
        v_ref: Front deflection rate that gives the full feed-forward [m/s].
        **kwargs: Gains of the law.

    Raises:
        ValueError: the env does not observe the ``lookahead`` preview entry.
    """

    def __init__(self, key: str = "skyhook_continuous", env: Any = None, gain: float = 1.0,
                 lookahead: float = 0.05, v_ref: float = 0.3, **kwargs: Any) -> None:
        super().__init__(key, env, **kwargs)
        from hps_gym.half_truck.core import observation_table

        names = [row[0] for row in observation_table(self.config)]
        name = f"wheelbase_preview_{lookahead:g}s_deflection_rate"
        if name not in names:
            raise ValueError(f"the env has no {name!r}: make it with wheelbase_preview="
                             f"({lookahead:g},); it observes {names}")
        self._col = names.index(name)
        self.gain, self.lookahead, self.v_ref = float(gain), float(lookahead), float(v_ref)

    def actions(self, obs: np.ndarray) -> np.ndarray:
        out = super().actions(obs)
        ff = np.minimum(np.abs(obs[:, self._col]) / self.v_ref, 1.0)
        out[:, 1] = out[:, 1] + self.gain * ff
        return out


class FixedOpenings:
    """Fixed front and rear openings (normalised actions), SB3's ``predict``.

    Args:
        front: The front valve's action in [-1, 1] (0: the passive orifice).
        rear: The rear valve's action in [-1, 1].

    Raises:
        ValueError: an opening outside [-1, 1].
    """

    def __init__(self, front: float = 0.0, rear: float = 0.0) -> None:
        for name, v in (("front", front), ("rear", rear)):
            if not -1.0 <= float(v) <= 1.0:
                raise ValueError(f"{name}={v!r} must lie in [-1, 1]")
        self.front, self.rear = float(front), float(rear)

    def predict(self, observation: Any, state: Any = None, episode_start: Any = None,
                deterministic: bool = True) -> tuple[np.ndarray, Any]:
        """Actions (2,) for one observation, (N, 2) for a batch."""
        obs = np.asarray(observation)
        a = np.array([self.front, self.rear], dtype=np.float32)
        return (a if obs.ndim == 1 else np.tile(a, (obs.shape[0], 1))), state
