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

``--sine-amplitudes 0.035,0.05`` instead scores the teacher on the evaluation's sine
scenarios (frequencies, phases, seeds, struts and loads) with their amplitude replaced by
each of the given ones, into ``<records>/teacher_sine_amplitude.csv`` (an ``amplitude``
column before the same columns): a diagnostic of how the teacher's lead over the law
depends on the sine's amplitude alone (the validation sines are 0.035 m, the
evaluation's 0.05 m).
"""

from __future__ import annotations

import argparse
import json
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import yaml

__all__ = ["AMPLITUDE_CSV", "CSV", "COLUMNS", "comparisons", "episode_rows", "main",
           "sine_scenarios"]

CSV = "teacher_evaluation.csv"
"""The file in a run's records."""
AMPLITUDE_CSV = "teacher_sine_amplitude.csv"
"""The file of the sine-amplitude diagnostic in a run's records."""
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


def sine_scenarios(plant: str, amplitude: float, seeds: int | None = None) -> list[Any]:
    """The main job's sine scenarios of ``plant`` with the road amplitude ``amplitude`` [m]
    (the road name says it); everything else as the evaluation has it."""
    from dataclasses import replace

    from hps_gym.analysis import main_job

    if not amplitude > 0.0:
        raise ValueError(f"amplitude={amplitude!r} must be positive [m]")
    return [replace(s, road={**s.road, "amplitude": float(amplitude)},
                    road_name=f"{s.road_name} {amplitude:g} m")
            for s in main_job.scenarios(seeds=seeds, plant=plant) if s.family == "sine"]


def _amplitudes(text: str) -> list[float]:
    try:
        out = [float(a) for a in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(f"--sine-amplitudes {text!r}: not comma-separated "
                                         "numbers [m]") from None
    bad = [a for a in out if not a > 0.0]
    if bad:
        raise argparse.ArgumentTypeError(f"--sine-amplitudes: {bad} must be positive [m]")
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
    ap.add_argument("--sine-amplitudes", type=_amplitudes, default=None, metavar="A,B",
                    help="score the evaluation's sines at these amplitudes [m] instead")
    args = ap.parse_args(argv)
    cfg = yaml.safe_load((args.records / "config.yml").read_text())
    laws = json.loads((args.records / "laws.json").read_text())["best_law"]
    plants = cfg["plants"] if args.plants is None else args.plants.split(",")
    unknown = sorted(set(plants) - set(laws))
    if unknown:
        ap.error(f"--plants: {unknown} not in the records' laws.json; valid: {sorted(laws)}")
    out = []
    for plant in plants:
        for amplitude in args.sine_amplitudes or [None]:
            scen = main_job.scenarios(seeds=args.seeds, plant=plant) if amplitude is None \
                else sine_scenarios(plant, amplitude, args.seeds)
            rows = episode_rows(cfg["teacher"], plant, laws[plant], scen, args.workers)
            out += [r if amplitude is None else {"amplitude": amplitude, **r}
                    for r in comparisons(rows, plant, laws[plant])]
    name, columns = (CSV, COLUMNS) if args.sine_amplitudes is None else \
        (AMPLITUDE_CSV, ("amplitude", *COLUMNS))
    write_atomic(args.records / name, csv_text(out, columns))
    print(csv_text(out, columns), end="")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
