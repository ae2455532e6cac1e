"""Batched rollouts of policies over scenarios in the vector env, with a 1 kHz replay.

Every policy (anything with SB3's ``predict``) runs in
:class:`hps_gym.envs.vector.HPSQuarterCarVectorEnv`: the scenarios of one axle,
load and duration are the cars of one vector env, stepped together. The env's
default reward is the benchmark objective (``docs/objective.md``): the episode
return and its named terms come from the env itself. A policy's ``env_kwargs`` can
set what it observes, never the reward.

Comfort and road-holding metrics come from signals at the integration step: each
episode's commanded openings are replayed through ``hps_gym.physics.simulate`` at
the RK4 step h = dt / substeps with the valve's lag and rate limit applied substep
by substep exactly as the env's kernel does, which reproduces the env's trajectory
(``tests/test_analysis.py`` checks it against the env's own 100 Hz signals).
"""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numba import njit

from hps_gym._numba_cache import bind_caches
from hps_gym.analysis.metrics import episode_metrics, wk_rms
from hps_gym.analysis.suite import Scenario
from hps_gym.physics import valve_step
from hps_gym.valve import area_of_action

__all__ = ["FixedActions", "Policy", "env_kwargs", "plants", "run", "run_group", "sweep",
           "sweep_openings"]

REPLAY_CHUNK = 16
"""Cars replayed per ``physics.simulate`` call (bounds the memory of the 1 kHz signals)."""
TERMS = ("comfort", "travel", "tire_load", "chatter", "termination")


@dataclass
class Policy:
    """A named policy to evaluate (a fixed opening, a classical law or an agent).

    Attributes:
        key: Identifier (``summary.csv``'s ``controller`` column).
        label: Human-readable name.
        make: ``make(env) -> object with predict``, called once per vector env.
        env_kwargs: Env keywords the policy needs (what it observes); ``reward`` is
            never taken from here.
        knows: What the controller knows (e.g. "exact plant, axle and load").
        kind: ``"passive"``, ``"fixed"``, ``"law"`` or ``"agent"``.
        gains: Its gains or opening, for the report.
        best: The plant's best law on the validation roads (the report's yardstick for
            the agents).
        trained_payloads: An agent whose training randomised the payload (so the
            held-out mid payload is not held out for it).
        plants: The plants the controller is made for (a plant's specialist, e.g. a
            residual over a law tuned on that plant); None: every plant.
    """

    key: str
    label: str
    make: Callable[[Any], Any]
    env_kwargs: Mapping[str, Any] = field(default_factory=dict)
    knows: str = ""
    kind: str = "law"
    gains: Mapping[str, Any] = field(default_factory=dict)
    best: bool = False
    trained_payloads: bool = False
    plants: tuple[str, ...] | None = None


class FixedActions:
    """A policy that holds one normalised action per car (a batch of fixed openings)."""

    def __init__(self, actions: Sequence[float]) -> None:
        self.actions = np.asarray(actions, dtype=np.float32).reshape(-1, 1)

    def predict(self, observation: Any, state: Any = None, episode_start: Any = None,
                deterministic: bool = True) -> tuple[np.ndarray, Any]:
        """The held actions (N, 1)."""
        return self.actions, state


def plants() -> tuple[str, ...]:
    """The plants the env offers (``hps_gym.params.PLANTS``)."""
    from hps_gym import params

    return tuple(params.PLANTS)


def env_kwargs(plant: str, axle: str, load: Any, duration: float,
               extra: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """Env keywords of one rollout: the policy's observation settings, the benchmark
    reward (the defaults), the plant, axle, load and duration.

    Raises:
        ValueError: ``plant`` is not one the env offers.
    """
    if plant not in plants():
        raise ValueError(f"plant={plant!r} is not one of {list(plants())}")
    out = {k: v for k, v in dict(extra or {}).items() if k != "reward"}
    out.update(axle=axle, load=load, duration=duration, plant=plant)
    return out


_VECS: dict[Any, Any] = {}


def _vector_env(kwargs: Mapping[str, Any], n: int, n_threads: int) -> Any:
    from hps_gym.envs.vector import HPSQuarterCarVectorEnv

    key = (repr(sorted(kwargs.items())), n, n_threads)
    if key not in _VECS:
        if len(_VECS) > 32:
            _VECS.clear()
        _VECS[key] = HPSQuarterCarVectorEnv(num_envs=n, n_threads=n_threads, **kwargs)
    return _VECS[key]


@njit(cache=True)
def _valve_schedule(actions, a_c, log_r, alpha, max_da, nsub, out):
    """Orifice area of every RK4 substep (the env kernel's valve, substep by substep).

    actions (N, K) normalised commands; out (N, K * nsub + 1): column m is the area
    held over RK4 step m (the last column repeats the final area).
    """
    n, k_steps = actions.shape
    for i in range(n):
        a = a_c
        m = 0
        for k in range(k_steps):
            cmd = area_of_action(actions[i, k], a_c, log_r)
            for _ in range(nsub):
                a = valve_step(a, cmd, alpha, max_da)
                out[i, m] = a
                m += 1
        out[i, m] = a


def valve_schedule(venv: Any, actions: np.ndarray) -> np.ndarray:
    """Orifice area [m^2] of every RK4 substep of a vector env's cars for recorded
    normalised actions (N, n_steps): (N, n_steps * substeps + 1) (its public ``valve``)."""
    v = venv.valve
    nsub = venv.config.substeps
    a = np.ascontiguousarray(actions, dtype=np.float64)
    sched = np.empty((a.shape[0], a.shape[1] * nsub + 1))
    _valve_schedule(a, v.a_center, v.log_ratio, v.alpha, v.max_da, nsub, sched)
    return sched


def replay(venv: Any, roads: Sequence[Any], actions: np.ndarray) -> dict[str, np.ndarray]:
    """The signals of recorded episodes at every RK4 step (``physics.simulate``).

    Args:
        venv: The vector env the episodes ran in (its car, valve and step).
        roads: The road of each episode (``venv.roads`` right after the reset).
        actions: The normalised actions sent to the env (N, n_steps).

    Returns:
        ``physics.simulate``'s dict: ``t`` (n,) and each signal (N, n), sampled at
        t = m h, m = 0 ... n_steps * substeps.
    """
    from hps_gym import physics

    cfg = venv.config
    return physics.simulate([venv.car] * len(roads), list(roads), cfg.duration,
                            dt=cfg.dt / cfg.substeps, substeps=1,
                            orifice_area=valve_schedule(venv, actions))


def _replay_metrics(venv: Any, roads: Sequence[Any], actions: np.ndarray,
                    scenarios: Sequence[Scenario]) -> list[dict[str, float]]:
    """1 kHz metrics of each car, replayed REPLAY_CHUNK cars at a time."""
    out: list[dict[str, float]] = []
    fs = venv.config.substeps / venv.config.dt
    for lo in range(0, len(scenarios), REPLAY_CHUNK):
        hi = min(lo + REPLAY_CHUNK, len(scenarios))
        sim = replay(venv, roads[lo:hi], actions[lo:hi])
        for j, s in enumerate(scenarios[lo:hi]):
            sig = {k: sim[k][j] for k in ("body_acc", "tire_force", "deflection",
                                          "orifice_area")}
            out.append(episode_metrics(sig, fs, venv.car, venv.valve.a_max, s.warmup))
    return out


def run_group(predictor: Any, scenarios: Sequence[Scenario], kwargs: Mapping[str, Any],
              n_threads: int = 1, replay: bool = True) -> list[dict[str, Any]]:
    """Run one policy over scenarios sharing the env keywords, in one vector env.

    Car i is reset with seed ``scenarios[i].seed`` on its own road and all cars are
    stepped together with batched ``predict``.

    Args:
        predictor: Has ``predict(obs (N, n_obs)) -> (actions (N, 1), state)``.
        scenarios: The episodes (axle, load and duration as in ``kwargs``).
        kwargs: Env keywords (:func:`env_kwargs`).
        n_threads: Threads of the vector env.
        replay: Compute the 1 kHz metrics (else only the return and the 100 Hz Wk RMS).

    Returns:
        One dict per scenario: ``return`` (the episode return), ``return_<term>``,
        ``aw_rms_100hz`` and (``replay``) the :data:`~hps_gym.analysis.metrics.METRICS`.
    """
    n = len(scenarios)
    venv = _vector_env(kwargs, n, n_threads)
    obs, _ = venv.reset(seed=[s.seed for s in scenarios], options={"road": scenarios[0].road})
    for i in range(1, n):
        mask = np.zeros(n, dtype=bool)
        mask[i] = True
        obs, _ = venv.reset(options={"road": scenarios[i].road, "reset_mask": mask})
    roads = list(venv.roads)
    steps = venv.config.n_steps
    actions = np.empty((n, steps))
    acc = np.empty((n, steps))
    ret = np.zeros(n)
    terms = np.zeros((len(TERMS), n))
    for k in range(steps):
        act, _ = predictor.predict(obs, deterministic=True)
        act = np.asarray(act)
        actions[:, k] = act.reshape(n)
        obs, rewards, terminated, truncated, infos = venv.step(act)
        src = infos["final_info"] if (terminated | truncated).any() else infos
        acc[:, k] = src["body_acc"]
        ret += rewards
        for j, t in enumerate(TERMS):
            terms[j] += src[f"reward_{t}"]
        if terminated.any():
            raise RuntimeError("an evaluation episode terminated early; the evaluation env "
                               "must not set terminate_on")
    fs = 1.0 / venv.config.dt
    rows = []
    for i, s in enumerate(scenarios):
        body = np.concatenate([[0.0], acc[i]])  # at rest at t = 0, then every step
        rows.append({"return": float(ret[i]),
                     **{f"return_{t}": float(terms[j, i]) for j, t in enumerate(TERMS)},
                     "aw_rms_100hz": wk_rms(body, fs, s.warmup)})
    if replay:
        for row, m in zip(rows, _replay_metrics(venv, roads, actions, scenarios)):
            row.update(m)
    return rows


def _groups(scenarios: Sequence[Scenario]) -> dict[tuple, list[int]]:
    groups: dict[tuple, list[int]] = {}
    for i, s in enumerate(scenarios):
        groups.setdefault((s.axle, s.load, s.duration), []).append(i)
    return groups


def _ids(s: Scenario, plant: str) -> dict[str, Any]:
    return {"plant": plant, "family": s.family, "road": s.road_name, "axle": s.axle,
            "load": s.load, "case": s.case, "seed": s.seed}


def run(policies: Sequence[Policy], scenarios: Sequence[Scenario], plant: str = "paper",
        n_threads: int = 1, progress: bool = True, replay: bool = True
        ) -> list[dict[str, Any]]:
    """Run every policy over every scenario on one plant (``replay``: with the 1 kHz
    metrics, see :func:`run_group`).

    Returns:
        One row per policy and scenario: identifiers (controller, label, plant,
        family, road, axle, load, case, seed) and the :func:`run_group` results.
    """
    rows: list[dict[str, Any]] = []
    t0 = time.perf_counter()
    for k, pol in enumerate(policies, start=1):
        t1 = time.perf_counter()
        for (axle, load, duration), idx in _groups(scenarios).items():
            group = [scenarios[i] for i in idx]
            kwargs = env_kwargs(plant, axle, load, duration, pol.env_kwargs)
            venv = _vector_env(kwargs, len(group), n_threads)
            res = run_group(pol.make(venv), group, kwargs, n_threads, replay)
            rows += [{"controller": pol.key, "label": pol.label, **_ids(s, plant), **r}
                     for s, r in zip(group, res)]
        if progress:
            total = time.perf_counter() - t0
            _note(f"{plant}: [{k}/{len(policies)}] {pol.label:<34} {len(scenarios):>4} episodes "
                  f"{time.perf_counter() - t1:6.1f} s (total {total:6.1f} s, "
                  f"{_eta(total, k, len(policies))})")
    return rows


def _eta(elapsed: float, done: int, total: int) -> str:
    """``about N s left`` from the mean time per finished item."""
    left = elapsed / done * (total - done) if done else math.nan
    return "done" if done >= total else f"about {left:.0f} s left"


SWEEP_INSIDE = 13
"""Fixed openings of the frontier sweep inside the valve's range (log-spaced, both ends)."""
SWEEP_PAST = ((1.19, 1.41), (1.41, 2.0))
"""Diameter factors of the sweep's openings past the hard end (d_min / f) and past the
soft end (d_max x f) of the valve's range: the reference part of the passive curve."""


def sweep_openings(config: Any = None) -> list[tuple[float, dict[str, float]]]:
    """(diameter [m], valve-range keywords) of every opening of the frontier sweep.

    The openings inside the range keep the env's valve range (their returns are the
    benchmark objective); those past an end get a range that reaches them.
    """
    from hps_gym.envs.config import EnvConfig

    c = config or EnvConfig()
    lo, hi = c.valve_min_diameter, c.valve_max_diameter
    out = [(float(d), {}) for d in np.geomspace(lo, hi, SWEEP_INSIDE)]
    hard, soft = SWEEP_PAST
    out += [(lo / f, {"valve_min_diameter": lo / max(hard), "valve_max_diameter": hi})
            for f in hard]
    out += [(hi * f, {"valve_min_diameter": lo, "valve_max_diameter": hi * max(soft)})
            for f in soft]
    return sorted(out, key=lambda t: t[0])


def sweep(scenarios: Sequence[Scenario], plant: str = "paper", n_threads: int = 1,
          progress: bool = True) -> list[dict[str, Any]]:
    """The passive frontier: the fixed openings of :func:`sweep_openings` over every
    scenario, batched (every opening with the same valve range in one vector env per
    axle, load and duration; RK4 substeps raised where the smallest opening needs it,
    ``physics.max_stable_step``).

    Returns:
        Rows like :func:`run`'s with ``controller = "sweep"``, ``diameter`` [m] and
        ``inside`` (the opening is inside the env's valve range). The return of an
        opening past the range is NaN: its env normalises the reward by another
        action-0 orifice.
    """
    rows: list[dict[str, Any]] = []
    t0 = time.perf_counter()
    by_range: dict[tuple, list[float]] = {}
    for d, valve in sweep_openings():
        by_range.setdefault(tuple(sorted(valve.items())), []).append(d)
    groups = _groups(scenarios)
    n_parts, part = len(by_range) * len(groups), 0
    for valve_items, ds in by_range.items():
        valve = dict(valve_items)
        for (axle, load, duration), idx in groups.items():
            group = [scenarios[i] for i in idx]
            extra = dict(valve)
            if valve:
                extra["substeps"] = _substeps(plant, axle, load, valve)
            kwargs = env_kwargs(plant, axle, load, duration, extra)
            venv = _vector_env(kwargs, len(group) * len(ds), n_threads)
            acts = [float(np.clip(venv.valve.action(math.pi * d * d / 4.0), -1.0, 1.0))
                    for d in ds]
            batch = [s for _ in ds for s in group]
            res = run_group(FixedActions(np.repeat(acts, len(group))), batch, kwargs, n_threads)
            for j, (s, r) in enumerate(zip(batch, res)):
                if valve:
                    r = {**r, **{k: float("nan") for k in r if k.startswith("return")}}
                rows.append({"controller": "sweep", "label": "fixed opening",
                             "diameter": ds[j // len(group)], "inside": not valve,
                             **_ids(s, plant), **r})
            part += 1
            if progress:
                elapsed = time.perf_counter() - t0
                _note(f"{plant}: frontier sweep [{part}/{n_parts}] {len(ds)} openings x "
                      f"{len(group)} episodes ({axle} {load}, {duration:g} s) "
                      f"{elapsed:6.1f} s, {_eta(elapsed, part, n_parts)}")
    if progress:
        _note(f"{plant}: frontier sweep, {len(sweep_openings())} openings x {len(scenarios)} "
              f"episodes {time.perf_counter() - t0:6.1f} s")
    return rows


def _substeps(plant: str, axle: str, load: Any, valve: Mapping[str, float]) -> int:
    """Smallest RK4 substep count >= the default that is stable at the valve range's
    smallest opening."""
    from hps_gym import physics
    from hps_gym.envs.config import EnvConfig
    from hps_gym.params import circle_area

    base = EnvConfig()
    probe = dict(axle=axle, load=load, plant=plant)
    car = EnvConfig.coerce(**probe).car()
    h_max = physics.max_stable_step(car, circle_area(valve["valve_min_diameter"]))
    return max(base.substeps, math.ceil(base.dt / h_max))


def _note(msg: str) -> None:
    print(f"hps-gym evaluate: {msg}", file=sys.stderr, flush=True)


# the valve kernel inlines physics.valve_step and the valve map: recompile it when they change.
bind_caches(globals(), __name__, ("hps_gym.physics", "hps_gym.valve"))
