"""Stages of the half-truck's MPC rows: runs of some families, kept side by side.

The MPC rows of :mod:`hps_gym.analysis.half_truck.mpc` take tens of minutes a family, and
they read no tuning record; the law rows they are paired with (passive, the best law, its
wheelbase-preview law) take seconds and read the tuning. A stage therefore

* keeps the MPC rows of every earlier stage in the folder that ran other families on the
  same plants with the same horizon (:func:`earlier`); any other earlier stage is
  replaced;
* reruns the law rows of every stage it keeps and of its own, with the tuning record given
  now (:func:`law_rows`), so all pairs share one tuning;
* refuses to keep an earlier stage whose passive rows the rerun does not reproduce
  (:func:`check_reproduced`): its episodes or the truck have changed since, so its MPC
  rows would be of another benchmark.

:data:`hps_gym.analysis.half_truck.mpc.RUN` lists the stages (command, families, seeds,
times, latency) and the best law of each plant the law rows ran.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from hps_gym.analysis.half_truck import mpc
from hps_gym.analysis.half_truck.rollout import run
from hps_gym.analysis.report import csv_text
from hps_gym.files import write_atomic

__all__ = ["check_reproduced", "earlier", "law_rows", "read", "write"]

MPC_KEYS = frozenset(v[0] for v in mpc.VARIANTS)
"""The row keys of the MPC rows (the rows a stage keeps)."""


def earlier(out: str | Path, families: Sequence[str], plants: Sequence[str]
            ) -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:
    """The earlier stages in ``out`` that a stage of ``families`` on ``plants`` keeps
    (other families, the same plants and horizon), and their episode rows (MPC and law
    rows)."""
    found = read(out)
    if found is None or found[1].get("horizon") != mpc.HORIZON:
        return [], []
    rows, meta = found
    kept = [s for s in meta.get("stages", []) if not set(s["families"]) & set(families)
            and set(s["latency"]) == set(plants)]
    fams = {f for s in kept for f in s["families"]}
    return kept, [r for r in rows if r["family"] in fams]


def read(out: str | Path) -> tuple[list[dict[str, Any]], dict[str, Any]] | None:
    """The MPC rows and record in the report folder ``out``, or None if no stage ran."""
    out = Path(out)
    if not (out / mpc.EPISODES).is_file() or not (out / mpc.RUN).is_file():
        return None
    return mpc.read_episodes(out / mpc.EPISODES), json.loads((out / mpc.RUN).read_text())


def law_rows(record: Mapping[str, Any], plant: str,
             stages: Sequence[tuple[Sequence[str], int]], progress: bool = False
             ) -> list[dict[str, Any]]:
    """The law rows (:func:`hps_gym.analysis.half_truck.mpc.law_policies` of ``record``)
    on the episodes of each ``(families, seeds)`` of ``stages``."""
    scen = [s for fams, seeds in stages for s in mpc.stage_scenarios(fams, seeds)]
    return run(mpc.law_policies(record), scen, plant, progress=progress)


def _key(r: Mapping[str, Any]) -> tuple:
    """An episode's identity; the payload as the episode file writes it (``"0.5"``)."""
    return r["plant"], r["family"], r["road"], str(r["load"]), int(r["seed"])


def check_reproduced(old: Sequence[Mapping[str, Any]], new: Sequence[Mapping[str, Any]],
                     rtol: float = 1e-5) -> None:
    """Raise unless the passive rows of ``new`` reproduce those of ``old`` (the earlier
    stages' rows): every old passive episode rerun, its return within ``rtol`` (the
    episode file keeps 6 significant digits).

    Raises:
        SystemExit: naming the first episode that differs or was not rerun.
    """
    fresh = {_key(r): r for r in new if r["controller"] == "passive"}
    for r in old:
        if r["controller"] != "passive":
            continue
        k = _key(r)
        got = fresh.get(k)
        if got is None or not math.isclose(float(got["return"]), r["return"], rel_tol=rtol):
            raise SystemExit(
                f"the earlier MPC stage's passive episode {k} returns {r['return']}, rerun "
                f"now {None if got is None else got['return']}: the episodes or the truck "
                "changed since, so its MPC rows are stale; run its families again "
                "(--mpc-families)")


def write(out: str | Path, results: Sequence[Mapping[str, Any]],
          laws: Sequence[Mapping[str, Any]], kept: Sequence[Mapping[str, Any]],
          kept_rows: Sequence[Mapping[str, Any]], stage: Mapping[str, Any],
          best_law: Mapping[str, str]) -> None:
    """Write :data:`~hps_gym.analysis.half_truck.mpc.EPISODES` and
    :data:`~hps_gym.analysis.half_truck.mpc.RUN` into ``out``.

    Args:
        out: The report folder.
        results: This stage's :func:`hps_gym.analysis.half_truck.mpc.run_plant` results.
        laws: The law rows of every stage (:func:`law_rows`).
        kept: The earlier stages kept (:func:`earlier`).
        kept_rows: Their rows; only their MPC rows are written again.
        stage: This stage's record (command, families, seeds, wall time, load average).
        best_law: Each plant's best law (the law rows').
    """
    out = Path(out)
    record = {**stage, "plant_times": {res["plant"]: [round(t, 1) for t in res["times"]]
                                       for res in results},
              "latency": {res["plant"]: res["latency"] for res in results}}
    rows = [*(r for r in kept_rows if r["controller"] in MPC_KEYS), *laws,
            *(r for res in results for r in res["rows"])]
    plants = list(dict.fromkeys(r["plant"] for r in rows))
    rows.sort(key=lambda r: (plants.index(r["plant"]), mpc.FAMILIES.index(r["family"])))
    meta = {"horizon": mpc.HORIZON, "best_law": dict(best_law), "stages": [*kept, record]}
    write_atomic(out / mpc.EPISODES, csv_text([{k: r[k] for k in mpc.COLUMNS} for r in rows],
                                              mpc.COLUMNS))
    write_atomic(out / mpc.RUN, json.dumps(meta, indent=1) + "\n")
