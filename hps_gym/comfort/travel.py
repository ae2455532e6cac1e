"""Suspension travel: how far the strut moves and how long it spends on its stops."""

from __future__ import annotations

import numpy as np

from hps_gym.comfort.records import as_array
from hps_gym.validate import positive, real


def travel_stats(deflection: np.ndarray) -> dict[str, float]:
    """Suspension travel statistics.

    Args:
        deflection: Suspension deflection [m] from static equilibrium,
            compression negative, 1-D.

    Returns:
        ``{"peak": max|x|, "rms": RMS(x), "min": min x, "max": max x}`` [m]
        (``min`` is the deepest compression, ``max`` the largest extension).
    """
    x = as_array(deflection, "deflection")
    return {
        "peak": float(np.max(np.abs(x))),
        "rms": float(np.sqrt(np.mean(x * x))),
        "min": float(np.min(x)),
        "max": float(np.max(x)),
    }


def time_on_stops(
    deflection: np.ndarray, fs: float, bump_limit: float, rebound_limit: float
) -> float:
    """Total time the suspension is beyond its bump or rebound stop.

    A sample counts when ``x < bump_limit`` or ``x > rebound_limit`` (strictly
    beyond: the compliant stops of hps_gym.physics only push once penetrated).

    Args:
        deflection: Suspension deflection [m], compression negative, 1-D.
        fs: Sample rate [Hz].
        bump_limit: Bump-stop position [m], < 0 (compression).
        rebound_limit: Rebound-stop position [m], > 0 (extension).

    Returns:
        Time on stops [s].
    """
    x = as_array(deflection, "deflection")
    rate = positive("fs", fs)
    lo = real("bump_limit", bump_limit)
    hi = real("rebound_limit", rebound_limit)
    if lo >= 0.0:
        raise ValueError(f"bump_limit must be < 0 (compression); got {bump_limit!r}")
    if hi <= 0.0:
        raise ValueError(f"rebound_limit must be > 0 (extension); got {rebound_limit!r}")
    return float(np.count_nonzero((x < lo) | (x > hi)) / rate)
