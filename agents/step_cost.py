"""Step time of shipped agents, exported (numpy) and compiled, beside CartPole-v1's step.

One 2 s episode (paper plant, front strut, full, ISO 8608 class D at 12 m/s) per agent:
every ``predict`` on one observation is timed on its own, for
:class:`~agents.pretrained.ExportedPolicy` and for
:class:`~agents.compiled_policy.CompiledPolicy` side by side on the same observations, and
CartPole-v1's ``step`` through ``gym.make`` is timed in the same run as the peer that
makes the figures comparable across machines. Written to a JSON record with the load
average and the largest action difference between the two.

    python scripts/policy_step_cost.py --out docs/agents/distill/policy_step.json
"""

from __future__ import annotations

import argparse
import json
import os
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["measure", "main"]

AGENTS = ("distill-preview", "distill-preview-v2", "sensors-v2", "preview-v2")
ROAD = {"type": "iso8608", "class": "D", "speed": 12.0, "seed": 0}


def _pct(times: list[float]) -> dict[str, float]:
    us = np.asarray(times[1:]) * 1e6
    return {"p50": round(float(np.percentile(us, 50)), 2),
            "p99": round(float(np.percentile(us, 99)), 2)}


def _cartpole(n: int = 3000) -> dict[str, float]:
    import gymnasium as gym

    env = gym.make("CartPole-v1")
    env.reset(seed=0)
    times = []
    for _ in range(n):
        t0 = time.perf_counter()
        _, _, terminated, truncated, _ = env.step(0)
        times.append(time.perf_counter() - t0)
        if terminated or truncated:
            env.reset()
    return _pct(times)


def measure(names: Sequence[str] = AGENTS) -> dict[str, Any]:
    """The record: per agent (a shipped name or an exported folder) the exported and
    compiled step (p50, p99 [us]) and the largest action difference; CartPole-v1's step;
    the load average at the start."""
    import gymnasium as gym

    import hps_gym  # noqa: F401 - registers the env

    from .compiled_policy import CompiledPolicy
    from .pretrained import load, load_pretrained

    out: dict[str, Any] = {"load_1min": round(os.getloadavg()[0], 2), "agents": {}}
    for spec in names:
        folder = Path(spec)
        exported, name = (load(folder), folder.name) if folder.is_dir() else \
            (load_pretrained(spec), spec)
        compiled = CompiledPolicy(exported)
        kw = {k: v for k, v in exported.env_kwargs.items() if k != "reward"}
        env = gym.make("HPSQuarterCar-v0", **kw, road=ROAD, duration=2.0)
        obs, _ = env.reset(seed=0)
        compiled.predict(obs)  # compile (or load the cache) outside the timing
        exported.reset()
        compiled.reset()
        t_exp, t_comp, diff, done = [], [], 0.0, False
        while not done:
            t0 = time.perf_counter()
            a, _ = exported.predict(obs)
            t1 = time.perf_counter()
            b, _ = compiled.predict(obs)
            t2 = time.perf_counter()
            t_exp.append(t1 - t0)
            t_comp.append(t2 - t1)
            diff = max(diff, float(np.max(np.abs(a - b))))
            obs, _, terminated, truncated, _ = env.step(a)
            done = terminated or truncated
        env.close()
        out["agents"][name] = {"exported_us": _pct(t_exp), "compiled_us": _pct(t_comp),
                               "max_action_difference": diff, "steps": len(t_exp) - 1}
    out["cartpole_step_us"] = _cartpole()
    return out


def main(argv: Sequence[str] | None = None) -> int:
    """Measure and write the record (``--out``), printing it."""
    ap = argparse.ArgumentParser(prog="python scripts/policy_step_cost.py",
                                 description="step time of shipped agents")
    ap.add_argument("--out", type=Path, default=None, help="JSON record to write")
    ap.add_argument("--agents", default=",".join(AGENTS),
                    help="comma-separated shipped names or exported folders (a folder's "
                         "record is keyed by its name)")
    args = ap.parse_args(argv)
    record = measure([n for n in args.agents.split(",") if n])
    text = json.dumps(record, indent=1)
    if args.out:
        from hps_gym.files import write_atomic

        write_atomic(args.out, text + "\n")
    print(text)
    return 0
