"""Paired comparison of an exported (residual) agent with a tuned law on the validation split.

Runs the agent, the law and the passive strut on one plant's validation scenarios
(:func:`hps_gym.analysis.suite.validation_scenarios`) with the benchmark's rollout
(:func:`hps_gym.analysis.rollout.run`), and reports the agent's objective minus the
law's [% points], paired per episode (same road, strut, load and seed):

* on the selection seeds (0, 1: the seeds the training run picked its model on, so
  biased upwards) and on the seeds the selection never saw (2 .. ``--seeds`` - 1);
* a 95 % Student-t interval over the paired episodes (n = episodes) and, as the
  benchmark states it, over the per-seed means (n = seeds);
* the residual's typical size on those episodes: RMS and mean |scale * pi(obs)|, and the
  share of steps where it exceeds 0.05 (action units; the law's two openings are about
  1 apart).

Usage::

    python scripts/residual_compare.py --agent agents/pretrained/residual-paper \\
        --law mixed_sh_add --plant paper --seeds 6 --out docs/agents/v3/compare_paper.json
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
from scipy import stats

from hps_gym import controllers
from hps_gym.analysis import rollout, statistics, suite


def t_interval(x: list[float]) -> dict[str, float]:
    """Mean, 95 % Student-t interval and n of independent values."""
    a = np.asarray(x, dtype=float)
    m = float(a.mean())
    h = float(stats.t.ppf(0.975, a.size - 1) * a.std(ddof=1) / math.sqrt(a.size)) \
        if a.size > 1 else math.nan
    return {"mean": round(m, 4), "lo": round(m - h, 4), "hi": round(m + h, 4), "n": int(a.size)}


class Recorder:
    """Wraps an exported residual agent; records |scale * correction| per step."""

    def __init__(self, agent: Any) -> None:
        self.agent = agent
        self.sizes: list[np.ndarray] = []

    def predict(self, obs: np.ndarray, state: Any = None, episode_start: Any = None,
                deterministic: bool = True) -> tuple[np.ndarray, Any]:
        """The agent's action; the correction's size is recorded."""
        if hasattr(self.agent, "correction"):
            self.sizes.append(np.abs(self.agent.law.scale
                                     * np.asarray(self.agent.correction(obs))).reshape(-1))
        return self.agent.predict(obs)

    def for_env(self, env: Any) -> Recorder:
        """The recorder of the agent bound to ``env``'s car (its ``for_env``), sharing
        this one's record."""
        from hps_gym.analysis.candidates import bind

        out = Recorder(bind(self.agent, env))
        out.sizes = self.sizes
        return out


def compare(agent_path: str, law: str, plant: str, seeds: int) -> dict[str, Any]:
    """The paired comparison (see the module docstring)."""
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
    from agents.pretrained import load

    agent = load(agent_path)
    rec = Recorder(agent)
    obs_kw = {k: v for k, v in agent.env_kwargs.items()
              if k in ("observation", "strut_pressure", "preview")}
    policies = [
        rollout.Policy("passive", "passive", lambda env: controllers.make_controller(
            "passive", env)),
        rollout.Policy(law, law, lambda env: controllers.make_controller(law, env)),
        rollout.Policy("agent", "agent", rec.for_env, env_kwargs=obs_kw, kind="agent"),
    ]
    scenarios = suite.validation_scenarios(seeds)
    t0 = time.perf_counter()
    rows = rollout.run(policies, scenarios, plant, progress=False, replay=False)
    wall = time.perf_counter() - t0
    by = {(r["controller"], r["case"], int(r["seed"])): r for r in rows}
    out: dict[str, Any] = {"agent": agent_path, "law": law, "plant": plant,
                           "scenarios": f"hps_gym.analysis.suite.validation_scenarios({seeds})",
                           "wall_time_s": round(wall, 1)}
    for name, keep in (("selection_seeds_0_1", lambda s: s < 2),
                       ("unseen_seeds", lambda s: s >= 2), ("all_seeds", lambda s: True)):
        diffs, fam = [], {}
        obj_agent, obj_law = [], []
        for (c, case, s), r in by.items():
            if c != "agent" or not keep(s):
                continue
            p, lw = by[("passive", case, s)], by[(law, case, s)]
            a = statistics.objective_pair(r, p)
            b = statistics.objective_pair(lw, p)
            diffs.append(a - b)
            obj_agent.append(a)
            obj_law.append(b)
            fam.setdefault(str(r["road"]).split(" ")[1], []).append(a - b)
        if not diffs:
            continue
        sub = [r for r in rows if keep(int(r["seed"]))]
        per_seed = statistics.paired_difference(sub, "agent", law)
        out[name] = {
            "agent_objective": round(float(np.mean(obj_agent)), 4),
            "law_objective": round(float(np.mean(obj_law)), 4),
            "paired_difference_over_episodes": t_interval(diffs),
            "paired_difference_over_seeds": {
                "mean": round(float(per_seed.mean), 4), "lo": round(float(per_seed.low), 4),
                "hi": round(float(per_seed.high), 4), "n": len({int(r["seed"]) for r in sub})},
            "by_road_type": {k: t_interval(v) for k, v in sorted(fam.items())},
            "episodes_agent_better": int(np.sum(np.asarray(diffs) > 0)),
        }
    if rec.sizes:
        sz = np.concatenate(rec.sizes)
        out["residual_size"] = {"rms": round(float(np.sqrt(np.mean(sz ** 2))), 4),
                                "mean_abs": round(float(np.mean(sz)), 4),
                                "p95_abs": round(float(np.quantile(sz, 0.95)), 4),
                                "share_above_0.05": round(float(np.mean(sz > 0.05)), 4),
                                "scale": agent.law.scale}
    return out


def main(argv: list[str] | None = None) -> int:
    """Command line: write the comparison as JSON (and print it)."""
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--agent", required=True, help="exported agent folder or run folder")
    p.add_argument("--law", default="mixed_sh_add")
    p.add_argument("--plant", default="paper")
    p.add_argument("--seeds", type=int, default=6)
    p.add_argument("--out", type=Path, default=None)
    args = p.parse_args(argv)
    res = compare(args.agent, args.law, args.plant, args.seeds)
    text = json.dumps(res, indent=1)
    print(text)
    if args.out is not None:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(text + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
