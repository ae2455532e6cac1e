"""Multi-seed runs (``hps-gym tune seeds``): one config over N seeds, one trial per seed.

Usage::

    hps-gym tune seeds --config configs/ppo.yml --seeds 5 --study ppo-seeds      # each worker
    hps-gym tune seeds --study ppo-seeds --report docs/ppo-seeds --report-only   # afterwards

The seeds are the trials of an Optuna study, so they spread over workers exactly
like a tuning study (:mod:`agents.tune.storage`: same storage, ``--storage`` or
``$HPS_GYM_OPTUNA_STORAGE``, same heartbeat and retry of a dead worker's trial).
The worker that creates the study queues one trial per seed
(``study.enqueue_trial``); every worker then takes queued trials until none is
left, trains the config with that seed through :func:`agents.train.train`, and
stores the run folder and the final validation figures (training-side
scenarios) with the trial. A seed whose worker died is queued again and taken by
the next worker that starts (or is restarted).

When every seed is done, ``--report OUT`` hands the runs to the evaluation
report (:mod:`hps_gym.analysis`: the evaluation suite, passive and the
classical laws vs one agent per seed, ``OUT/evaluation.md``). The run folders
must then be readable from the reporting machine (a shared filesystem, or copy
them back: each trial's ``run_dir`` and ``worker`` are in the leaderboard).
"""

from __future__ import annotations

import json
import time
import warnings
from pathlib import Path
from typing import Any

from ..config import ConfigError, TrainConfig, load_config
from .objective import objective_from_config
from .search import METRICS
from .storage import worker_id


def seed_list(n: int, first: int) -> list[int]:
    if n < 1:
        raise ConfigError(f"--seeds {n}: at least one seed")
    return list(range(first, first + n))


def enqueue_seeds(study: Any, seeds: list[int]) -> list[int]:
    """Queue a trial for every seed that has no trial yet; returns the seeds queued."""
    have = {t.user_attrs.get("seed") for t in study.get_trials(deepcopy=False)}
    queued = []
    for s in seeds:
        if s not in have:
            study.enqueue_trial({}, user_attrs={"seed": int(s)})
            queued.append(s)
    return queued


def make_seed_objective(cfg: TrainConfig, runs_dir: str | Path, study_name: str) -> Any:
    """Objective of a seed trial: train ``cfg`` with the trial's queued seed, no pruning."""
    runs_dir = Path(runs_dir)

    def objective(trial: Any) -> float:
        import optuna

        seed = trial.user_attrs.get("seed")
        trial.set_user_attr("worker", worker_id())
        if seed is None:  # another worker took the last queued seed between our checks
            trial.study.stop()
            raise optuna.TrialPruned("no seed left in the queue")
        run = load_config(data=cfg.to_dict(), seed=int(seed))
        run_dir = runs_dir / study_name / f"seed-{int(seed)}"
        trial.set_user_attr("run_dir", str(run_dir.resolve()))
        trial.set_user_attr("config", json.loads(json.dumps(run.to_dict())))
        value = objective_from_config(run, trial, run_dir, {"metric": METRICS[0]}, prune=False)
        return value

    return objective


def stop_when_queue_empty(study: Any, trial: Any) -> None:
    from optuna.trial import TrialState

    if not study.get_trials(deepcopy=False, states=(TrialState.WAITING,)):
        study.stop()


def seed_runs(study: Any) -> list[dict[str, Any]]:
    """The completed seed trials: ``{seed, run_dir, value, worker}``, by seed."""
    from optuna.trial import TrialState

    out = {}
    for t in study.get_trials(deepcopy=False, states=(TrialState.COMPLETE,)):
        seed = t.user_attrs.get("seed")
        if seed is not None and seed not in out:
            out[seed] = {"seed": int(seed), "run_dir": t.user_attrs.get("run_dir"),
                         "value": t.value, "worker": t.user_attrs.get("worker")}
    return [out[s] for s in sorted(out)]


def report(study: Any, out: str | Path, quick: bool = False, controllers: str | None = None,
           plots: bool = True) -> Path:
    """Evaluate every seed's agent with :mod:`hps_gym.analysis` and write its report.

    The policies are passive, the classical laws (``controllers``, default: all;
    ``"none"``: passive only) and one agent per seed (``agent:<study>-s<seed>``, the
    run's exported best model), on the paper's plant.

    Returns:
        The path of ``OUT/evaluation.md``.
    """
    from hps_gym.analysis import main_job as ev
    from hps_gym.analysis.rollout import Policy

    from ..pretrained import load

    runs = seed_runs(study)
    if not runs:
        raise ConfigError(f"study {study.study_name!r} has no completed seed yet")
    agents = []
    for r in runs:
        name = f"{study.study_name}-s{r['seed']}"
        pol = ev.agent_policy(str(Path(r["run_dir"]) / "export"), loaders=[load])
        if pol is None:
            raise ConfigError(f"seed {r['seed']}: no loadable agent in {r['run_dir']}/export "
                              f"(trained on {r['worker']}; copy the run folder here)")
        agents.append(Policy(f"agent:{name}", f"agent {name}", pol.make, pol.env_kwargs,
                             pol.knows, "agent"))
    keys = None if controllers is None else \
        [k for k in controllers.split(",") if k.strip() and k.strip() != "none"]

    def policies(plant: str) -> list[Policy]:
        return [*ev.classical_policies(plant, keys, extras=False), *agents]

    command = f"hps-gym tune seeds --study {study.study_name} --report {out} --report-only" + \
        (" --quick" if quick else "")
    return ev.evaluate(policies, out, ["paper"], quick=quick, plots=plots, command=command,
                       frontier=not quick)


def queue_seeds(study: Any, seeds: list[int]) -> list[int]:
    """The creator queues every seed; a joining worker waits for that (up to 30 s), then
    queues only what is still missing (the creator died before queueing them all)."""
    if getattr(study, "created_here", False):
        queued = enqueue_seeds(study, seeds)
        study.set_user_attr("seeds_queued", True)
        return queued
    for _ in range(300):
        if study.user_attrs.get("seeds_queued"):
            return []
        time.sleep(0.1)
    return enqueue_seeds(study, seeds)


def fail_stale_trials(study: Any) -> None:
    """Fail the study's RUNNING trials whose heartbeat went stale, and run their callback.

    The storage's stale-trial callback (:func:`~agents.tune.storage.retry_callback`)
    queues each one again, so a dead worker's seed is taken by this worker now rather
    than after its next trial. Without heartbeats (a storage made with
    ``heartbeat=None``) nothing is failed.

    Args:
        study: The seeds study.
    """
    import optuna

    with warnings.catch_warnings():
        # Optuna marks fail_stale_trials (its heartbeat feature) experimental: every call
        # warns ExperimentalWarning, which says nothing about this study.
        warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
        optuna.storages.fail_stale_trials(study)


def has_waiting(study: Any) -> bool:
    from optuna.trial import TrialState

    return bool(study.get_trials(deepcopy=False, states=(TrialState.WAITING,)))
