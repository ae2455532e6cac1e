"""Road holding: how much the tire load varies and how long the tire leaves the ground."""

from __future__ import annotations

import numpy as np

from hps_gym.comfort.records import as_array
from hps_gym.validate import positive


def dynamic_load_ratio(tire_force_dynamic: np.ndarray, static_load: float) -> float:
    """Dynamic load coefficient RMS(F_dyn) / F_static.

    Args:
        tire_force_dynamic: Dynamic tire load [N], i.e. total tire load minus
            the static load, 1-D.
        static_load: Static tire load [N], finite and > 0.

    Returns:
        The ratio [-].
    """
    f = as_array(tire_force_dynamic, "tire_force_dynamic")
    w = positive("static_load", static_load)
    return float(np.sqrt(np.mean(f * f)) / w)


def lift_off_time(tire_force_total: np.ndarray, fs: float) -> float:
    """Total time the tire is off the ground (total tire load <= 0).

    Args:
        tire_force_total: Total tire load [N] (static + dynamic, compression
            positive), 1-D, sampled at ``fs``.
        fs: Sample rate [Hz].

    Returns:
        Lift-off time [s] = (number of samples with load <= 0) / fs.
    """
    f = as_array(tire_force_total, "tire_force_total")
    rate = positive("fs", fs)
    return float(np.count_nonzero(f <= 0.0) / rate)
