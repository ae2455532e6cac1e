"""Digital ISO 2631-1 weighting filters: second-order sections fitted to Annex A.

A plain bilinear transform, with or without prewarping, cannot keep the gain
within 2 % of the analog response (:mod:`hps_gym.comfort.weighting`) up to
fs/5: frequency warping gives ~10-35 % error there at any sample rate, because
the weighting still slopes at fs/5. The digital filter of
:func:`weighting_sos` is therefore

1. the analog poles and zeros mapped with ``z = exp(s/fs)`` (matched
   z-transform; the two zeros at s = 0 become exact zeros at z = 1),
2. refined by a least-squares fit of ``log|H(f)|`` to the analog definition on
   0.02 Hz..fs/4 (scipy.optimize.least_squares; only pole/zero frequencies and
   damping ratios move, inside bounds, so every pole stays inside the unit
   circle),
3. followed by the nearest whole number of samples of pure delay that brings
   the phase back towards the analog one (one sample for fs above roughly
   55 Hz (Wd) / 85 Hz (Wk), else none).

Measured over 1 Hz <= fs <= 100 kHz, the magnitude is within 0.75 % of the
analog definition up to fs/5. The phase is not fitted; after step 3 it is
within about half a sample of the analog phase (e.g. Wk: -13 deg at 8 Hz for
fs = 100 Hz, -3 deg at 8 Hz for fs = 200 Hz, < 3 deg up to 63 Hz for
fs >= 400 Hz). r.m.s.-based quantities do not depend on phase; VDV, MTVV and
crest factor of transients can differ slightly from an analog instrument's.
"""

from __future__ import annotations

import functools
import math

import numpy as np
from scipy import optimize, signal

from hps_gym.comfort.weighting import (
    F2_LOW_PASS,
    analog_response,
    analog_zpk,
    check_weighting,
)
from hps_gym.validate import positive

# Fit grid: log-spaced band [lower edge, _FIT_UPPER * fs] plus a lightly weighted
# guard band up to 0.49 fs that keeps the response sane near Nyquist.
_FIT_LOWER_HZ = 0.02
_FIT_UPPER = 0.25
_FIT_POINTS = 240
_GUARD_POINTS = 40
_GUARD_WEIGHT = 0.1
_FIT_MAX_NFEV = 200
_FREQ_RANGE = 100.0


def _split_roots(roots: np.ndarray) -> tuple[int, list[complex], list[float]]:
    """Split analog roots into (#roots at s=0, upper-half-plane pair members, real roots)."""
    scale = max(1.0, float(np.max(np.abs(roots)))) if roots.size else 1.0
    tol = 1e-9 * scale
    at_origin = int(np.sum(np.abs(roots) <= tol))
    pairs = [complex(r) for r in roots if abs(r) > tol and r.imag > tol]
    reals = [float(r.real) for r in roots if abs(r) > tol and abs(r.imag) <= tol]
    return at_origin, pairs, reals


class _Structure:
    """Digital pole/zero layout mapped from the analog roots (matched z-transform).

    Parameters: for every complex analog root pair, (log natural frequency,
    logit damping ratio); for every real analog root, log(-root); for every
    excess digital zero, artanh(position on (-1, 1)). Analog zeros at s = 0
    become fixed digital zeros at z = 1. The mapping z = exp(s/fs) with damping
    in (0, 1) and positive frequencies keeps every pole inside the unit circle.
    """

    def __init__(self, weighting: str, low_pass: bool):
        z, p, _ = analog_zpk(weighting, low_pass)
        self.n_origin_zeros, zero_pairs, zero_reals = _split_roots(z)
        n_origin_poles, pole_pairs, pole_reals = _split_roots(p)
        if n_origin_poles:
            raise AssertionError("weighting has poles at s = 0")  # never for Wk/Wd
        self.pole_pairs, self.pole_reals = len(pole_pairs), len(pole_reals)
        self.zero_pairs, self.zero_reals = len(zero_pairs), len(zero_reals)
        n_poles = 2 * self.pole_pairs + self.pole_reals
        n_zeros = self.n_origin_zeros + 2 * self.zero_pairs + self.zero_reals
        self.n_extra = n_poles - n_zeros
        # Start at the analog values; bounds keep frequencies within a factor
        # _FREQ_RANGE of them, damping ratios in [0.02, 0.995] and the excess
        # zeros inside |z| <= 0.999.
        log_range = math.log(_FREQ_RANGE)
        zeta_lo, zeta_hi = math.log(0.02 / 0.98), math.log(0.995 / 0.005)
        x0: list[float] = []
        lo: list[float] = []
        hi: list[float] = []
        for r in pole_pairs + zero_pairs:
            log_wn = math.log(abs(r))
            zeta = -r.real / abs(r)
            x0 += [log_wn, math.log(zeta / (1.0 - zeta))]
            lo += [log_wn - log_range, zeta_lo]
            hi += [log_wn + log_range, zeta_hi]
        for r in pole_reals + zero_reals:
            log_w = math.log(-r)
            x0.append(log_w)
            lo.append(log_w - log_range)
            hi.append(log_w + log_range)
        x0 += [math.atanh(-0.5)] * self.n_extra
        lo += [-math.atanh(0.999)] * self.n_extra
        hi += [math.atanh(0.999)] * self.n_extra
        self.x0 = np.asarray(x0)
        self.bounds = (np.asarray(lo), np.asarray(hi))

    def zp(self, x: np.ndarray, fs: float) -> tuple[np.ndarray, np.ndarray]:
        i = 0

        def pairs(n: int) -> list[complex]:
            nonlocal i
            out: list[complex] = []
            for _ in range(n):
                wn = math.exp(x[i])
                zeta = 1.0 / (1.0 + math.exp(-x[i + 1]))
                s = wn * complex(-zeta, math.sqrt(1.0 - zeta * zeta))
                zd = complex(np.exp(s / fs))
                out += [zd, zd.conjugate()]
                i += 2
            return out

        def reals(n: int) -> list[complex]:
            nonlocal i
            out = [complex(math.exp(-math.exp(x[i + j]) / fs)) for j in range(n)]
            i += n
            return out

        poles = pairs(self.pole_pairs)
        zeros = pairs(self.zero_pairs)
        poles += reals(self.pole_reals)
        zeros += reals(self.zero_reals)
        zeros += [complex(math.tanh(v)) for v in x[i : i + self.n_extra]]
        zeros += [1.0 + 0.0j] * self.n_origin_zeros
        return np.asarray(zeros), np.asarray(poles)


def _uses_low_pass(fs: float) -> bool:
    """Realise the 100 Hz low-pass poles only if they map below Nyquist.

    Their damped frequency is f2 sqrt(1 - zeta^2) = f2 / sqrt(2) = 70.7 Hz, so
    the section exists for fs > sqrt(2) f2 = 141.4 Hz.
    """
    return fs > math.sqrt(2.0) * F2_LOW_PASS


def _phase_lead_samples(h: np.ndarray, h_analog: np.ndarray, f: np.ndarray, fs: float) -> float:
    """Median phase lead of ``h`` over ``h_analog`` in samples, for f <= fs/10."""
    band = f <= 0.1 * fs
    phase = np.angle(h[band] / h_analog[band])
    return float(np.median(phase / (2.0 * math.pi * f[band] / fs)))


@functools.lru_cache(maxsize=64)
def cached_design(weighting: str, fs: float) -> np.ndarray:
    """The read-only, cached sections of :func:`weighting_sos` (arguments already checked)."""
    structure = _Structure(weighting, _uses_low_pass(fs))
    f_fit = np.geomspace(min(_FIT_LOWER_HZ, fs / 1000.0), _FIT_UPPER * fs, _FIT_POINTS)
    f_guard = np.linspace(_FIT_UPPER * fs, 0.49 * fs, _GUARD_POINTS + 1)[1:]
    freqs = np.concatenate([f_fit, f_guard])
    weights = np.concatenate([np.ones(f_fit.size), np.full(f_guard.size, _GUARD_WEIGHT)])
    target = np.log(np.abs(analog_response(weighting, freqs)))
    n_fit = f_fit.size

    def log_error(x: np.ndarray) -> np.ndarray:
        z, p = structure.zp(x, fs)
        _, h = signal.freqz_zpk(z, p, 1.0, worN=freqs, fs=fs)
        err = np.log(np.maximum(np.abs(h), 1e-300)) - target
        return err - np.mean(err[:n_fit])  # the gain is fitted in closed form

    sol = optimize.least_squares(
        lambda x: weights * log_error(x),
        structure.x0,
        bounds=structure.bounds,
        method="trf",
        x_scale="jac",
        xtol=1e-10,
        ftol=1e-10,
        max_nfev=_FIT_MAX_NFEV,
    )
    z, p = structure.zp(sol.x, fs)
    _, h = signal.freqz_zpk(z, p, 1.0, worN=f_fit, fs=fs)
    k = float(np.exp(-np.mean(np.log(np.abs(h)) - target[:n_fit])))
    sos = signal.zpk2sos(z, p, k)
    # Only |H| is fitted; the result leads the analog phase by a roughly
    # constant time. Append the nearest whole number of samples of pure delay
    # (sections y[n] = x[n-1] or x[n-2], |H| unchanged) to bring it back.
    lead = _phase_lead_samples(h, analog_response(weighting, f_fit), f_fit, fs)
    delay = max(0, round(lead))
    two, one = [0.0, 0.0, 1.0, 1.0, 0.0, 0.0], [0.0, 1.0, 0.0, 1.0, 0.0, 0.0]
    rows = [two] * (delay // 2) + [one] * (delay % 2)
    sos = np.ascontiguousarray(np.vstack([sos] + rows), dtype=np.float64)
    if not np.all(np.isfinite(sos)):
        raise RuntimeError(f"weighting design failed for {weighting} at fs={fs}")
    sos.setflags(write=False)
    return sos


def weighting_sos(weighting: str, fs: float) -> np.ndarray:
    """Second-order sections of the digital ISO 2631-1 weighting at sample rate fs.

    This is the single source of the weighting-filter coefficients in hps-gym
    (the offline metrics of :mod:`hps_gym.comfort` and the env's streaming filter
    both use it). Run
    them with ``scipy.signal.sosfilt`` or any direct-form SOS filter.

    Design (details in the module docstring): analog Annex A poles/zeros
    mapped by ``z = exp(s/fs)``, refined by least squares on ``log|H|``
    against :func:`~hps_gym.comfort.weighting_gain` over 0.02 Hz..fs/4, plus a whole-sample
    delay for the phase. Measured gain error up to fs/5 is below 0.75 %
    (1 Hz <= fs <= 100 kHz; the tests require 2 %).

    Band limit rule: the 100 Hz low-pass pole pair (damped frequency
    f2/sqrt(2) = 70.7 Hz) is realised only when ``fs > sqrt(2) * 100 Hz =
    141.4 Hz``, i.e. when it maps below Nyquist without aliasing. At lower fs
    it cannot be represented and is omitted; its in-band effect (about -0.75 %
    at 35 Hz = fs/4 for fs = 141 Hz) stays in the fit target, so the gain up to
    fs/5 is still right. The 0.4 Hz high-pass is always realised.

    Designs are cached per (weighting, fs) (one fit costs ~5-300 ms).

    Args:
        weighting: "Wk" (vertical) or "Wd" (horizontal); case-sensitive.
        fs: Sample rate [Hz], finite and > 0.

    Returns:
        A new (n_sections, 6) float64 array, rows ``[b0, b1, b2, 1, a1, a2]``
        as for ``scipy.signal.sosfilt``: 3 sections for Wk and 2 for Wd, one
        more with the low-pass, and one more delay row ``[0, 1, 0, 1, 0, 0]``
        when the phase needs it (fs above roughly 55 Hz for Wd, 85 Hz for Wk).

    Raises:
        ValueError: Unknown ``weighting`` or invalid ``fs``.
    """
    name = check_weighting(weighting)
    rate = positive("fs", fs)
    return cached_design(name, rate).copy()
