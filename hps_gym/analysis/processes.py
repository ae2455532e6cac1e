"""Worker processes of an evaluation job: one per plant, forked, at most one per CPU."""

from __future__ import annotations

import multiprocessing
import os
from collections.abc import Callable, Sequence
from typing import Any

__all__ = ["default_jobs", "job_count", "map_plants"]


def default_jobs(n_plants: int) -> int:
    """Worker processes of a job: one per plant, at most one per CPU."""
    cpus = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    return max(1, min(n_plants, cpus or 1))


def job_count(n_plants: int, jobs: int | None) -> int:
    """``jobs`` clipped to [1, n_plants], or :func:`default_jobs` when None."""
    return default_jobs(n_plants) if jobs is None else max(1, min(int(jobs), n_plants))


def map_plants(fn: Callable[[Any], Any], work: Sequence[Any], jobs: int) -> list[Any]:
    """``[fn(w) for w in work]``, in ``jobs`` forked processes where the platform forks
    (the workers inherit the parent's state, e.g. the job's policies); else in order here."""
    if jobs > 1 and "fork" in multiprocessing.get_all_start_methods():
        with multiprocessing.get_context("fork").Pool(jobs) as pool:
            return pool.map(fn, work, chunksize=1)
    return [fn(w) for w in work]
