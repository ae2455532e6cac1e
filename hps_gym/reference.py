"""A tight-tolerance scipy ``solve_ivp`` reference for the fixed-step kernel.

It integrates the same right-hand side (:func:`hps_gym.physics.accelerations`)
with an adaptive high-order method, restarting at the road's kinks (bump
edges) so that no step straddles a jump in dq/dt, and samples the same
output signals. It exists to verify the RK4 kernel, not to be fast.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

from hps_gym import physics
from hps_gym.roads import as_road, pack_roads


def simulate_reference(car, road, duration: float, dt: float = 1e-3, rtol: float = 1e-9,
                       atol: float = 1e-12, method: str = "DOP853",
                       orifice_area: float | None = None) -> dict[str, np.ndarray]:
    """Simulate one car like :func:`hps_gym.physics.simulate`, with solve_ivp.

    Args:
        car: QuarterCarParams.
        road: road object or mapping.
        duration: simulated time [s].
        dt: output sample interval [s].
        rtol, atol: solve_ivp tolerances.
        method: solve_ivp method.
        orifice_area: fixed orifice area [m^2]; default the strut's passive one.

    Returns:
        dict of sampled signals, keys as in physics.SIGNALS plus "t".
    """
    road = as_road(road)
    p = car.to_vector()[None]
    kinds, rps, prof = pack_roads([road], duration + dt, car.contact_length)
    kind = int(kinds[0])
    area = car.strut.orifice_area if orifice_area is None else float(orifice_area)
    n_out = int(round(duration / dt)) + 1
    t_eval = np.arange(n_out) * dt

    ir, ic = physics.orifice_factors(p, 0, area)

    def rhs(t, y):
        q, dq = physics.tire_road_eval(kind, rps, 0, prof, t)
        ab, aa = physics.accelerations(p, 0, y[0], y[1], y[2], y[3], ir, ic, q, dq)
        return np.array([y[2], y[3], ab, aa])

    edges = [0.0, *[b for b in road_breakpoints(road, car.contact_length)
                    if 0.0 < b < t_eval[-1]], t_eval[-1]]
    states = solve_piecewise(rhs, edges, np.zeros(4), t_eval, method, rtol, atol)
    res = {"t": t_eval}
    cols = np.empty((n_out, physics.N_SIGNALS))
    physics.outputs_batch(np.repeat(p, n_out, 0), states, t_eval, np.full(n_out, area),
                          np.repeat(kinds, n_out), np.repeat(rps, n_out, 0), prof, cols)
    for j, name in enumerate(physics.SIGNALS):
        res[name] = cols[:, j].copy()
    return res


def solve_piecewise(rhs, edges: list[float], y0: np.ndarray, t_eval: np.ndarray, method: str,
                    rtol: float, atol: float) -> np.ndarray:
    """``solve_ivp`` restarted at every road kink: the states (len(t_eval), len(y0)).

    Args:
        rhs: ``f(t, y) -> dy/dt``.
        edges: Interval ends, the first 0 and the last ``t_eval[-1]``, the road's kinks
            between (the integrator never steps across a kink).
        y0: State at ``edges[0]``.
        t_eval: Output times (ascending).
        method, rtol, atol: As for ``solve_ivp``.

    Raises:
        RuntimeError: ``solve_ivp`` failed on an interval (named).
    """
    states = np.empty((len(t_eval), len(y0)))
    for a, b in zip(edges[:-1], edges[1:]):
        last = b == edges[-1]
        mask = (t_eval >= a) & ((t_eval <= b) if last else (t_eval < b))
        te = t_eval[mask] if last else np.append(t_eval[mask], b)
        sol = solve_ivp(rhs, (a, b), y0, method=method, rtol=rtol, atol=atol, t_eval=te)
        if not sol.success:
            raise RuntimeError(f"solve_ivp failed on [{a}, {b}]: {sol.message}")
        states[mask] = sol.y.T[: int(mask.sum())]
        y0 = sol.y[:, -1]
    return states


def road_breakpoints(road, contact_length: float = 0.0) -> list[float]:
    """Times [s] at which the rate the tire feels has a kink: the edges of half-sine
    bumps, or with a contact length L the times each edge enters and leaves the
    footprint (edge -/+ L / 2)."""
    from hps_gym.roads import BumpRoad

    if not isinstance(road, BumpRoad):
        return []
    spacing = road.spacing if road.count > 1 else road.length
    shifts = (0.0,) if contact_length == 0 else (-0.5 * contact_length, 0.5 * contact_length)
    times = []
    for k in range(int(road.count)):
        x0 = road.start + k * spacing
        for edge in (x0, x0 + road.length):
            times += [(edge + d) / road.speed for d in shifts]
    return sorted(set(times))


def rms_error(a: np.ndarray, b: np.ndarray) -> float:
    """RMS of (a - b) relative to the RMS of b [-]."""
    return float(np.sqrt(np.mean((a - b) ** 2)) / np.sqrt(np.mean(b**2)))
