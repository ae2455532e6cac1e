"""The compiled, batched step shared by the single and the vector environment.

One numba call per control step does, for every car of the batch: the action
to commanded orifice area mapping, the valve lag and rate limit plus the RK4
substeps with the streaming ISO 2631-1 Wk filter on the body acceleration of every
RK4 step (:func:`hps_gym.physics.advance_weighted`, so the comfort term is measured at
the integration rate), the output signals (:func:`hps_gym.physics.outputs`), the reward terms
(:mod:`hps_gym.rewards`), termination and truncation, and the observation.
The single env is this code with N = 1, so single and vector trajectories are
bit-identical (the per-car arithmetic never depends on N or on the thread).

Memory layout (all preallocated by :class:`Core`, nothing allocated per step
except the returned observation):

* ``pv`` (N, physics.N_PARAMS): the car parameters (``physics.pack_params``);
* ``cfg`` (K,): env constants, named by :class:`Cfg`, with the Wk sections, preview
  times and observation bounds at the offsets stored in its head;
* ``buf``: one flat float64 buffer with the per-car dynamic state, seen as the
  C-contiguous views ``state`` (N, 4) [z_b, z_a, dz_b, dz_a], ``t`` (N,) [s],
  ``area`` (N,) and ``cmd`` (N,) [m^2] (what ``physics.advance`` reads), then
  ``work`` (N, W) (:class:`Work` columns: action, last opening, velocity estimate,
  reward scales, step count, noise pointer, the step's weighted acceleration (mean
  square, last sample), Wk filter state, the scratch of the step's ``substeps``
  acceleration samples, noise block);
* ``kinds``, ``rps``, ``prof``: the packed roads (``roads.pack_roads`` layout;
  ``prof`` has one row per car when any road is a sampled profile);
* ``out`` (N_OUT, N): per-car results of a step, one row per signal
  (:class:`Out`: ``physics.SIGNALS``, then the env's rows), so that the vector env hands out
  each info key as a row of a fresh array without copying.
"""

from __future__ import annotations

import math
from collections import OrderedDict
from collections.abc import Sequence
from enum import IntEnum
from typing import Any

import numpy as np
from numba import njit, prange

from hps_gym import physics
from hps_gym._numba_cache import bind_caches
from hps_gym.envs.config import NOISE_SENSORS, EnvConfig
from hps_gym.params import G
from hps_gym.rewards import REWARD_TERMS, chatter_term, comfort_term, tire_load_term, travel_term
from hps_gym.roads import BumpRoad, ISO8608Road, Road, road_eval, set_profile_row
from hps_gym.streaming import check_sos
from hps_gym.valve import action_of_area, area_of_action

# --- layout ----------------------------------------------------------------------------

WORK_COLUMNS: tuple[str, ...] = (
    "ACT", "UPREV", "VEST", "INV_AREF", "INV_FREF", "STEP", "NPTR", "AW_MS", "AW", "FILT")
"""Columns of ``work`` (the per-car scalars after the physics state, see Core.buf):
the action, the last opening, the body velocity estimate, 1 / a_ref, 1 / F_ref, the
step count, the noise pointer, the mean square of the Wk-weighted body acceleration over
the last step's RK4 steps and its last sample, then (from FILT on) the Wk filter state,
2 per section, and the noise block."""
Work = IntEnum("Work", [(name, k) for k, name in enumerate(WORK_COLUMNS)])
"""Named columns of ``work`` (generated from :data:`WORK_COLUMNS`)."""

OUT_NAMES: tuple[str, ...] = (
    physics.SIGNALS + ("body_acc_weighted", "body_acc_weighted_ms")
    + tuple(f"reward_{t}" for t in REWARD_TERMS) + ("reward", "terminated", "truncated", "time"))
"""Rows of ``out``: the physics signals, then the weighted acceleration (the last RK4
step's sample and the mean square over the control step), the reward terms, the reward,
the flags and the time."""
Out = IntEnum("Out", [(name.upper(), k) for k, name in enumerate(OUT_NAMES)])
"""Named rows of ``out`` (generated from :data:`OUT_NAMES`, e.g. ``Out.BODY_ACC``)."""
N_OUT = len(OUT_NAMES)

CFG_HEAD: tuple[str, ...] = (
    "DT", "H", "NSUB", "ALPHA", "MAXDA", "AC", "LOGR", "LAMV", "WC", "WT", "WTIRE", "WCH",
    "WTERM", "ONSET", "TSTOP", "TLIFT", "STOPHIT", "NSTEPS", "FULL", "NPREV", "NOISE", "NBLOCK",
    "NOBS", "NSOS", "SOS", "PREV", "LOW", "HIGH", "AWBUF", "NOISEOFF", "PGAS0", "PGASK")
"""Scalars at the head of ``cfg`` (see :meth:`Core._pack_cfg`); SOS, PREV, LOW and HIGH
hold the offsets of the variable-length sections that follow the head (the Wk
sections at the RK4 rate, the preview times, the observation bounds); AWBUF and NOISEOFF
are the ``work`` columns of the acceleration scratch and of the noise block."""
Cfg = IntEnum("Cfg", [(name, k) for k, name in enumerate(CFG_HEAD)])
"""Named slots of the ``cfg`` head (generated from :data:`CFG_HEAD`)."""
C_HEAD = len(CFG_HEAD)

NOISE_BLOCK = 256
"""Noise samples drawn per car at a time (refilled from the env's generator)."""

INFO_KEYS: tuple[str, ...] = (
    "deflection", "deflection_rate", "orifice_area", "elastic_force", "damping_force",
    "stop_force", "suspension_force", "tire_force", "body_acc", "axle_acc",
    "body_acc_weighted", "body_acc_weighted_ms", "road_height", "time",
) + tuple(f"reward_{t}" for t in REWARD_TERMS)
"""Keys of the per-step ``info`` (each a float [SI units]), in this order."""
INFO_COLS = np.array([OUT_NAMES.index(k) for k in INFO_KEYS], dtype=np.int64)

# --- observation table -----------------------------------------------------------------

OBS_SENSORS: tuple[tuple[str, str, float], ...] = (
    ("deflection", "m", 0.5),
    ("deflection_rate", "m/s", 20.0),
    ("body_acc", "m/s^2", 500.0),
    ("axle_acc", "m/s^2", 5000.0),
    ("valve_opening", "-", 1.0),
    ("body_vel_est", "m/s", 20.0),
)
"""(name, unit, bound) of the sensor observation; the Box is [-bound, bound]."""
OBS_FULL: tuple[tuple[str, str, float], ...] = (
    ("body_pos", "m", 2.0),
    ("axle_pos", "m", 2.0),
    ("body_vel", "m/s", 20.0),
    ("axle_vel", "m/s", 20.0),
    ("road_height", "m", 2.0),
    ("road_rate", "m/s", 50.0),
)
"""Extra entries of ``observation="full"``."""
PREVIEW_BOUND = 2.0
"""Bound of each road-preview height [m]."""
OBS_PRESSURE: tuple[str, str, float] = ("strut_pressure", "MPa", 200.0)
"""The entry ``strut_pressure=True`` appends (last)."""


def observation_table(config: EnvConfig) -> list[tuple[str, str, float]]:
    """(name, unit, bound) of every observation entry of a config, in order."""
    rows = list(OBS_SENSORS)
    if config.observation == "full":
        rows += list(OBS_FULL)
    rows += [(f"road_preview_{tau:g}s", "m", PREVIEW_BOUND) for tau in config.preview]
    if config.strut_pressure:
        rows.append(OBS_PRESSURE)
    return rows


# --- compiled kernels --------------------------------------------------------------------
#
# The per-car helpers are inlined into the kernels (numba IR inlining): a call
# that passes a dozen arrays costs more than their arithmetic (argument
# marshalling and reference counting, ~0.1 us per call). ``_outputs`` is
# physics.outputs itself (the same Python function), compiled to be inlined.

_outputs = njit(inline="always")(physics.outputs.py_func)


PHYSICS_BLOCK = 7
"""Per-car floats of ``buf`` ahead of ``work``: the state (4), t, area and cmd."""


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
                                  "hps_gym.rewards", "hps_gym.streaming", "hps_gym.valve"))


# --- the Python side -------------------------------------------------------------------

_REFERENCE_CACHE: OrderedDict[Any, tuple[float, float]] = OrderedDict()
_REFERENCE_CACHE_SIZE = 20000
PARALLEL_MIN_CARS = 64
"""Below this batch size the serial kernel is used (thread start-up costs more)."""


class Core:
    """Buffers and compiled step of N cars sharing one :class:`EnvConfig`.

    Args:
        config: The validated configuration.
        n: Number of cars.
        n_threads: Threads of the parallel kernel (None: numba's default); the
            serial kernel is used when 1 or when n < PARALLEL_MIN_CARS.
    """

    def __init__(self, config: EnvConfig, n: int, n_threads: int | None = None) -> None:
        from hps_gym.comfort import weighting_sos  # scipy.signal: imported on first env only

        self.config = config
        self.n = int(n)
        self.car = config.car()
        pv1 = physics.pack_params(self.car)
        self.pv = np.ascontiguousarray(np.repeat(pv1[None], self.n, axis=0))
        self.sos = check_sos(weighting_sos("Wk", config.substeps / config.dt))
        """ISO 2631-1 Wk sections at the RK4 rate substeps / dt (the reward's comfort filter)."""
        self.obs_table = observation_table(config)
        self.n_obs = len(self.obs_table)
        self.noise = any(s > 0 for s in config.sensor_noise)
        self.cfg = self._pack_cfg()
        n_sos = self.sos.shape[0]
        self.noise_col = Work.FILT + 2 * n_sos + config.substeps
        width = self.noise_col + (4 * NOISE_BLOCK if self.noise else 0)
        self.buf = np.zeros(self.n * (PHYSICS_BLOCK + width))
        self._make_views()
        self.out = np.zeros((N_OUT, self.n))
        """Results of the last step (N_OUT, N); ``step_all`` replaces it by a fresh array."""
        self.kinds = np.zeros(self.n, dtype=np.int64)
        self.rps = np.zeros((self.n, 8))
        self.prof = np.zeros((1, 1, 2))
        self.roads: list[Road | None] = [None] * self.n
        self._warned: set[str] = set()
        self.road_duration = config.duration + max(config.preview, default=0.0) + 2 * config.dt
        if n_threads is None:
            import numba

            n_threads = numba.get_num_threads()
        if int(n_threads) != n_threads or n_threads < 1:
            raise ValueError(f"n_threads={n_threads!r} must be a positive integer")
        self.n_chunks = int(min(n_threads, self.n))
        self.parallel = self.n_chunks > 1 and self.n >= PARALLEL_MIN_CARS
        # everything the passive reference depends on (not the reward weights or obs options)
        self._ref_key = (pv1.tobytes(), self.car.contact_length, config.dt, config.substeps,
                         config.n_steps, float(self.cfg[Cfg.AC]), self.sos.tobytes())
        r = config.reward
        self._fixed_inv = (1.0 / r.a_ref, 1.0 / (r.tire_ref * self.car.static_tire_load))

    # -- construction helpers ------------------------------------------------------------

    def _make_views(self) -> None:
        n, b = self.n, self.buf
        self.state = b[: 4 * n].reshape(n, 4)
        """Physics state (N, 4): z_b, z_a [m], dz_b, dz_a [m/s] (a view of ``buf``)."""
        self.t = b[4 * n: 5 * n]
        """Time of each car [s]."""
        self.area = b[5 * n: 6 * n]
        """Current orifice area of each car [m^2]."""
        self.cmd = b[6 * n: PHYSICS_BLOCK * n]
        """Commanded orifice area of each car [m^2]."""
        self.work = b[PHYSICS_BLOCK * n:].reshape(n, -1)
        """The other per-car scalars (``W_*`` columns)."""

    def __getstate__(self) -> dict[str, Any]:
        state = self.__dict__.copy()
        for key in ("state", "t", "area", "cmd", "work"):
            del state[key]  # views of buf: rebuilt on load so that they share its memory
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__dict__.update(state)
        self._make_views()

    def _pack_cfg(self) -> np.ndarray:
        c = self.config
        r = c.reward
        h = c.dt / c.substeps
        valve = c.valve(self.car)
        tail: list[float] = []
        offsets = {}
        for key, values in (("sos", self.sos.ravel()), ("prev", c.preview),
                            ("low", [-b for _, _, b in self.obs_table]),
                            ("high", [b for _, _, b in self.obs_table])):
            offsets[key] = C_HEAD + len(tail)
            tail.extend(float(v) for v in values)
        values = {
            "DT": c.dt, "H": h, "NSUB": c.substeps,
            "ALPHA": valve.alpha, "MAXDA": valve.max_da, "AC": valve.a_center,
            "LOGR": valve.log_ratio,
            "LAMV": math.exp(-c.dt / c.velocity_filter_tau),
            "WC": r.comfort, "WT": r.travel, "WTIRE": r.tire_load, "WCH": r.chatter,
            "WTERM": r.termination, "ONSET": r.travel_onset,
            "TSTOP": float("stop_hit" in c.terminate_on),
            "TLIFT": float("lift_off" in c.terminate_on),
            "STOPHIT": c.stop_hit_load, "NSTEPS": c.n_steps,
            "FULL": float(c.observation == "full"), "NPREV": len(c.preview),
            "NOISE": float(self.noise), "NBLOCK": NOISE_BLOCK, "NOBS": self.n_obs,
            "NSOS": self.sos.shape[0], "SOS": offsets["sos"], "PREV": offsets["prev"],
            "LOW": offsets["low"], "HIGH": offsets["high"],
            "AWBUF": Work.FILT + 2 * self.sos.shape[0],
            "NOISEOFF": Work.FILT + 2 * self.sos.shape[0] + c.substeps,
            # gas pressure [MPa] = p_0 + F_k / A_b (Eq. 4), 0 = not observed
            "PGAS0": self.car.strut.p_static * 1e-6 if c.strut_pressure else 0.0,
            "PGASK": 1e-6 / self.car.strut.rod_area if c.strut_pressure else 0.0,
        }
        assert set(values) == set(CFG_HEAD), set(values) ^ set(CFG_HEAD)
        head = np.zeros(C_HEAD)
        for name, value in values.items():
            head[Cfg[name]] = value
        self.valve = valve
        """The valve's :class:`~hps_gym.valve.ValveMap` (what ``cfg`` packs of it)."""
        self.a_min, self.a_max, self.a_center = valve.a_min, valve.a_max, valve.a_center
        return np.concatenate([head, np.asarray(tail, dtype=np.float64)])

    # -- roads and reward scales ---------------------------------------------------------

    def set_roads(self, idx: Sequence[int], roads: Sequence[Road]) -> None:
        """Pack ``roads[k]`` as the road of car ``idx[k]``."""
        for i, road in zip(idx, roads):
            kind, rp, prof = road.encode(self.road_duration, self.car.contact_length)
            self.kinds[i] = kind
            self.rps[i] = rp
            if prof is not None:
                old = self.prof
                if old.shape[0] != self.n or old.shape[1] < prof.shape[0] \
                        or old.shape[2] < prof.shape[1]:
                    bank = np.zeros((self.n, max(prof.shape[0], old.shape[1]),
                                     max(prof.shape[1], old.shape[2])))
                    if old.shape[0] == self.n:
                        bank[:, : old.shape[1], : old.shape[2]] = old
                    self.prof = bank
                self.prof[i, : prof.shape[0], : prof.shape[1]] = prof
                self.prof[i, prof.shape[0]:] = 0.0
                set_profile_row(self.rps[i], i)
            self.roads[i] = road

    def set_reward_scales(self, idx: Sequence[int]) -> None:
        """Set 1 / a_ref and 1 / F_ref of cars ``idx`` (passive reference or fixed)."""
        idx = list(idx)
        if self.config.reward.normalization == "fixed":
            self.work[idx, Work.INV_AREF] = self._fixed_inv[0]
            self.work[idx, Work.INV_FREF] = self._fixed_inv[1]
            return
        refs = self.passive_refs(idx)
        r = self.config.reward
        w = self.car.static_tire_load
        for i, (ms_aw, ms_ft) in zip(idx, refs):
            self.work[i, Work.INV_AREF] = 1.0 / max(math.sqrt(ms_aw), r.a_ref_floor)
            self.work[i, Work.INV_FREF] = 1.0 / max(math.sqrt(ms_ft), r.tire_ref_floor * w)

    def passive_refs(self, idx: Sequence[int]) -> list[tuple[float, float]]:
        """(mean a_w^2, mean F_t^2) of the passive strut over an episode on the road of
        each car ``idx[k]`` (cached by road; set by :meth:`set_roads` first).

        The passive runs read the roads as :meth:`set_roads` packed them (no second
        encoding of an ISO profile).
        """
        roads = [self.roads[i] for i in idx]
        out: list[tuple[float, float] | None] = [None] * len(roads)
        todo: dict[Any, list[int]] = {}
        for k, road in enumerate(roads):
            key = (road.cache_key() if isinstance(road, Road) else road, self._ref_key)
            try:
                hit = _REFERENCE_CACHE.get(key)
            except TypeError:  # an unhashable custom road: never cached
                key, hit = ("uncached", k), None
            if hit is not None:
                out[k] = hit
            else:
                todo.setdefault(key, []).append(k)
        if todo:
            keys = list(todo)
            cars = [idx[todo[key][0]] for key in keys]  # one car per distinct road
            kinds = self.kinds[cars]
            rps = self.rps[cars]  # a profile road's Profile.ROW is its row of self.prof
            prof = self.prof
            pv = np.ascontiguousarray(self.pv[: 1].repeat(len(cars), axis=0))
            cfg = self.cfg.copy()
            cfg[Cfg.NOISE] = 0.0
            n_chunks = min(self.n_chunks, len(cars))
            if n_chunks > 1:
                res = passive_reference_parallel(pv, cfg, kinds, rps, prof, n_chunks)
            else:
                res = passive_reference(pv, cfg, kinds, rps, prof)
            for key, r in zip(keys, res):
                val = (float(r[0]), float(r[1]))
                for k in todo[key]:
                    out[k] = val
                if key[0] != "uncached":
                    _REFERENCE_CACHE[key] = val
                    if len(_REFERENCE_CACHE) > _REFERENCE_CACHE_SIZE:
                        _REFERENCE_CACHE.popitem(last=False)
        return out  # type: ignore[return-value]

    # -- noise ---------------------------------------------------------------------------

    def draw_noise(self, i: int, rng: np.random.Generator) -> None:
        """Fill car i's noise block from ``rng`` and rewind its pointer."""
        block = rng.standard_normal((NOISE_BLOCK, len(NOISE_SENSORS)))
        block *= np.asarray(self.config.sensor_noise)
        self.work[i, self.noise_col:] = block.ravel()
        self.work[i, Work.NPTR] = 0.0

    # -- reset and step ------------------------------------------------------------------

    def reset(self, idx: Sequence[int], rngs: Sequence[np.random.Generator], sampler: Any,
              obs: np.ndarray) -> list[Road]:
        """Reset cars ``idx`` (car idx[k] draws from rngs[k]) and write their observations.

        Per car the generator is used in a fixed order: road, then noise block.

        Args:
            idx: Car indices.
            rngs: One generator per entry of idx.
            sampler: The RoadSampler of this reset.
            obs: Flat float32 observation buffer (n * n_obs) to write into.

        Returns:
            The roads drawn, aligned with idx.
        """
        roads = []
        for i, rng in zip(idx, rngs):
            roads.append(self._check_road(sampler.sample(rng)))
            if self.noise:
                self.draw_noise(i, rng)
        self.set_roads(idx, roads)
        self.set_reward_scales(idx)
        reset_cars(self.pv, self.cfg, self.buf, self.kinds, self.rps, self.prof, self.out, obs,
                   np.asarray(idx, dtype=np.int64))
        return roads

    def _check_road(self, road: Road) -> Road:
        """The road; warns (once per batch and kind) if a bump series is never reached
        or an ISO profile repeats within the episode."""
        duration = self.config.duration
        if isinstance(road, BumpRoad) and road.start >= road.speed * duration:
            self._warn_once("bump", (
                f"half_sine road: the first bump starts at start={road.start:g} m, which "
                f"speed={road.speed:g} m/s reaches after {road.start / road.speed:.3g} s, not "
                f"within the episode (duration={duration:g} s): this episode's road is flat. "
                "Lower 'start' (or 'start_time'), raise 'speed' or lengthen the episode"))
        elif isinstance(road, ISO8608Road) and road.period < road.speed * duration:
            self._warn_once("period", (
                f"iso8608 road: its profile repeats every {road.period:g} m "
                f"({road.period / road.speed:.3g} s at speed={road.speed:g} m/s), within the "
                f"episode (duration={duration:g} s); give a larger 'length' for a road that "
                "does not repeat"))
        return road

    def _warn_once(self, kind: str, message: str) -> None:
        if kind not in self._warned:
            self._warned.add(kind)
            import gymnasium as gym

            gym.logger.warn(message + " (warned once per env).")

    def step_all(self) -> np.ndarray:
        """Step every car (actions already in ``work[:, Work.ACT]``); returns obs (n, n_obs).

        The results go to a fresh ``self.out`` (arrays handed out earlier stay valid).
        """
        self.out = out = np.empty((N_OUT, self.n))
        if self.parallel:
            obs = step_parallel(self.pv, self.cfg, self.buf, self.kinds, self.rps, self.prof,
                                out, self.n_chunks)
        else:
            obs = step_serial(self.pv, self.cfg, self.buf, self.kinds, self.rps, self.prof, out)
        return obs.reshape(self.n, self.n_obs)

    def opening(self, area: float | np.ndarray) -> float | np.ndarray:
        """Normalised opening in [-1, 1] of an orifice area [m^2] (inverse of the action map)."""
        return action_of_area(np.asarray(area, dtype=np.float64), self.a_center,
                              self.cfg[Cfg.LOGR])

    def commanded_area(self, action: float | np.ndarray) -> float | np.ndarray:
        """Orifice area [m^2] commanded by a normalised action (clipped to [-1, 1])."""
        return area_of_action(np.asarray(action, dtype=np.float64), self.a_center,
                              self.cfg[Cfg.LOGR])
