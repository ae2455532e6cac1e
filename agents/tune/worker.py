"""One worker's loop over a study's trials (Ctrl-C or SIGTERM fails only its own trial)."""

from __future__ import annotations

import argparse
import copy
from collections.abc import Callable
from pathlib import Path
from typing import Any

from .storage import (
    DEFAULT_GRACE,
    DEFAULT_HEARTBEAT,
    DEFAULT_MAX_RETRY,
    retry_callback,
    worker_id,
)


def run_worker(study: Any, objective: Callable[[Any], float], n_trials: int | None = None,
               timeout: float | None = None, max_trials: int | None = None,
               catch: tuple[type[BaseException], ...] = (Exception,),
               callbacks: list[Callable[[Any, Any], None]] | None = None,
               max_retry: int | None = DEFAULT_MAX_RETRY) -> Any:
    """Run trials of ``study`` in this process until a limit is reached.

    Args:
        study: The study (from :func:`open_study`).
        objective: ``f(trial) -> float``.
        n_trials: Trials this worker runs (None: until ``timeout``/``max_trials``).
        timeout: Seconds after which this worker starts no new trial.
        max_trials: Stop once the whole study has this many COMPLETE + PRUNED trials.
        catch: Exceptions of one trial that fail it without stopping the worker.
        callbacks: Extra Optuna callbacks.
        max_retry: Times an interrupted trial is queued again in all.

    Raises:
        KeyboardInterrupt: after the interrupted trial was marked FAIL and queued again.
    """
    import optuna
    from optuna.trial import TrialState

    cbs = list(callbacks or [])
    if max_trials is not None:
        cbs.append(optuna.study.MaxTrialsCallback(
            max_trials, states=(TrialState.COMPLETE, TrialState.PRUNED)))
        done = len(study.get_trials(deepcopy=False,
                                    states=(TrialState.COMPLETE, TrialState.PRUNED)))
        if done >= max_trials:
            return study
    try:
        study.optimize(objective, n_trials=n_trials, timeout=timeout, catch=catch,
                       callbacks=cbs, gc_after_trial=True)
    except KeyboardInterrupt:
        _retry_interrupted(study, max_retry)
        raise
    return study


def _retry_interrupted(study: Any, max_retry: int | None = DEFAULT_MAX_RETRY) -> None:
    """Queue again this worker's trial that Ctrl-C/SIGTERM just failed.

    A failed trial counts as queued once a later trial names it as the one it retries
    (Optuna's public ``retried_trial_number``), so a second interrupt queues nothing twice.
    """
    from optuna.trial import TrialState

    callback = retry_callback(max_retry)
    trials = study.get_trials(deepcopy=False)
    retried = {callback.retried_trial_number(t) for t in trials}
    me = worker_id()
    failed = [t for t in trials if t.state == TrialState.FAIL
              and t.user_attrs.get("worker") == me and t.number not in retried]
    if failed:
        callback(study, copy.deepcopy(failed[-1]))


def add_worker_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("--n-trials", type=int, default=None,
                   help="trials this worker runs (default: until --timeout / --max-trials)")
    p.add_argument("--timeout", type=float, default=None,
                   help="seconds after which this worker starts no new trial")
    p.add_argument("--max-trials", type=int, default=None,
                   help="stop when the whole study has this many complete + pruned trials")
    p.add_argument("--runs-dir", type=Path, default=Path("runs/tune"),
                   help="parent of the trials' run folders (default: runs/tune)")
    p.add_argument("--heartbeat", type=int, default=DEFAULT_HEARTBEAT,
                   help=f"seconds between heartbeats of a running trial ({DEFAULT_HEARTBEAT})")
    p.add_argument("--grace", type=int, default=DEFAULT_GRACE,
                   help="seconds without heartbeat after which a running trial is failed "
                        f"({DEFAULT_GRACE})")
    p.add_argument("--max-retry", type=int, default=DEFAULT_MAX_RETRY,
                   help=f"times a dead worker's trial is queued again ({DEFAULT_MAX_RETRY})")
