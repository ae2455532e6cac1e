"""``hps-gym ceiling``: the semi-active ceiling and the MPC rows on the study's scenarios."""

from __future__ import annotations

import argparse
import os
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from hps_gym.cli import plain
from hps_gym.optimal.study.additions import FAST_MPC, add_agents, add_fast_mpc, load_agents
from hps_gym.optimal.study.cases import FIGURE_SCENARIO, cases
from hps_gym.optimal.study.figure import figure_caption, figure_histories, write_figure
from hps_gym.optimal.study.files import (
    CSV_NAME,
    DATA_OUT,
    META_NAME,
    REPO,
    SCHEDULES_NAME,
    git_version,
    provenance,
    read_rows,
    read_schedules,
    typed,
    write_csv,
    write_meta,
    write_schedules,
)
from hps_gym.optimal.study.solve import AGENT_PREFIX, COMPILED, horizon_study, solve_all
from hps_gym.optimal.study.tables import write_markdown

__all__ = ["main"]


def main(argv: Sequence[str] | None = None, prog: str = "hps-gym ceiling") -> int:
    """Run the study (or its ``--provenance``, ``--add-agents``, ``--horizon-study`` modes);
    ``prog`` is how the command is named in the files it writes."""
    ap = argparse.ArgumentParser(prog=prog, description=plain(__doc__.split("\n")[0]))
    ap.add_argument("--out", type=Path, default=Path("docs") / "optimal",
                    help="folder of ceiling.md and the figure (default: docs/optimal)")
    ap.add_argument("--data-out", type=Path, default=DATA_OUT,
                    help=f"folder of {CSV_NAME}, {SCHEDULES_NAME} and {META_NAME} (default: "
                         "the package data, hps_gym/data/optimal)")
    ap.add_argument("--provenance", type=Path, default=None, metavar="CEILING_MD",
                    help=f"only rewrite {META_NAME} from the header of this ceiling.md "
                         "(after moving its CSVs into the package data)")
    ap.add_argument("--all", action="store_true",
                    help="also the first road of each family on every axle and load (48 "
                         "scenarios; default: front full and rear empty of every road, 36)")
    ap.add_argument("--duration", type=float, default=2.0, help="episode length [s]")
    ap.add_argument("--horizon", type=int, default=20, help="MPC horizon [control steps]")
    ap.add_argument("--no-mpc", action="store_true",
                    help="skip the MPC rows (with --add-agents: the figure's MPC trace)")
    ap.add_argument("--scenarios", default="",
                    help="comma-separated scenario names (of any axle x load)")
    ap.add_argument("--agents", default="", metavar="NAME[,NAME...]",
                    help="shipped agents (agents/pretrained) to roll as controllers "
                         f"{AGENT_PREFIX}NAME")
    ap.add_argument("--add-agents", action="store_true",
                    help="only add (or replace) the --agents rows in the results of "
                         "--data-out and rewrite --out's ceiling.md and figure (no solve)")
    ap.add_argument("--own-plant", action="store_true",
                    help="with --add-agents: roll each agent on the scenarios of the plants "
                         "it was trained on only (a plant's specialist; default: every "
                         "scenario)")
    ap.add_argument("--add-fast-mpc", nargs="?", const=",".join(FAST_MPC), default=None,
                    metavar="ROW[,ROW...]",
                    help="only add (or replace) the fast MPC's rows (Gauss-Newton SQP; "
                         f"default all of {', '.join(FAST_MPC)}, with their step latency) in "
                         "the results of --data-out and rewrite --out's ceiling.md (no "
                         "ceiling solve)")
    ap.add_argument("--no-compile", action="store_true",
                    help="solve on CasADi's virtual machine instead of compiled C (slower, the "
                         "same results; the compiled NLPs are cached, hps_gym.optimal.codegen)")
    ap.add_argument("--jobs", type=int, default=1,
                    help="worker processes solving scenarios in parallel (one per core at "
                         "most; each single-threaded; the results are written in scenario "
                         "order)")
    ap.add_argument("--resume", action="store_true",
                    help="keep the rows and schedules of --data-out's scenarios that are in "
                         "this run and solve only the others (an interrupted run goes on; the "
                         "figure's scenario is always solved, its traces are not stored)")
    ap.add_argument("--horizon-study", default="",
                    help="comma-separated MPC horizons: compare them on the first scenario "
                         "and print a table (no files written)")
    ap.add_argument("--horizon-solvers", default="ipopt",
                    help="comma-separated MPC solvers of --horizon-study (ipopt, sqp; "
                         "default: ipopt)")
    args = ap.parse_args(argv)
    COMPILED["on"] = not args.no_compile
    if args.provenance is not None:
        p = provenance(args.provenance.read_text())
        write_meta(args.data_out / META_NAME, p["command"], p["version"], p["n_scenarios"],
                   p["additions"])
        return 0
    command = f"{prog} " + " ".join(
        a if not a.startswith("/") else os.path.relpath(a, REPO) for a in
        (argv if argv is not None else sys.argv[1:]))
    version = git_version()  # the code that runs, read before it runs
    if args.add_fast_mpc:
        add_fast_mpc(args.data_out, args.out, command.strip(), version, args.horizon,
                     [k.strip() for k in args.add_fast_mpc.split(",") if k.strip()])
        return 0
    agents = load_agents(args.agents)
    if args.add_agents:
        if not agents:
            raise SystemExit("--add-agents needs --agents NAME[,NAME...]")
        add_agents(args.data_out, args.out, agents, command.strip(), version, args.horizon,
                   mpc=not args.no_mpc, own_plant=args.own_plant)
        return 0
    todo = cases(args.all, args.duration, [s for s in args.scenarios.split(",") if s])
    if args.horizon_study:
        horizon_study(todo[0], [int(h) for h in args.horizon_study.split(",")],
                      [x.strip() for x in args.horizon_solvers.split(",") if x.strip()])
        return 0
    rows, schedules = _resumed(args.data_out, todo) if args.resume else ([], {})
    order = {c.name: i for i, c in enumerate(todo)}
    todo = [c for c in todo if c.name not in schedules]
    figure_data = None
    t0 = time.perf_counter()
    for i, (case, case_rows, data, wall) in enumerate(
            solve_all(todo, args.horizon, not args.no_mpc, agents, args.jobs)):
        rows = sorted(rows + case_rows, key=lambda r: order[r["scenario"]])
        if case.name == FIGURE_SCENARIO or figure_data is None:
            figure_data = (case, data)
        c = next(r for r in case_rows if r["controller"] == "ceiling")
        print(f"[{i + 1}/{len(todo)}] {case.name}: ceiling {c['episode_return']:.3f} "
              f"({wall:.0f} s)", flush=True)
        schedules[case.name] = data["schedule"]
        schedules = dict(sorted(schedules.items(), key=lambda kv: order[kv[0]]))
        write_csv(args.data_out / CSV_NAME, rows)
        write_schedules(args.data_out / SCHEDULES_NAME, schedules)
        write_meta(args.data_out / META_NAME, command.strip(), version, len(schedules))
    figure, caption = None, ""
    if figure_data is not None:
        case, data = figure_data
        figure = "ceiling_time_histories.png"
        hist = figure_histories(data["histories"], data["best_law"])
        write_figure(args.out / figure, hist, data["dt"], f"{case.name}, {case.duration:g} s",
                     data["best_law"])
        caption = figure_caption(case, hist, data["best_law"])
    prov = {"command": command.strip(), "version": version, "n_scenarios": len(schedules),
            "wall_min": (time.perf_counter() - t0) / 60}
    write_markdown(args.out / "ceiling.md", rows, prov, args.horizon, figure, args.data_out,
                   caption=caption)
    return 0


def _resumed(data_out: Path, todo: Sequence[Any]) -> tuple[list[dict[str, Any]],
                                                            dict[str, np.ndarray]]:
    """The rows and schedules of ``data_out`` for the scenarios of ``todo`` solved there
    (all but the figure's): what ``--resume`` keeps."""
    keep = {c.name for c in todo} - {FIGURE_SCENARIO}
    if not (data_out / CSV_NAME).is_file():
        return [], {}
    schedules = {k: v for k, v in read_schedules(data_out / SCHEDULES_NAME).items()
                 if k in keep}
    rows = [typed(r) for r in read_rows(data_out / CSV_NAME) if r["scenario"] in schedules]
    return rows, schedules
