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
from dataclasses import dataclass
from typing import Any

import numpy as np
from numba import njit

from hps_gym._numba_cache import bind_caches
from hps_gym.envs.layout import OBS_PRESSURE, OBS_SENSORS, PREVIEW_BOUND
from hps_gym.half_truck import kernels
from hps_gym.half_truck import physics as hphys
from hps_gym.half_truck.config import HalfTruckConfig
from hps_gym.roads import Road, pack_roads, road_eval
from hps_gym.streaming import check_sos
from hps_gym.valve import action_of_area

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


_OBS_COLS = np.array([_SIG[f"{name}_{ax}"] for ax in AXLES for name in (
    "deflection", "deflection_rate", "body_acc", "axle_acc", "orifice_area")], dtype=np.int64)
_PITCH_RATE = _SIG["pitch_rate"]
_HIST_COLS = np.array([_SIG["deflection_rate_front"], _SIG["axle_acc_front"]], dtype=np.int64)
_BODY_ACC = np.array([_SIG["body_acc_front"], _SIG["body_acc_rear"]], dtype=np.int64)
_ELASTIC = np.array([_SIG["elastic_force_front"], _SIG["elastic_force_rear"]], dtype=np.int64)


@njit(cache=True)
def _observe(idx, integrate, sig, vest, lamv, dt, hist, step, t, delay, kinds, rps, prof,
             preview, wheelbase, pressure, a_center, log_ratio, bounds, obs):
    """Write the observation rows of trucks idx into obs (len(idx), n_obs).

    With ``integrate`` each strut point's velocity estimate first integrates its body
    acceleration (leaky, factor lamv) and the front strut's measurements of this step
    are stored in ``hist`` for the wheelbase preview. ``pressure`` (2, 2) holds each
    strut's p_0 [MPa] and 1e-6 / (n A_b); an empty one observes no pressure.
    """
    for r in range(idx.shape[0]):
        i = idx[r]
        k = int(step[i])
        if integrate:
            for ax in range(2):
                vest[i, ax] = lamv * vest[i, ax] + dt * sig[i, _BODY_ACC[ax]]
        if k < hist.shape[1]:
            hist[i, k, 0] = sig[i, _HIST_COLS[0]]
            hist[i, k, 1] = sig[i, _HIST_COLS[1]]
        j = 0
        for ax in range(2):
            for c in range(4):
                obs[r, j] = sig[i, _OBS_COLS[5 * ax + c]]
                j += 1
            obs[r, j] = action_of_area(sig[i, _OBS_COLS[5 * ax + 4]], a_center, log_ratio)
            obs[r, j + 1] = vest[i, ax]
            j += 2
        obs[r, j] = sig[i, _PITCH_RATE]
        j += 1
        for m in range(preview.shape[0]):
            obs[r, j] = road_eval(kinds[2 * i], rps, 2 * i, prof, t[i] + preview[m])[0]
            j += 1
        for m in range(wheelbase.shape[0]):
            lag = int(np.rint((delay[i] - wheelbase[m]) / dt))
            past = k - (lag if lag > 0 else 0)
            for c in range(2):
                obs[r, j + c] = hist[i, past, c] if past >= 0 else 0.0
            j += 2
        for ax in range(pressure.shape[0]):
            obs[r, j] = pressure[ax, 0] + pressure[ax, 1] * sig[i, _ELASTIC[ax]]
            j += 1
        for c in range(j):
            if obs[r, c] > bounds[c]:
                obs[r, c] = bounds[c]
            elif obs[r, c] < -bounds[c]:
                obs[r, c] = -bounds[c]


@dataclass(frozen=True)
class HalfTruckPlantState:
    """The truck's exact state after the last ``reset`` or ``step`` (copies, SI units).

    Attributes:
        time: Episode time [s].
        step: Control steps since the reset.
        state: (8,) bounce, pitch, front and rear axle [m, rad, m, m] and their rates
            [m/s, rad/s, m/s, m/s] (:mod:`hps_gym.half_truck.physics`), from static
            equilibrium.
        orifice_area: (2,) the front and rear valve's actual area [m^2].
        last_action: (2,) the last actions as played (clipped; 0 after a reset).
        comfort_filter: State of the Wk filter of the seat acceleration (2 per section).
        reward_scales: (3,) 1 / a_ref [s^2/m], 1 / F_ref of the front and the rear axle
            [1/N]: the episode's reward normalisation.
    """

    time: float
    step: int
    state: np.ndarray
    orifice_area: np.ndarray
    last_action: np.ndarray
    comfort_filter: np.ndarray
    reward_scales: np.ndarray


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
        self.wheelbase_times = np.asarray(c.wheelbase_preview, dtype=np.float64)
        tr = self.truck
        self.pressure = np.array([[car.strut.p_static * 1e-6,
                                   1e-6 / (tr.struts_per_axle * car.strut.rod_area)]
                                  for car in (tr.front, tr.rear)]) if c.strut_pressure \
            else np.zeros((0, 2))
        self._all = np.arange(n, dtype=np.int64)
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
        return roads, self.observe(idx)

    # -- step --------------------------------------------------------------------------

    def step(self, actions: np.ndarray) -> np.ndarray:
        """Step every truck with actions (N, 2); returns the observations (N, n_obs)."""
        self.act[:] = actions
        kernels.step_batch(self.pv, self.hp, self.cfg, self.coef, self.s, self.t, self.area,
                           self.cmd, self.act, self.uprev, self.filt, self.rec, self.scale,
                           self.step_count, self.kinds, self.rps, self.prof, self.sig, self.res)
        return self.observe(self._all, integrate=True)

    def observe(self, idx, integrate: bool = False) -> np.ndarray:
        """The observations (len(idx), n_obs) of trucks idx, clipped to their bounds
        (float32); ``integrate``: after a step (see :func:`_observe`)."""
        idx = np.asarray(idx, dtype=np.int64)
        obs = np.empty((idx.shape[0], self.n_obs))
        _observe(idx, integrate, self.sig, self.vest, self.lamv, self.config.dt, self.hist,
                 self.step_count, self.t, self.hp[:, hphys.DELAY].copy(), self.kinds,
                 self.rps, self.prof, self.preview_times, self.wheelbase_times,
                 self.pressure, self.valve.a_center, self.valve.log_ratio, self.bounds, obs)
        return obs.astype(np.float32)

    def plant_state(self, i: int) -> HalfTruckPlantState:
        """Truck i's exact state now (copies)."""
        return HalfTruckPlantState(
            time=float(self.t[i]), step=int(self.step_count[i]), state=self.s[i].copy(),
            orifice_area=self.area[i].copy(), last_action=2.0 * self.uprev[i] - 1.0,
            comfort_filter=self.filt[i].copy(), reward_scales=self.scale[i].copy())

    def tire_roads(self, i: int, times: Any) -> np.ndarray:
        """(len(times), 4): the road truck i's front, then rear tire feels at ``times``
        [s] (height [m], rate [m/s] each; :func:`hps_gym.half_truck.physics.tire_roads`)."""
        t = np.ascontiguousarray(np.asarray(times, dtype=np.float64).reshape(-1))
        out = np.empty((t.size, 4))
        hphys.tire_roads(self.kinds, self.rps, self.prof, self.hp, int(i), t, out)
        return out

    def view(self, i: int) -> TruckView:
        """Truck i as a full-state controller reads a single env (:class:`TruckView`)."""
        return TruckView(self, i)

    def info(self, i: int) -> dict[str, Any]:
        """The step's ``info`` of truck i: every signal and result (floats, SI units)."""
        info = dict(zip(hphys.SIGNALS, self.sig[i].tolist()))
        info.update(zip(kernels.RESULTS, self.res[i].tolist()))
        info["time"] = float(self.t[i])
        return info


class TruckView:
    """One truck of a :class:`HalfCore` with the single env's full-state interface:
    ``config``, ``road``, ``wheelbase_delay``, ``plant_state()``, ``tire_roads(times)``
    and ``unwrapped`` (itself), so a controller written for HPSHalfTruck-v0 (e.g.
    :class:`hps_gym.optimal.half_truck.HalfTruckMPC`) drives truck i of a batch.

    Args:
        core: The batch.
        i: The truck's index.
    """

    def __init__(self, core: HalfCore, i: int) -> None:
        self.core, self.i = core, int(i)
        self.config = core.config

    @property
    def unwrapped(self) -> TruckView:
        """Itself (as ``env.unwrapped``)."""
        return self

    @property
    def road(self) -> Road | None:
        """The truck's road of this episode."""
        return self.core.roads[self.i]

    @property
    def wheelbase_delay(self) -> float:
        """This episode's wheelbase time L / v [s]."""
        return float(self.core.hp[self.i, hphys.DELAY])

    def plant_state(self) -> HalfTruckPlantState:
        """See :meth:`HalfCore.plant_state`."""
        return self.core.plant_state(self.i)

    def tire_roads(self, times: Any) -> np.ndarray:
        """See :meth:`HalfCore.tire_roads`."""
        return self.core.tire_roads(self.i, times)


# _observe inlines the road kernels and the valve map: recompile it when they change.
bind_caches(globals(), __name__, ("hps_gym.roads", "hps_gym.valve", "hps_gym.half_truck.physics"))
