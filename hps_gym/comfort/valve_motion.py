"""Valve activity: how fast the semi-active valve moves."""

from __future__ import annotations

import numpy as np

from hps_gym.comfort.records import as_array
from hps_gym.validate import positive


def valve_activity(orifice_area: np.ndarray, fs: float, max_area: float | None = None) -> float:
    """Valve activity: RMS rate of change of the normalised valve opening.

    ``u = orifice_area / max_area``; activity = RMS of ``diff(u) * fs``
    (first differences, N-1 values). 0 for a valve that never moves; a valve
    swinging fully open/closed once per second as a triangle wave gives 2.

    Args:
        orifice_area: Valve orifice area [m^2], >= 0, 1-D, at least 2 samples.
        fs: Sample rate [Hz].
        max_area: Full-open area [m^2] used for normalising, finite and > 0.
            None uses the largest area in the record (0.0 is returned if the
            record is all zero).

    Returns:
        Activity [1/s].
    """
    a = as_array(orifice_area, "orifice_area", min_size=2)
    rate = positive("fs", fs)
    if np.any(a < 0.0):
        raise ValueError("orifice_area must be >= 0 [m^2]")
    if max_area is None:
        scale = float(np.max(a))
        if scale == 0.0:
            return 0.0
    else:
        scale = positive("max_area", max_area)
    rate_of_change = np.diff(a / scale) * rate
    return float(np.sqrt(np.mean(rate_of_change * rate_of_change)))
