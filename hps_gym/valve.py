"""The semi-active valve's action map, written once.

A normalised action a in [-1, 1] commands the orifice area
A = A_c exp(a ln(d_max / d_min)), log-linear between A_min (a = -1) and A_max
(a = +1), A_c = sqrt(A_min A_max) the area of a = 0 (the paper's 7.5 mm with the
default range). Actions outside [-1, 1] are clipped (documented in the env).

Both functions are numba ufuncs: the compiled env kernel calls them on scalars, the
controllers and the env's Python side on arrays, so there is one formula. The valve's
lag and rate limit are :func:`hps_gym.physics.valve_step`. :class:`ValveMap` holds one
env's valve constants (``EnvConfig.valve()``, ``env.valve`` on the single and the vector
env): what the kernel, the controllers' strut model and the evaluation's replay read.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numba import vectorize

__all__ = ["ValveMap", "action_of_area", "area_of_action", "center_area", "log_ratio"]


def center_area(d_min: float, d_max: float, passive_area: float) -> float:
    """Area of action 0 [m^2]: pi d_min d_max / 4 = sqrt(A_min A_max), or exactly the
    strut's passive orifice ``passive_area`` when it is that to 1e-9 (so action 0 is the
    preset's passive strut to the bit).

    Args:
        d_min, d_max: The valve's smallest and largest diameters [m].
        passive_area: The preset's passive orifice area [m^2].
    """
    a_c = math.pi * d_min * d_max / 4.0
    return passive_area if abs(a_c / passive_area - 1.0) < 1e-9 else a_c


def log_ratio(d_min: float, d_max: float) -> float:
    """The action's scale ln(d_max / d_min) [-]."""
    return math.log(d_max / d_min)


@vectorize(["float64(float64, float64, float64)"], cache=True)
def area_of_action(action, a_center, log_ratio):
    """Orifice area [m^2] commanded by ``action`` (clipped to [-1, 1]).

    Args:
        action: Normalised action [-].
        a_center: Area of action 0, A_c [m^2].
        log_ratio: ln(d_max / d_min) = ln(A_max / A_min) / 2 [-].
    """
    if action > 1.0:
        action = 1.0
    elif action < -1.0:
        action = -1.0
    return a_center * math.exp(action * log_ratio)


@vectorize(["float64(float64, float64, float64)"], cache=True)
def action_of_area(area, a_center, log_ratio):
    """Normalised action [-] of an orifice area [m^2] (the inverse map, not clipped)."""
    return math.log(area / a_center) / log_ratio


@dataclass(frozen=True)
class ValveMap:
    """One env's semi-active valve: its action map and its dynamics at the RK4 step.

    Attributes:
        a_min: Smallest orifice area (action -1) [m^2].
        a_max: Largest orifice area (action +1) [m^2].
        a_center: Area of action 0 [m^2] (:func:`center_area`).
        log_ratio: The action's scale ln(d_max / d_min) [-].
        alpha: Lag factor per RK4 step, 1 - exp(-h / tau) (1: no lag) [-].
        max_da: Largest area change per RK4 step [m^2] (inf: no rate limit).
    """

    a_min: float
    a_max: float
    a_center: float
    log_ratio: float
    alpha: float
    max_da: float

    @classmethod
    def of(cls, d_min: float, d_max: float, passive_area: float, tau: float, rate: float,
           h: float) -> ValveMap:
        """The map of a valve of diameters d_min..d_max [m] around a strut's passive orifice
        [m^2], lag ``tau`` [s] (0: none) and rate ``rate`` [full ranges/s] (inf: none), at
        RK4 step ``h`` [s]."""
        a_min, a_max = math.pi * d_min**2 / 4.0, math.pi * d_max**2 / 4.0
        return cls(a_min=a_min, a_max=a_max, a_center=center_area(d_min, d_max, passive_area),
                   log_ratio=log_ratio(d_min, d_max),
                   alpha=1.0 if tau == 0 else -math.expm1(-h / tau),
                   max_da=math.inf if math.isinf(rate) else rate * (a_max - a_min) * h)

    def area(self, action: Any) -> np.ndarray:
        """Orifice area [m^2] commanded by normalised action(s) (clipped to [-1, 1])."""
        return area_of_action(np.asarray(action, dtype=np.float64), self.a_center,
                              self.log_ratio)

    def action(self, area: Any) -> np.ndarray:
        """Normalised action(s) [-] of orifice area(s) [m^2] (the inverse map, not clipped)."""
        return action_of_area(np.asarray(area, dtype=np.float64), self.a_center,
                              self.log_ratio)
