"""The compiled control step of a batch of half-trucks (single and vector env).

One call does, for every truck: the two actions to commanded orifice areas
(:func:`hps_gym.valve.area_of_action`), the RK4 substeps with both valves' lag and
rate limit (:func:`hps_gym.half_truck.physics.advance`), the ISO 2631-1 Wk weighting of
the seat point's vertical acceleration at every RK4 step
(:func:`hps_gym.streaming.sos_block_flat`), the signals, and the quarter car's reward
terms (:mod:`hps_gym.rewards`): comfort at the seat, and travel, tire load and chatter
per axle (their mean over the two axles is the term; each axle's is returned too).

Per-truck arrays (leading axis N): ``s`` (N, 8), ``t`` (N,), ``area``, ``cmd``,
``act``, ``uprev`` (N, 2), ``filt`` (N, 2 n_sos) the Wk state, ``rec`` (N, nsub, 2)
scratch, ``scale`` (N, 3) = (1 / a_ref, 1 / F_ref front, 1 / F_ref rear), ``step``
(N,); results: ``sig`` (N, N_SIGNALS) and ``res`` (N, len(RESULTS)).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from hps_gym import physics
from hps_gym._numba_cache import bind_caches
from hps_gym.half_truck import physics as hphys
from hps_gym.params import G
from hps_gym.rewards import REWARD_TERMS, chatter_term, comfort_term, tire_load_term, travel_term
from hps_gym.streaming import sos_block_flat
from hps_gym.valve import area_of_action

CFG = ("DT", "H", "NSUB", "ALPHA", "MAXDA", "AC", "LOGR", "WC", "WT", "WTIRE", "WCH",
       "WTERM", "ONSET", "TSTOP", "TLIFT", "STOPHIT", "NSTEPS")
"""Slots of the kernel's constants ``cfg`` (see :meth:`HalfTruckConfig.kernel_cfg`)."""
(DT, H, NSUB, ALPHA, MAXDA, AC, LOGR, WC, WT, WTIRE, WCH, WTERM, ONSET, TSTOP, TLIFT,
 STOPHIT, NSTEPS) = range(len(CFG))

RESULTS = tuple(f"reward_{t}" for t in REWARD_TERMS) + (
    "reward", "terminated", "truncated", "seat_acc_weighted", "seat_acc_weighted_ms",
    "pitch_acc_ms", "reward_travel_front", "reward_travel_rear", "reward_tire_load_front",
    "reward_tire_load_rear", "reward_chatter_front", "reward_chatter_rear")
"""Columns of ``res``: the reward terms (:data:`hps_gym.rewards.REWARD_TERMS`), the
reward, the flags, the Wk-weighted seat acceleration (last RK4 sample [m/s^2] and mean
square over the step [m^2/s^4]), the mean square pitch acceleration over the step
[rad^2/s^4], and each axle's share of the per-axle terms."""
(R_COMFORT, R_TRAVEL, R_TIRE, R_CHATTER, R_TERM, R_REWARD, R_TERMINATED, R_TRUNCATED, R_AW,
 R_AWMS, R_PITCHMS, R_TRAVEL_F, R_TRAVEL_R, R_TIRE_F, R_TIRE_R, R_CHATTER_F,
 R_CHATTER_R) = range(len(RESULTS))
assert RESULTS[R_TERM] == "reward_termination" and RESULTS[R_CHATTER] == "reward_chatter"

_SIG = {name: k for k, name in enumerate(hphys.SIGNALS)}
S_DEFL = (_SIG["deflection_front"], _SIG["deflection_rear"])
S_STOP = (_SIG["stop_force_front"], _SIG["stop_force_rear"])
S_TIRE = (_SIG["tire_force_front"], _SIG["tire_force_rear"])


@njit(cache=True)
def step_batch(pv, hp, cfg, sos, s, t, area, cmd, act, uprev, filt, rec, scale, step,
               kinds, rps, prof, sig, res):
    """One control step of every truck (actions in ``act``, normalised); see the module."""
    n = s.shape[0]
    nsub = int(cfg[NSUB])
    n_sos = sos.shape[0] // 6
    _actions(cfg, act, cmd, uprev, res)
    hphys.advance(pv, hp, s, t, cfg[H], nsub, area, cmd, cfg[ALPHA], cfg[MAXDA], kinds, rps,
                  prof, rec)
    buf = np.empty(nsub)
    for i in range(n):
        step[i] += 1.0
        t[i] = step[i] * cfg[DT]
        pitch2 = 0.0
        for j in range(nsub):
            buf[j] = rec[i, j, 0]
            pitch2 += rec[i, j, 1] * rec[i, j, 1]
        sos_block_flat(sos, 0, n_sos, filt[i], 0, buf, 0, nsub)
        aw2 = 0.0
        for j in range(nsub):
            aw2 += buf[j] * buf[j]
        res[i, R_AW] = buf[nsub - 1]
        res[i, R_AWMS] = aw2 / nsub
        res[i, R_PITCHMS] = pitch2 / nsub
    hphys.outputs_batch(pv, hp, s, t, area, kinds, rps, prof, sig)
    for i in range(n):
        _reward(pv, hp, cfg, i, scale, step, sig, res)


@njit(cache=True, inline="always")
def _actions(cfg, act, cmd, uprev, res):
    """Actions -> commanded areas (clipped to [-1, 1]) and each valve's chatter term."""
    for i in range(act.shape[0]):
        for k in range(2):
            a = act[i, k]
            if a > 1.0:
                a = 1.0
            elif a < -1.0:
                a = -1.0
            cmd[i, k] = area_of_action(a, cfg[AC], cfg[LOGR])
            u = 0.5 * (a + 1.0)
            res[i, R_CHATTER_F + k] = chatter_term(cfg[WCH], u - uprev[i, k])
            uprev[i, k] = u


@njit(cache=True, inline="always")
def _reward(pv, hp, cfg, i, scale, step, sig, res):
    rc = comfort_term(cfg[WC], res[i, R_AWMS], scale[i, 0])
    term = False
    for k in range(2):
        r = 2 * i + k
        res[i, R_TRAVEL_F + k] = travel_term(cfg[WT], sig[i, S_DEFL[k]], -pv[r, physics.XB],
                                             pv[r, physics.XR], cfg[ONSET])
        res[i, R_TIRE_F + k] = tire_load_term(cfg[WTIRE], sig[i, S_TIRE[k]], scale[i, 1 + k])
        n = hp[i, hphys.N]
        if cfg[TSTOP] > 0.0 and abs(sig[i, S_STOP[k]]) > cfg[STOPHIT] * n * pv[r, physics.MB] * G:
            term = True
        if cfg[TLIFT] > 0.0 and sig[i, S_TIRE[k]] <= -n * pv[r, physics.W]:
            term = True
    rt = 0.5 * (res[i, R_TRAVEL_F] + res[i, R_TRAVEL_R])
    rtire = 0.5 * (res[i, R_TIRE_F] + res[i, R_TIRE_R])
    rch = 0.5 * (res[i, R_CHATTER_F] + res[i, R_CHATTER_R])
    rterm = -cfg[WTERM] * (cfg[NSTEPS] - step[i]) if term else 0.0
    res[i, R_COMFORT], res[i, R_TRAVEL], res[i, R_TIRE] = rc, rt, rtire
    res[i, R_CHATTER], res[i, R_TERM] = rch, rterm
    res[i, R_REWARD] = rc + rt + rtire + rch + rterm
    res[i, R_TERMINATED] = 1.0 if term else 0.0
    res[i, R_TRUNCATED] = 1.0 if step[i] >= cfg[NSTEPS] else 0.0


@njit(cache=True)
def passive_reference(pv, hp, cfg, sos, kinds, rps, prof):
    """(mean a_w^2 at the seat [m^2/s^4], mean F_t^2 front, rear [N^2]) of the passive
    struts (action 0) over one episode from rest, per truck: what an env that always
    plays 0 sees, from the same step."""
    n = hp.shape[0]
    nsub = int(cfg[NSUB])
    s = np.zeros((n, hphys.N_STATE))
    t = np.zeros(n)
    area = np.full((n, 2), cfg[AC])
    cmd = area.copy()
    act = np.zeros((n, 2))
    uprev = np.full((n, 2), 0.5)
    filt = np.zeros((n, sos.shape[0] // 3))
    rec = np.empty((n, nsub, 2))
    scale = np.ones((n, 3))
    step = np.zeros(n)
    sig = np.empty((n, hphys.N_SIGNALS))
    res = np.empty((n, len(RESULTS)))
    out = np.zeros((n, 3))
    n_steps = int(cfg[NSTEPS])
    for _ in range(n_steps):
        step_batch(pv, hp, cfg, sos, s, t, area, cmd, act, uprev, filt, rec, scale, step,
                   kinds, rps, prof, sig, res)
        for i in range(n):
            out[i, 0] += res[i, R_AWMS]
            for k in range(2):
                out[i, 1 + k] += sig[i, S_TIRE[k]] * sig[i, S_TIRE[k]]
    return out / n_steps


bind_caches(globals(), __name__, ("hps_gym.physics", "hps_gym.roads", "hps_gym.params",
                                  "hps_gym.rewards", "hps_gym.streaming", "hps_gym.valve",
                                  "hps_gym.half_truck.physics"))
