"""The compiled, batched step shared by the single and the vector environment.

One numba call per control step does, for every car of the batch: the action to
commanded orifice area mapping, the valve lag and rate limit plus the RK4 substeps with
the streaming ISO 2631-1 Wk filter on the body acceleration of every RK4 step
(:func:`hps_gym.physics.advance_weighted`), the output signals
(:func:`hps_gym.physics.outputs`), the reward terms (:mod:`hps_gym.rewards`),
termination and truncation, and the observation. The single env is this code with
N = 1, so single and vector trajectories are bit-identical (the per-car arithmetic never
depends on N or on the thread). The arrays' layout is :mod:`hps_gym.envs.layout`; the
buffers are :class:`hps_gym.envs.core.Core`'s.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from hps_gym import physics
from hps_gym._numba_cache import bind_caches
from hps_gym.envs.layout import N_OUT, PHYSICS_BLOCK, Cfg, Out, Work
from hps_gym.params import G
from hps_gym.rewards import chatter_term, comfort_term, tire_load_term, travel_term
from hps_gym.roads import road_eval
from hps_gym.valve import action_of_area, area_of_action

__all__ = ["passive_reference", "passive_reference_parallel", "reset_cars", "step_one",
           "step_parallel", "step_serial"]

# --- compiled kernels --------------------------------------------------------------------
#
# The per-car helpers are inlined into the kernels (numba IR inlining): a call
# that passes a dozen arrays costs more than their arithmetic (argument
# marshalling and reference counting, ~0.1 us per call). ``_outputs`` is
# physics.outputs itself (the same Python function), compiled to be inlined.

_outputs = njit(inline="always")(physics.outputs.py_func)


@njit(cache=True)
def _views(buf, n):
    """The per-car arrays inside the flat buffer (all C-contiguous views)."""
    s = buf[0: 4 * n].reshape(n, 4)
    t = buf[4 * n: 5 * n]
    area = buf[5 * n: 6 * n]
    cmd = buf[6 * n: PHYSICS_BLOCK * n]
    work = buf[PHYSICS_BLOCK * n:].reshape(n, (buf.shape[0] - PHYSICS_BLOCK * n) // n)
    return s, t, area, cmd, work


@njit(cache=True, inline="always")
def _pre(cfg, cmd, work, out, i):
    """Action -> commanded area (log-linear), chatter term; before the substeps."""
    a = work[i, Work.ACT]
    if a > 1.0:
        a = 1.0
    elif a < -1.0:
        a = -1.0
    cmd[i] = area_of_action(a, cfg[Cfg.AC], cfg[Cfg.LOGR])
    u = 0.5 * (a + 1.0)
    out[Out.REWARD_CHATTER, i] = chatter_term(cfg[Cfg.WCH], u - work[i, Work.UPREV])
    work[i, Work.UPREV] = u


@njit(cache=True, inline="always")
def _clip(v, lo, hi):
    if v < lo:
        return lo
    if v > hi:
        return hi
    return v


@njit(cache=True, inline="always")
def _observe(cfg, s, t, area, work, kinds, rps, prof, out, obs, i, integrate):
    """Write the observation of car i (measured signals, estimate, options) into obs."""
    x = out[Out.DEFLECTION, i]
    v = out[Out.DEFLECTION_RATE, i]
    ab = out[Out.BODY_ACC, i]
    aa = out[Out.AXLE_ACC, i]
    if cfg[Cfg.NOISE] > 0.0:
        p = int(work[i, Work.NPTR])
        if p >= int(cfg[Cfg.NBLOCK]):
            p = 0
        b = int(cfg[Cfg.NOISEOFF]) + 4 * p
        x += work[i, b]
        v += work[i, b + 1]
        ab += work[i, b + 2]
        aa += work[i, b + 3]
        work[i, Work.NPTR] = p + 1
    if integrate:
        work[i, Work.VEST] = cfg[Cfg.LAMV] * work[i, Work.VEST] + cfg[Cfg.DT] * ab
    n_obs = int(cfg[Cfg.NOBS])
    o = i * n_obs
    lo = int(cfg[Cfg.LOW])
    hi = int(cfg[Cfg.HIGH])
    obs[o] = _clip(x, cfg[lo], cfg[hi])
    obs[o + 1] = _clip(v, cfg[lo + 1], cfg[hi + 1])
    obs[o + 2] = _clip(ab, cfg[lo + 2], cfg[hi + 2])
    obs[o + 3] = _clip(aa, cfg[lo + 3], cfg[hi + 3])
    obs[o + 4] = _clip(action_of_area(area[i], cfg[Cfg.AC], cfg[Cfg.LOGR]), -1.0, 1.0)
    obs[o + 5] = _clip(work[i, Work.VEST], cfg[lo + 5], cfg[hi + 5])
    j = 6
    if cfg[Cfg.FULL] > 0.0:
        for c in range(4):
            obs[o + j] = _clip(s[i, c], cfg[lo + j], cfg[hi + j])
            j += 1
        obs[o + j] = _clip(out[Out.ROAD_HEIGHT, i], cfg[lo + j], cfg[hi + j])
        obs[o + j + 1] = _clip(out[Out.ROAD_RATE, i], cfg[lo + j + 1], cfg[hi + j + 1])
        j += 2
    n_prev = int(cfg[Cfg.NPREV])
    if n_prev > 0:
        p0 = int(cfg[Cfg.PREV])
        for m in range(n_prev):
            q, _ = road_eval(kinds[i], rps, i, prof, t[i] + cfg[p0 + m])
            obs[o + j] = _clip(q, cfg[lo + j], cfg[hi + j])
            j += 1
    if cfg[Cfg.PGASK] > 0.0:
        p_gas = cfg[Cfg.PGAS0] + cfg[Cfg.PGASK] * out[Out.ELASTIC_FORCE, i]
        obs[o + j] = _clip(p_gas, cfg[lo + j], cfg[hi + j])


@njit(cache=True, inline="always")
def _post(pv, cfg, s, t, area, work, kinds, rps, prof, out, obs, i):
    """Signals, reward, flags and observation of car i; after the substeps."""
    k = work[i, Work.STEP] + 1.0
    work[i, Work.STEP] = k
    t[i] = k * cfg[Cfg.DT]
    _outputs(pv, i, s, t, area, kinds, rps, prof, out[:, i])
    out[Out.BODY_ACC_WEIGHTED, i] = work[i, Work.AW]
    out[Out.BODY_ACC_WEIGHTED_MS, i] = work[i, Work.AW_MS]
    x = out[Out.DEFLECTION, i]
    ft = out[Out.TIRE_FORCE, i]
    rc = comfort_term(cfg[Cfg.WC], work[i, Work.AW_MS], work[i, Work.INV_AREF])
    rt = travel_term(cfg[Cfg.WT], x, -pv[i, physics.XB], pv[i, physics.XR], cfg[Cfg.ONSET])
    rtire = tire_load_term(cfg[Cfg.WTIRE], ft, work[i, Work.INV_FREF])
    rch = out[Out.REWARD_CHATTER, i]
    term = False
    hit = cfg[Cfg.STOPHIT] * pv[i, physics.MB] * G
    if cfg[Cfg.TSTOP] > 0.0 and abs(out[Out.STOP_FORCE, i]) > hit:
        term = True
    if cfg[Cfg.TLIFT] > 0.0 and ft <= -pv[i, physics.W]:
        term = True
    rterm = -cfg[Cfg.WTERM] * (cfg[Cfg.NSTEPS] - k) if term else 0.0
    out[Out.REWARD_COMFORT, i] = rc
    out[Out.REWARD_TRAVEL, i] = rt
    out[Out.REWARD_TIRE_LOAD, i] = rtire
    out[Out.REWARD_TERMINATION, i] = rterm
    out[Out.REWARD, i] = rc + rt + rtire + rch + rterm
    out[Out.TERMINATED, i] = 1.0 if term else 0.0
    out[Out.TRUNCATED, i] = 1.0 if k >= cfg[Cfg.NSTEPS] else 0.0
    out[Out.TIME, i] = t[i]
    _observe(cfg, s, t, area, work, kinds, rps, prof, out, obs, i, True)


@njit(cache=True)
def _step_range(pv, cfg, buf, kinds, rps, prof, out, obs, lo, hi):
    """One control step of cars lo <= i < hi.

    Every caller passes ``lo`` and ``hi`` as int64 (``np.int64(0)``, not the
    literal 0): numba compiles a function once per argument type and a literal
    is a type of its own, so one compiled copy of this (the largest kernel)
    serves the single env, the vector env and the passive reference.
    """
    s, t, area, cmd, work = _views(buf, pv.shape[0])
    for i in range(lo, hi):
        _pre(cfg, cmd, work, out, i)
    physics.advance_weighted(pv[lo:hi], s[lo:hi], t[lo:hi], cfg[Cfg.H], int(cfg[Cfg.NSUB]),
                             area[lo:hi], cmd[lo:hi], cfg[Cfg.ALPHA], cfg[Cfg.MAXDA],
                             kinds[lo:hi], rps[lo:hi], prof, cfg, int(cfg[Cfg.SOS]),
                             int(cfg[Cfg.NSOS]), work[lo:hi], Work.FILT, Work.AW_MS, Work.AW,
                             int(cfg[Cfg.AWBUF]))
    for i in range(lo, hi):
        _post(pv, cfg, s, t, area, work, kinds, rps, prof, out, obs, i)


@njit(cache=True)
def step_one(pv, cfg, buf, kinds, rps, prof, out, action):
    """Step a batch of one car with normalised action ``action``; returns its observation."""
    buf[PHYSICS_BLOCK + Work.ACT] = action  # work[0, Work.ACT] of a one-car buffer
    obs = np.empty(int(cfg[Cfg.NOBS]), dtype=np.float32)
    _step_range(pv, cfg, buf, kinds, rps, prof, out, obs, np.int64(0), np.int64(1))
    return obs


@njit(cache=True)
def step_serial(pv, cfg, buf, kinds, rps, prof, out):
    """Step every car (actions in ``work[:, Work.ACT]``); returns the flat observations."""
    n = pv.shape[0]
    obs = np.empty(n * int(cfg[Cfg.NOBS]), dtype=np.float32)
    _step_range(pv, cfg, buf, kinds, rps, prof, out, obs, np.int64(0), n)
    return obs


@njit(cache=True, parallel=True)
def step_parallel(pv, cfg, buf, kinds, rps, prof, out, n_chunks):
    """:func:`step_serial` over ``n_chunks`` contiguous slices, one thread each."""
    n = pv.shape[0]
    obs = np.empty(n * int(cfg[Cfg.NOBS]), dtype=np.float32)
    for c in prange(n_chunks):
        _step_range(pv, cfg, buf, kinds, rps, prof, out, obs, c * n // n_chunks,
                    (c + 1) * n // n_chunks)
    return obs


@njit(cache=True)
def _init_car(cfg, s, t, area, cmd, work, i):
    for c in range(4):
        s[i, c] = 0.0
    t[i] = 0.0
    area[i] = cfg[Cfg.AC]
    cmd[i] = cfg[Cfg.AC]
    work[i, Work.ACT] = 0.0
    work[i, Work.UPREV] = 0.5
    work[i, Work.VEST] = 0.0
    work[i, Work.STEP] = 0.0
    work[i, Work.AW_MS] = 0.0
    work[i, Work.AW] = 0.0
    for c in range(Work.FILT, Work.FILT + 2 * int(cfg[Cfg.NSOS])):
        work[i, c] = 0.0


@njit(cache=True)
def reset_cars(pv, cfg, buf, kinds, rps, prof, out, obs, idx):
    """Put cars ``idx`` at rest at t = 0 (static equilibrium, passive opening, filter
    at zero) and write their signals into out and their observations into obs.

    The reward scales, noise block and noise pointer are set by the caller first.
    """
    s, t, area, cmd, work = _views(buf, pv.shape[0])
    for i in idx:
        _init_car(cfg, s, t, area, cmd, work, i)
        _outputs(pv, i, s, t, area, kinds, rps, prof, out[:, i])
        for c in range(Out.BODY_ACC_WEIGHTED, N_OUT):
            out[c, i] = 0.0
        _observe(cfg, s, t, area, work, kinds, rps, prof, out, obs, i, False)


@njit(cache=True)
def _reference_range(pv, cfg, buf, kinds, rps, prof, out, obs, res, lo, hi):
    s, t, area, cmd, work = _views(buf, pv.shape[0])
    for i in range(lo, hi):
        _init_car(cfg, s, t, area, cmd, work, i)
        work[i, Work.INV_AREF] = 1.0
        work[i, Work.INV_FREF] = 1.0
    for _ in range(int(cfg[Cfg.NSTEPS])):
        _step_range(pv, cfg, buf, kinds, rps, prof, out, obs, lo, hi)
        for i in range(lo, hi):
            res[i, 0] += out[Out.BODY_ACC_WEIGHTED_MS, i]
            res[i, 1] += out[Out.TIRE_FORCE, i] * out[Out.TIRE_FORCE, i]


@njit(cache=True)
def _reference_buffers(pv, cfg):
    n = pv.shape[0]
    buf = np.zeros(n * (PHYSICS_BLOCK + int(cfg[Cfg.NOISEOFF])))
    out = np.zeros((N_OUT, n))
    obs = np.empty(n * int(cfg[Cfg.NOBS]), dtype=np.float32)
    return buf, out, obs, np.zeros((n, 2))


@njit(cache=True)
def passive_reference(pv, cfg, kinds, rps, prof):
    """Mean square of a_w [m^2/s^4] and of F_t [N^2] over one passive episode, per car.

    Runs :func:`_step_range` with action 0 from rest for the episode length, so the
    numbers are exactly those an env sees when it always plays action 0.
    ``cfg`` must have noise off (``cfg[Cfg.NOISE] = 0``).
    """
    buf, out, obs, res = _reference_buffers(pv, cfg)
    _reference_range(pv, cfg, buf, kinds, rps, prof, out, obs, res, np.int64(0), pv.shape[0])
    return res / cfg[Cfg.NSTEPS]


@njit(cache=True, parallel=True)
def passive_reference_parallel(pv, cfg, kinds, rps, prof, n_chunks):
    """:func:`passive_reference` over ``n_chunks`` threads (identical numbers)."""
    n = pv.shape[0]
    buf, out, obs, res = _reference_buffers(pv, cfg)
    for c in prange(n_chunks):
        _reference_range(pv, cfg, buf, kinds, rps, prof, out, obs, res, c * n // n_chunks,
                         (c + 1) * n // n_chunks)
    return res / cfg[Cfg.NSTEPS]


# --- cache freshness -------------------------------------------------------------------
#
# numba's on-disk cache (cache=True) is invalidated only when the file that
# defines a function changes, not when a function it calls (physics, roads,
# rewards, streaming, params constants) changes: the kernels above would keep
# stale physics. Each kernel's cache stamp is therefore extended with a hash of
# those sources, so that editing any of them recompiles the kernels.


bind_caches(globals(), __name__, ("hps_gym.physics", "hps_gym.roads", "hps_gym.params",
                                  "hps_gym.envs.layout",
                                  "hps_gym.rewards", "hps_gym.streaming", "hps_gym.valve"))


