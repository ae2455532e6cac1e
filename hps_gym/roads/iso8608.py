"""Random roads of an ISO 8608:2016 class (A-H), synthesised from the class's PSD.

The displacement PSD is G_d(n) = G_d(n0) (n / n0)^-w with n0 = 0.1 cycle/m
(:func:`iso8608_psd`); a profile is synthesised by the inverse FFT of
random-phase harmonics (:func:`iso8608_profile`). :class:`ISO8608Road` is a
periodic profile fixed by its fields (seed, class, speed, period), whatever
span is simulated.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from hps_gym.roads.base import Road
from hps_gym.roads.envelope import envelope_factor
from hps_gym.roads.packed import N_ROAD_PARAMS, PROFILE, Profile
from hps_gym.validate import positive, real

ISO8608_N0 = 0.1
"""Reference spatial frequency n0 of ISO 8608 [cycle/m]."""
ISO8608_CLASSES = {c: 16e-6 * 4.0**i for i, c in enumerate("ABCDEFGH")}
"""Geometric-mean G_d(n0) of each ISO 8608 class [m^3]; class limits are x/2 and x2."""


def iso8608_psd(n, road_class: str | float, waviness: float = 2.0) -> np.ndarray:
    """ISO 8608 displacement PSD G_d(n) [m^3] at spatial frequency n [cycle/m]."""
    gd0 = ISO8608_CLASSES[road_class] if isinstance(road_class, str) else float(road_class)
    return gd0 * (np.asarray(n, dtype=float) / ISO8608_N0) ** (-waviness)


def iso8608_profile(road_class: str, length: float, dx: float, rng: np.random.Generator,
                    waviness: float = 2.0, n_min: float = 0.011, n_max: float = 2.83
                    ) -> tuple[np.ndarray, np.ndarray]:
    """Synthesise a random ISO 8608 profile by random-phase harmonics (inverse FFT).

    Args:
        road_class: "A" ... "H".
        length: profile length [m].
        dx: sample spacing [m]; n_max must stay below the Nyquist 1 / (2 dx).
        rng: numpy Generator (the only source of randomness).
        waviness: PSD slope w [-] (ISO 8608: 2).
        n_min, n_max: band of spatial frequencies kept [cycle/m].

    Returns:
        (height [m], slope dq/dx [-]) at x = k dx, k = 0 ... M - 1, with M a
        power of two covering ``length``.
    """
    m = 1 << max(4, math.ceil(math.log2(length / dx + 2)))
    n = np.fft.rfftfreq(m, d=dx)
    dn = n[1]
    band = (n >= n_min) & (n <= n_max) & (n > 0)
    amp = np.zeros_like(n)
    amp[band] = np.sqrt(2.0 * iso8608_psd(n[band], road_class, waviness) * dn)
    phase = rng.uniform(0.0, 2.0 * math.pi, size=n.size)
    coeff = amp * np.exp(1j * phase) * (m / 2.0)
    height = np.fft.irfft(coeff, n=m)
    slope = np.fft.irfft(coeff * (2j * math.pi * n), n=m)
    return height, slope


ISO8608_MIN_PERIOD = 200.0
"""Shortest default period of an ISO 8608 profile [m]: over twice the longest
wavelength 1 / n_min = 91 m, so the lowest band has several FFT lines."""
ISO8608_PERIOD_TIME = 20.0
"""The default period also covers this much driving at the road's speed [s]."""


@dataclass(frozen=True)
class ISO8608Road(Road):
    """A random road of an ISO 8608 class passed at constant speed.

    The profile is a pure function of the fields: the inverse FFT of
    random-phase harmonics from ``numpy.random.default_rng(seed)`` over a
    period of M samples (M a power of two covering ``length``, or by default
    ``max(ISO8608_MIN_PERIOD, ISO8608_PERIOD_TIME * speed)``). FFT synthesis is
    periodic, so a run longer than the period drives the same profile again,
    seamlessly (height and slope). The same road object therefore gives the
    same heights to the env, to :meth:`Road.height` and to the renderer,
    whatever time span each asks for.
    """

    road_class: str = "D"
    """ISO 8608 class "A" ... "H"."""
    speed: float = 10.0
    """Vehicle speed v [m/s]."""
    seed: int = 0
    """Seed of the profile (numpy default_rng)."""
    length: float = 0.0
    """Least period of the profile [m] (rounded up to a power of two of samples);
    0 = ``max(ISO8608_MIN_PERIOD, ISO8608_PERIOD_TIME * speed)``."""
    dx: float = 0.05
    """Sample spacing [m]."""
    waviness: float = 2.0
    """PSD slope w [-]."""
    n_min: float = 0.011
    """Lowest spatial frequency [cycle/m]."""
    n_max: float = 2.83
    """Highest spatial frequency [cycle/m]."""
    _cache: dict = field(default_factory=dict, init=False, repr=False, compare=False)
    type_name = "iso8608"
    kind = PROFILE

    def __post_init__(self) -> None:
        if not isinstance(self.road_class, str) or self.road_class not in ISO8608_CLASSES:
            raise ValueError(f"class={self.road_class!r} is not one of {list(ISO8608_CLASSES)}")
        positive("speed", self.speed)
        positive("length", self.length, allow_zero=True)
        positive("dx", self.dx)
        positive("waviness", self.waviness)
        positive("n_min", self.n_min)
        positive("n_max", self.n_max)
        if not 0 < self.n_min < self.n_max < 0.5 / self.dx:
            raise ValueError(f"need 0 < n_min={self.n_min} < n_max={self.n_max} < "
                             f"1/(2 dx)={0.5 / self.dx}")
        if 0 < self.length < 1.0 / self.n_min:
            raise ValueError(f"length={self.length!r} m is shorter than the longest wavelength "
                             f"1/n_min = {1.0 / self.n_min:.4g} m of the band: the period "
                             "could not hold it (give 0 for the default period)")
        if real("seed", self.seed) != int(self.seed):
            raise ValueError(f"seed={self.seed!r} must be an integer")

    @property
    def period(self) -> float:
        """Period of the profile [m] (M dx, M the power of two of samples)."""
        return self.profile()[0].size * self.dx

    def profile(self) -> tuple[np.ndarray, np.ndarray]:
        """(height [m], slope [-]) over one period, samples spaced dx (read-only arrays)."""
        if "period" not in self._cache:
            least = self.length if self.length > 0 else max(
                ISO8608_MIN_PERIOD, ISO8608_PERIOD_TIME * self.speed)
            rng = np.random.default_rng(int(self.seed))
            h, s = iso8608_profile(self.road_class, least, self.dx, rng, self.waviness,
                                   self.n_min, self.n_max)
            h.flags.writeable = False
            s.flags.writeable = False
            self._cache["period"] = (h, s)
        return self._cache["period"]

    def enveloped_profile(self, contact_length: float) -> tuple[np.ndarray, np.ndarray]:
        """(height [m], slope [-]) of the profile averaged over ``contact_length`` [m].

        Exact for the synthesised profile, a finite Fourier series: each harmonic
        of spatial frequency n is scaled by :func:`envelope_factor`.
        """
        key = ("enveloped", float(contact_length))
        if key not in self._cache:
            h, _ = self.profile()
            n = np.fft.rfftfreq(h.size, d=self.dx)
            coeff = np.fft.rfft(h) * envelope_factor(n, contact_length)
            he = np.fft.irfft(coeff, n=h.size)
            se = np.fft.irfft(coeff * (2j * math.pi * n), n=h.size)
            he.flags.writeable = False
            se.flags.writeable = False
            self._cache[key] = (he, se)
        return self._cache[key]

    def encode(self, duration, contact_length=0.0):
        h, s = self.profile()
        n = math.ceil(self.speed * max(duration, 0.0) / self.dx) + 3
        idx = np.arange(n) % h.size  # periodic: the same profile again past one period
        rp = np.zeros(N_ROAD_PARAMS)
        rp[[Profile.SPEED, Profile.DX, Profile.X0, Profile.N]] = self.speed, self.dx, 0.0, n
        channels = [h[idx], s[idx]]
        if contact_length > 0:
            he, se = self.enveloped_profile(contact_length)
            channels += [he[idx], se[idx]]
            rp[Profile.TIRE_CHANNEL] = 2.0  # first channel of the enveloped profile
        return PROFILE, rp, np.stack(channels, axis=1)

    def to_dict(self) -> dict[str, Any]:
        """The mapping of this road; ``length`` only when set (0 means the default period,
        see :attr:`period` for the period in metres)."""
        d = {"type": self.type_name, "class": self.road_class}
        d.update({k: getattr(self, k) for k in ("speed", "seed", "length", "dx", "waviness",
                                                 "n_min", "n_max")})
        if not self.length > 0:
            del d["length"]
        return d
