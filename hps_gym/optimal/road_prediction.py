"""The road a no-preview MPC predicts over its horizon, from the road it has driven.

A controller without a road sensor knows the road under the tire now (its height and
rate; with the full state, from the tire's deflection) and the road it has already
driven. Two predictors of the road ahead, both causal:

* :func:`extrapolated_road`: the height and rate now, the rate decaying exponentially
  with a time constant ``tau`` (0: the road held flat; ``inf``: a constant rate);
* :func:`ar2_road`: a second-order autoregression ``y[n+1] = a1 y[n] + a2 y[n-1]`` of the
  road at the control rate, fitted by least squares to the last ``window`` steps and pulled
  (ridge) towards the decaying-rate predictor's coefficients (``a1 = 1 + d``, ``a2 = -d``,
  ``d = exp(-dt / tau)``). A sine of angular frequency w obeys it exactly with
  ``a1 = 2 cos(w dt)``, ``a2 = -1``; on a flat stretch the fit has no information and the
  prior (the decaying rate) predicts. Between the predicted samples the road is a cubic
  Hermite spline whose slopes are the samples' central differences.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from scipy.interpolate import CubicHermiteSpline

__all__ = ["AR_RIDGE", "AR_ROAD", "ar2_coefficients", "ar2_road", "check_road_model",
           "decaying_rate_coefficients",
           "extrapolated_road", "predicted_rows"]

AR_RIDGE = 0.01
"""The AR(2) fit's ridge weight towards its prior, relative to the window's regressor
energy (``sum y[n]^2 + y[n-1]^2``)."""
AR_ROAD = {"road_tau": 0.1, "road_window": 100, "road_ridge": 0.001}
"""The road model picked for the no-preview MPC on training roads (``python -m
agents.distill.road_model``, ``docs/agents/distill/road_model.json``): an AR(2) fit of the
last 1 s driven, ridge 0.001 towards a rate decaying with 0.1 s (``MPC`` keywords)."""


def check_road_model(road_tau: Any, road_window: Any, road_ridge: Any, preview: bool
                     ) -> tuple[float, int, float]:
    """``(road_tau, road_window, road_ridge)`` as numbers, or ValueError naming the bad one
    (NaN or negative, a window not a whole number of steps, or a road model set with
    preview, where the road over the horizon is known)."""
    tau = float(road_tau)
    if math.isnan(tau) or tau < 0:
        raise ValueError(f"road_tau={road_tau!r} must be >= 0 [s] (0: the road held flat, "
                         "inf: its rate held constant)")
    if int(road_window) != road_window or road_window < 0:
        raise ValueError(f"road_window={road_window!r} must be a whole number of control "
                         "steps >= 0 (0: no AR(2) fit)")
    if not float(road_ridge) >= 0.0:
        raise ValueError(f"road_ridge={road_ridge!r} must be >= 0")
    for name, value in (("road_tau", road_tau), ("road_window", road_window)):
        if preview and value != 0:
            raise ValueError(f"{name}={value!r} applies without preview only: with "
                             "preview=True the road over the horizon is known")
    return tau, int(road_window), float(road_ridge)


def extrapolated_road(height: float, rate: float, offsets: np.ndarray, tau: float
                      ) -> np.ndarray:
    """The road predicted from its height [m] and rate [m/s] now, at time ``offsets`` [s].

    The rate decays exponentially with time constant ``tau`` [s], so the height rises by
    ``rate * tau * (1 - exp(-s / tau))``: ``tau=0`` holds the road flat at ``height`` (zero
    rate), ``tau=inf`` extrapolates the rate unchanged (``height + rate * s``).

    Returns:
        ``offsets.shape + (2,)``: the predicted height and rate, the tire road's columns.
    """
    s = np.asarray(offsets, dtype=float)
    if tau == 0:
        h, v = np.full_like(s, height), np.zeros_like(s)
    elif math.isinf(tau):
        h, v = height + rate * s, np.full_like(s, rate)
    else:
        decay = np.exp(-s / tau)
        h, v = height + rate * tau * (1.0 - decay), rate * decay
    return np.stack([h, v], axis=-1)


def decaying_rate_coefficients(dt: float, tau: float) -> np.ndarray:
    """AR(2) coefficients ``(1 + d, -d)``, ``d = exp(-dt / tau)``: the road's increment per
    control step ``dt`` [s] shrinking by ``d`` a step (tau [s]: 0 holds, inf a constant
    rate)."""
    d = 0.0 if tau == 0 else 1.0 if math.isinf(tau) else math.exp(-dt / tau)
    return np.array([1.0 + d, -d])


def ar2_coefficients(y: np.ndarray, prior: np.ndarray, ridge: float = AR_RIDGE
                     ) -> np.ndarray:
    """The ridge least-squares AR(2) fit ``y[n+1] ~ a1 y[n] + a2 y[n-1]`` over ``y``.

    Args:
        y: The road's heights at the control rate, oldest first (at least 3).
        prior: The coefficients the ridge pulls towards (and returned when the fit's
            characteristic roots lie outside the unit circle: a growing prediction).
        ridge: The ridge weight relative to the regressors' energy.
    """
    x = np.stack([y[1:-1], y[:-2]], axis=1)
    target = y[2:]
    lam = ridge * float(np.sum(x * x)) + 1e-12
    a = np.linalg.solve(x.T @ x + lam * np.eye(2), x.T @ target + lam * prior)
    if np.max(np.abs(np.roots([1.0, -a[0], -a[1]]))) > 1.0 + 1e-3:
        return np.asarray(prior, dtype=float)
    return a


def ar2_road(history: np.ndarray, rate: float, offsets: np.ndarray, dt: float, tau: float,
             ridge: float = AR_RIDGE) -> np.ndarray:
    """The road at time ``offsets`` [s] ahead, from an AR(2) fit of the road driven.

    Args:
        history: The road's heights [m] at the control rate up to now (the last is the
            height now), oldest first; fewer than 4 falls back to
            :func:`extrapolated_road`.
        rate: The road's rate now [m/s] (the spline's slope at offset 0).
        offsets: Times ahead [s], within ``[0, horizon dt]``.
        dt: The control interval [s].
        tau: The prior's decay time constant [s] (:func:`decaying_rate_coefficients`).
        ridge: The fit's relative ridge weight.

    Returns:
        ``offsets.shape + (2,)``: the predicted height and rate.
    """
    y = np.asarray(history, dtype=float)
    s = np.asarray(offsets, dtype=float)
    if y.size < 4:
        return extrapolated_road(float(y[-1]), rate, s, tau)
    a = ar2_coefficients(y, decaying_rate_coefficients(dt, tau), ridge)
    steps = int(math.ceil(float(np.max(s)) / dt - 1e-9)) + 1
    pred = [y[-2], y[-1]]
    for _ in range(steps):
        pred.append(a[0] * pred[-1] + a[1] * pred[-2])
    heights = np.array(pred[1:])
    slopes = np.gradient(heights, dt)
    slopes[0] = rate
    spline = CubicHermiteSpline(np.arange(heights.size) * dt, heights, slopes)
    return np.stack([spline(s), spline(s, 1)], axis=-1)


def predicted_rows(tire_road: np.ndarray, col: int, row: int, n_rows: int, m: int,
                   dt: float, tau: float, window: int = 0, ridge: float = AR_RIDGE
                   ) -> np.ndarray:
    """One tire's road at rows ``row ... row + n_rows - 1`` of a tire-road table, predicted
    from the rows up to ``row`` only.

    Args:
        tire_road: The table (rows at the RK4 stage times, ``m`` per control step).
        col: The height's column (the rate is ``col + 1``).
        row: The last known row (the prediction's offset 0).
        n_rows: Rows to predict, ``row`` included.
        m: Rows per control step.
        dt: The control interval [s].
        tau: The rate's decay time constant [s] (:func:`extrapolated_road`).
        window: Control steps driven that :func:`ar2_road` is fitted to (0: no fit).
        ridge: The fit's relative ridge weight.

    Returns:
        ``(n_rows, 2)``: height and rate.
    """
    height, rate = tire_road[row, col], tire_road[row, col + 1]
    offsets = np.arange(n_rows) * (dt / m)
    if not window:
        return extrapolated_road(height, rate, offsets, tau)
    first = row - min(window, row // m) * m
    return ar2_road(tire_road[first: row + 1: m, col], rate, offsets, dt, tau, ridge)
