"""Half-sine bumps (Eq. 15): ``count`` bumps of height q0 and length L_E passed at speed v.

The first bump starts at position x0, the others follow ``spacing`` metres
apart (one bump by default).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from hps_gym.roads.base import Road
from hps_gym.roads.packed import BUMPS, N_ROAD_PARAMS, Bump
from hps_gym.validate import positive, real


@dataclass(frozen=True)
class BumpRoad(Road):
    """Eq. 15: half-sine bumps q0 sin(pi (x - x0) / L_E) on x0 <= x <= x0 + L_E, x = v t."""

    amplitude: float = 0.065
    """Bump height q0 [m] (paper: 0.065); the mapping key is ``"height"``."""
    length: float = 0.64
    """Bump length L_E [m] (paper: 0.64)."""
    speed: float = 5.0
    """Vehicle speed v [m/s] (the paper does not give it)."""
    start: float = 5.0
    """Position x0 of the first bump [m]; at speed v it is reached at t = x0 / v."""
    count: int = 1
    """Number of bumps."""
    spacing: float = 0.0
    """Distance between bump starts [m]; >= length when count > 1."""
    type_name = "half_sine"
    kind = BUMPS

    def __post_init__(self) -> None:
        positive("height", self.amplitude, allow_zero=True)
        positive("length", self.length)
        positive("speed", self.speed)
        positive("start", self.start, allow_zero=True)
        if real("count", self.count) != int(self.count) or self.count < 1:
            raise ValueError(f"count={self.count!r} must be a positive integer")
        positive("spacing", self.spacing, allow_zero=True)
        if self.count > 1 and not self.spacing >= self.length:
            raise ValueError(f"spacing={self.spacing!r} must be >= length={self.length!r} "
                             "when count > 1")

    def encode(self, duration, contact_length=0.0):
        rp = np.zeros(N_ROAD_PARAMS)
        spacing = self.spacing if self.count > 1 else self.length
        end = (self.count - 1) * spacing + self.length  # last bump's end, from the first's start
        rp[list(Bump)] = (self.amplitude, self.length, self.speed, self.start, spacing,
                          self.count, 0.5 * contact_length, end)
        return BUMPS, rp, None

    def to_dict(self) -> dict[str, Any]:
        d = Road.to_dict(self)
        d["height"] = d.pop("amplitude")
        return d
