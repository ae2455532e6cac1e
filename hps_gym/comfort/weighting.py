"""The ISO 2631-1:1997 Annex A frequency weightings Wk and Wd, as analog transfer functions.

The analog weighting (Annex A, Table A.2 parameters) is the product of

* a band-limiting high-pass ``H_h`` (f1 = 0.4 Hz) and low-pass ``H_l``
  (f2 = 100 Hz), each a 2nd-order Butterworth (Q = 1/sqrt(2)),
* the acceleration-velocity transition
  ``H_t(s) = (1 + s/w3) / (1 + s/(Q4 w4) + (s/w4)^2)``,
* the upward step ``H_s(s) = (s^2 + s w5/Q5 + w5^2) / (s^2 + s w6/Q6 + w6^2)``
  (Wk only; unity gain at high frequency, (f5/f6)^2 at low frequency),

with ``w_i = 2 pi f_i``. Wk (vertical, z-axis, seated/standing): f3 = f4 =
12.5 Hz, Q4 = 0.63, f5 = 2.37 Hz, Q5 = 0.91, f6 = 3.35 Hz, Q6 = 0.91.
Wd (horizontal): f3 = f4 = 2.0 Hz, Q4 = 0.63, no upward step.

This definition is what :func:`weighting_gain` returns and what the digital
design (:mod:`hps_gym.comfort.design`) is fitted to.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import signal

from hps_gym.comfort.records import as_array

#: Band-limiting corner frequencies of ISO 2631-1 Annex A [Hz].
F1_HIGH_PASS = 0.4
F2_LOW_PASS = 100.0
_Q_BUTTERWORTH = 1.0 / math.sqrt(2.0)


@dataclass(frozen=True)
class _WeightingParams:
    """ISO 2631-1 Table A.2 parameters of one weighting [Hz, -]."""

    f3: float
    f4: float
    q4: float
    f5: float | None = None
    q5: float | None = None
    f6: float | None = None
    q6: float | None = None


_PARAMS: dict[str, _WeightingParams] = {
    "Wk": _WeightingParams(f3=12.5, f4=12.5, q4=0.63, f5=2.37, q5=0.91, f6=3.35, q6=0.91),
    "Wd": _WeightingParams(f3=2.0, f4=2.0, q4=0.63),
}

#: Names accepted by the ``weighting`` arguments (case-sensitive).
WEIGHTINGS: tuple[str, ...] = tuple(_PARAMS)


def check_weighting(weighting: object, allow_none: bool = False) -> str | None:
    """``weighting`` if it names a weighting of :data:`WEIGHTINGS` (or is None if allowed).

    Raises:
        ValueError: Any other value (the message lists the valid names).
    """
    if weighting is None and allow_none:
        return None
    if not isinstance(weighting, str) or weighting not in _PARAMS:
        valid = ", ".join(repr(w) for w in WEIGHTINGS) + (" or None" if allow_none else "")
        raise ValueError(f"weighting must be one of {valid}; got {weighting!r}")
    return weighting


def analog_factors(weighting: str, low_pass: bool = True) -> list[tuple[np.ndarray, np.ndarray]]:
    """(b, a) polynomials in s [rad/s] of the Annex A factors, highest power first.

    Args:
        weighting: "Wk" or "Wd".
        low_pass: Include the 100 Hz band-limiting low-pass ``H_l``.
    """
    p = _PARAMS[weighting]
    w1 = 2.0 * math.pi * F1_HIGH_PASS
    w2 = 2.0 * math.pi * F2_LOW_PASS
    w3 = 2.0 * math.pi * p.f3
    w4 = 2.0 * math.pi * p.f4
    q = _Q_BUTTERWORTH
    factors = [(np.array([1.0, 0.0, 0.0]), np.array([1.0, w1 / q, w1**2]))]  # H_h
    if low_pass:
        factors.append((np.array([w2**2]), np.array([1.0, w2 / q, w2**2])))  # H_l
    # H_t = (1 + s/w3) / (1 + s/(Q4 w4) + (s/w4)^2), multiplied through by w4^2
    factors.append((np.array([w4**2 / w3, w4**2]), np.array([1.0, w4 / p.q4, w4**2])))
    if p.f5 is not None:
        w5 = 2.0 * math.pi * p.f5
        w6 = 2.0 * math.pi * p.f6
        # H_s = (1 + s/(Q5 w5) + (s/w5)^2) / (1 + s/(Q6 w6) + (s/w6)^2) * (w5/w6)^2
        factors.append((np.array([1.0, w5 / p.q5, w5**2]), np.array([1.0, w6 / p.q6, w6**2])))
    return factors


def analog_zpk(weighting: str, low_pass: bool = True) -> tuple[np.ndarray, np.ndarray, float]:
    """Analog zeros, poles [rad/s] and gain of the Annex A weighting."""
    zeros, poles, gain = [], [], 1.0
    for b, a in analog_factors(weighting, low_pass):
        z, p, k = signal.tf2zpk(b, a)
        zeros.extend(z)
        poles.extend(p)
        gain *= float(np.real(k))
    return np.asarray(zeros, dtype=complex), np.asarray(poles, dtype=complex), gain


def analog_response(weighting: str, f: np.ndarray) -> np.ndarray:
    """Complex analog response H(j 2 pi f) of the full weighting at frequencies f [Hz]."""
    z, p, k = analog_zpk(weighting)
    _, h = signal.freqs_zpk(z, p, k, worN=2.0 * math.pi * np.ravel(f))
    return h.reshape(np.shape(f))


def weighting_gain(weighting: str, f: float | np.ndarray) -> float | np.ndarray:
    """Analog magnitude |H(j 2 pi f)| of an ISO 2631-1 Annex A weighting.

    This is the definition itself (both band limits, the transition and, for
    Wk, the upward step); ISO 2631-1 Table 3 lists it, x1000, at the nominal
    one-third-octave frequencies.

    Args:
        weighting: "Wk" (vertical) or "Wd" (horizontal).
        f: Frequency or array of frequencies [Hz], finite and >= 0.

    Returns:
        The gain [-], a float for scalar ``f``, else an array shaped like ``f``.

    Raises:
        ValueError: Unknown ``weighting``, or ``f`` negative or non-finite.
    """
    name = check_weighting(weighting)
    scalar = np.ndim(f) == 0
    freq = as_array(np.atleast_1d(f), "f", ndim=None)
    if np.any(freq < 0.0):
        raise ValueError("f must be >= 0 [Hz]")
    g = np.abs(analog_response(name, freq))
    return float(g[0]) if scalar else g.reshape(np.shape(f))
