"""The no-preview teacher's road prediction, chosen on training roads.

Without preview the MPC sees only the road under the tire now and the road it has driven,
and predicts the road over its horizon (:mod:`hps_gym.optimal.road_prediction`): held flat,
at a rate that decays with the time constant ``road_tau``, or by an AR(2) fit of the last
``road_window`` steps (ridge ``road_ridge`` towards that decaying rate). This study runs
the no-preview teacher of a distillation recipe with each road model of a grid
(:data:`MODELS`) on training roads only (the road set of the sensors recipe's round 0, from
:func:`hps_gym.analysis.suite.training_scenarios` and
:func:`~hps_gym.analysis.suite.stratified_sine_scenarios`), on each plant, strut and load,
and scores every episode against the passive strut and the plant's validation-best law
on the same episode. The rule, fixed before the study: the road model with the highest
mean objective over both plants' episodes.

``--study horizon`` runs the same episodes with the picked road model over the horizons of
:data:`HORIZONS` instead (``--plants`` narrows either study to some plants); its rule is
the same, the highest mean over the episodes run.

    python -m agents.distill.road_model --out docs/agents/distill/road_model.json
    python -m agents.distill.road_model --study horizon --plants field \
        --out docs/agents/distill/teacher_horizon_field.json
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
from collections.abc import Mapping, Sequence
from concurrent.futures import ProcessPoolExecutor
from multiprocessing import get_context
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["HORIZONS", "LAWS", "MODELS", "STUDIES", "main", "pick", "render", "scenarios",
           "sweep"]

MODELS: dict[str, dict[str, float]] = {
    "hold": {"road_tau": 0.0},
    **{f"rate {t:g}": {"road_tau": t} for t in (0.02, 0.05, 0.1, 0.2, math.inf)},
    **{f"ar2 {w} {r:g}": {"road_tau": 0.1, "road_window": w, "road_ridge": r}
       for w in (25, 50, 100) for r in (0.01, 0.001)},
}
"""The grid of road models (``MPC`` keywords): the road held flat, a rate decaying with
``road_tau`` [s] (inf: constant), and AR(2) fits over ``road_window`` steps with the
``road_ridge`` towards the 0.1 s decay."""
LAWS = {"paper": "mixed_sh_add", "field": "hybrid"}
"""Each plant's validation-best law (``docs/agents/distill/*/laws.json``)."""
TEACHER = {"horizon": 20, "preview": False, "solver": "sqp", "iterations": 3}
"""The no-preview teacher of ``configs/distill/mpc_sensors.yml`` (its road model aside)."""
HORIZONS: dict[str, dict[str, float]] = {
    f"ar2 h{h}": {**MODELS["ar2 100 0.001"], "horizon": h} for h in (20, 40, 80)}
"""The horizon study: the picked road model (AR(2) over 100 steps, ridge 0.001) with a
horizon of 20, 40 and 80 control steps (0.2, 0.4 and 0.8 s)."""
STUDIES = {"road": MODELS, "horizon": HORIZONS}
"""The studies ``--study`` runs: teacher variants by name (``MPC`` keywords over
:data:`TEACHER`)."""


def scenarios(seed: int = 20240, duration: float = 5.0) -> list[Any]:
    """The training roads of the study: per strut and load, one default-distribution
    road, one ISO 8608 road and four stratified sines (the sensors recipe's round 0)."""
    from hps_gym.analysis import suite

    return (suite.training_scenarios(n_default=1, n_iso=1, seed=seed, duration=duration)
            + suite.stratified_sine_scenarios(4, seed=seed, duration=duration))


def _teacher_returns(plant: str, variant: Mapping[str, float], seed: int, duration: float
                     ) -> list[float]:
    from .pairs import teacher_return

    teacher = {**TEACHER, **variant}
    return [teacher_return(teacher, plant, s) for s in scenarios(seed, duration)]


def _reference_returns(plant: str, seed: int, duration: float) -> dict[str, list[float]]:
    from hps_gym.analysis import main_job, rollout

    scen = scenarios(seed, duration)
    pols = [p for p in main_job.classical_policies(plant, extras=False)
            if p.key in ("passive", LAWS[plant])]
    rows = rollout.run(pols, scen, plant, replay=False, progress=False)
    ret = {(r["controller"], r["case"], r["seed"]): r["return"] for r in rows}
    return {k: [ret[(k, s.case, s.seed)] for s in scen] for k in ("passive", LAWS[plant])}


def sweep(models: Mapping[str, Mapping[str, float]] = MODELS,
          plants: Sequence[str] = ("paper", "field"), seed: int = 20240,
          duration: float = 5.0, workers: int = 2) -> list[dict[str, Any]]:
    """One row per plant and episode: its family and case, and the objective [%] against
    the passive strut of the law and of the teacher with every variant of ``models``
    (name -> ``MPC`` keywords over :data:`TEACHER`)."""
    from ..callbacks import objective_score

    jobs = [(p, m) for p in plants for m in models]
    with ProcessPoolExecutor(max_workers=workers, mp_context=get_context("spawn")) as pool:
        refs = {p: pool.submit(_reference_returns, p, seed, duration) for p in plants}
        futs = {(p, m): pool.submit(_teacher_returns, p, models[m], seed, duration)
                for p, m in jobs}
        refs = {p: f.result() for p, f in refs.items()}
        teacher = {j: f.result() for j, f in futs.items()}
    scen = scenarios(seed, duration)
    rows = []
    for p in plants:
        passive = np.array(refs[p]["passive"])
        law = objective_score(np.array(refs[p][LAWS[p]]), passive)
        score = {m: objective_score(np.array(teacher[(p, m)]), passive) for m in models}
        for i, s in enumerate(scen):
            rows.append({"plant": p, "family": s.family, "case": s.case, "law": LAWS[p],
                         "law_objective": round(float(law[i]), 4),
                         "teacher": {m: round(float(score[m][i]), 4) for m in models}})
    return rows


def pick(rows: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
    """The rule: the variant with the highest mean objective over all rows; with the
    mean per plant and family of the law and of every variant."""
    models = list(rows[0]["teacher"])
    mean = {m: float(np.mean([r["teacher"][m] for r in rows])) for m in models}
    best = max(models, key=lambda m: mean[m])
    groups: dict[str, dict[str, Any]] = {}
    for key in sorted({(r["plant"], r["family"]) for r in rows}):
        sel = [r for r in rows if (r["plant"], r["family"]) == key]
        groups[" ".join(key)] = {
            "n": len(sel), "law": round(float(np.mean([r["law_objective"] for r in sel])), 2),
            **{m: round(float(np.mean([r["teacher"][m] for r in sel])), 2) for m in models}}
    return {"pick": best, "mean": {m: round(v, 3) for m, v in mean.items()},
            "per_plant_family": groups}


def main(argv: Sequence[str] | None = None) -> int:
    """Run the sweep and write its rows and pick as one JSON file."""
    ap = argparse.ArgumentParser(prog="python -m agents.distill.road_model",
                                 description=__doc__.split("\n")[0])
    ap.add_argument("--out", type=Path, required=True, help="the JSON file to write")
    ap.add_argument("--workers", type=int, default=min(2, os.cpu_count() or 1))
    ap.add_argument("--duration", type=float, default=5.0, help="episode length [s]")
    ap.add_argument("--study", choices=sorted(STUDIES), default="road",
                    help="road: the road models (MODELS); horizon: the picked road model "
                         "over three horizons (HORIZONS)")
    ap.add_argument("--plants", default="paper,field", help="comma-separated plants")
    args = ap.parse_args(argv)
    plants = [p.strip() for p in args.plants.split(",") if p.strip()]
    unknown = sorted(set(plants) - set(LAWS))
    if unknown or not plants:
        ap.error(f"--plants: unknown plant(s) {unknown}; valid: {sorted(LAWS)}")
    models = STUDIES[args.study]
    rows = sweep(models, plants, workers=args.workers, duration=args.duration)
    args_given = sys.argv[1:] if argv is None else list(argv)
    result = {"command": " ".join(["python -m agents.distill.road_model", *args_given]),
              "teacher": TEACHER, "models": models, **pick(rows), "rows": rows}
    from hps_gym.files import write_atomic

    write_atomic(args.out, json.dumps(result, indent=1) + "\n")
    print(json.dumps({k: result[k] for k in ("pick", "mean", "per_plant_family")},
                     indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())


def render(result: Mapping[str, Any], what: str = "road model") -> list[str]:
    """Markdown lines of a study's result: the mean objective per plant and family of the
    law and of every variant (``what`` heads their column), the pick in bold."""
    groups = result["per_plant_family"]
    keys = list(groups)
    lines = [f"| {what} | " + " | ".join(f"{k} (n = {groups[k]['n']})" for k in keys)
             + " | mean |", "|---|" + "---|" * (len(keys) + 1)]
    law_mean = float(np.mean([r["law_objective"] for r in result["rows"]]))
    lines.append("| best law | " + " | ".join(f"{groups[k]['law']:+.2f}" for k in keys)
                 + f" | {law_mean:+.2f} |")
    for m, mean in result["mean"].items():
        name = f"**{m}**" if m == result["pick"] else m
        lines.append(f"| {name} | " + " | ".join(f"{groups[k][m]:+.2f}" for k in keys)
                     + f" | {mean:+.2f} |")
    return lines
