"""``hps-gym evaluate``: the benchmark's main job (policies in, report out).

Builds the policies of each plant (the paper's passive strut, the best fixed
opening, the classical laws with their tuned gains, a load-blind row for the best
law, the same law with the other plant's gains, and agents), runs them with the
frontier sweep over the evaluation suite and the held-out family
(:mod:`hps_gym.analysis.rollout`), and writes the Markdown report, its figures and
``summary.csv`` (:mod:`hps_gym.analysis.report`).

Agents are never imported from here: an agent is loaded through the agent loaders
registered as entry points (:mod:`hps_gym.plugins`, a callable ``load(name_or_path)
-> object with predict``; the ``agents`` package of this repository registers one),
or passed in as a :class:`~hps_gym.analysis.rollout.Policy` to :func:`evaluate`.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from hps_gym.analysis import rollout, suite
from hps_gym.analysis.candidates import CandidateError, load_candidate
from hps_gym.analysis.processes import job_count, map_plants
from hps_gym.analysis.rollout import Policy

__all__ = ["MODELS", "JobResult", "agent_policy", "classical_policies", "evaluate", "main",
           "run_job"]

DEFAULT_AGENTS = ("sensors-v2", "preview-v2", "td3-long", "distill-preview", "distill-preview-v2",
                  "residual-paper", "residual-field")
"""The shipped agents the main job evaluates (when an entry point can load them)."""
NOMINAL_LOAD = "full"
"""Payload of the load-blind law's strut model: the paper's design case."""
LAWS = ("skyhook_on_off", "skyhook_continuous", "groundhook", "hybrid", "add", "mixed_sh_add")

KNOWS_LAW = "sensors; exact plant, axle and payload (load-scheduled)"
KNOWS_FREE = "sensors only (two-state law: reads no plant parameter)"
MODEL_FREE = ("skyhook_on_off", "groundhook_on_off", "add", "mixed_sh_add")
"""Laws that read no plant parameter (they switch between two tuned openings)."""
KNOWS_BLIND = "sensors; exact plant and axle, full-truck payload (load-blind)"
KNOWS_FIXED = "axle (one orifice per plant and axle)"


def _note(msg: str) -> None:
    print(f"hps-gym evaluate: {msg}", file=sys.stderr, flush=True)


def _gains_meta(plant: str, gains_file: str | Path | None = None) -> Mapping[str, Any]:
    import yaml

    from hps_gym.controllers import gains_path

    path = Path(gains_file) if gains_file else gains_path(plant)
    if not path.exists():
        return {}
    return (yaml.safe_load(path.read_text()) or {}).get("meta", {}) or {}


def best_law(plant: str, gains_file: str | Path | None = None, model_based: bool = False
             ) -> str:
    """The law with the highest objective on the validation roads on a plant (its gains
    file's ``validation_objective``, written by ``scripts/tune_classical.py``; skyhook
    continuous when the file records none); ``model_based``: among the laws that read
    the plant's parameters. Never chosen on the evaluation or held-out roads."""
    laws = _gains_meta(plant, gains_file).get("laws", {}) or {}
    ok = {k: v for k, v in laws.items() if not (model_based and k in MODEL_FREE)
          and "validation_objective" in v}
    if not ok:
        return "skyhook_continuous"
    return max(ok, key=lambda k: ok[k]["validation_objective"])


def _law(key: str, plant: str, gains_file: Path | None, label: str | None = None,
         suffix: str = "", knows: str = KNOWS_LAW, model: Mapping[str, Any] | None = None,
         ) -> Policy:
    from hps_gym.controllers import make_controller

    probe = make_controller(key, {"plant": plant},
                            gains_file=gains_file)

    def make(env: Any) -> Any:
        if model is None:
            return make_controller(key, env, gains_file=gains_file)
        config = env.config.to_dict()
        config.pop("road", None)
        return make_controller(key, {**config, **model}, gains_file=gains_file)

    kind = "passive" if key == "passive" else "fixed" if key == "best_passive" else "law"
    return Policy(key + suffix, label or probe.label, make, knows=knows, kind=kind,
                  gains=dict(probe.gains))


def classical_policies(plant: str, keys: Sequence[str] | None = None,
                       gains_file: str | Path | None = None, extras: bool = True
                       ) -> list[Policy]:
    """The passive strut, the best fixed opening and the classical laws on one plant.

    Args:
        plant: The plant (its gains file, :func:`hps_gym.controllers.gains_path`).
        keys: Controller keys (default: the best fixed opening and every law).
        gains_file: Gains file instead of the plant's.
        extras: Add a load-blind row for the plant's best law that reads the plant
            (strut model of the full truck), and, when another plant has a gains file,
            that plant's best law with its gains (a controller tuned on the other plant).
    """
    from hps_gym.controllers import gains_path

    gf = Path(gains_file) if gains_file else None
    keys = list(keys) if keys is not None else ["best_passive", *LAWS]
    out = [_law("passive", plant, gf, "Passive (paper's 7.5 mm)", knows="nothing")]
    for k in keys:
        if k == "passive":
            continue
        knows = KNOWS_FIXED if k == "best_passive" else KNOWS_FREE if k in MODEL_FREE \
            else KNOWS_LAW
        out.append(_law(k, plant, gf, "Best fixed opening" if k == "best_passive" else None,
                        knows=knows))
    top = best_law(plant, gf)
    for pol in out:
        pol.best = pol.key == top
    if extras:
        best = best_law(plant, gf, model_based=True)
        blind = _law(best, plant, gf, suffix="_load_blind", knows=KNOWS_BLIND,
                     model={"load": NOMINAL_LOAD})
        blind.label += " (load-blind)"
        out.append(blind)
        for other in rollout.plants():
            if other != plant and gains_path(other).exists():
                best_o = best_law(other)
                pol = _law(best_o, plant, gains_path(other), suffix=f"_{other}_gains")
                pol.label += f" ({other}-plant gains)"
                pol.knows = ("sensors only" if best_o in MODEL_FREE else
                             "sensors; exact plant, axle and payload") + \
                    f"; gains tuned on the {other} plant"
                out.append(pol)
    return out


def agent_policy(spec: str, loaders: Sequence[Callable[..., Any]] | None = None,
                 vecnormalize: str | Path | None = None,
                 env_kwargs: Mapping[str, Any] | None = None) -> Policy:
    """A :class:`Policy` for an agent spec (:func:`hps_gym.analysis.candidates.load_candidate`,
    which takes the same arguments).

    Raises:
        CandidateError: Nothing could load it.
    """
    return load_candidate(spec, vecnormalize=vecnormalize, env_kwargs=env_kwargs,
                          loaders=loaders)


def scenarios(quick: bool = False, seeds: int | None = None,
              families: Sequence[str] = suite.ALL_FAMILIES, plant: str = "paper"
              ) -> list[suite.Scenario]:
    """The scenarios of the main job on one plant (every plant takes the held-out mid
    payload, a payload fraction)."""
    out = [s for s in suite.evaluation_suite(quick=quick, seeds=seeds) if s.family in families]
    if "heldout" in families:
        out += suite.heldout_scenarios(quick=quick, seeds=seeds)
    return out


_JOB: dict[str, Any] = {}
"""The job a forked worker runs (set by :func:`evaluate` before the fork)."""


def _run_plant(plant: str) -> tuple[str, list[dict[str, Any]], float, float]:
    """Rollouts and the frontier sweep of one plant (in this process or a worker):
    ``(plant, rows, wall time [s], CPU time [s])``."""
    from threadpoolctl import threadpool_limits

    job = _JOB
    t0 = time.perf_counter()
    c0 = time.process_time()
    scen = scenarios(job["quick"], job["seeds"], job["families"], plant)
    # a policy's small matrix products are far slower on a thread pool than on one thread
    with threadpool_limits(limits=1):
        rows = rollout.run(list(job["policies"](plant)), scen, plant, job["n_threads"],
                           job["progress"])
        if job["frontier"]:
            rows += rollout.sweep(scen, plant, job["n_threads"], job["progress"])
    return plant, rows, time.perf_counter() - t0, time.process_time() - c0


@dataclass(frozen=True)
class JobResult:
    """The rollouts of a main job: every episode row (sweep rows included), per plant its
    wall and CPU time [s], the job's wall time [s] and its worker processes."""

    rows: list[dict[str, Any]]
    plant_times: dict[str, tuple[float, float]]
    wall_time: float
    jobs: int


def run_job(policies: Callable[[str], Sequence[Policy]], plants: Sequence[str] | None = None,
            quick: bool = False, seeds: int | None = None,
            families: Sequence[str] = suite.ALL_FAMILIES, n_threads: int = 1,
            progress: bool = True, frontier: bool = True, jobs: int | None = None
            ) -> JobResult:
    """The rollouts of the main job (no file written).

    Args:
        policies: ``policies(plant)`` -> the policies of that plant (passive first).
        plants: Plants to evaluate (default: every plant the env offers).
        quick: The quick subset of every family (:func:`hps_gym.analysis.suite.evaluation_suite`).
        seeds: Seeds per scenario.
        families: Families to run.
        n_threads: Threads of each vector env.
        progress: Progress lines on stderr.
        frontier: Run the fixed-opening sweep (the frontier gains need it).
        jobs: Worker processes, one plant each (None: one per plant, at most one per
            CPU; 1 runs everything in this process). Workers are forked, so ``policies`` need
            not be picklable.
    """
    plants = list(plants or rollout.plants())
    jobs = job_count(len(plants), jobs)
    _JOB.clear()
    _JOB.update(policies=policies, quick=quick, seeds=seeds, families=tuple(families),
                n_threads=n_threads, progress=progress, frontier=frontier)
    t0 = time.perf_counter()
    results = map_plants(_run_plant, plants, jobs)
    return JobResult([r for _, rr, _, _ in results for r in rr],
                     {p: (t, c) for p, _, t, c in results}, time.perf_counter() - t0, jobs)


def evaluate(policies: Callable[[str], Sequence[Policy]], out: str | Path,
             plants: Sequence[str] | None = None, quick: bool = False,
             seeds: int | None = None, families: Sequence[str] = suite.ALL_FAMILIES,
             n_threads: int = 1, plots: bool = True, command: str = "hps-gym evaluate",
             progress: bool = True, frontier: bool = True, jobs: int | None = None) -> Path:
    """Run the main job (:func:`run_job`) and write the report; returns its path.

    ``plots``: draw the figures; ``command``: the command line quoted in the report; the
    other arguments are :func:`run_job`'s.
    """
    from hps_gym.analysis import report

    plants = list(plants or rollout.plants())
    res = run_job(policies, plants, quick, seeds, families, n_threads, progress, frontier,
                  jobs)
    pols = {p: list(policies(p)) for p in plants}
    return report.write(out, res.rows, pols, command=command, wall_time=res.wall_time,
                        plant_times=res.plant_times, quick=quick, plots=plots,
                        fingerprint=suite.suite_fingerprint(), jobs=res.jobs,
                        frontier=frontier)


MODELS = ("quarter_car", "half_truck")
"""The models ``--model`` selects: the quarter car (this job) or the half-truck
(:mod:`hps_gym.analysis.half_truck.job`, its own options)."""


def _model(argv: Sequence[str]) -> tuple[str, list[str]]:
    """``--model`` (default ``quarter_car``) and the other arguments.

    Raises:
        SystemExit: an unknown model, naming the valid ones.
    """
    p = argparse.ArgumentParser(prog="hps-gym evaluate", add_help=False)
    p.add_argument("--model", default=MODELS[0])
    ns, rest = p.parse_known_args(list(argv))
    if ns.model not in MODELS:
        raise SystemExit(f"hps-gym evaluate: unknown --model {ns.model!r}; valid: "
                         f"{list(MODELS)}")
    return ns.model, rest


def _parse(argv: Sequence[str]) -> argparse.Namespace:
    p = argparse.ArgumentParser(
        prog="hps-gym evaluate",
        description="The benchmark: every controller on the declared objective, against "
                    "the passive frontier, per plant and road family, with 95 % intervals "
                    "over road seeds; writes OUT/evaluation.md, OUT/summary.csv and figures.")
    p.add_argument("--model", default=MODELS[0], choices=MODELS,
                   help="quarter_car (default: this report) or half_truck (the half-truck "
                        "section, docs/evaluation/half_truck; `hps-gym evaluate --model "
                        "half_truck --help` lists its options)")
    p.add_argument("--out", default="evaluation-report",
                   help="output folder (default: ./evaluation-report; the committed report: "
                        "docs/evaluation)")
    p.add_argument("--plants", default="all",
                   help=f"comma-separated plants or 'all' (valid: {', '.join(rollout.plants())})")
    p.add_argument("--controllers", default=None,
                   help="comma-separated controller keys (default: best_passive and every "
                        f"law: {','.join(LAWS)}); passive is always the reference")
    p.add_argument("--agent", action="append", default=None, metavar="SPEC",
                   help="an agent to evaluate (repeatable): a shipped name, an exported "
                        "folder, an SB3 .zip, an rl-baselines3-zoo log folder or "
                        f"module:callable (default: {', '.join(DEFAULT_AGENTS)})")
    p.add_argument("--vecnormalize", default=None, metavar="FILE",
                   help="with an SB3 .zip: its saved VecNormalize (default: a "
                        "vecnormalize.pkl beside the zip)")
    p.add_argument("--agent-env-kwargs", default=None, type=_mapping, metavar="YAML",
                   help="what the agents observe, when their files do not say: env keywords "
                        "as a YAML/JSON mapping, e.g. '{observation: full}' ('{}': the "
                        "default sensors)")
    p.add_argument("--no-agent", action="store_true", help="evaluate no agent")
    p.add_argument("--quick", action="store_true",
                   help="a small subset of every family, no frontier sweep, the best fixed "
                        "opening and the best law only (scores a candidate in about a "
                        "minute; the report says so)")
    p.add_argument("--seeds", type=int, default=None, choices=range(1, suite.N_SEEDS + 1),
                   metavar=f"1-{suite.N_SEEDS}", help="seeds per scenario")
    p.add_argument("--families", default=",".join(suite.ALL_FAMILIES),
                   help="comma-separated families (sine,bump,iso,heldout)")
    p.add_argument("--threads", type=int, default=1, help="threads of each vector env")
    p.add_argument("--jobs", type=int, default=None,
                   help="worker processes, one plant each (default: one per plant, at most "
                        "one per CPU)")
    p.add_argument("--gains", default=None, help="a gains file instead of each plant's")
    p.add_argument("--no-frontier", action="store_true", help="skip the fixed-opening sweep")
    p.add_argument("--no-plots", action="store_true", help="skip the figures")
    p.add_argument("--quiet", action="store_true", help="no progress lines")
    return p.parse_args(list(argv))


def _mapping(text: str) -> dict[str, Any]:
    """A YAML (or JSON) mapping from the command line."""
    import yaml

    try:
        value = yaml.safe_load(text)
    except yaml.YAMLError as err:
        raise argparse.ArgumentTypeError(f"not YAML: {err}") from None
    if not isinstance(value, dict):
        raise argparse.ArgumentTypeError(f"{text!r} is not a mapping")
    return value


def _choices(text: str, valid: Sequence[str], what: str) -> list[str]:
    items = [x.strip() for x in text.split(",") if x.strip()]
    bad = [x for x in items if x not in valid]
    if bad or not items:
        raise SystemExit(f"hps-gym evaluate: unknown {what} {bad or [text]}; valid: "
                         f"{list(valid)}")
    return items


def main(argv: Sequence[str] | None = None) -> int:
    """``hps-gym evaluate``: run the main job and write the report; prints its path."""
    from hps_gym.controllers import CONTROLLER_KEYS

    argv = list(sys.argv[1:] if argv is None else argv)
    model, rest = _model(argv)
    if model == "half_truck":
        from hps_gym.analysis.half_truck import job

        return job.main(rest)
    args = _parse(argv)
    plants = list(rollout.plants()) if args.plants == "all" else \
        _choices(args.plants, rollout.plants(), "plant(s)")
    families = _choices(args.families, suite.ALL_FAMILIES, "famil(ies)")
    keys = None if args.controllers is None else \
        _choices(args.controllers, CONTROLLER_KEYS, "controller(s)")
    agents: list[Policy] = []
    if not args.no_agent:
        options = {k: v for k, v in (("vecnormalize", args.vecnormalize),
                                     ("env_kwargs", args.agent_env_kwargs)) if v is not None}
        for spec in (args.agent or DEFAULT_AGENTS):
            try:
                agents.append(load_candidate(spec, **options))
            except CandidateError as err:
                print(f"hps-gym evaluate: {err}", file=sys.stderr)
                return 2
    if args.quick and keys is None:
        keys = ["best_passive", "best_law"]

    def policies(plant: str) -> list[Policy]:
        ks = None if keys is None else [best_law(plant, args.gains) if k == "best_law" else k
                                         for k in keys]
        own = [a for a in agents if a.plants is None or plant in a.plants]
        return [*classical_policies(plant, ks, args.gains, extras=args.controllers is None
                                    and not args.quick), *own]

    command = " ".join(["hps-gym evaluate", *argv])
    path = evaluate(policies, args.out, plants, args.quick, args.seeds, families, args.threads,
                    not args.no_plots, command, not args.quiet,
                    not (args.no_frontier or args.quick), args.jobs)
    print(f"Report: {Path(path).resolve()}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

