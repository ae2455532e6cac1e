"""Evaluation quantities of ISO 2631-1:1997 §6 for a weighted acceleration record.

§6.1 weighted r.m.s., §6.3.1 running r.m.s. and maximum transient vibration
value (MTVV), §6.3.2 fourth-power vibration dose value (VDV) and §6.2.1 crest
factor. Each takes the raw acceleration and weights it with
:func:`~hps_gym.comfort.apply_weighting`'s filter, or takes an already
weighted record with ``weighting=None``.
"""

from __future__ import annotations

import numpy as np

from hps_gym.comfort.filtering import weighted_1d
from hps_gym.validate import positive


def weighted_rms(acc: np.ndarray, fs: float, weighting: str | None = "Wk") -> float:
    """Frequency-weighted r.m.s. acceleration a_w (ISO 2631-1 §6.1, Eq. 1).

    Args:
        acc: Acceleration record [m/s^2], 1-D, sampled at ``fs``.
        fs: Sample rate [Hz].
        weighting: "Wk", "Wd", or None if ``acc`` is already weighted (or no
            weighting is wanted).

    Returns:
        a_w [m/s^2] over the whole record (including any start-up transient).
    """
    a_w, _ = weighted_1d(acc, fs, weighting)
    return float(np.sqrt(np.mean(a_w * a_w)))


def running_rms(
    acc: np.ndarray, fs: float, weighting: str | None = "Wk", tau: float = 1.0
) -> np.ndarray:
    """Running r.m.s. with linear integration (ISO 2631-1 §6.3.1, Eq. 3).

    ``a_w(t0) = sqrt(1/tau * integral_{t0-tau}^{t0} a_w(t)^2 dt)``, evaluated
    as an exact moving window of ``n = round(tau * fs)`` samples (so the
    effective window is ``n / fs`` seconds): output sample i is the r.m.s. of
    samples i-n+1..i. Before the first sample the signal is taken as zero (an
    instrument at rest), so the first n-1 outputs cover partial windows but are
    still divided by the full window length.

    Args:
        acc: Acceleration record [m/s^2], 1-D.
        fs: Sample rate [Hz].
        weighting: "Wk", "Wd", or None if ``acc`` is already weighted.
        tau: Integration time [s], finite and > 0 (ISO: 1 s); must span at
            least one sample.

    Returns:
        Running r.m.s. [m/s^2], same length as ``acc``.
    """
    a_w, rate = weighted_1d(acc, fs, weighting)
    window = positive("tau", tau)
    n = round(window * rate)
    if n < 1:
        raise ValueError(f"tau={tau!r} s is shorter than one sample at fs={fs!r} Hz")
    csum = np.concatenate(([0.0], np.cumsum(a_w * a_w)))
    idx = np.arange(1, a_w.size + 1)
    mean_sq = (csum[idx] - csum[np.maximum(idx - n, 0)]) / n
    return np.sqrt(np.maximum(mean_sq, 0.0))


def mtvv(acc: np.ndarray, fs: float, weighting: str | None = "Wk", tau: float = 1.0) -> float:
    """Maximum transient vibration value (ISO 2631-1 §6.3.1, Eq. 4).

    Args:
        acc: Acceleration record [m/s^2], 1-D.
        fs: Sample rate [Hz].
        weighting: "Wk", "Wd", or None if ``acc`` is already weighted.
        tau: Running r.m.s. integration time [s] (ISO: 1 s).

    Returns:
        MTVV = max of :func:`running_rms` [m/s^2].
    """
    return float(np.max(running_rms(acc, fs, weighting, tau)))


def vdv(acc: np.ndarray, fs: float, weighting: str | None = "Wk") -> float:
    """Fourth-power vibration dose value (ISO 2631-1 §6.3.2, Eq. 5).

    ``VDV = (integral a_w(t)^4 dt)^(1/4)`` over the record, with the integral
    taken as ``sum(a_w^4) / fs``.

    Args:
        acc: Acceleration record [m/s^2], 1-D.
        fs: Sample rate [Hz].
        weighting: "Wk", "Wd", or None if ``acc`` is already weighted.

    Returns:
        VDV [m/s^1.75].
    """
    a_w, rate = weighted_1d(acc, fs, weighting)
    return float((np.sum(a_w**4) / rate) ** 0.25)


def crest_factor(acc: np.ndarray, fs: float, weighting: str | None = "Wk") -> float:
    """Crest factor max|a_w| / a_w,rms (ISO 2631-1 §6.2.1).

    Args:
        acc: Acceleration record [m/s^2], 1-D.
        fs: Sample rate [Hz].
        weighting: "Wk", "Wd", or None if ``acc`` is already weighted.

    Returns:
        The crest factor [-] (sqrt(2) for a sine; ISO: above 9 the basic r.m.s.
        method may underestimate, use VDV/MTVV).

    Raises:
        ValueError: If the (weighted) signal is identically zero.
    """
    a_w, _ = weighted_1d(acc, fs, weighting)
    rms = float(np.sqrt(np.mean(a_w * a_w)))
    if rms == 0.0:
        raise ValueError("acc: crest factor is undefined for a (weighted) signal of zero r.m.s.")
    return float(np.max(np.abs(a_w)) / rms)
