"""The semi-active ceiling and the MPC rows on a subset of scenarios (needs the optimal extra).

For every scenario (a road of one of the three evaluation families, an axle, a load,
a plant; short episodes from rest, the whole episode counted) this computes the
exact-env return of: the passive strut, the best fixed opening (a 1-D scan on that
episode), each classical law (tuned gains), full-state MPC with and without road
preview, and the ceiling (:func:`hps_gym.optimal.optimal_schedule`, started from
passive, the best fixed opening and the commands of the law that does best on that
episode; if a controller still beats it, it is re-optimised from that controller's
commands too). Three roads per family (:data:`ROADS`): the first of each family on
every axle and load, the other two on the front-full and rear-empty cases.

It writes the data into the package (:data:`DATA_OUT`, read by
``hps-gym evaluate`` through :mod:`hps_gym.analysis.ceiling`): ``ceiling.csv`` (one
row per scenario and controller, with ``fraction_of_ceiling`` and
``headroom_closed``), ``ceiling_schedules.csv`` (the ceiling's actions, replayable
on the exact env without CasADi) and ``ceiling_meta.json`` (the command and the
code version); and into ``--out`` the summary ``ceiling.md`` (tables, solve times,
the command and the code version) and ``ceiling_time_histories.png``.

``--agents NAME[,NAME...]`` adds shipped agents (``agents.load_pretrained``) as
controllers ``agent:NAME``: each observes what its own env keywords give it
(``observation``, ``preview``, ...) on the scenario's plant, axle, load and road,
and is scored with the scenario's reward (the benchmark's default), never the
reward it was trained for. ``--add-agents`` rolls them on every scenario of an
existing results folder without solving anything: it adds (or replaces) their rows
in ``ceiling.csv`` with the yardsticks against that folder's passive, best fixed and
ceiling rows, records its own command and code version in ``ceiling_meta.json``
(``additions``) beside the solve's, and rewrites ``ceiling.md`` and the figure
(the ceiling replayed from ``ceiling_schedules.csv``; only the figure's MPC trace
is re-run).

Usage::

    NUMBA_NUM_THREADS=1 OMP_NUM_THREADS=1 .venv/bin/python scripts/optimal_ceiling.py \\
        --out docs/optimal            # front full and rear empty of every road (36 scenarios)
    ... --all --out docs/optimal      # and the first road of each family on every case (48)
    ... --scenarios paper-sine-2hz-rear-full,field-iso-d12-front-empty --out /tmp/x \\
        --data-out /tmp/x
    ... --scenarios paper-bump-5ms-rear-empty --duration 1 --horizon-study 10,20,30
    ... --provenance docs/optimal/ceiling.md   # rewrite ceiling_meta.json from that header
    ... --add-agents --agents td3-long,td3     # agent rows into the committed results
"""

from __future__ import annotations

from hps_gym.optimal.study.cases import ROADS, Case, case_of, cases
from hps_gym.optimal.study.cli import main
from hps_gym.optimal.study.files import CSV_NAME, DATA_OUT, META_NAME, SCHEDULES_NAME, provenance
from hps_gym.optimal.study.solve import BEST_START, run_case, solve_all

__all__ = ["BEST_START", "CSV_NAME", "DATA_OUT", "META_NAME", "ROADS", "SCHEDULES_NAME", "Case",
           "case_of", "cases", "main", "provenance", "run_case", "solve_all"]
