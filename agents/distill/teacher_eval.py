"""A recipe's teacher on the evaluation suite, paired against each plant's best law.

``python -m agents.distill.pairs --teacher`` scores the teacher on the validation split;
this module scores it where the benchmark reports: the main job's scenarios
(:func:`hps_gym.analysis.main_job.scenarios`: the evaluation families and the held-out
one, every road seed). The MPC (``hps_gym.optimal.MPC(env, **teacher)``, full state) runs
each episode in its own env (:func:`agents.distill.pairs.teacher_return`, in worker
processes); the passive strut and the plant's validation-best law run the same scenarios
through :func:`hps_gym.analysis.rollout.run`. The teacher minus the law is paired by case
and seed with the evaluation's own statistics
(:func:`hps_gym.analysis.findings.paired_objective_difference`: a Student-t interval over
the road seeds per family, ``all`` stratified over the evaluation families), so its rows
read like the ``comparisons.csv`` of ``hps-gym evaluate``.

    python -m agents.distill.teacher_eval --records docs/agents/distill/mpc-sensors-ar-paper \\
        --plants paper                  # writes <records>/teacher_evaluation.csv
"""

from __future__ import annotations

import argparse
import json
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import yaml

__all__ = ["CSV", "COLUMNS", "comparisons", "episode_rows", "main"]

CSV = "teacher_evaluation.csv"
"""The file in a run's records."""
COLUMNS = ("plant", "family", "law", "law_objective", "teacher_objective", "difference",
           "difference_lo", "difference_hi", "n", "verdict")
TEACHER = "teacher"
"""The teacher's controller key in the episode rows."""


def episode_rows(teacher: Mapping[str, Any], plant: str, law: str, scenarios: Sequence[Any],
                 workers: int = 1) -> list[dict[str, Any]]:
    """Episode rows (``controller``, ``case``, ``seed``, ``family``, ``return``) of the
    passive strut, ``law`` and the teacher on ``scenarios`` of ``plant``."""
    from concurrent.futures import ProcessPoolExecutor
    from multiprocessing import get_context

    from hps_gym.analysis import main_job, rollout

    from .pairs import teacher_return

    with ProcessPoolExecutor(max_workers=workers, mp_context=get_context("spawn")) as pool:
        returns = list(pool.map(teacher_return, [dict(teacher)] * len(scenarios),
                                [plant] * len(scenarios), scenarios))
    pols = [p for p in main_job.classical_policies(plant, extras=False)
            if p.key in ("passive", law)]
    rows = rollout.run(pols, list(scenarios), plant, replay=False, progress=False)
    keep = ("plant", "controller", "case", "seed", "family", "return")
    out = [{k: r[k] for k in keep} for r in rows]
    out += [{"plant": plant, "controller": TEACHER, "case": s.case, "seed": s.seed,
             "family": s.family, "return": float(ret)} for s, ret in zip(scenarios, returns)]
    return out


def comparisons(rows: Sequence[Mapping[str, Any]], plant: str, law: str
                ) -> list[dict[str, Any]]:
    """Per family of the rows (and ``all``): the law's and the teacher's objective and the
    teacher minus the law, paired, with its interval, n and verdict."""
    from hps_gym.analysis import statistics as st
    from hps_gym.analysis.findings import paired_objective_difference
    from hps_gym.analysis.phrases import verdict
    from hps_gym.analysis.summary import family_cases, strata

    out = []
    for fam in family_cases(rows):
        cases = strata(family_cases(rows), fam)
        d = paired_objective_difference(rows, TEACHER, law, cases)
        objective = {k: st.objective(rows, k, cases=cases).mean for k in (law, TEACHER)}
        out.append({"plant": plant, "family": fam, "law": law,
                    "law_objective": round(objective[law], 4),
                    "teacher_objective": round(objective[TEACHER], 4),
                    "difference": round(d.mean, 4), "difference_lo": round(d.low, 4),
                    "difference_hi": round(d.high, 4), "n": d.n, "verdict": verdict(d)})
    return out


def main(argv: Sequence[str] | None = None) -> int:
    """Score the teacher of a run's records on the main job's scenarios; write the CSV."""
    from hps_gym.analysis import main_job
    from hps_gym.analysis.report import csv_text
    from hps_gym.files import write_atomic

    ap = argparse.ArgumentParser(prog="python -m agents.distill.teacher_eval",
                                 description=__doc__.split("\n")[0])
    ap.add_argument("--records", type=Path, required=True,
                    help="a run's records: config.yml (the teacher) and laws.json (the law)")
    ap.add_argument("--plants", default=None, help="comma-separated (default: the recipe's)")
    ap.add_argument("--workers", type=int, default=min(2, os.cpu_count() or 1))
    ap.add_argument("--seeds", type=int, default=None, help="road seeds (default: the suite's)")
    args = ap.parse_args(argv)
    cfg = yaml.safe_load((args.records / "config.yml").read_text())
    laws = json.loads((args.records / "laws.json").read_text())["best_law"]
    plants = cfg["plants"] if args.plants is None else args.plants.split(",")
    unknown = sorted(set(plants) - set(laws))
    if unknown:
        ap.error(f"--plants: {unknown} not in the records' laws.json; valid: {sorted(laws)}")
    out = []
    for plant in plants:
        scen = main_job.scenarios(seeds=args.seeds, plant=plant)
        rows = episode_rows(cfg["teacher"], plant, laws[plant], scen, args.workers)
        out += comparisons(rows, plant, laws[plant])
    write_atomic(args.records / CSV, csv_text(out, COLUMNS))
    print(csv_text(out, COLUMNS), end="")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
