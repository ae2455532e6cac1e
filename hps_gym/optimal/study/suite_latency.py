"""The fast MPC on the benchmark's own episodes: its latency and return per road family.

The ceiling study's scenarios are 2-5 s long and start from rest; a deployed controller
runs on long, varied roads. :func:`measure` runs the fast MPC
(``hps_gym.optimal.MPC(solver="sqp", preview=...)``, its defaults) on ``per_family``
episodes of each family of the evaluation suite (sine, bump, ISO 8608) and of the
held-out family, cut to ``duration`` seconds, on each plant, and times every ``predict``
(the whole call, after the episode's first step, which builds the solver). Beside its
return it records the passive strut's on the same episode (the objective's reference).
The IPOPT MPC is not run here: at 0.2-0.8 s a step, one 10 s episode takes several
minutes (docs/optimal-control.md, "What each kind of controller needs at run time").

    NUMBA_NUM_THREADS=1 OMP_NUM_THREADS=1 python scripts/fast_mpc_latency.py \\
        --out docs/optimal/fast_mpc_latency.json
"""

from __future__ import annotations

import os
import time
from collections.abc import Sequence
from typing import Any

import numpy as np

__all__ = ["FAMILIES", "episodes", "measure", "render"]

FAMILIES = ("sine", "bump", "iso", "heldout")
"""The suite's families the latency is measured on."""


def episodes(per_family: int = 2) -> list[Any]:
    """The first ``per_family`` scenarios of each family with distinct strut and load
    (evaluation suite, then the held-out family)."""
    from hps_gym.analysis.suite import evaluation_suite, heldout_scenarios

    if int(per_family) != per_family or per_family < 1:
        raise ValueError(f"per_family={per_family!r} must be a positive integer")
    pool = [*evaluation_suite(), *heldout_scenarios()]
    out = []
    for fam in FAMILIES:
        seen: set[tuple[str, Any]] = set()
        for s in pool:
            if s.family == fam and (s.axle, s.load) not in seen and len(seen) < per_family:
                seen.add((s.axle, s.load))
                out.append(s)
    return out


def _episode(plant: str, scenario: Any, duration: float, policy: str, preview: bool
             ) -> dict[str, Any]:
    import gymnasium as gym

    from hps_gym.analysis.rollout import env_kwargs
    from hps_gym.optimal import MPC

    env = gym.make("HPSQuarterCar-v0", **env_kwargs(plant, scenario.axle, scenario.load,
                                                      duration))
    obs, _ = env.reset(seed=scenario.seed, options={"road": scenario.road})
    mpc = MPC(env, preview=preview) if policy == "mpc" else None
    a_passive = np.array([env.unwrapped.a_passive], dtype=np.float32)
    total, done, t0 = 0.0, False, time.perf_counter()
    while not done:
        action = mpc.predict(obs)[0] if mpc is not None else a_passive
        obs, r, terminated, truncated, _ = env.step(action)
        total, done = total + float(r), terminated or truncated
    env.close()
    out: dict[str, Any] = {"return": total, "wall_s": time.perf_counter() - t0,
                           "dt_ms": env.unwrapped.config.dt * 1e3}
    if mpc is not None:
        out["step_ms"] = [round(t * 1e3, 4) for t in mpc.step_times[1:]]
        out["failed_steps"] = sum(s != "Finite" for s in mpc.statuses)
    return out


def measure(plants: Sequence[str] = ("paper", "field"), per_family: int = 2,
            duration: float = 10.0, preview: bool = True) -> dict[str, Any]:
    """Run the fast MPC and the passive strut on the episodes of :func:`episodes`.

    Returns:
        A JSON-ready record: the settings, the load average at the start and end, and per
        episode its plant, family, road, strut and load, both returns and the fast MPC's
        step times [ms] after the first step.
    """
    if duration <= 0:
        raise ValueError(f"duration={duration!r} must be positive (seconds)")
    rows = []
    load0 = os.getloadavg()[0]
    for plant in plants:
        for s in episodes(per_family):
            mpc = _episode(plant, s, duration, "mpc", preview)
            passive = _episode(plant, s, duration, "passive", preview)
            rows.append({"plant": plant, "family": s.family, "road": s.road_name,
                         "axle": s.axle, "load": s.load, "passive_return": passive["return"],
                         "mpc_return": mpc["return"], "failed_steps": mpc["failed_steps"],
                         "dt_ms": mpc["dt_ms"], "step_ms": mpc["step_ms"]})
    return {"controller": f"MPC(solver='sqp', preview={preview})", "duration_s": duration,
            "per_family": per_family, "load_1min_start": round(load0, 2),
            "load_1min_end": round(os.getloadavg()[0], 2), "episodes": rows}


def _pct(v: Sequence[float], q: float) -> float:
    return float(np.percentile(np.asarray(v, float), q))


def render(record: dict[str, Any]) -> str:
    """The record as a Markdown table, one row per episode and one over all steps."""
    rows = record["episodes"]
    lines = [f"Fast MPC (`{record['controller']}`, defaults: horizon 20, 3 QPs a step) on "
             f"{record['per_family']} suite episodes per family and plant, cut to "
             f"{record['duration_s']:g} s; every `predict` after the first step timed; load "
             f"average {record['load_1min_start']} at the start, {record['load_1min_end']} "
             "at the end (2 cores). Objective: 100 (R - R_passive) / |R_passive|.", "",
             "| plant | family | road | strut | passive return | MPC return | objective | "
             "failed steps | p50 [ms] | p99 [ms] | max [ms] | RTF |",
             "|" + "---|" * 12]
    for r in rows:
        t = r["step_ms"]
        obj = 100 * (r["mpc_return"] - r["passive_return"]) / abs(r["passive_return"])
        lines.append(f"| {r['plant']} | {r['family']} | {r['road']} | {r['axle']} "
                     f"{r['load']} | {r['passive_return']:.1f} | {r['mpc_return']:.1f} | "
                     f"{obj:+.1f} | {r['failed_steps']} | {_pct(t, 50):.2f} | "
                     f"{_pct(t, 99):.2f} | {max(t):.2f} | {np.mean(t) / r['dt_ms']:.2f} |")
    steps = [t for r in rows for t in r["step_ms"]]
    lines += ["", f"All {len(steps):,} steps of the {len(rows)} episodes: p50 "
              f"{_pct(steps, 50):.2f} ms, p99 {_pct(steps, 99):.2f} ms, max {max(steps):.2f} ms; "
              f"{sum(t > r['dt_ms'] for r in rows for t in r['step_ms'])} steps over the "
              "control interval."]
    return "\n".join(lines) + "\n"
