"""What each kind of controller needs at run time, and its compute per control step.

One episode of the same scenario (the paper plant's front strut, full, ISO 8608 class D
at 12 m/s, 2 s) for each kind: the plant's best law on the validation roads, a shipped
RL agent, the policy distilled from the fast MPC (``hps-gym distill``), the fast MPC
(Gauss-Newton SQP) and the IPOPT MPC, both with preview. Each
``predict`` is timed on its own (the whole call: the agent's observation
normalisation, the MPC's state read and its solve), beside the env's own ``step`` in
the same run, the peer that makes the figures comparable across machines.

    NUMBA_NUM_THREADS=1 OMP_NUM_THREADS=1 python scripts/controller_cost.py
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

__all__ = ["KINDS", "Cost", "measure", "table"]

ENV_KWARGS = {"plant": "paper", "axle": "front", "load": "full", "duration": 2.0}
ROAD = {"type": "iso8608", "class": "D", "speed": 12.0, "seed": 0}
AGENT = "sensors-v2"
DISTILLED = "distill-preview"


@dataclass(frozen=True)
class Kind:
    """A kind of controller and what it needs at run time."""

    name: str
    sensors: str
    preview: str
    model: str


KINDS = {
    "law": Kind("classical law (best on validation)", "the env's sensors", "no",
                "what the law reads (its report's `knows`)"),
    "agent": Kind(f"RL agent (`{AGENT}`, an MLP)", "the env's sensors and strut pressure",
                  "no", "none (learned)"),
    "distilled": Kind(f"distilled MPC (`{DISTILLED}`, an MLP)",
                      "the env's sensors and strut pressure, the last 4 observations",
                      "road height 0-0.2 s ahead (5 points)", "none (learned from the MPC)"),
    "sqp": Kind("fast MPC (Gauss-Newton SQP, 3 QPs a step)", "the plant's full state",
                "the road over 0.2 s", "the env's equations (smoothed), the reward scales"),
    "ipopt": Kind("IPOPT MPC", "the plant's full state", "the road over 0.2 s",
                  "the env's equations (smoothed), the reward scales"),
}


@dataclass(frozen=True)
class Cost:
    """Compute per control step of one controller on the episode [us].

    Attributes:
        kind: A key of :data:`KINDS`.
        label: The controller.
        p50, p99, max: Percentiles of its ``predict`` time (after the first call).
        env_p50: Median ``env.step`` time in the same episode.
        episode_return: Its return on the episode.
        model: What it knows of the plant.
    """

    kind: str
    label: str
    p50: float
    p99: float
    max: float
    env_p50: float
    episode_return: float
    model: str


def _episode(make: Callable[[Any], Any], env_kwargs: dict[str, Any]) -> tuple[np.ndarray,
                                                                                 np.ndarray,
                                                                                 float]:
    import gymnasium as gym

    import hps_gym  # noqa: F401 - registers the env

    env = gym.make("HPSQuarterCar-v0", **ENV_KWARGS, **env_kwargs)
    obs, _ = env.reset(seed=0, options={"road": ROAD})
    policy = make(env)
    t_pol, t_env, total, done = [], [], 0.0, False
    while not done:
        t0 = time.perf_counter()
        action, _ = policy.predict(obs, deterministic=True)
        t1 = time.perf_counter()
        obs, r, terminated, truncated, _ = env.step(action)
        t_env.append(time.perf_counter() - t1)
        t_pol.append(t1 - t0)
        total, done = total + float(r), terminated or truncated
    env.close()
    return np.asarray(t_pol[1:]) * 1e6, np.asarray(t_env[1:]) * 1e6, total


def _controllers(kinds: Sequence[str]) -> list[tuple[str, str, Callable[[Any], Any],
                                                       dict[str, Any], str]]:
    from hps_gym.analysis.main_job import agent_policy, best_law, classical_policies

    out = []
    for kind in kinds:
        if kind == "law":
            key = best_law(ENV_KWARGS["plant"])
            pol = next(p for p in classical_policies(ENV_KWARGS["plant"], [key], extras=False)
                       if p.key == key)
            out.append((kind, pol.label, pol.make, {}, pol.knows))
        elif kind in ("agent", "distilled"):
            pol = agent_policy(AGENT if kind == "agent" else DISTILLED)
            kw = {k: v for k, v in pol.env_kwargs.items() if k != "reward"}
            out.append((kind, pol.label, pol.make, kw, KINDS[kind].model))
        else:
            from hps_gym.optimal import MPC

            out.append((kind, KINDS[kind].name,
                        lambda env, s=kind: MPC(env, horizon=20, preview=True, solver=s,
                                                compiled=True), {}, KINDS[kind].model))
    return out


def measure(kinds: Sequence[str] = tuple(KINDS)) -> list[Cost]:
    """One episode of each kind (:data:`KINDS`), timed step by step."""
    costs = []
    for kind, label, make, kw, model in _controllers(kinds):
        pol, env, ret = _episode(make, kw)
        costs.append(Cost(kind, label, float(np.percentile(pol, 50)),
                          float(np.percentile(pol, 99)), float(pol.max()),
                          float(np.percentile(env, 50)), ret, model))
    return costs


def table(costs: Sequence[Cost]) -> list[str]:
    """Markdown: what each kind needs and its compute per step (also in env steps)."""
    lines = ["| controller | sensors | preview | model | return | compute per step p50 / "
             "p99 / max [us] | p50 in env steps |", "|---|---|---|---|---|---|---|"]
    for c in costs:
        k = KINDS[c.kind]
        lines.append(f"| {c.label} | {k.sensors} | {k.preview} | {c.model} | "
                     f"{c.episode_return:.1f} | {c.p50:.0f} / {c.p99:.0f} / {c.max:.0f} | "
                     f"{c.p50 / c.env_p50:.1f} |")
    env = float(np.median([c.env_p50 for c in costs]))
    lines += ["", f"The env's own step: {env:.1f} us (median over the runs above)."]
    return lines
