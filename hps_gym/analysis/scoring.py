"""Score any controller on the benchmark from Python: :func:`evaluate`.

The controller runs the benchmark's episodes beside the paper's passive strut (the
reference) and, unless ``laws=False``, the plant's best fixed opening and its best law on
the validation roads, each on the declared objective; the result is the rows that
``hps-gym evaluate`` writes to ``summary.csv`` for these controllers.

Example (an open valve, a callable on batched observations; the default sensors)::

    import numpy as np
    from hps_gym.analysis import evaluate

    rows = evaluate(lambda obs: np.ones((len(obs), 1)), name="open", env_kwargs={},
                    quick=True)
    [(r["plant"], r["family"], round(r["objective"], 1)) for r in rows
     if r["controller"] == "agent:open"]
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from hps_gym.analysis import suite

__all__ = ["evaluate"]


def evaluate(policy: Any, plants: Sequence[str] | None = None,
             families: Sequence[str] = suite.ALL_FAMILIES, quick: bool = False,
             seeds: int | None = None, name: str | None = None,
             env_kwargs: Mapping[str, Any] | None = None, laws: bool = True,
             frontier: bool | None = None, progress: bool = False, jobs: int = 1,
             out: str | Path | None = None) -> list[dict[str, Any]]:
    """The benchmark's summary rows of a controller (and its yardsticks) per plant and family.

    Args:
        policy: An object with SB3's ``predict``, a callable on batched observations
            (N, n_obs) -> actions (N, 1), or a spec string as ``hps-gym evaluate --agent``
            takes it (a shipped name, a folder, an SB3 ``.zip``, ``module:callable``).
        plants: Plants (default: both).
        families: Road families (default: every one, held-out included).
        quick: The quick subset of every family (seconds to a minute), no frontier sweep.
        seeds: Seeds per scenario (default: all; 2 with ``quick``).
        name: The controller's name in the rows (``agent:<name>``).
        env_kwargs: What it observes (``observation``, ``preview``, ``strut_pressure``),
            when it does not say so itself (an ``env_kwargs`` attribute).
        laws: Run the best fixed opening and the best law beside it.
        frontier: Run the fixed-opening sweep for the frontier gains (default: not with
            ``quick``).
        progress: Progress lines on stderr.
        jobs: Worker processes, one plant each.
        out: Also write the full report (``evaluation.md``, ``summary.csv``, ...) there.

    Returns:
        ``summary.csv``'s rows (dicts with its columns) of every controller run.

    Raises:
        CandidateError: A policy that cannot be run (the message says why).
    """
    from hps_gym.analysis import ceiling as cl
    from hps_gym.analysis import main_job
    from hps_gym.analysis.candidates import load_candidate, policy_from
    from hps_gym.analysis.summary import summarise

    if isinstance(policy, (str, Path)):
        cand = load_candidate(policy, env_kwargs=env_kwargs)
    else:
        cand = policy_from(policy, name, env_kwargs)
    sweep = (not quick) if frontier is None else bool(frontier)

    def policies(plant: str) -> list[Any]:
        keys = ["best_passive", main_job.best_law(plant)] if laws else []
        return [*main_job.classical_policies(plant, keys, extras=False), cand]

    res = main_job.run_job(policies, plants, quick, seeds, families, progress=progress,
                           frontier=sweep, jobs=jobs)
    if out is not None:
        from hps_gym.analysis import report

        report.write(out, res.rows, {p: policies(p) for p in res.plant_times},
                     command="hps_gym.analysis.evaluate(...)", wall_time=res.wall_time,
                     plant_times=res.plant_times, quick=quick, plots=False,
                     fingerprint=suite.suite_fingerprint(), jobs=res.jobs, frontier=sweep)
    table, _ = summarise(res.rows)
    return [*table, *cl.summary_rows(table, cl.load())]
