"""The buffers of N half-trucks and their step: what the single and the vector env run.

:class:`HalfCore` holds one config's packed truck, constants and per-truck state, calls
the compiled step (:func:`hps_gym.half_truck.kernels.step_batch`) and assembles the
observation (:func:`observation_table`). The single env is this with N = 1, so single
and vector trajectories are the same arithmetic.
"""

from __future__ import annotations

import math
from collections import OrderedDict
from collections.abc import Sequence
from typing import Any

import numpy as np
from numba import njit

from hps_gym.envs.layout import OBS_PRESSURE, OBS_SENSORS, PREVIEW_BOUND
from hps_gym.half_truck import kernels
from hps_gym.half_truck import physics as hphys
from hps_gym.half_truck.config import HalfTruckConfig
from hps_gym.roads import Road, pack_roads, road_eval
from hps_gym.streaming import check_sos

AXLES = ("front", "rear")
PITCH_RATE_BOUND = 5.0
"""Bound of the pitch-rate observation [rad/s]."""
WHEELBASE_SIGNALS = (("deflection_rate", "m/s", 20.0), ("axle_acc", "m/s^2", 5000.0))
"""(name, unit, bound) of the front strut's signals the wheelbase preview offers."""

_REFERENCE_CACHE: OrderedDict[Any, tuple[float, float, float]] = OrderedDict()
_REFERENCE_CACHE_SIZE = 5000
_SIG = {name: k for k, name in enumerate(hphys.SIGNALS)}


def observation_table(config: HalfTruckConfig) -> list[tuple[str, str, float]]:
    """(name, unit, bound) of every observation entry of a config, in order: each strut's
    sensors (the quarter car's ``observation="sensors"``, front then rear), the pitch
    rate, the road preview, the wheelbase preview, the strut pressures."""
    rows = [(f"{name}_{ax}", unit, b) for ax in AXLES for name, unit, b in OBS_SENSORS]
    rows.append(("pitch_rate", "rad/s", PITCH_RATE_BOUND))
    rows += [(f"road_preview_{tau:g}s", "m", PREVIEW_BOUND) for tau in config.preview]
    rows += [(f"wheelbase_preview_{d:g}s_{name}", unit, b) for d in config.wheelbase_preview
             for name, unit, b in WHEELBASE_SIGNALS]
    if config.strut_pressure:
        name, unit, b = OBS_PRESSURE
        rows += [(f"{name}_{ax}", unit, b) for ax in AXLES]
    return rows


@njit(cache=True)
def _road_heights(kinds, rps, prof, t, times, out):
    """out[i, k] = the front road's height [m] at t[i] + times[k] of truck i."""
    for i in range(t.shape[0]):
        for k in range(times.shape[0]):
            out[i, k] = road_eval(kinds[2 * i], rps, 2 * i, prof, t[i] + times[k])[0]


class HalfCore:
    """Buffers and step of N half-trucks sharing one :class:`HalfTruckConfig`.

    Args:
        config: The validated configuration.
        n: Number of trucks.
    """

    def __init__(self, config: HalfTruckConfig, n: int) -> None:
        from hps_gym.comfort import weighting_sos

        self.config = c = config
        self.n = n = int(n)
        self.truck = config.truck()
        self.valve = config.valve(self.truck)
        self.cfg = config.kernel_cfg(self.truck)
        self.sos = check_sos(weighting_sos("Wk", c.substeps / c.dt))
        self.coef = np.ascontiguousarray(self.sos.ravel())
        pv1 = np.stack([self.truck.front.to_vector(), self.truck.rear.to_vector()])
        self.pv = np.ascontiguousarray(np.tile(pv1, (n, 1)))
        self.hp = np.tile(hphys.pack_half(self.truck, 0.0), (n, 1))
        self.obs_table = observation_table(config)
        self.n_obs = len(self.obs_table)
        self.bounds = np.array([b for _, _, b in self.obs_table])
        self.s = np.zeros((n, hphys.N_STATE))
        self.t = np.zeros(n)
        self.area = np.full((n, 2), self.valve.a_center)
        self.cmd = self.area.copy()
        self.act = np.zeros((n, 2))
        self.uprev = np.full((n, 2), 0.5)
        self.filt = np.zeros((n, 2 * self.sos.shape[0]))
        self.rec = np.zeros((n, c.substeps, 2))
        self.scale = np.ones((n, 3))
        self.step_count = np.zeros(n)
        self.sig = np.zeros((n, hphys.N_SIGNALS))
        self.res = np.zeros((n, len(kernels.RESULTS)))
        self.vest = np.zeros((n, 2))
        self.lamv = math.exp(-c.dt / c.velocity_filter_tau)
        self.hist = np.zeros((n, c.n_steps + 1, 2))
        """The front strut's measured (deflection rate, axle acceleration) at every step."""
        self.preview_times = np.asarray(c.preview, dtype=np.float64)
        self.kinds = np.zeros(2 * n, dtype=np.int64)
        self.rps = np.zeros((2 * n, 8))
        self.prof = np.zeros((1, 1, 2))
        self.roads: list[Road | None] = [None] * n
        self.road_duration = c.duration + max(c.preview, default=0.0) + 2 * c.dt
        self._ref_key = (pv1.tobytes(), self.hp[0].tobytes(), self.cfg.tobytes(),
                         self.sos.tobytes())

    # -- reset -------------------------------------------------------------------------

    def set_roads(self, idx: Sequence[int], roads: Sequence[Road]) -> None:
        """Pack ``roads[k]`` as the road of truck ``idx[k]`` (both tires, each its own
        contact patch) and set its wheelbase delay."""
        for i, road in zip(idx, roads):
            self.roads[i] = road
            self.hp[i, hphys.DELAY] = hphys.wheelbase_delay(self.truck, road)
        all_roads = [r if r is not None else roads[0] for r in self.roads]
        self.kinds, self.rps, self.prof = pack_roads(
            [r for r in all_roads for _ in range(2)], self.road_duration,
            [self.truck.front.contact_length, self.truck.rear.contact_length] * self.n)

    def passive_refs(self, idx: Sequence[int]) -> list[tuple[float, float, float]]:
        """(mean a_w^2 at the seat, mean F_t^2 front, rear) of the passive struts on each
        truck's road (cached by road)."""
        out = []
        for i in idx:
            road = self.roads[i]
            try:
                key = (road.cache_key(), self._ref_key)
                hit = _REFERENCE_CACHE.get(key)
            except TypeError:
                key, hit = None, None
            if hit is None:
                rows = [2 * i, 2 * i + 1]
                res = kernels.passive_reference(
                    np.ascontiguousarray(self.pv[rows]), self.hp[i:i + 1].copy(), self.cfg,
                    self.coef, self.kinds[rows].copy(), np.ascontiguousarray(self.rps[rows]),
                    self.prof)
                hit = (float(res[0, 0]), float(res[0, 1]), float(res[0, 2]))
                if key is not None:
                    _REFERENCE_CACHE[key] = hit
                    if len(_REFERENCE_CACHE) > _REFERENCE_CACHE_SIZE:
                        _REFERENCE_CACHE.popitem(last=False)
            out.append(hit)
        return out

    def set_reward_scales(self, idx: Sequence[int]) -> None:
        """1 / a_ref and 1 / F_ref per axle of trucks ``idx`` (passive reference or fixed)."""
        r = self.config.reward
        loads = [self.truck.struts_per_axle * c.static_tire_load
                 for c in (self.truck.front, self.truck.rear)]
        if r.normalization == "fixed":
            for i in idx:
                self.scale[i] = (1.0 / r.a_ref, 1.0 / (r.tire_ref * loads[0]),
                                 1.0 / (r.tire_ref * loads[1]))
            return
        for i, (ms_aw, ms_f, ms_r) in zip(idx, self.passive_refs(idx)):
            self.scale[i] = (1.0 / max(math.sqrt(ms_aw), r.a_ref_floor),
                             1.0 / max(math.sqrt(ms_f), r.tire_ref_floor * loads[0]),
                             1.0 / max(math.sqrt(ms_r), r.tire_ref_floor * loads[1]))

    def reset(self, idx: Sequence[int], rngs: Sequence[np.random.Generator], sampler: Any
              ) -> tuple[list[Road], np.ndarray]:
        """Reset trucks ``idx`` (truck idx[k] draws its road from rngs[k]) at rest.

        Returns:
            The roads drawn and the observations (len(idx), n_obs).
        """
        idx = list(idx)
        roads = [sampler.sample(rng) for rng in rngs]
        self.set_roads(idx, roads)
        self.set_reward_scales(idx)
        for i in idx:
            self.s[i] = 0.0
            self.t[i] = 0.0
            self.area[i] = self.cmd[i] = self.valve.a_center
            self.act[i] = 0.0
            self.uprev[i] = 0.5
            self.filt[i] = 0.0
            self.step_count[i] = 0.0
            self.vest[i] = 0.0
            self.res[i] = 0.0
            self.hist[i] = 0.0
        hphys.outputs_batch(self.pv, self.hp, self.s, self.t, self.area, self.kinds, self.rps,
                            self.prof, self.sig)
        self._record(idx)
        return roads, self.observe(idx)

    # -- step --------------------------------------------------------------------------

    def step(self, actions: np.ndarray) -> np.ndarray:
        """Step every truck with actions (N, 2); returns the observations (N, n_obs)."""
        self.act[:] = actions
        kernels.step_batch(self.pv, self.hp, self.cfg, self.coef, self.s, self.t, self.area,
                           self.cmd, self.act, self.uprev, self.filt, self.rec, self.scale,
                           self.step_count, self.kinds, self.rps, self.prof, self.sig, self.res)
        for k, ax in enumerate(AXLES):
            self.vest[:, k] = self.lamv * self.vest[:, k] + self.config.dt \
                * self.sig[:, _SIG[f"body_acc_{ax}"]]
        idx = range(self.n)
        self._record(idx)
        return self.observe(idx)

    def _record(self, idx) -> None:
        """Store the front strut's measurements of this step for the wheelbase preview."""
        for i in idx:
            k = min(int(self.step_count[i]), self.hist.shape[1] - 1)
            self.hist[i, k, 0] = self.sig[i, _SIG["deflection_rate_front"]]
            self.hist[i, k, 1] = self.sig[i, _SIG["axle_acc_front"]]

    def observe(self, idx) -> np.ndarray:
        """The observations (len(idx), n_obs) of trucks idx, clipped to their bounds."""
        idx = np.asarray(list(idx), dtype=np.int64)
        sig = self.sig[idx]
        cols = []
        for k, ax in enumerate(AXLES):
            cols += [sig[:, _SIG[f"deflection_{ax}"]], sig[:, _SIG[f"deflection_rate_{ax}"]],
                     sig[:, _SIG[f"body_acc_{ax}"]], sig[:, _SIG[f"axle_acc_{ax}"]],
                     self.valve.action(sig[:, _SIG[f"orifice_area_{ax}"]]),
                     self.vest[idx, k]]
        cols.append(sig[:, _SIG["pitch_rate"]])
        if self.preview_times.size:
            q = np.empty((len(idx), self.preview_times.size))
            _road_heights(self.kinds[np.stack([2 * idx, 2 * idx + 1], 1).ravel()],
                          self.rps[np.stack([2 * idx, 2 * idx + 1], 1).ravel()], self.prof,
                          self.t[idx], self.preview_times, q)
            cols += list(q.T)
        dt = self.config.dt
        for d in self.config.wheelbase_preview:
            steps = self.step_count[idx].astype(np.int64)
            lag = np.maximum(np.rint((self.hp[idx, hphys.DELAY] - d) / dt).astype(np.int64), 0)
            m = steps - lag
            vals = self.hist[idx, np.maximum(m, 0)]
            vals[m < 0] = 0.0
            cols += [vals[:, 0], vals[:, 1]]
        if self.config.strut_pressure:
            n = self.truck.struts_per_axle
            for ax, car in zip(AXLES, (self.truck.front, self.truck.rear)):
                s = car.strut
                cols.append((s.p_static + sig[:, _SIG[f"elastic_force_{ax}"]] / n / s.rod_area)
                            * 1e-6)
        obs = np.stack(cols, axis=1)
        np.clip(obs, -self.bounds, self.bounds, out=obs)
        return obs.astype(np.float32)

    def info(self, i: int) -> dict[str, Any]:
        """The step's ``info`` of truck i: every signal and result (floats, SI units)."""
        info = dict(zip(hphys.SIGNALS, self.sig[i].tolist()))
        info.update(zip(kernels.RESULTS, self.res[i].tolist()))
        info["time"] = float(self.t[i])
        return info
