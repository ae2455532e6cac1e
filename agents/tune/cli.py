"""``hps-gym tune [run|leaderboard|studies|export|seeds]``: the command line of the tuning."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import Any

from ..config import ConfigError, TrainConfig, load_config
from .objective import make_objective
from .results import export_config, leaderboard
from .search import SearchSpec, check_groups, load_search, make_pruner, make_sampler
from .seeds import (
    fail_stale_trials,
    has_waiting,
    make_seed_objective,
    queue_seeds,
    report,
    seed_list,
    seed_runs,
    stop_when_queue_empty,
)
from .storage import (
    STUDY_ATTR,
    add_storage_args,
    make_storage,
    open_study,
    redact,
    resolve_storage,
)
from .worker import add_worker_args, run_worker, worker_id

_DESCRIPTION = "Optuna studies over a configs/search/ space, shared by many workers."
_SEEDS_DESCRIPTION = "Train one config over N seeds, one trial per seed, on many workers."

def parse_args(argv: list[str]) -> argparse.Namespace:
    """Arguments of ``hps-gym tune [run|leaderboard|studies|export|seeds] ...``."""
    p = argparse.ArgumentParser(prog="hps-gym tune", description=_DESCRIPTION,
                                formatter_class=argparse.RawDescriptionHelpFormatter,
                                epilog="Without a subcommand, 'run' is assumed.")
    sub = p.add_subparsers(dest="command")
    run = sub.add_parser("run", help="run trials of a study (join it if it exists)")
    run.add_argument("--search", required=True,
                     help="search space by name (ppo, sac, td3: configs/search/) or file")
    run.add_argument("--study", default=None, help="study name (default: the search file's "
                                                   "stem, plus the groups beyond the default)")
    run.add_argument("--groups", default=None,
                     help="comma-separated groups of the search space (default: the file's "
                          "'groups'), e.g. algo,reward,valve")
    run.add_argument("--set", dest="overrides", action="append", default=[],
                     metavar="KEY=VALUE",
                     help="change the search file: budget.<config key>=v, pruner.<key>=v, "
                          "sampler.<key>=v, objective.<key>=v (e.g. budget.n_timesteps=50000)")
    run.add_argument("--seed", type=int, default=None,
                     help="training seed of every trial (default: the base config's)")
    run.add_argument("--sampler-seed", type=int, default=None,
                     help="seed of this worker's sampler (give each worker its own)")
    add_storage_args(run)
    add_worker_args(run)
    lb = sub.add_parser("leaderboard", help="print a study's best trials")
    lb.add_argument("--study", required=True)
    lb.add_argument("--top", type=int, default=10)
    lb.add_argument("--all", action="store_true", help="every trial, whatever its state")
    lb.add_argument("--watch", type=float, default=None, metavar="SECONDS",
                    help="reprint every SECONDS until Ctrl-C")
    add_storage_args(lb)
    st = sub.add_parser("studies", help="list the studies in the storage")
    add_storage_args(st)
    ex = sub.add_parser("export", help="write a trial as a configs/ file for hps-gym train")
    ex.add_argument("--study", required=True)
    ex.add_argument("--out", type=Path, required=True)
    ex.add_argument("--trial", type=int, default=None, help="trial number (default: the best)")
    ex.add_argument("--as-trained", action="store_true",
                    help="the exact config the trial ran (tuning budget), not the base budget")
    ex.add_argument("--total-timesteps", type=int, default=None,
                    help="set n_timesteps of the exported file")
    add_storage_args(ex)
    sub.add_parser("seeds", help="multi-seed runner (hps-gym tune seeds --help)", add_help=False)
    return p.parse_args(argv)


def _study_name(args: argparse.Namespace, spec: SearchSpec, groups: list[str]) -> str:
    if args.study:
        return args.study
    extra = [g for g in groups if g not in spec.groups]
    return "-".join([spec.path.stem, *extra])


def _cmd_run(args: argparse.Namespace) -> int:
    spec = load_search(args.search, args.overrides)
    groups = [g.strip() for g in args.groups.split(",")] if args.groups else spec.groups
    check_groups(spec, groups)
    name = _study_name(args, spec, groups)
    storage = make_storage(args.storage, args.heartbeat, args.grace, args.max_retry)
    sampler_spec = dict(spec.sampler)
    if args.sampler_seed is not None:
        sampler_spec["seed"] = args.sampler_seed
    searched = {g: spec.space[g] for g in groups}
    # What defines the study (checked when a worker joins); the sampler is per worker.
    search = {k: v for k, v in spec.to_dict().items() if k != "sampler"}
    attrs = {"kind": "tune", "search": {**search, "space": searched}, "groups": groups,
             "seed": args.seed}
    study = open_study(name, storage, attrs, make_sampler(sampler_spec),
                       make_pruner(spec.pruner))
    url = resolve_storage(args.storage)
    print(f"hps-gym tune: worker {worker_id()} on study {name!r} ({redact(url)}), groups "
          f"{groups}", file=sys.stderr, flush=True)
    objective = make_objective(spec, groups, args.runs_dir, args.seed, name)
    t0 = time.perf_counter()
    try:
        run_worker(study, objective, args.n_trials, args.timeout, args.max_trials,
                   max_retry=args.max_retry)
    except KeyboardInterrupt:
        print("hps-gym tune: interrupted; this worker's trial was failed and queued again",
              file=sys.stderr)
        return 130
    print(f"hps-gym tune: worker done in {time.perf_counter() - t0:.0f} s", file=sys.stderr)
    print(leaderboard(study))
    return 0


def _cmd_leaderboard(args: argparse.Namespace) -> int:
    import optuna

    storage = make_storage(args.storage, heartbeat=None)
    study = optuna.load_study(study_name=args.study, storage=storage)
    while True:
        print(leaderboard(study, args.top, args.all), flush=True)
        if args.watch is None:
            return 0
        time.sleep(args.watch)
        print()


def _cmd_studies(args: argparse.Namespace) -> int:
    import optuna

    storage = make_storage(args.storage, heartbeat=None)
    for s in optuna.get_all_study_summaries(storage, include_best_trial=True):
        best = f"best {s.best_trial.value:.5g} (trial {s.best_trial.number})" \
            if s.best_trial is not None and s.best_trial.value is not None else "no result yet"
        kind = (s.user_attrs.get(STUDY_ATTR) or {}).get("kind", "?")
        print(f"{s.study_name:<32} {kind:<6} {s.n_trials:>5} trials  {best}")
    return 0


def _cmd_export(args: argparse.Namespace) -> int:
    import optuna

    storage = make_storage(args.storage, heartbeat=None)
    study = optuna.load_study(study_name=args.study, storage=storage)
    path = export_config(study, args.out, args.trial, args.as_trained, args.total_timesteps)
    print(f"wrote {path}; train it with: hps-gym train --config {path}")
    return 0


def main(argv: list[str] | None = None) -> int:
    """Run ``hps-gym tune``; returns the exit status."""
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv and argv[0] == "seeds":
        return seeds_main(argv[1:])
    commands = ("run", "leaderboard", "studies", "export", "-h", "--help")
    if argv and argv[0] not in commands:
        argv = ["run", *argv]
    args = parse_args(argv)
    if args.command is None:
        parse_args(["--help"])
        return 2
    handler = {"run": _cmd_run, "leaderboard": _cmd_leaderboard, "studies": _cmd_studies,
               "export": _cmd_export}[args.command]
    try:
        return handler(args)
    except (ConfigError, OSError, KeyError) as err:
        print(f"hps-gym tune: {err}", file=sys.stderr)
        return 2


def parse_seeds_args(argv: list[str]) -> argparse.Namespace:
    """Arguments of ``hps-gym tune seeds``."""
    p = argparse.ArgumentParser(prog="hps-gym tune seeds", description=_SEEDS_DESCRIPTION,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--config", default=None,
                   help="training config, by name (ppo) or file (needed to create the study; "
                        "joining workers may omit it: the study holds the config)")
    p.add_argument("--seeds", type=int, default=3, help="number of seeds (default 3)")
    p.add_argument("--first-seed", type=int, default=0, help="first seed (default 0)")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override one config key, as in hps-gym train")
    p.add_argument("--total-timesteps", type=int, default=None, help="training budget per seed")
    p.add_argument("--study", required=True, help="study name")
    p.add_argument("--report", type=Path, default=None, metavar="OUT",
                   help="when every seed is done, write the evaluation report to OUT")
    p.add_argument("--report-only", action="store_true", help="only write the report")
    p.add_argument("--quick", action="store_true", help="the quick evaluation suite (CI)")
    p.add_argument("--controllers", default=None,
                   help="classical controllers in the report (default: all; 'none': passive "
                        "only)")
    p.add_argument("--no-plots", action="store_true", help="no figures in the report")
    add_storage_args(p)
    add_worker_args(p)
    p.set_defaults(runs_dir=None)
    return p.parse_args(argv)


def _open_seeds(args: argparse.Namespace) -> tuple[Any, TrainConfig | None, list[int]]:
    import optuna

    storage = make_storage(args.storage, args.heartbeat, args.grace, args.max_retry)
    if args.config is None:
        study = optuna.load_study(study_name=args.study, storage=storage)
        attrs = study.user_attrs.get(STUDY_ATTR) or {}
        if attrs.get("kind") != "seeds":
            raise ConfigError(f"study {args.study!r} is not a multi-seed study")
        return study, load_config(data=attrs["config"]), list(attrs["seeds"])
    cfg = load_config(args.config, args.overrides, n_timesteps=args.total_timesteps)
    seeds = seed_list(args.seeds, args.first_seed)
    plain = cfg.to_dict()
    plain.pop("seed")
    attrs = {"kind": "seeds", "config": plain, "seeds": seeds}
    study = open_study(args.study, storage, attrs,
                       sampler=optuna.samplers.RandomSampler(),
                       pruner=optuna.pruners.NopPruner())
    return study, load_config(data=plain), seeds


def seeds_main(argv: list[str] | None = None) -> int:
    """Run ``hps-gym tune seeds``; returns the exit status."""
    args = parse_seeds_args(list(sys.argv[1:] if argv is None else argv))
    try:
        study, cfg, seeds = _open_seeds(args)
        if not args.report_only:
            queued = queue_seeds(study, seeds)
            if queued:
                print(f"hps-gym tune seeds: queued seeds {queued}", file=sys.stderr)
            runs_dir = args.runs_dir or Path("runs/seeds")
            objective = make_seed_objective(cfg, runs_dir, args.study)
            fail_stale_trials(study)  # a dead worker's seed goes back to the queue now
            if has_waiting(study):
                run_worker(study, objective, args.n_trials, args.timeout,
                           callbacks=[stop_when_queue_empty], max_retry=args.max_retry)
            print(leaderboard(study, top=len(seeds)))
        if args.report is not None:
            done = {r["seed"] for r in seed_runs(study)}
            missing = [s for s in seeds if s not in done]
            if missing:
                print(f"hps-gym tune seeds: seeds {missing} not done yet; no report (rerun "
                      "with --report-only when they are)", file=sys.stderr)
                return 0 if not args.report_only else 1
            path = report(study, args.report, quick=args.quick, controllers=args.controllers,
                          plots=not args.no_plots)
            print(f"Report: {path}")
    except KeyboardInterrupt:
        return 130
    except (ConfigError, OSError, KeyError) as err:
        print(f"hps-gym tune seeds: {err}", file=sys.stderr)
        return 2
    return 0
