"""Weighting an acceleration record with the digital ISO 2631-1 filter."""

from __future__ import annotations

import numpy as np
from scipy import signal

from hps_gym.comfort.design import cached_design
from hps_gym.comfort.records import as_array
from hps_gym.comfort.weighting import check_weighting
from hps_gym.validate import positive


def apply_weighting(
    acc: np.ndarray, fs: float, weighting: str | None = "Wk", axis: int = -1
) -> np.ndarray:
    """Frequency-weight an acceleration record with the causal digital filter.

    Uses ``scipy.signal.sosfilt`` with :func:`~hps_gym.comfort.weighting_sos` and zero
    initial state, like an instrument switched on at the first sample (so the first
    seconds contain the filter's start-up transient).

    Args:
        acc: Acceleration [m/s^2], any shape with at least one dimension.
        fs: Sample rate [Hz], finite and > 0.
        weighting: "Wk", "Wd", or None for no weighting (returns a copy).
        axis: Time axis of ``acc``.

    Returns:
        The weighted acceleration a_w [m/s^2], float64, same shape as ``acc``.

    Raises:
        ValueError: Invalid ``acc``, ``fs``, ``weighting`` or ``axis``.
    """
    x = as_array(acc, "acc", ndim=None)
    rate = positive("fs", fs)
    name = check_weighting(weighting, allow_none=True)
    valid_axis = isinstance(axis, (int, np.integer)) and not isinstance(axis, bool)
    if not valid_axis or not -x.ndim <= axis < x.ndim:
        raise ValueError(f"axis={axis!r} is not a valid axis of acc with {x.ndim} dimension(s)")
    if name is None:
        return x.copy()
    return signal.sosfilt(cached_design(name, rate).copy(), x, axis=int(axis))


def weighted_1d(acc: np.ndarray, fs: float, weighting: str | None) -> tuple[np.ndarray, float]:
    """A checked 1-D record weighted by ``weighting`` (as is for None), and the checked fs [Hz]."""
    x = as_array(acc, "acc", ndim=1)
    rate = positive("fs", fs)
    name = check_weighting(weighting, allow_none=True)
    if name is None:
        return x, rate
    return signal.sosfilt(cached_design(name, rate).copy(), x), rate
