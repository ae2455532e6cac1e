"""A student against the validation-best law of each plant, paired per episode.

The run's ``val_objective`` is a mean; this module gives the comparison its interval. On
the benchmark's validation split (:func:`hps_gym.analysis.suite.validation_scenarios`,
the seeds of the recipe's ``validation_seeds``), every plant runs the passive strut, the
plant's validation-best law (``best_law`` of the run's ``laws.json``) and the student
through :func:`hps_gym.analysis.rollout.run`, so that all three meet the same road, strut,
load and reset seed. Each episode's objective is :func:`agents.callbacks.objective_score`
against the passive strut on that episode; the student minus the law is paired per
episode, per road family of the split (sine, bump, ISO) and over all of them, with a
95 % Student-t interval over the n episodes. The episodes of one road seed share their
road across struts and loads, so they are not independent draws: read n as episodes,
not as road seeds (the validation split has only ``validation_seeds`` of those).

    python -m agents.distill.pairs --agent /work/runs/distill-sensors/best \\
        --records docs/agents/distill/mpc-sensors     # writes <records>/pairs.csv
"""

from __future__ import annotations

import argparse
import csv
import io
import json
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import yaml

__all__ = ["FAMILIES", "PAIRS", "TEACHER_PAIRS", "episode_objectives", "main", "paired_rows",
           "teacher_objectives", "teacher_return"]

FAMILIES = ("sine", "bump", "iso", "all")
"""The validation split's road families, and all of them."""
PAIRS = "pairs.csv"
"""The file in a run's records."""
TEACHER_PAIRS = "teacher_pairs.csv"
"""The same comparison of the recipe's teacher (``--teacher``)."""
COLUMNS = ("plant", "family", "law", "law_objective", "student_objective", "difference",
           "difference_lo", "difference_hi", "n")


def _family(road_name: str) -> str:
    name = road_name.lower()
    for fam in ("sine", "bump", "iso"):
        if name.startswith(f"val {fam}"):
            return fam
    raise ValueError(f"{road_name!r} is not a validation road")


def episode_objectives(agent: str | Path, laws: Mapping[str, str], seeds: int = 2
                       ) -> list[dict[str, Any]]:
    """Per plant of ``laws`` (plant -> law key) and validation episode: the family, the
    case and seed, and the objective of the law and of the agent against the passive."""
    from hps_gym.analysis import main_job, rollout, suite

    from ..callbacks import objective_score

    student = main_job.agent_policy(str(agent))
    scenarios = suite.validation_scenarios(seeds)
    out = []
    for plant, law in laws.items():
        pols = [p for p in main_job.classical_policies(plant, extras=False)
                if p.key in ("passive", law)]
        rows = rollout.run([*pols, student], scenarios, plant, replay=False, progress=False)
        ret = {(r["controller"], r["case"], r["seed"]): r["return"] for r in rows}
        for r in rows:
            if r["controller"] != "passive":
                continue
            key = (r["case"], r["seed"])
            p = np.array([r["return"]])
            out.append({"plant": plant, "family": _family(r["road"]), "case": r["case"],
                        "seed": r["seed"], "law": law,
                        "law_objective": float(objective_score(
                            np.array([ret[(law, *key)]]), p)[0]),
                        "student_objective": float(objective_score(
                            np.array([ret[(student.key, *key)]]), p)[0])})
    return out


def teacher_objectives(teacher: Mapping[str, Any], laws: Mapping[str, str], seeds: int = 2,
                       workers: int = 1) -> list[dict[str, Any]]:
    """:func:`episode_objectives` with the recipe's teacher in the student's place: the
    MPC (``hps_gym.optimal.MPC(env, **teacher)``, full state) on each validation episode
    in its own env (in ``workers`` processes), against the passive strut on the same
    episode. What a student of that teacher could at best imitate."""
    from concurrent.futures import ProcessPoolExecutor
    from multiprocessing import get_context

    from hps_gym.analysis import main_job, rollout, suite

    from ..callbacks import objective_score

    scenarios = suite.validation_scenarios(seeds)
    with ProcessPoolExecutor(max_workers=workers, mp_context=get_context("spawn")) as pool:
        futures = {(plant, k): pool.submit(teacher_return, dict(teacher), plant, s)
                   for plant in laws for k, s in enumerate(scenarios)}
        returns = {key: f.result() for key, f in futures.items()}
    out = []
    for plant, law in laws.items():
        pols = [p for p in main_job.classical_policies(plant, extras=False)
                if p.key in ("passive", law)]
        rows = rollout.run(pols, scenarios, plant, replay=False, progress=False)
        ret = {(r["controller"], r["case"], r["seed"]): r["return"] for r in rows}
        for k, s in enumerate(scenarios):
            total = returns[(plant, k)]
            p = np.array([ret[("passive", s.case, s.seed)]])
            out.append({"plant": plant, "family": _family(s.road_name), "case": s.case,
                        "seed": s.seed, "law": law,
                        "law_objective": float(objective_score(
                            np.array([ret[(law, s.case, s.seed)]]), p)[0]),
                        "student_objective": float(objective_score(np.array([total]), p)[0])})
    return out


def teacher_return(teacher: Mapping[str, Any], plant: str, scenario: Any) -> float:
    """The return of ``hps_gym.optimal.MPC(env, **teacher)`` (full state) on one episode
    (a :class:`hps_gym.analysis.suite.Scenario`) of ``plant``, in its own env."""
    import gymnasium as gym

    from hps_gym.analysis import rollout
    from hps_gym.optimal import MPC

    s = scenario
    env = gym.make("HPSQuarterCar-v0", **rollout.env_kwargs(plant, s.axle, s.load, s.duration))
    obs, _ = env.reset(seed=s.seed, options={"road": s.road})
    mpc = MPC(env, **dict(teacher))
    total, done = 0.0, False
    while not done:
        obs, r, terminated, truncated, _ = env.step(mpc.predict(obs)[0])
        total, done = total + float(r), terminated or truncated
    env.close()
    return total


def paired_rows(episodes: Sequence[Mapping[str, Any]], level: float = 0.95
                ) -> list[dict[str, Any]]:
    """Per plant and family: the law, both mean objectives and the student minus the law,
    paired per episode, with its t-interval and n."""
    from hps_gym.analysis.statistics import t_interval

    out = []
    for plant in dict.fromkeys(e["plant"] for e in episodes):
        for fam in FAMILIES:
            sel = [e for e in episodes if e["plant"] == plant and fam in ("all", e["family"])]
            if not sel:
                continue
            d = t_interval([e["student_objective"] - e["law_objective"] for e in sel], level)
            out.append({"plant": plant, "family": fam, "law": sel[0]["law"],
                        "law_objective": round(float(np.mean([e["law_objective"] for e in sel])),
                                               4),
                        "student_objective": round(float(np.mean(
                            [e["student_objective"] for e in sel])), 4),
                        "difference": round(d.mean, 4), "difference_lo": round(d.low, 4),
                        "difference_hi": round(d.high, 4), "n": d.n})
    return out


def main(argv: Sequence[str] | None = None) -> int:
    """Write ``<records>/pairs.csv`` for an exported student."""
    ap = argparse.ArgumentParser(prog="python -m agents.distill.pairs",
                                 description=__doc__.split("\n")[0])
    who = ap.add_mutually_exclusive_group(required=True)
    who.add_argument("--agent", help="the student: an exported folder or a shipped name")
    who.add_argument("--teacher", action="store_true",
                     help="score the recipe's teacher (its MPC, full state) instead; writes "
                          f"{TEACHER_PAIRS}")
    ap.add_argument("--workers", type=int, default=1,
                    help="processes for the teacher's episodes (--teacher)")
    ap.add_argument("--records", type=Path, required=True,
                    help="the run's records (config.yml, laws.json); pairs.csv goes here")
    ap.add_argument("--plants", help="comma-separated plants to score (default: the "
                                     "recipe's; a specialist: its plant)")
    ap.add_argument("--name", help=f"the file written in --records (default {PAIRS}, or "
                                   f"{TEACHER_PAIRS} with --teacher)")
    args = ap.parse_args(argv)
    laws = json.loads((args.records / "laws.json").read_text())["best_law"]
    cfg = yaml.safe_load((args.records / "config.yml").read_text())
    plants = [p.strip() for p in args.plants.split(",")] if args.plants else cfg["plants"]
    bad = [p for p in plants if p not in cfg["plants"]]
    if bad:
        ap.error(f"--plants: {bad[0]!r} is not a plant of the recipe {cfg['plants']}")
    laws = {p: laws[p] for p in plants}
    seeds = int(cfg["validation_seeds"])
    rows = paired_rows(teacher_objectives(cfg["teacher"], laws, seeds, args.workers) if args.teacher
                       else episode_objectives(args.agent, laws, seeds))
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=list(COLUMNS), lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    from hps_gym.files import write_atomic

    name = args.name or (TEACHER_PAIRS if args.teacher else PAIRS)
    write_atomic(args.records / name, buf.getvalue())
    print(buf.getvalue(), end="")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
