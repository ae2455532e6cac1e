"""Batched half-truck episodes and their metrics at the integration rate.

:func:`run_group` runs one policy over scenarios sharing a payload and a duration: the
scenarios are the trucks of one :class:`hps_gym.half_truck.core.HalfCore` (what the
single and the vector env step), each on its own road, stepped together with batched
``predict``. The env's default reward is the objective (``docs/objective.md``: Wk comfort
at the seat, travel and tire load per axle); the return and its named terms come from
the env's step. As for the quarter car (:mod:`hps_gym.analysis.rollout`), the metrics come
from a replay of the recorded commands at the RK4 step (1 kHz) through
``hps_gym.half_truck.physics.simulate`` with each valve's lag and rate limit substep by
substep (:func:`hps_gym.analysis.rollout.valve_schedule`), which reproduces the env's
trajectory (``tests/test_half_truck_evaluation.py``).

Per episode: the quarter car's metric keys (:data:`hps_gym.analysis.metrics.METRICS`)
for the truck - ``aw_rms`` and ``vdv`` at the seat, ``dlc`` the mean of the two axles',
``stops`` and ``lift_off`` summed over the axles, ``travel_peak`` the larger axle's,
``valve_activity`` the mean of the two valves - then each axle's own (``<key>_front``,
``<key>_rear``: ``aw_rms`` of the body point above that strut) and the RMS pitch
acceleration ``pitch_acc_rms`` [rad/s^2] (unweighted).
"""

from __future__ import annotations

import dataclasses
import sys
import time
from collections.abc import Sequence
from typing import Any

import numpy as np

from hps_gym.analysis.metrics import episode_metrics, wk_rms
from hps_gym.analysis.rollout import Policy, valve_schedule
from hps_gym.analysis.suite import Scenario
from hps_gym.half_truck import kernels
from hps_gym.half_truck import physics as hphys
from hps_gym.half_truck.config import HalfTruckConfig

__all__ = ["AXLES", "OBSERVATION_KEYS", "TERMS", "env_config", "policy_config", "replay", "run",
           "run_group"]

AXLES = ("front", "rear")
TERMS = ("comfort", "travel", "tire_load", "chatter", "termination", "travel_front",
         "travel_rear", "tire_load_front", "tire_load_rear", "chatter_front", "chatter_rear")
"""The reward terms summed per episode (``return_<term>``); the ``_front``/``_rear`` ones
are each axle's own term (the reward takes the mean of the two)."""
WHEELBASE_PREVIEW = (0.03, 0.1, 0.2)
"""Look-aheads [s] every evaluation env observes (the preview law picks one of them; the
other laws ignore these entries, and the reward does not depend on them)."""
REPLAY_CHUNK = 8
"""Trucks replayed per ``simulate`` call (bounds the memory of the 1 kHz signals)."""
_COL = {name: k for k, name in enumerate(kernels.RESULTS)}
_SEAT = hphys.SIGNALS.index("seat_acc")


def env_config(plant: str, load: Any, duration: float) -> HalfTruckConfig:
    """The env of an evaluation episode: the defaults (the benchmark's reward, valve and
    timing) with the plant, payload, duration and :data:`WHEELBASE_PREVIEW`.

    Raises:
        hps_gym.envs.config.ConfigError: an unknown plant or payload, naming the valid ones.
    """
    return HalfTruckConfig(plant=plant, load=load, duration=duration,
                           wheelbase_preview=WHEELBASE_PREVIEW)


class _Given:
    """A road sampler that hands out given roads in order (one per truck reset)."""

    def __init__(self, roads: Sequence[Any]) -> None:
        self._roads = iter(roads)

    def sample(self, rng: np.random.Generator) -> Any:
        return next(self._roads)


def replay(env: Any, roads: Sequence[Any], actions: np.ndarray) -> dict[str, np.ndarray]:
    """The signals of recorded episodes at every RK4 step (``physics.simulate``).

    Args:
        env: What the episodes ran in: a half-truck env or its core (its ``config``,
            ``truck`` and ``valve``).
        roads: The road of each episode.
        actions: The normalised actions sent (N, n_steps, 2), front then rear.

    Returns:
        ``hps_gym.half_truck.physics.simulate``'s dict: ``t`` (n,) and each signal (N, n),
        sampled at t = m h, m = 0 ... n_steps * substeps.
    """
    cfg = env.config
    areas = np.stack([valve_schedule(env, actions[:, :, k]) for k in range(2)], axis=1)
    return hphys.simulate([env.truck] * len(roads), list(roads), cfg.duration,
                          dt=cfg.dt / cfg.substeps, substeps=1, orifice_area=areas)


def _replay_metrics(core: Any, roads: Sequence[Any], actions: np.ndarray,
                    scenarios: Sequence[Scenario]) -> list[dict[str, float]]:
    """1 kHz metrics of each truck (see the module), REPLAY_CHUNK trucks at a time."""
    fs = core.config.substeps / core.config.dt
    truck = core.truck
    n_ax = truck.struts_per_axle
    out: list[dict[str, float]] = []
    for lo in range(0, len(scenarios), REPLAY_CHUNK):
        hi = min(lo + REPLAY_CHUNK, len(scenarios))
        sim = replay(core, roads[lo:hi], actions[lo:hi])
        for j, s in enumerate(scenarios[lo:hi]):
            k0 = int(round(s.warmup * fs))
            row: dict[str, float] = {}
            for ax, car in zip(AXLES, (truck.front, truck.rear)):
                sig = {"body_acc": sim[f"body_acc_{ax}"][j],
                       "tire_force": sim[f"tire_force_{ax}"][j] / n_ax,  # one side's tire
                       "deflection": sim[f"deflection_{ax}"][j],
                       "orifice_area": sim[f"orifice_area_{ax}"][j]}
                m = episode_metrics(sig, fs, car, core.valve.a_max, s.warmup)
                row.update({f"{k}_{ax}": v for k, v in m.items()})
            seat = episode_metrics({**sig, "body_acc": sim["seat_acc"][j]}, fs, truck.rear,
                                   core.valve.a_max, s.warmup)
            row["aw_rms"], row["vdv"] = seat["aw_rms"], seat["vdv"]
            row["dlc"] = 0.5 * (row["dlc_front"] + row["dlc_rear"])
            row["stops"] = row["stops_front"] + row["stops_rear"]
            row["lift_off"] = row["lift_off_front"] + row["lift_off_rear"]
            row["travel_peak"] = max(row["travel_peak_front"], row["travel_peak_rear"])
            row["valve_activity"] = 0.5 * (row["valve_activity_front"]
                                           + row["valve_activity_rear"])
            pitch = sim["pitch_acc"][j][k0:]
            row["pitch_acc_rms"] = float(np.sqrt(np.mean(pitch * pitch)))
            out.append(row)
    return out


def run_group(predictor: Any, scenarios: Sequence[Scenario], config: HalfTruckConfig,
              replay: bool = True) -> list[dict[str, Any]]:
    """One policy over scenarios sharing ``config`` (payload and duration), batched.

    Args:
        predictor: Has ``predict(obs (N, n_obs)) -> (actions (N, 2), state)``; one with a
            ``bind(core)`` method is bound to the trucks' HalfCore after the reset (a
            full-state controller, e.g. :class:`hps_gym.optimal.half_truck.HalfTruckMPCBatch`).
        scenarios: The episodes (their roads; payload and duration are ``config``'s).
        config: The env (:func:`env_config`).
        replay: Compute the 1 kHz metrics (else only the return, its terms and the 100 Hz
            seat Wk RMS).

    Returns:
        One dict per scenario: ``return``, ``return_<term>`` (:data:`TERMS`),
        ``aw_rms_100hz`` and (``replay``) the metrics of the module.

    Raises:
        RuntimeError: an episode terminated early (the evaluation env sets no
            ``terminate_on``).
    """
    from hps_gym.envs.road_dist import road_sampler
    from hps_gym.half_truck.core import HalfCore

    n = len(scenarios)
    core = HalfCore(config, n)
    rngs = [np.random.default_rng(s.seed) for s in scenarios]
    roads = [road_sampler(s.road, config.duration).sample(rng)
             for s, rng in zip(scenarios, rngs)]
    _, obs = core.reset(range(n), rngs, _Given(roads))
    if callable(getattr(predictor, "bind", None)):  # a full-state controller reads the trucks
        predictor.bind(core)
    steps = config.n_steps
    actions = np.empty((n, steps, 2))
    seat = np.zeros((n, steps + 1))  # at rest at t = 0, then every step
    ret = np.zeros(n)
    terms = np.zeros((len(TERMS), n))
    cols = [_COL[f"reward_{t}"] for t in TERMS]
    for k in range(steps):
        act, _ = predictor.predict(obs, deterministic=True)
        actions[:, k] = np.asarray(act, dtype=np.float64).reshape(n, 2)
        obs = core.step(actions[:, k])
        ret += core.res[:, kernels.R_REWARD]
        terms += core.res[:, cols].T
        seat[:, k + 1] = core.sig[:, _SEAT]
        if core.res[:, kernels.R_TERMINATED].any():
            raise RuntimeError("an evaluation episode terminated early; the evaluation env "
                               "must not set terminate_on")
    fs = 1.0 / config.dt
    rows = [{"return": float(ret[i]),
             **{f"return_{t}": float(terms[j, i]) for j, t in enumerate(TERMS)},
             "aw_rms_100hz": wk_rms(seat[i], fs, s.warmup)} for i, s in enumerate(scenarios)]
    if replay:
        for row, m in zip(rows, _replay_metrics(core, roads, actions, scenarios)):
            row.update(m)
    return rows


def _ids(s: Scenario, plant: str) -> dict[str, Any]:
    return {"plant": plant, "family": s.family, "road": s.road_name, "axle": s.axle,
            "load": s.load, "case": s.case, "seed": s.seed}


OBSERVATION_KEYS = ("preview", "wheelbase_preview", "strut_pressure", "velocity_filter_tau")
"""The env keywords a policy's ``env_kwargs`` may set in its episodes' env: what it
observes (the reward, the truck and the valve stay the evaluation's)."""


def policy_config(pol: Policy, config: HalfTruckConfig) -> HalfTruckConfig:
    """The env a policy runs in: ``config`` with the policy's observation keywords
    (:data:`OBSERVATION_KEYS` of ``pol.env_kwargs``, e.g. an agent's strut pressures).

    Raises:
        ValueError: ``pol.env_kwargs`` sets another key (naming it and the valid ones).
    """
    extra = dict(pol.env_kwargs)
    bad = sorted(set(extra) - set(OBSERVATION_KEYS))
    if bad:
        raise ValueError(f"policy {pol.key!r}: env keyword(s) {bad} would change the "
                         f"episode; a policy may set only {list(OBSERVATION_KEYS)}")
    return dataclasses.replace(config, **extra) if extra else config


def run(policies: Sequence[Policy], scenarios: Sequence[Scenario], plant: str,
        progress: bool = True, replay: bool = True) -> list[dict[str, Any]]:
    """Every policy over every scenario on one plant; ``policy.make(config)`` builds its
    predictor for each env (payload and duration) it runs in, that env observing what the
    policy's ``env_kwargs`` ask for (:func:`policy_config`).

    Returns:
        One row per policy and scenario: identifiers (controller, label, plant, family,
        road, axle, load, case, seed) and :func:`run_group`'s results.
    """
    groups: dict[tuple, list[Scenario]] = {}
    for s in scenarios:
        groups.setdefault((repr(s.load), s.duration), []).append(s)
    rows: list[dict[str, Any]] = []
    t0 = time.perf_counter()
    for k, pol in enumerate(policies, start=1):
        t1 = time.perf_counter()
        for group in groups.values():
            config = policy_config(pol, env_config(plant, group[0].load, group[0].duration))
            res = run_group(pol.make(config), group, config, replay)
            rows += [{"controller": pol.key, "label": pol.label, **_ids(s, plant), **r}
                     for s, r in zip(group, res)]
        if progress:
            print(f"hps-gym evaluate --model half_truck: {plant}: [{k}/{len(policies)}] "
                  f"{pol.label:<40} {len(scenarios):>4} episodes "
                  f"{time.perf_counter() - t1:6.1f} s (total {time.perf_counter() - t0:6.1f} s)",
                  file=sys.stderr, flush=True)
    return rows
