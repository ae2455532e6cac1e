"""Sine roads (Eq. 14): q = q0 sin(2 pi f t + phase), by frequency or by wavelength and speed."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from hps_gym.roads.base import Road
from hps_gym.roads.envelope import envelope_factor
from hps_gym.roads.packed import N_ROAD_PARAMS, SINE, Sine
from hps_gym.validate import positive, real


@dataclass(frozen=True)
class SineRoad(Road):
    """Eq. 14: q = amplitude sin(2 pi frequency t + phase)."""

    amplitude: float = 0.05
    """Amplitude q0 [m]."""
    frequency: float = 1.0
    """Excitation frequency f [Hz]."""
    phase: float = 0.0
    """Phase at t = 0 [rad]."""
    speed: float = 0.0
    """Vehicle speed v [m/s] of a sine road by wavelength (wavelength v / f), which
    the tire envelopes; 0 = a rig input q(t) by frequency, not enveloped."""
    kind = SINE
    type_name = "sine"

    def __post_init__(self) -> None:
        positive("amplitude", self.amplitude, allow_zero=True)
        positive("frequency", self.frequency)
        positive("speed", self.speed, allow_zero=True)
        real("phase", self.phase)

    @classmethod
    def from_wavelength(cls, amplitude: float, wavelength: float, speed: float,
                        phase: float = 0.0) -> SineRoad:
        """Sine of wavelength L [m] passed at speed v [m/s]: f = v / L."""
        v = positive("speed", speed)
        return cls(amplitude, v / positive("wavelength", wavelength), phase, v)

    @property
    def wavelength(self) -> float:
        """Wavelength v / f [m] of a sine road by wavelength; inf for a rig input."""
        return self.speed / self.frequency if self.speed > 0 else math.inf

    def encode(self, duration, contact_length=0.0):
        rp = np.zeros(N_ROAD_PARAMS)
        rp[[Sine.AMPLITUDE, Sine.OMEGA, Sine.PHASE]] = (self.amplitude,
                                                        2.0 * math.pi * self.frequency, self.phase)
        gain = 1.0
        if self.speed > 0 and contact_length > 0:
            gain = float(envelope_factor(1.0 / self.wavelength, contact_length))
        rp[Sine.TIRE_AMPLITUDE] = self.amplitude * gain
        return SINE, rp, None

    def to_dict(self) -> dict[str, Any]:
        d = Road.to_dict(self)
        if self.speed == 0:
            del d["speed"]
        return d
