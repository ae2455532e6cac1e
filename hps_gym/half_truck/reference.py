"""A tight-tolerance scipy ``solve_ivp`` reference for the half-truck's RK4 kernel.

It integrates the same right-hand side (:func:`hps_gym.half_truck.physics.derivative`)
with an adaptive high-order method, restarting at the kinks of both tires' roads (the
front's bump edges and the rear's, delayed by the wheelbase time), and samples the same
signals. It exists to verify the fixed-step kernel, not to be fast.
"""

from __future__ import annotations

import numpy as np

from hps_gym.half_truck import physics as hphys
from hps_gym.reference import road_breakpoints, solve_piecewise
from hps_gym.roads import as_road


def simulate_reference(truck, road, duration: float, dt: float = 1e-3, rtol: float = 1e-10,
                       atol: float = 1e-13, method: str = "DOP853", orifice_area=None,
                       state0=None) -> dict[str, np.ndarray]:
    """Simulate one truck like :func:`hps_gym.half_truck.physics.simulate`, with solve_ivp.

    Args:
        truck: HalfTruckParams.
        road: the front tire's road (object or mapping).
        duration: simulated time [s].
        dt: output sample interval [s].
        rtol, atol: solve_ivp tolerances.
        method: solve_ivp method.
        orifice_area: None (passive), a scalar or a pair (front, rear) [m^2], held.
        state0: initial state (8,); default static equilibrium.

    Returns:
        dict with "t" and every name of ``physics.SIGNALS``.
    """
    road = as_road(road)
    pv, hp, kinds, rps, prof = hphys.pack_trucks([truck], [road], duration + dt)
    areas = hphys.area_schedule([truck], orifice_area, 1)[0, :, 0]
    n_out = int(round(duration / dt)) + 1
    t_eval = np.arange(n_out) * dt
    tau = hp[0, hphys.DELAY]
    dy = np.empty(hphys.N_STATE)

    def rhs(t, y):
        hphys.derivative(pv, hp, 0, t, y, areas[0], areas[1], kinds, rps, prof, dy)
        return dy.copy()

    kinks = road_breakpoints(road, truck.front.contact_length) + [
        b + tau for b in road_breakpoints(road, truck.rear.contact_length)]
    edges = [0.0, *sorted({b for b in kinks if 0.0 < b < t_eval[-1]}), t_eval[-1]]
    y0 = np.zeros(hphys.N_STATE) if state0 is None else np.asarray(state0, float).copy()
    states = solve_piecewise(rhs, edges, y0, t_eval, method, rtol, atol)
    cols = np.empty((n_out, hphys.N_SIGNALS))
    hphys.outputs_batch(np.tile(pv, (n_out, 1)), np.repeat(hp, n_out, 0), states, t_eval,
                        np.repeat(areas[None], n_out, 0), np.tile(kinds, n_out),
                        np.tile(rps, (n_out, 1)), prof, cols)
    res = {"t": t_eval}
    for j, name in enumerate(hphys.SIGNALS):
        res[name] = cols[:, j].copy()
    return res
