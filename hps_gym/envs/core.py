"""The buffers of N cars and their compiled step: what the single and the vector env run.

:class:`Core` holds one config's car parameters, constants and per-car state in
preallocated arrays and calls the compiled step of :mod:`hps_gym.envs.kernels` (one
numba call per control step for the whole batch); the arrays' offsets are named in
:mod:`hps_gym.envs.layout`. The single env is this with N = 1, so single and vector
trajectories are bit-identical (the per-car arithmetic never depends on N or on the
thread).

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
from typing import Any

import numpy as np

from hps_gym import physics
from hps_gym.envs.config import NOISE_SENSORS, EnvConfig
from hps_gym.envs.kernels import (
    passive_reference,
    passive_reference_parallel,
    reset_cars,
    step_one,
    step_parallel,
    step_serial,
)
from hps_gym.envs.layout import (
    C_HEAD,
    CFG_HEAD,
    INFO_COLS,
    INFO_KEYS,
    N_OUT,
    NOISE_BLOCK,
    OUT_NAMES,
    PHYSICS_BLOCK,
    Cfg,
    Out,
    Work,
    observation_table,
)
from hps_gym.roads import BumpRoad, ISO8608Road, Road, set_profile_row
from hps_gym.streaming import check_sos
from hps_gym.valve import action_of_area, area_of_action

__all__ = ["CFG_HEAD", "Cfg", "Core", "INFO_COLS", "INFO_KEYS", "NOISE_BLOCK", "N_OUT",
           "OUT_NAMES", "Out", "PHYSICS_BLOCK", "Work", "observation_table", "reset_cars",
           "step_one", "step_parallel", "step_serial"]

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
