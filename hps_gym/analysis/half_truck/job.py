"""``hps-gym evaluate --model half_truck``: tune on the training roads, evaluate, report.

Per plant (one worker process each, forked; at most one per CPU): the choices of
:func:`hps_gym.analysis.half_truck.tuning.tune_plant` on the training and validation
roads, then every controller of :func:`hps_gym.analysis.half_truck.policies.policies`
(with the agents of ``--agent``, default the shipped half-truck TD3) over the evaluation
families and the held-out family, and (unless ``--no-frontier``) the fixed (front, rear)
opening sweep and every controller on the training roads
(:mod:`hps_gym.analysis.half_truck.frontier`). Writes to ``--out``: ``summary.csv``,
``comparisons.csv`` (:mod:`hps_gym.analysis.half_truck.tables`), ``frontier.csv`` (the
sweep's points), ``run.json`` (the command, times and tuning records) and
``evaluation.md``, generated from the summary, comparisons and run files alone
(:mod:`hps_gym.analysis.half_truck.report`).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from hps_gym.analysis import rollout as qc_rollout
from hps_gym.analysis import suite
from hps_gym.analysis.half_truck import frontier, report, scenarios, tables, tuning
from hps_gym.analysis.half_truck import policies as pol
from hps_gym.analysis.half_truck.rollout import run
from hps_gym.analysis.processes import job_count, map_plants
from hps_gym.analysis.report import csv_text
from hps_gym.bench.machine import load_1min
from hps_gym.files import write_atomic
from hps_gym.plugins import agent_loaders

__all__ = ["PROG", "ceiling_study", "check_ceiling", "main", "mpc_stage", "render",
           "run_plant", "tuning_records", "write"]

PROG = "hps-gym evaluate --model half_truck"
DEFAULT_OUT = "evaluation-report/half_truck"


def _log(quiet: bool) -> Any:
    if quiet:
        return lambda msg: None
    return lambda msg: print(f"{PROG}: {msg}", file=sys.stderr, flush=True)


def run_plant(args: tuple[Any, ...]) -> dict[str, Any]:
    """Tune and evaluate one plant (``(plant, seeds, quiet[, agents, frontier[, record]])``;
    in a worker or here): its tuning record, policies' labels and keys, episode rows, wall
    and CPU time [s]; with ``frontier``, also ``train_rows``: the fixed-opening sweep
    (:func:`hps_gym.analysis.half_truck.frontier.sweep`) and every policy on the training
    roads, for the frontier gains. A given tuning ``record`` is used as it is (no tuning)."""
    from threadpoolctl import threadpool_limits

    plant, seeds, quiet = args[:3]
    agents, with_frontier = (tuple(args[3]), bool(args[4])) if len(args) > 3 else ((), False)
    given = args[5] if len(args) > 5 else None
    t0, c0 = time.perf_counter(), time.process_time()
    # a policy's small matrix products are far slower on a thread pool than on one thread
    with threadpool_limits(limits=1):
        record = given or tuning.tune_plant(plant, _log(quiet))
        pols = pol.policies(record, agents)
        scen = [*scenarios.evaluation(seeds), *scenarios.heldout(seeds)]
        rows = run(pols, scen, plant, progress=not quiet)
        train_rows = None
        if with_frontier:
            _log(quiet)(f"{plant}: the fixed-opening sweep and every controller on the "
                        "training roads (the frontier) ...")
            train = scenarios.training()
            train_rows = [*frontier.sweep(plant, train, progress=not quiet),
                          *run(pols, train, plant, progress=not quiet)]
    return {"plant": plant, "record": record, "rows": rows, "train_rows": train_rows,
            "policies": [(p.key, p.label, p.best) for p in pols],
            "bases": {p.key: dict(p.gains) for p in pols
                      if p.key.startswith(pol.BASE_PREFIX)},
            "times": (time.perf_counter() - t0, time.process_time() - c0)}


def write(out: str | Path, results: Sequence[dict[str, Any]], command: str, wall_time: float,
          jobs: int, seeds: int, tuning_from: str | None = None,
          ceiling: dict[str, Any] | None = None) -> Path:
    """Write the report's four files from the plants' results; returns the Markdown path
    (``tuning_from``: the run.json whose tuning the job reused, recorded in run.json;
    ``ceiling``: the ceiling study of :func:`ceiling_study`, checked against the plants'
    best laws and recorded in run.json)."""
    from hps_gym.analysis.rollout import Policy

    out = Path(out)
    rows = [r for res in results for r in res["rows"]]
    policies = {res["plant"]: [Policy(k, label, lambda c: None, best=best)
                               for k, label, best in res["policies"]] for res in results}
    preview = {res["plant"]: (pol.preview_key(res["record"]["preview"]["base"]),
                              res["record"]["preview"]["base"]) for res in results}
    train_rows = [r for res in results for r in (res.get("train_rows") or [])]
    gains = frontier.frontier_gains(train_rows) if train_rows else None
    summary = csv_text(tables.summary_rows(rows, gains), tables.summary_columns(bool(gains)))
    comps = csv_text(tables.comparison_rows(rows, policies, preview), tables.COMPARISON_COLUMNS)
    train, val = scenarios.training(), scenarios.validation()
    meta = {"command": command, "wall_time": round(wall_time, 1), "jobs": jobs, "seeds": seeds,
            "plant_times": {res["plant"]: [round(t, 1) for t in res["times"]]
                            for res in results},
            "suite_version": suite.SUITE_VERSION, "sine_speed": scenarios.SINE_SPEED,
            "loads": sorted({str(s.load) for s in scenarios.evaluation(1)}),
            "training_episodes": len(train), "validation_episodes": len(val),
            "budget": ("one gain: Brent to 0.05 in log10 zeta; two gains: a 3 x 3 grid then "
                       "at most 15 Powell evaluations; three: a 2 x 2 x 2 grid then 15"),
            "labels": {res["plant"]: {k: label for k, label, _ in res["policies"]}
                       for res in results},
            "preview": preview,
            "tuning": {res["plant"]: res["record"] for res in results}}
    if tuning_from:
        meta["tuning_from"] = tuning_from
    if ceiling:
        check_ceiling(ceiling, meta["tuning"])
        meta["ceiling_study"] = ceiling
    if gains:
        points = frontier.point_rows(train_rows)
        meta["frontier"] = {"grid": list(frontier.GRID), "roads": "training",
                            "episodes": len(train), "pairs": len(frontier.GRID) ** 2}
        write_atomic(out / "frontier.csv", csv_text(points, frontier.POINT_COLUMNS))
    agents = {k: label for res in results for k, label, _ in res["policies"]
              if k.startswith(pol.AGENT_PREFIX)}
    if agents:
        meta["agents"] = agents
    bases = {k: g for res in results for k, g in (res.get("bases") or {}).items()}
    if bases:
        meta["bases"] = bases
    write_atomic(out / "summary.csv", summary)
    write_atomic(out / "comparisons.csv", comps)
    write_atomic(out / "run.json", json.dumps(meta, indent=1, sort_keys=False) + "\n")
    path = out / "evaluation.md"
    write_atomic(path, report.markdown(report.parse_csv(summary), report.parse_csv(comps),
                                       json.loads(json.dumps(meta)), mpc_stage(out)))
    return path


def mpc_stage(out: Path) -> tuple[list[dict[str, Any]], dict[str, Any]] | None:
    """The MPC stage's rows and record in ``out`` (``--mpc``), or None if it has not run."""
    from hps_gym.analysis.half_truck import mpc_stages

    return mpc_stages.read(out)


def render(out: str | Path) -> Path:
    """Regenerate ``evaluation.md`` of a report folder from its ``summary.csv``,
    ``comparisons.csv`` and ``run.json`` (no rollout); returns its path."""
    out = Path(out)
    path = out / "evaluation.md"
    write_atomic(path, report.markdown(report.read_csv(out / "summary.csv"),
                                       report.read_csv(out / "comparisons.csv"),
                                       json.loads((out / "run.json").read_text()),
                                       mpc_stage(out)))
    return path


def _parse(argv: Sequence[str]) -> argparse.Namespace:
    p = argparse.ArgumentParser(
        prog=PROG, description="The half-truck section of the benchmark: passive, the best "
        "fixed openings, each law per strut and the wheelbase-preview law, tuned on the "
        "training roads, and the half-truck agents, per plant and road family with 95 % "
        "intervals, with the passive frontier of a fixed (front, rear) opening sweep on the "
        "training roads; writes OUT/evaluation.md, summary.csv, comparisons.csv, "
        "frontier.csv and run.json.")
    p.add_argument("--out", default=DEFAULT_OUT,
                   help=f"output folder (default: ./{DEFAULT_OUT}; the committed report: "
                        "docs/evaluation/half_truck)")
    p.add_argument("--plants", default="all",
                   help=f"comma-separated plants or 'all' (valid: "
                        f"{', '.join(qc_rollout.plants())})")
    p.add_argument("--seeds", type=int, default=suite.N_SEEDS,
                   choices=range(1, suite.N_SEEDS + 1), metavar=f"1-{suite.N_SEEDS}",
                   help=f"road seeds per road (default {suite.N_SEEDS})")
    p.add_argument("--jobs", type=int, default=None,
                   help="worker processes, one plant each (default: one per plant, at most "
                        "one per CPU)")
    p.add_argument("--mpc", action="store_true",
                   help="run only the two-valve MPC rows (hps_gym.analysis.half_truck.mpc; "
                        "needs CasADi and OUT/run.json of a finished job for the laws' "
                        "gains) and write OUT/mpc_episodes.csv and mpc_run.json")
    p.add_argument("--tuning", metavar="RUN_JSON", default=None,
                   help="reuse the tuning records of a finished job's run.json (e.g. "
                        "docs/evaluation/half_truck/run.json) instead of tuning again; its "
                        "training and validation roads must be this version's")
    p.add_argument("--ceiling", metavar="STUDY_JSON", default=None,
                   help="the half-truck ceiling study's record (scripts/half_truck_ceiling.py; "
                        "committed: docs/optimal/half_truck_ceiling.json), made with this "
                        "job's tuning: the report shows its headroom closed per plant and "
                        "family (copied into run.json)")
    p.add_argument("--mpc-seeds", type=int, default=1, choices=range(1, suite.N_SEEDS + 1),
                   metavar=f"1-{suite.N_SEEDS}",
                   help="road seeds per road of the MPC rows (default 1)")
    p.add_argument("--mpc-families", default="evaluation", metavar="FAMILIES",
                   help="comma-separated families of the MPC rows: sine, bump, iso, heldout, "
                        "or evaluation for the first three (default: evaluation); the rows "
                        "of other families already in OUT are kept")
    p.add_argument("--agent", dest="agents", action="append", default=None, metavar="SPEC",
                   help="a half-truck agent to evaluate, by shipped name or exported folder "
                        "(repeatable; default: " + ", ".join(pol.DEFAULT_AGENTS) + ", when "
                        "the agents extra is installed)")
    p.add_argument("--no-agents", action="store_true", help="no agent rows")
    p.add_argument("--no-frontier", action="store_true",
                   help="skip the fixed (front, rear) opening sweep on the training roads "
                        "(no frontier columns, no frontier.csv)")
    p.add_argument("--quiet", action="store_true", help="no progress lines")
    return p.parse_args(list(argv))


def main(argv: Sequence[str] | None = None, command: str | None = None) -> int:
    """Run the half-truck job and write its report; prints the report's path."""
    argv = list(sys.argv[1:] if argv is None else argv)
    args = _parse(argv)
    valid = qc_rollout.plants()
    plants = list(valid) if args.plants == "all" else \
        [x.strip() for x in args.plants.split(",") if x.strip()]
    bad = [x for x in plants if x not in valid]
    if bad or not plants:
        raise SystemExit(f"{PROG}: unknown plant(s) {bad or [args.plants]}; valid: "
                         f"{list(valid)}")
    jobs = job_count(len(plants), args.jobs)
    if args.mpc:
        return _main_mpc(args, plants, jobs, command or " ".join([PROG, *argv]))
    agents = () if args.no_agents else tuple(args.agents or pol.DEFAULT_AGENTS)
    if args.agents is None and agents and not agent_loaders():
        _log(args.quiet)("no agent loader is installed (the agents extra): no agent rows")
        agents = ()
    for spec in agents:  # fail before the tuning, naming the agent
        pol.load_agent(spec)
    given = tuning_records(args.tuning, plants) if args.tuning else dict.fromkeys(plants)
    ceiling = ceiling_study(args.ceiling, plants) if args.ceiling else None
    if ceiling and args.tuning:  # fail before the rollouts
        check_ceiling(ceiling, given)
    work = [(p, args.seeds, args.quiet, agents, not args.no_frontier, given[p])
            for p in plants]
    t0 = time.perf_counter()
    results = map_plants(run_plant, work, jobs)
    path = write(args.out, results, command or " ".join([PROG, *argv]),
                 time.perf_counter() - t0, jobs, args.seeds, args.tuning, ceiling)
    print(f"Report: {Path(path).resolve()}")
    return 0


def tuning_records(run_json: str | Path, plants: Sequence[str]) -> dict[str, Any]:
    """The tuning record of each of ``plants`` in a finished job's ``run_json``.

    Raises:
        SystemExit: the file is missing, lacks a plant, or was tuned on other training or
            validation roads than this version's (their fingerprints differ).
    """
    path = Path(run_json)
    if not path.is_file():
        raise SystemExit(f"{PROG}: no tuning file {path}")
    records = json.loads(path.read_text()).get("tuning") or {}
    missing = [p for p in plants if p not in records]
    if missing:
        raise SystemExit(f"{PROG}: {path} has no tuning record of {missing} (it has "
                         f"{sorted(records)})")
    want = {"training": suite.suite_fingerprint(scenarios.training()),
            "validation": suite.suite_fingerprint(scenarios.validation())}
    for p in plants:
        for split, fingerprint in want.items():
            got = (records[p].get(split) or {}).get("fingerprint")
            if got != fingerprint:
                raise SystemExit(f"{PROG}: {path}: the {p} tuning's {split} roads "
                                 f"(fingerprint {got}) are not this version's "
                                 f"({fingerprint}): tune again without --tuning")
    return {p: records[p] for p in plants}


def ceiling_study(path: str | Path, plants: Sequence[str]) -> dict[str, Any]:
    """The part of a ceiling study's record (``scripts/half_truck_ceiling.py``) that the
    report shows: its source, command and the rows of ``plants``.

    Raises:
        SystemExit: the file is missing or has no row of one of ``plants``.
    """
    path = Path(path)
    if not path.is_file():
        raise SystemExit(f"{PROG}: no ceiling study {path}")
    record = json.loads(path.read_text())
    rows = [r for r in record.get("rows", []) if r.get("plant") in plants]
    missing = [p for p in plants if not any(r["plant"] == p for r in rows)]
    if missing:
        raise SystemExit(f"{PROG}: the ceiling study {path} has no rows of {missing}")
    return {"source": str(path), "command": record["command"],
            "added": [a["command"] for a in record.get("added", [])], "rows": rows}


def check_ceiling(study: dict[str, Any], records: dict[str, Any]) -> None:
    """Refuse a ceiling study whose law is not the best law of the tuning ``records``.

    Raises:
        SystemExit: naming the plant and both laws.
    """
    for r in study["rows"]:
        want = (records.get(r["plant"]) or {}).get("best_law")
        if r["best_law"] != want:
            raise SystemExit(f"{PROG}: the ceiling study {study['source']} ran the "
                             f"{r['plant']} plant's {r['best_law']}, this job's best law is "
                             f"{want}: run its law rows again with this job's tuning "
                             "(python scripts/half_truck_ceiling.py --refresh-laws --gains "
                             "RUN_JSON --out STUDY_JSON)")


def _main_mpc(args: argparse.Namespace, plants: Sequence[str], jobs: int, command: str
              ) -> int:
    from hps_gym.analysis.half_truck import mpc, mpc_stages

    try:
        families = mpc.parse_families(args.mpc_families)
    except ValueError as err:
        raise SystemExit(f"{PROG}: --mpc-families: {err}") from None
    run_json = Path(args.out) / "run.json"
    if not run_json.is_file():
        raise SystemExit(f"{PROG}: --mpc needs {run_json} (the laws' gains): run the job "
                         f"without --mpc first")
    records = tuning_records(run_json, plants)
    kept, kept_rows = mpc_stages.earlier(args.out, families, plants)
    stages = [*((s["families"], s["seeds"]) for s in kept), (families, args.mpc_seeds)]
    t0, load = time.perf_counter(), load_1min()
    _log(args.quiet)(f"the law rows of {[list(f) for f, _ in stages]} (every stage) ...")
    laws = [r for p in plants for r in mpc_stages.law_rows(records[p], p, stages)]
    try:
        mpc_stages.check_reproduced(kept_rows, laws)
    except SystemExit as err:
        raise SystemExit(f"{PROG}: {err}") from None
    work = [(p, args.mpc_seeds, families, args.quiet) for p in plants]
    results = map_plants(mpc.run_plant, work, jobs)
    stage = {"command": command, "families": list(families), "seeds": args.mpc_seeds,
             "wall_time": round(time.perf_counter() - t0, 1), "load_average_start": load}
    mpc_stages.write(args.out, results, laws, kept, kept_rows, stage,
                     {p: records[p]["best_law"] for p in plants})
    path = render(args.out) if (Path(args.out) / "summary.csv").is_file() else None
    print(f"MPC rows: {(Path(args.out) / mpc.EPISODES).resolve()}"
          + (f"; report: {path.resolve()}" if path else ""))
    return 0
