"""Force laws (Eqs. 1-13, errata resolved) and the fixed-step RK4 integrator.

This is the only implementation of the quarter-car dynamics in hps-gym: the
single env, the vector env, the controllers, the scipy reference and the
scripts all call these compiled functions. Nothing here imports gymnasium.

State of one car, ``s = (z_b, z_a, dz_b, dz_a)`` [m, m, m/s, m/s], all
measured from static equilibrium on a flat road (gravity is balanced by the
static gas pressure and the static tire load, so it does not appear).

Equations (x = z_b - z_a, v = dx/dt, compression x < 0, ERRATA header):

* gas spring (Eq. 4):   F_k = p_0 A_b ((V_0 / max(V_0 + A_b x, V_min))^n - 1)
* damper (Eq. 8 with ERRATA 1-3): the check valve adds A_2 in compression,
  F_c = -sat(K_d v|v| / (A_1 + A_2 [v < 0])^2, F_r) - c_f v,
  K_d = rho (A_a - A_b)^3 / (2 C_d^2), c_f = mu pi d_c L / h (Eq. 6), and a relief
  valve caps the orifice force at F_r; F_c v <= 0 for every A_1 > 0.
* cavitation (field plant): in compression the rebound chamber C is at
  p_C = p_B - dp and cannot fall below p_min, so the orifice force there is also
  capped at F_cav = (p_gas(x) - p_min) (A_a - A_b), p_gas(x) = p_0 (V_0 / V_A)^n
  (chamber B is at the gas pressure). p_min = -inf (the paper plant) never binds.
* stops: bump stop below x = -bump_travel, rebound stop above +rebound_travel,
  a Hunt-Crossley contact k pen + c pen pen_rate that never pulls.
* tire (Eq. 13 with ERRATA 4): F_t = max(k_t (q_e - z_a) + c_t (dq_e - dz_a), -W),
  W = (m_a + m_b) g, so the total tire load W + F_t never goes below zero; q_e is
  the road averaged over the contact length (:func:`hps_gym.roads.tire_road_eval`),
  the road itself for the paper's point contact.
* body and axle (Eqs. 11-12): m_b ddz_b = F_h,  m_a ddz_a = F_t - F_h,
  F_h = F_k + F_c + F_stop.

The orifice area A_1 is an argument of every call (the semi-active valve).
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from hps_gym._numba_cache import bind_caches
from hps_gym.roads import (
    SINE,
    road_eval,
    sine_phase,
    sine_rotate,
    sine_rotation,
    sine_tire_from_phase,
    tire_road_eval,
)
from hps_gym.streaming import sos_block_flat

# Indices of the packed parameter vector (see pack_params).
(MB, MA, KT, CT, W, PS, VS, AB, NPOLY, VMIN, KD, A2, CF, XB, XR, KS, CS, IMB, IMA, LVS, LVMIN,
 FR, AANN, PMIN) = range(24)
N_PARAMS = 24

# Indices of the output signals written by `outputs` (order is the public API
# of `simulate`; names in SIGNALS).
SIGNALS = (
    "deflection", "deflection_rate", "elastic_force", "damping_force", "stop_force",
    "suspension_force", "tire_force", "body_acc", "axle_acc", "road_height", "road_rate",
    "body_pos", "axle_pos", "body_vel", "axle_vel", "orifice_area", "tire_road_height",
    "cavitating",
)
N_SIGNALS = len(SIGNALS)


def pack_params(car) -> np.ndarray:
    """Flatten a QuarterCarParams into the float64 vector (N_PARAMS,) the kernel reads."""
    s = car.strut
    p = np.empty(N_PARAMS)
    p[MB], p[MA] = car.sprung_mass, car.unsprung_mass
    p[KT], p[CT] = car.tire_stiffness, car.tire_damping
    p[W] = np.inf if car.tire_can_pull else car.static_tire_load
    p[PS], p[VS], p[AB] = s.p_static, s.v_static, s.rod_area
    p[NPOLY], p[VMIN] = s.polytropic_index, s.min_gas_fraction * s.v_static
    p[KD], p[A2], p[CF] = s.damping_constant, s.check_valve_area, s.friction_coeff
    p[XB], p[XR] = -s.bump_travel, s.rebound_travel
    p[KS], p[CS] = s.stop_stiffness, s.stop_damping
    p[IMB], p[IMA] = 1.0 / car.sprung_mass, 1.0 / car.unsprung_mass
    p[LVS], p[LVMIN] = np.log(p[VS]), np.log(p[VMIN])
    p[FR] = s.relief_force
    p[AANN], p[PMIN] = s.annulus_area, s.min_chamber_pressure
    return p


def max_stable_step(car, min_area: float) -> float:
    """Largest RK4 step [s] that stays stable with the orifice at min_area [m^2].

    Near-closed, the orifice is a very stiff damper: its tangent coefficient
    dF/dv = 2 K_d |v| / A^2 grows with v until the relief valve caps the
    force, so it never exceeds 2 sqrt(F_r K_d) / A. Acting on the reduced
    mass mu = m_a m_b / (m_a + m_b), explicit RK4 needs h c / mu below its
    real-axis limit 2.78; this returns the step at 2.5 (a 10 % margin).
    """
    s = car.strut
    mu = car.sprung_mass * car.unsprung_mass / (car.sprung_mass + car.unsprung_mass)
    c_max = 2.0 * np.sqrt(s.relief_force * s.damping_constant) / min_area
    return 2.5 * mu / c_max


@njit(cache=True, inline="always")
def gas_ratio(P, i, x):
    """(V_0 / V_A)^n [-] at extension x [m] (Eq. 3): the gas pressure over p_0.

    Evaluated as exp(n (ln V_0 - ln V_A)): no division, and the volume is floored
    at V_min (a numerical guard the stops never reach).
    """
    vol = P[i, VS] + P[i, AB] * x
    lv = np.log(vol) if vol > P[i, VMIN] else P[i, LVMIN]
    return np.exp(P[i, NPOLY] * (P[i, LVS] - lv))


@njit(cache=True, inline="always")
def elastic_force(P, i, x):
    """Gas-spring force F_k [N] on the body at extension x [m] (Eq. 4)."""
    return P[i, PS] * P[i, AB] * (gas_ratio(P, i, x) - 1.0)


@njit(cache=True, inline="always")
def cavitation_force(P, i, x):
    """Largest compression orifice force [N] the rebound chamber allows at x [m]:
    (p_gas(x) - p_min) (A_a - A_b); inf when p_min = -inf (no limit)."""
    if P[i, PMIN] == -np.inf:
        return np.inf
    return (P[i, PS] * gas_ratio(P, i, x) - P[i, PMIN]) * P[i, AANN]


@njit(cache=True, inline="always")
def orifice_factors(P, i, area):
    """(1 / A_1^2, 1 / (A_1 + A_2)^2) [1/m^4]: rebound and compression flow areas."""
    return 1.0 / (area * area), 1.0 / ((area + P[i, A2]) * (area + P[i, A2]))


@njit(cache=True, inline="always")
def damping_force(P, i, x, v, inv_reb, inv_comp):
    """Orifice + check valve + seal friction force F_c [N] at extension x [m] and rate
    v [m/s] (Eq. 8 fixed).

    inv_reb, inv_comp are the :func:`orifice_factors` of the current orifice;
    the orifice part is capped at the relief force F_r, and in compression also at
    the cavitation limit :func:`cavitation_force`.
    """
    return _damping(P, i, v, inv_reb, inv_comp, gas_ratio(P, i, x))


@njit(cache=True, inline="always")
def _damping(P, i, v, inv_reb, inv_comp, ratio):
    """:func:`damping_force` with the gas ratio (V_0 / V_A)^n at x already computed."""
    inv = inv_comp if v < 0.0 else inv_reb
    f = P[i, KD] * v * abs(v) * inv
    if f > P[i, FR]:
        f = P[i, FR]
    elif f < -P[i, FR]:
        f = -P[i, FR]
    if f < 0.0 and P[i, PMIN] != -np.inf:
        cav = (P[i, PS] * ratio - P[i, PMIN]) * P[i, AANN]
        if f < -cav:
            f = -cav
    return -f - P[i, CF] * v


@njit(cache=True, inline="always")
def cavitating(P, i, x, v, inv_comp):
    """True when the cavitation limit sets the damping force (compression, the
    orifice's demand above both the limit and no relief cap below it)."""
    if v >= 0.0 or P[i, PMIN] == -np.inf:
        return False
    cav = cavitation_force(P, i, x)
    return cav < P[i, FR] and P[i, KD] * v * v * inv_comp > cav


@njit(cache=True, inline="always")
def stop_force(P, i, x, v):
    """Bump/rebound stop force [N] on the body; zero inside the travel, never pulls."""
    if x < P[i, XB]:
        pen = P[i, XB] - x
        f = P[i, KS] * pen - P[i, CS] * pen * v
        return f if f > 0.0 else 0.0
    if x > P[i, XR]:
        pen = x - P[i, XR]
        f = P[i, KS] * pen + P[i, CS] * pen * v
        return -f if f > 0.0 else 0.0
    return 0.0


@njit(cache=True, inline="always")
def tire_force(P, i, za, va, q, dq):
    """Dynamic tire force [N] on the axle (Eq. 13, physical sign, lift-off at -W)."""
    f = P[i, KT] * (q - za) + P[i, CT] * (dq - va)
    return f if f > -P[i, W] else -P[i, W]


@njit(cache=True, inline="always")
def strut_force(P, i, x, v, inv_reb, inv_comp):
    """Suspension force F_h = F_k + F_c + F_stop [N] of strut i on the body at extension
    x [m] and rate v [m/s] (Eqs. 4, 8, the stops); inv_reb, inv_comp are the
    :func:`orifice_factors` of the current orifice. The quarter car and the half-truck
    (:mod:`hps_gym.half_truck.physics`) both call it."""
    r = gas_ratio(P, i, x)
    return P[i, PS] * P[i, AB] * (r - 1.0) + _damping(P, i, v, inv_reb, inv_comp, r) \
        + stop_force(P, i, x, v)


@njit(cache=True, inline="always")
def accelerations(P, i, zb, za, vb, va, inv_reb, inv_comp, q, dq):
    """Body and axle accelerations [m/s^2] (Eqs. 11-12) of car i; q, dq [m, m/s] are
    the road the tire feels (:func:`hps_gym.roads.tire_road_eval`)."""
    fh = strut_force(P, i, zb - za, vb - va, inv_reb, inv_comp)
    ft = tire_force(P, i, za, va, q, dq)
    return fh * P[i, IMB], (ft - fh) * P[i, IMA]


@njit(cache=True, inline="always")
def valve_step(area, cmd, alpha, max_da):
    """The valve's area [m^2] after one RK4 step: a first-order lag towards ``cmd``
    discretised exactly (``alpha`` = 1 - exp(-h / tau), 1 = no lag), the change
    rate-limited to ``max_da`` [m^2 per step]."""
    d = alpha * (cmd - area)
    if d > max_da:
        d = max_da
    elif d < -max_da:
        d = -max_da
    return area + d


@njit(cache=True, inline="always")
def _advance_car(pv, s, t, h, nsub, area, cmd, alpha, max_da, kinds, rps, prof, i,
                 coef, c0, n_sos, zi, z0, b0):
    """Advance car i by nsub RK4 steps (see :func:`_advance`) and weight its body
    acceleration at every RK4 step with ``n_sos`` second-order sections.

    The weighted signal samples the body acceleration at the start of each RK4
    step (time t + j h, with the orifice area held over that step): the samples
    :func:`simulate` returns at the same times. ``coef`` holds the sections from
    index ``c0`` and ``zi`` their state from index ``z0``
    (:func:`hps_gym.streaming.sos_step_flat`); the nsub samples are collected in
    ``zi[b0:b0 + nsub]`` and filtered as one block
    (:func:`hps_gym.streaming.sos_block_flat`). ``n_sos = 0`` filters nothing.

    Returns:
        (sum of the squared weighted samples [m^2/s^4], the last weighted sample [m/s^2]).
    """
    hh = 0.5 * h
    h6 = h / 6.0
    aw2 = 0.0
    aw = 0.0
    zb, za, vb, va = s[i, 0], s[i, 1], s[i, 2], s[i, 3]
    a = area[i]
    kind = kinds[i]
    sine = kind == SINE
    sn, cs, cr, sr = 0.0, 1.0, 1.0, 0.0
    if sine:
        sn, cs = sine_phase(rps, i, t[i])
        cr, sr = sine_rotation(rps, i, hh)
        q0, dq0 = sine_tire_from_phase(rps, i, sn, cs)
    else:
        q0, dq0 = tire_road_eval(kind, rps, i, prof, t[i])
    for j in range(nsub):
        a = valve_step(a, cmd[i], alpha, max_da)
        ir, ic = orifice_factors(pv, i, a)
        if sine:
            sn, cs = sine_rotate(sn, cs, cr, sr)
            qm, dqm = sine_tire_from_phase(rps, i, sn, cs)
            sn, cs = sine_rotate(sn, cs, cr, sr)
            q1, dq1 = sine_tire_from_phase(rps, i, sn, cs)
        else:
            tj = t[i] + j * h
            qm, dqm = tire_road_eval(kind, rps, i, prof, tj + hh)
            q1, dq1 = tire_road_eval(kind, rps, i, prof, tj + h)
        ab1, aa1 = accelerations(pv, i, zb, za, vb, va, ir, ic, q0, dq0)
        if n_sos > 0:
            zi[b0 + j] = ab1
        vb2 = vb + hh * ab1
        va2 = va + hh * aa1
        ab2, aa2 = accelerations(pv, i, zb + hh * vb, za + hh * va, vb2, va2, ir, ic, qm, dqm)
        vb3 = vb + hh * ab2
        va3 = va + hh * aa2
        ab3, aa3 = accelerations(pv, i, zb + hh * vb2, za + hh * va2, vb3, va3, ir, ic,
                                 qm, dqm)
        vb4 = vb + h * ab3
        va4 = va + h * aa3
        ab4, aa4 = accelerations(pv, i, zb + h * vb3, za + h * va3, vb4, va4, ir, ic, q1, dq1)
        zb += h6 * (vb + 2.0 * vb2 + 2.0 * vb3 + vb4)
        za += h6 * (va + 2.0 * va2 + 2.0 * va3 + va4)
        vb += h6 * (ab1 + 2.0 * ab2 + 2.0 * ab3 + ab4)
        va += h6 * (aa1 + 2.0 * aa2 + 2.0 * aa3 + aa4)
        q0, dq0 = q1, dq1
    s[i, 0], s[i, 1], s[i, 2], s[i, 3] = zb, za, vb, va
    area[i] = a
    if n_sos > 0:
        sos_block_flat(coef, c0, n_sos, zi, z0, zi, b0, nsub)
        for j in range(nsub):
            aw = zi[b0 + j]
            aw2 += aw * aw
    return aw2, aw


def _advance(pv, s, t, h, nsub, area, cmd, alpha, max_da, kinds, rps, prof):
    """Advance every car of s (N, 4) by nsub RK4 steps of h [s] from its time t[i] [s].

    Per car the arithmetic is the same whatever N is, so one car stepped alone
    and the same car inside a batch give bit-identical results.

    The valve: before each RK4 step, area[i] [m^2] moves towards cmd[i] as a
    first-order lag discretised exactly (alpha = 1 - exp(-h / tau); 1 = no
    lag), rate-limited to |change| <= max_da [m^2 per step], and is then
    held over the RK4 step.

    A sine road's phase is advanced from one half step to the next by a
    rotation (two multiply-adds) instead of a sin and a cos at every half
    step; it restarts from the exact phase at each call, and its rounding
    grows about linearly with nsub (about 1e-15 at nsub = 10, 1e-13 at 1000,
    5e-13 at 10000: always far below the integration error).
    """
    for i in range(s.shape[0]):
        row = pv[i]  # no filter (n_sos = 0): any float64 row stands in for its arrays
        _advance_car(pv, s, t, h, nsub, area, cmd, alpha, max_da, kinds, rps, prof, i,
                     row, 0, 0, row, 0, 0)


advance = njit(cache=True)(_advance)
"""Serial compiled :func:`_advance` (the single env, small batches, simulate)."""


@njit(cache=True, parallel=True)
def advance_parallel(pv, s, t, h, nsub, area, cmd, alpha, max_da, kinds, rps, prof,
                     n_chunks):
    """:func:`_advance` over n_chunks contiguous slices of the batch, one thread each."""
    n = s.shape[0]
    for c in prange(n_chunks):
        a = c * n // n_chunks
        b = (c + 1) * n // n_chunks
        advance(pv[a:b], s[a:b], t[a:b], h, nsub, area[a:b], cmd[a:b], alpha, max_da,
                kinds[a:b], rps[a:b], prof)


@njit(cache=True)
def advance_weighted(pv, s, t, h, nsub, area, cmd, alpha, max_da, kinds, rps, prof,
                     coef, c0, n_sos, work, z0, col_ms, col_last, col_buf):
    """:func:`advance`, with the body acceleration of every RK4 step weighted on the way.

    Car i's filter state is ``work[i, z0:z0 + 2 n_sos]`` (the sections are ``coef``
    from ``c0``, :func:`hps_gym.streaming.sos_step_flat`) and ``work[i, col_buf:col_buf
    + nsub]`` its scratch for the step's samples; the mean square of its
    ``nsub`` weighted samples goes to ``work[i, col_ms]`` [m^2/s^4] and the last
    sample to ``work[i, col_last]`` [m/s^2]. With the ISO 2631-1 Wk sections at the
    RK4 rate 1 / h this is the comfort signal of the reward, sampled at the
    integration step (the env's kernel, :mod:`hps_gym.envs.core`).
    """
    for i in range(s.shape[0]):
        aw2, aw = _advance_car(pv, s, t, h, nsub, area, cmd, alpha, max_da, kinds, rps, prof,
                               i, coef, c0, n_sos, work[i], z0, col_buf)
        work[i, col_ms] = aw2 / nsub
        work[i, col_last] = aw


@njit(cache=True)
def outputs(P, i, s, t, area, kinds, rps, prof, out):
    """Write the SIGNALS of car i (state s (N, 4), time t (N,) [s]) into out (N_SIGNALS,)."""
    zb, za, vb, va = s[i, 0], s[i, 1], s[i, 2], s[i, 3]
    q, dq = road_eval(kinds[i], rps, i, prof, t[i])
    qe, dqe = tire_road_eval(kinds[i], rps, i, prof, t[i])
    x = zb - za
    v = vb - va
    fk = elastic_force(P, i, x)
    ir, ic = orifice_factors(P, i, area[i])
    fc = damping_force(P, i, x, v, ir, ic)
    fs = stop_force(P, i, x, v)
    fh = fk + fc + fs
    ft = tire_force(P, i, za, va, qe, dqe)
    out[0], out[1], out[2], out[3], out[4] = x, v, fk, fc, fs
    out[5], out[6], out[7], out[8] = fh, ft, fh * P[i, IMB], (ft - fh) * P[i, IMA]
    out[9], out[10], out[11], out[12], out[13], out[14] = q, dq, zb, za, vb, va
    out[15] = area[i]
    out[16] = qe
    out[17] = 1.0 if cavitating(P, i, x, v, ic) else 0.0


@njit(cache=True)
def damping_force_many(P, x, v, area, out):
    """:func:`damping_force` of car 0 of P at each (x[k], v[k], area[k]) into out[k] [N]."""
    for k in range(x.shape[0]):
        ir, ic = orifice_factors(P, 0, area[k])
        out[k] = damping_force(P, 0, x[k], v[k], ir, ic)


@njit(cache=True)
def outputs_batch(pv, s, t, area, kinds, rps, prof, out):
    """Write the SIGNALS of every car into out (N, N_SIGNALS)."""
    for i in range(s.shape[0]):
        outputs(pv, i, s, t, area, kinds, rps, prof, out[i])


@njit(cache=True)
def _simulate(pv, s0, areas, kinds, rps, prof, dt, substeps, n_out, out):
    n = pv.shape[0]
    h = dt / substeps
    s = s0.copy()
    t = np.zeros(n)
    area = np.empty(n)
    sig = np.empty((n, N_SIGNALS))
    for k in range(n_out):
        for i in range(n):
            t[i] = k * dt
            area[i] = areas[i, k]
        outputs_batch(pv, s, t, area, kinds, rps, prof, sig)
        out[:, k, :] = sig
        advance(pv, s, t, h, substeps, area, area.copy(), 1.0, np.inf, kinds, rps, prof)


def simulate(cars, roads, duration: float, dt: float = 1e-3, substeps: int = 1,
             orifice_area=None, state0=None) -> dict[str, np.ndarray]:
    """Simulate a batch of cars over their roads with the fixed-step RK4 kernel.

    Args:
        cars: one QuarterCarParams or a sequence of them (leading batch axis).
        roads: one road (see hps_gym.roads) or a sequence, same length as cars.
        duration: simulated time [s]; samples at k dt for k < round(duration/dt) + 1.
        dt: output sample interval [s].
        substeps: RK4 steps per output sample (step h = dt / substeps).
        orifice_area: None (each strut's passive orifice), a scalar [m^2], an
            array (N,) or a schedule (N, n_samples), held over each sample.
        state0: initial states (N, 4) [m, m, m/s, m/s]; default static equilibrium.

    Returns:
        dict with "t" (n_samples,) and every name in SIGNALS as an (N, n_samples)
        array, squeezed to (n_samples,) when a single car was given.
    """
    from hps_gym.roads import as_road, pack_roads

    single = not isinstance(cars, (list, tuple))
    cars = [cars] if single else list(cars)
    roads = [roads] * len(cars) if not isinstance(roads, (list, tuple)) else list(roads)
    if len(roads) != len(cars):
        raise ValueError(f"{len(roads)} roads for {len(cars)} cars")
    roads = [as_road(r) for r in roads]
    if not (np.isfinite(dt) and dt > 0) or not (np.isfinite(duration) and duration >= 0):
        raise ValueError(f"dt={dt!r} and duration={duration!r} must be finite, dt > 0")
    if int(substeps) != substeps or substeps < 1:
        raise ValueError(f"substeps={substeps!r} must be a positive integer")
    n_out = int(round(duration / dt)) + 1
    pv = np.stack([c.to_vector() for c in cars])
    kinds, rps, prof = pack_roads(roads, duration + dt, [c.contact_length for c in cars])
    areas = _area_schedule(cars, orifice_area, n_out)
    for car, a_min in zip(cars, areas.min(axis=1)):
        h_max = max_stable_step(car, a_min)
        if dt / substeps > h_max:
            raise ValueError(f"RK4 step dt/substeps={dt / substeps:.3g} s is unstable for "
                             f"{car.name} at orifice_area={a_min:.3g} m^2: use substeps >= "
                             f"{int(np.ceil(dt / h_max))} (see physics.max_stable_step)")
    s0 = np.zeros((len(cars), 4)) if state0 is None else np.array(state0, float).reshape(-1, 4)
    if s0.shape[0] != len(cars) or not np.all(np.isfinite(s0)):
        raise ValueError(f"state0 must be finite with shape ({len(cars)}, 4)")
    out = np.empty((len(cars), n_out, N_SIGNALS))
    _simulate(pv, s0, areas, kinds, rps, prof, float(dt), int(substeps), n_out, out)
    res = {"t": np.arange(n_out) * dt}
    for j, name in enumerate(SIGNALS):
        res[name] = out[0, :, j].copy() if single else out[:, :, j].copy()
    return res


def _area_schedule(cars, orifice_area, n_out: int) -> np.ndarray:
    n = len(cars)
    if orifice_area is None:
        a = np.array([c.strut.orifice_area for c in cars])[:, None]
    else:
        a = np.asarray(orifice_area, dtype=float)
        a = a.reshape(-1, 1) if a.ndim < 2 else a
    a = np.broadcast_to(a, (n, n_out)).copy()
    if not np.all(np.isfinite(a)) or np.any(a <= 0):
        raise ValueError("orifice_area must be finite and > 0 everywhere")
    return a


# physics kernels inline hps_gym.roads and hps_gym.streaming: recompile them when those change.
bind_caches(globals(), __name__, ("hps_gym.roads", "hps_gym.streaming"))
