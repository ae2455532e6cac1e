"""Equations of motion of the half-truck and their fixed-step RK4 integrator.

The strut, tire, valve and road laws are the quarter car's compiled functions
(:func:`hps_gym.physics.strut_force`, :func:`~hps_gym.physics.tire_force`,
:func:`~hps_gym.physics.orifice_factors`, :func:`~hps_gym.physics.valve_step`,
:func:`hps_gym.roads.tire_road_eval`); this module adds only the rigid body's bounce and
pitch. Nothing here imports gymnasium.

State of one truck, ``s = (z, theta, z_f, z_r, dz, dtheta, dz_f, dz_r)`` [m, rad, m, m,
m/s, rad/s, m/s, m/s]: the sprung centre of gravity's bounce, the pitch (positive when
the front rises), the front and rear axles, all from static equilibrium on a flat road.

Equations (a, b: the centre of gravity behind the front and ahead of the rear axle; n:
struts per axle; F_h, F_t: one strut's and one side's tire force of the quarter car)::

    x_f = z + a theta - z_f          x_r = z - b theta - z_r      (strut extensions)
    M ddz      = n (F_hf + F_hr)
    I ddtheta  = n (a F_hf - b F_hr)
    m_af ddz_f = F_tf(q_f) - F_hf    m_ar ddz_r = F_tr(q_r) - F_hr  (per side)

The rear tire feels the front's road delayed by the wheelbase time tau = L / v,
q_r(t) = q(t - tau), each tire averaged over its own contact patch; tau = 0 for a road
without a speed (a rig's sine by frequency: both axles shaken in phase).

Packed arrays (batched over trucks i, leading axis):

* ``pv`` (2N, physics.N_PARAMS): row 2i the front strut's quarter car, 2i + 1 the rear's
  (:func:`hps_gym.physics.pack_params`);
* ``hp`` (N, N_HALF): the body's constants, slots :data:`HALF_SLOTS`;
* ``kinds``, ``rps``, ``prof``: the road packed twice per truck (row 2i with the front
  tire's contact length, 2i + 1 with the rear's, :func:`hps_gym.roads.pack_roads`);
* ``area``, ``cmd`` (N, 2): actual and commanded orifice areas [m^2], front then rear.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from hps_gym import physics
from hps_gym._numba_cache import bind_caches
from hps_gym.physics import IMA, orifice_factors, strut_force, tire_force, valve_step
from hps_gym.roads import road_eval, tire_road_eval

HALF_SLOTS = ("INV_M", "INV_I", "A", "B", "N", "DELAY", "SEAT")
"""Slots of a packed ``hp`` row: 1 / M [1/kg], 1 / I [1/(kg m^2)], a [m], b [m], struts per
axle, the wheelbase delay tau [s] and the seat lever (seat ahead of the CG) [m]."""
INV_M, INV_I, A, B, N, DELAY, SEAT = range(len(HALF_SLOTS))
N_HALF = len(HALF_SLOTS)
N_STATE = 8

AXLE_SIGNALS = ("deflection", "deflection_rate", "elastic_force", "damping_force",
                "stop_force", "suspension_force", "tire_force", "body_acc", "axle_acc",
                "road_height", "road_rate", "tire_road_height", "axle_pos", "axle_vel",
                "orifice_area", "cavitating")
"""Signals of each axle (``<name>_front``, ``<name>_rear``): one strut's extension and
rate, the axle's lumped forces (n struts, n sides' tires) [N], the body point's and the
axle's acceleration, the raw and the enveloped road under its tire."""
BODY_SIGNALS = ("bounce", "pitch", "bounce_vel", "pitch_rate", "bounce_acc", "pitch_acc",
                "seat_acc")
"""Signals of the body: the centre of gravity's bounce [m, m/s, m/s^2], the pitch
[rad, rad/s, rad/s^2] and the vertical acceleration of the seat point [m/s^2]."""
SIGNALS = tuple(f"{s}_{ax}" for ax in ("front", "rear") for s in AXLE_SIGNALS) + BODY_SIGNALS
N_SIGNALS = len(SIGNALS)
N_AXLE = len(AXLE_SIGNALS)


def pack_half(truck, delay: float) -> np.ndarray:
    """The ``hp`` row (N_HALF,) of a HalfTruckParams with wheelbase delay ``delay`` [s]."""
    h = np.empty(N_HALF)
    h[INV_M], h[INV_I] = 1.0 / truck.body_mass, 1.0 / truck.pitch_inertia
    h[A], h[B] = truck.cg_behind_front_axle, truck.cg_ahead_of_rear_axle
    h[N], h[DELAY], h[SEAT] = truck.struts_per_axle, delay, truck.seat_lever
    return h


def wheelbase_delay(truck, road) -> float:
    """tau = L / v [s] of a road with a speed v > 0, else 0 (a rig input)."""
    v = float(getattr(road, "speed", 0.0) or 0.0)
    return truck.wheelbase / v if v > 0.0 else 0.0


@njit(cache=True, inline="always")
def _struts(pv, hp, i, z, th, zf, zr, vz, vth, vf, vr, irf, icf, irr, icr):
    """(x_f, v_f, F_hf, x_r, v_r, F_hr): each strut's extension [m], rate [m/s] and force
    [N] (one strut)."""
    xf = z + hp[i, A] * th - zf
    vxf = vz + hp[i, A] * vth - vf
    xr = z - hp[i, B] * th - zr
    vxr = vz - hp[i, B] * vth - vr
    return (xf, vxf, strut_force(pv, 2 * i, xf, vxf, irf, icf),
            xr, vxr, strut_force(pv, 2 * i + 1, xr, vxr, irr, icr))


@njit(cache=True, inline="always")
def accelerations(pv, hp, i, z, th, zf, zr, vz, vth, vf, vr, irf, icf, irr, icr,
                  qf, dqf, qr, dqr):
    """(ddz, ddtheta, ddz_f, ddz_r) of truck i [m/s^2, rad/s^2, m/s^2, m/s^2]; qf, dqf and
    qr, dqr are the roads the front and rear tires feel [m, m/s]."""
    _, _, fhf, _, _, fhr = _struts(pv, hp, i, z, th, zf, zr, vz, vth, vf, vr,
                                   irf, icf, irr, icr)
    ftf = tire_force(pv, 2 * i, zf, vf, qf, dqf)
    ftr = tire_force(pv, 2 * i + 1, zr, vr, qr, dqr)
    n = hp[i, N]
    return (n * (fhf + fhr) * hp[i, INV_M], n * (hp[i, A] * fhf - hp[i, B] * fhr) * hp[i, INV_I],
            (ftf - fhf) * pv[2 * i, IMA], (ftr - fhr) * pv[2 * i + 1, IMA])


@njit(cache=True, inline="always")
def _roads(kinds, rps, prof, hp, i, t):
    """(q_f, dq_f, q_r, dq_r) the two tires feel at time t [s]."""
    qf, dqf = tire_road_eval(kinds[2 * i], rps, 2 * i, prof, t)
    qr, dqr = tire_road_eval(kinds[2 * i + 1], rps, 2 * i + 1, prof, t - hp[i, DELAY])
    return qf, dqf, qr, dqr


@njit(cache=True)
def tire_roads(kinds, rps, prof, hp, i, times, out):
    """Write (q_f, dq_f, q_r, dq_r) the two tires of truck i feel at each of ``times`` [s]
    into out (len(times), 4) [m, m/s]: what the RK4 steps evaluate."""
    for m in range(times.shape[0]):
        out[m, 0], out[m, 1], out[m, 2], out[m, 3] = _roads(kinds, rps, prof, hp, i, times[m])


@njit(cache=True, inline="always")
def _advance_truck(pv, hp, s, t, h, nsub, area, cmd, alpha, max_da, kinds, rps, prof, i,
                   rec):
    """Advance truck i by nsub RK4 steps of h [s] from its time t[i] (see :func:`advance`).

    The classical RK4 on the eight states held in scalars; the roads are evaluated at the
    start, the middle and the end of each step (the end's reused as the next start).
    """
    hh = 0.5 * h
    h6 = h / 6.0
    z, th, zf, zr = s[i, 0], s[i, 1], s[i, 2], s[i, 3]
    vz, vth, vf, vr = s[i, 4], s[i, 5], s[i, 6], s[i, 7]
    af, ar = area[i, 0], area[i, 1]
    record = rec.shape[1] >= nsub
    qf0, dqf0, qr0, dqr0 = _roads(kinds, rps, prof, hp, i, t[i])
    for j in range(nsub):
        af = valve_step(af, cmd[i, 0], alpha, max_da)
        ar = valve_step(ar, cmd[i, 1], alpha, max_da)
        irf, icf = orifice_factors(pv, 2 * i, af)
        irr, icr = orifice_factors(pv, 2 * i + 1, ar)
        tj = t[i] + j * h
        qfm, dqfm, qrm, dqrm = _roads(kinds, rps, prof, hp, i, tj + hh)
        qf1, dqf1, qr1, dqr1 = _roads(kinds, rps, prof, hp, i, tj + h)
        a1z, a1t, a1f, a1r = accelerations(pv, hp, i, z, th, zf, zr, vz, vth, vf, vr,
                                           irf, icf, irr, icr, qf0, dqf0, qr0, dqr0)
        if record:
            rec[i, j, 0] = a1z + hp[i, SEAT] * a1t
            rec[i, j, 1] = a1t
        vz2, vth2, vf2, vr2 = vz + hh * a1z, vth + hh * a1t, vf + hh * a1f, vr + hh * a1r
        a2z, a2t, a2f, a2r = accelerations(pv, hp, i, z + hh * vz, th + hh * vth,
                                           zf + hh * vf, zr + hh * vr, vz2, vth2, vf2, vr2,
                                           irf, icf, irr, icr, qfm, dqfm, qrm, dqrm)
        vz3, vth3, vf3, vr3 = vz + hh * a2z, vth + hh * a2t, vf + hh * a2f, vr + hh * a2r
        a3z, a3t, a3f, a3r = accelerations(pv, hp, i, z + hh * vz2, th + hh * vth2,
                                           zf + hh * vf2, zr + hh * vr2, vz3, vth3, vf3, vr3,
                                           irf, icf, irr, icr, qfm, dqfm, qrm, dqrm)
        vz4, vth4, vf4, vr4 = vz + h * a3z, vth + h * a3t, vf + h * a3f, vr + h * a3r
        a4z, a4t, a4f, a4r = accelerations(pv, hp, i, z + h * vz3, th + h * vth3,
                                           zf + h * vf3, zr + h * vr3, vz4, vth4, vf4, vr4,
                                           irf, icf, irr, icr, qf1, dqf1, qr1, dqr1)
        z += h6 * (vz + 2.0 * vz2 + 2.0 * vz3 + vz4)
        th += h6 * (vth + 2.0 * vth2 + 2.0 * vth3 + vth4)
        zf += h6 * (vf + 2.0 * vf2 + 2.0 * vf3 + vf4)
        zr += h6 * (vr + 2.0 * vr2 + 2.0 * vr3 + vr4)
        vz += h6 * (a1z + 2.0 * a2z + 2.0 * a3z + a4z)
        vth += h6 * (a1t + 2.0 * a2t + 2.0 * a3t + a4t)
        vf += h6 * (a1f + 2.0 * a2f + 2.0 * a3f + a4f)
        vr += h6 * (a1r + 2.0 * a2r + 2.0 * a3r + a4r)
        qf0, dqf0, qr0, dqr0 = qf1, dqf1, qr1, dqr1
    s[i, 0], s[i, 1], s[i, 2], s[i, 3] = z, th, zf, zr
    s[i, 4], s[i, 5], s[i, 6], s[i, 7] = vz, vth, vf, vr
    area[i, 0], area[i, 1] = af, ar


@njit(cache=True)
def advance(pv, hp, s, t, h, nsub, area, cmd, alpha, max_da, kinds, rps, prof, rec):
    """Advance every truck of s (N, 8) by nsub RK4 steps of h [s] from its time t[i] [s].

    Before each RK4 step each valve's area moves towards its command
    (:func:`hps_gym.physics.valve_step`) and is held over the step. With ``rec`` of
    shape (N, >= nsub, 2) the seat point's vertical acceleration [m/s^2] and the pitch
    acceleration [rad/s^2] at the start of every RK4 step are written into it (the
    samples the comfort filter weights); a ``rec`` of shape (N, 0, 2) records nothing.
    The times t are not advanced.
    """
    for i in range(s.shape[0]):
        _advance_truck(pv, hp, s, t, h, nsub, area, cmd, alpha, max_da, kinds, rps, prof,
                       i, rec)


@njit(cache=True)
def outputs(pv, hp, i, s, t, area, kinds, rps, prof, out):
    """Write the SIGNALS of truck i (state s (N, 8), time t (N,) [s]) into out (N_SIGNALS,)."""
    z, th, zf, zr, vz, vth, vf, vr = s[i, 0], s[i, 1], s[i, 2], s[i, 3], s[i, 4], s[i, 5], \
        s[i, 6], s[i, 7]
    n = hp[i, N]
    irf, icf = orifice_factors(pv, 2 * i, area[i, 0])
    irr, icr = orifice_factors(pv, 2 * i + 1, area[i, 1])
    qf, dqf, qr, dqr = _roads(kinds, rps, prof, hp, i, t[i])
    acc = accelerations(pv, hp, i, z, th, zf, zr, vz, vth, vf, vr, irf, icf, irr, icr,
                        qf, dqf, qr, dqr)
    lever = (hp[i, A], -hp[i, B])
    ics = (icf, icr)
    axle_pos = (zf, zr)
    axle_vel = (vf, vr)
    for k in range(2):
        r = 2 * i + k
        x = z + lever[k] * th - axle_pos[k]
        v = vz + lever[k] * vth - axle_vel[k]
        ir, ic = orifice_factors(pv, r, area[i, k])
        fk = physics.elastic_force(pv, r, x)
        fc = physics.damping_force(pv, r, x, v, ir, ic)
        fs = physics.stop_force(pv, r, x, v)
        tq = t[i] - (hp[i, DELAY] if k == 1 else 0.0)
        q, dq = road_eval(kinds[r], rps, r, prof, tq)
        qe = qf if k == 0 else qr
        dqe = dqf if k == 0 else dqr
        ft = tire_force(pv, r, axle_pos[k], axle_vel[k], qe, dqe)
        o = k * N_AXLE
        out[o], out[o + 1], out[o + 2], out[o + 3], out[o + 4] = x, v, n * fk, n * fc, n * fs
        out[o + 5], out[o + 6] = n * (fk + fc + fs), n * ft
        out[o + 7] = acc[0] + lever[k] * acc[1]
        out[o + 8] = acc[2 + k]
        out[o + 9], out[o + 10], out[o + 11] = q, dq, qe
        out[o + 12], out[o + 13], out[o + 14] = axle_pos[k], axle_vel[k], area[i, k]
        out[o + 15] = 1.0 if physics.cavitating(pv, r, x, v, ics[k]) else 0.0
    o = 2 * N_AXLE
    out[o], out[o + 1], out[o + 2], out[o + 3] = z, th, vz, vth
    out[o + 4], out[o + 5], out[o + 6] = acc[0], acc[1], acc[0] + hp[i, SEAT] * acc[1]


@njit(cache=True)
def outputs_batch(pv, hp, s, t, area, kinds, rps, prof, out):
    """Write the SIGNALS of every truck into out (N, N_SIGNALS)."""
    for i in range(s.shape[0]):
        outputs(pv, hp, i, s, t, area, kinds, rps, prof, out[i])


@njit(cache=True)
def derivative(pv, hp, i, t, y, area_f, area_r, kinds, rps, prof, dy):
    """dy/dt (8,) of truck i at time t [s], state y (8,), orifice areas held [m^2]."""
    irf, icf = orifice_factors(pv, 2 * i, area_f)
    irr, icr = orifice_factors(pv, 2 * i + 1, area_r)
    qf, dqf, qr, dqr = _roads(kinds, rps, prof, hp, i, t)
    a = accelerations(pv, hp, i, y[0], y[1], y[2], y[3], y[4], y[5], y[6], y[7],
                      irf, icf, irr, icr, qf, dqf, qr, dqr)
    for c in range(4):
        dy[c] = y[4 + c]
        dy[4 + c] = a[c]


@njit(cache=True)
def _simulate(pv, hp, s0, areas, kinds, rps, prof, dt, substeps, n_out, out):
    n = hp.shape[0]
    h = dt / substeps
    s = s0.copy()
    t = np.zeros(n)
    area = np.empty((n, 2))
    rec = np.empty((n, 0, 2))
    sig = np.empty((n, N_SIGNALS))
    for k in range(n_out):
        for i in range(n):
            t[i] = k * dt
            area[i, 0], area[i, 1] = areas[i, 0, k], areas[i, 1, k]
        outputs_batch(pv, hp, s, t, area, kinds, rps, prof, sig)
        out[:, k, :] = sig
        advance(pv, hp, s, t, h, substeps, area, area.copy(), 1.0, np.inf, kinds, rps, prof,
                rec)


def pack_trucks(trucks, roads, duration: float):
    """(pv (2N, N_PARAMS), hp (N, N_HALF), kinds (2N,), rps (2N, 8), prof) of trucks on
    roads, the profiles covering ``duration`` [s]."""
    from hps_gym.roads import as_road, pack_roads

    roads = [as_road(r) for r in roads]
    pv = np.stack([c.to_vector() for tr in trucks for c in (tr.front, tr.rear)])
    hp = np.stack([pack_half(tr, wheelbase_delay(tr, r)) for tr, r in zip(trucks, roads)])
    kinds, rps, prof = pack_roads([r for r in roads for _ in range(2)], duration,
                                  [c.contact_length for tr in trucks
                                   for c in (tr.front, tr.rear)])
    return pv, hp, kinds, rps, prof


def simulate(trucks, roads, duration: float, dt: float = 1e-3, substeps: int = 1,
             orifice_area=None, state0=None) -> dict[str, np.ndarray]:
    """Simulate a batch of half-trucks over their roads with the fixed-step RK4 kernel.

    Args:
        trucks: one HalfTruckParams or a sequence (leading batch axis).
        roads: one road (see hps_gym.roads) or a sequence, same length as trucks; the
            front tire's road (the rear's is delayed by L / v).
        duration: simulated time [s]; samples at k dt for k < round(duration/dt) + 1.
        dt: output sample interval [s].
        substeps: RK4 steps per output sample.
        orifice_area: None (each strut's passive orifice), a scalar [m^2], a pair
            (front, rear), an array (N, 2) or a schedule (N, 2, n_samples).
        state0: initial states (N, 8); default static equilibrium.

    Returns:
        dict with "t" (n_samples,) and every name in SIGNALS as an (N, n_samples) array,
        squeezed to (n_samples,) when a single truck was given.
    """
    single = not isinstance(trucks, (list, tuple))
    trucks = [trucks] if single else list(trucks)
    roads = [roads] * len(trucks) if not isinstance(roads, (list, tuple)) else list(roads)
    if len(roads) != len(trucks):
        raise ValueError(f"{len(roads)} roads for {len(trucks)} trucks")
    if not (np.isfinite(dt) and dt > 0) or not (np.isfinite(duration) and duration >= 0):
        raise ValueError(f"dt={dt!r} and duration={duration!r} must be finite, dt > 0")
    if int(substeps) != substeps or substeps < 1:
        raise ValueError(f"substeps={substeps!r} must be a positive integer")
    n, n_out = len(trucks), int(round(duration / dt)) + 1
    pv, hp, kinds, rps, prof = pack_trucks(trucks, roads, duration + dt)
    areas = area_schedule(trucks, orifice_area, n_out)
    for tr, a_min in zip(trucks, areas.min(axis=2)):
        for car, a in zip((tr.front, tr.rear), a_min):
            h_max = physics.max_stable_step(car, a)
            if dt / substeps > h_max:
                raise ValueError(f"RK4 step dt/substeps={dt / substeps:.3g} s is unstable for "
                                 f"{car.name} at orifice_area={a:.3g} m^2: use substeps >= "
                                 f"{int(np.ceil(dt / h_max))}")
    s0 = np.zeros((n, N_STATE)) if state0 is None else \
        np.array(state0, float).reshape(-1, N_STATE)
    if s0.shape[0] != n or not np.all(np.isfinite(s0)):
        raise ValueError(f"state0 must be finite with shape ({n}, {N_STATE})")
    out = np.empty((n, n_out, N_SIGNALS))
    _simulate(pv, hp, s0, areas, kinds, rps, prof, float(dt), int(substeps), n_out, out)
    res = {"t": np.arange(n_out) * dt}
    for j, name in enumerate(SIGNALS):
        res[name] = out[0, :, j].copy() if single else out[:, :, j].copy()
    return res


def area_schedule(trucks, orifice_area, n_out: int) -> np.ndarray:
    """Orifice areas (N, 2, n_out) [m^2] from the forms :func:`simulate` accepts."""
    n = len(trucks)
    if orifice_area is None:
        a = np.array([[tr.front.strut.orifice_area, tr.rear.strut.orifice_area]
                      for tr in trucks])[:, :, None]
    else:
        a = np.asarray(orifice_area, dtype=float)
        if a.ndim == 0:
            a = a.reshape(1, 1, 1)
        elif a.ndim == 1:
            a = a.reshape(1, 2, 1)
        elif a.ndim == 2:
            a = a[:, :, None]
    a = np.broadcast_to(a, (n, 2, n_out)).copy()
    if not np.all(np.isfinite(a)) or np.any(a <= 0):
        raise ValueError("orifice_area must be finite and > 0 everywhere")
    return a


# the kernels inline hps_gym.physics and hps_gym.roads: recompile them when those change.
bind_caches(globals(), __name__, ("hps_gym.physics", "hps_gym.roads", "hps_gym.streaming"))
