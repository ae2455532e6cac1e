"""The half-truck's passive frontier: a fixed (front, rear) opening sweep on the training roads.

The quarter car's frontier (:mod:`hps_gym.analysis.frontier`, its curves and gains in
:mod:`hps_gym.analysis.summary`) for two valves: every pair of :data:`GRID` (both valves'
normalised openings, all inside the valve's range) is a fixed controller, run over the
half-truck's training roads (:func:`hps_gym.analysis.half_truck.scenarios.training`, the
roads the best fixed openings are tuned on). Per plant and road family of those roads each
pair is a point (dynamic tire load, seat Wk RMS), both geometric-mean ratios to the passive
truck (:func:`hps_gym.analysis.summary.curves`, the pair of diameters being the opening),
and the frontier F(x) is the least seat Wk RMS a fixed pair reaches with a tire load of at
most x (:func:`hps_gym.analysis.frontier.frontier_at`).

A controller's frontier gain, 100 (y_c / F(x_c) - 1) [%] (negative: more comfortable than
every fixed pair with the same road holding), needs its point on the same roads: the job
runs every controller over the training roads too (:func:`frontier_gains`), and
``summary.csv``'s frontier columns of a family are that family's gain on the training
roads (none for ``heldout`` and ``all``, as the quarter car's) - in-sample for the tuned
laws and the agents, which were chosen on those roads. No choice is made here: nothing is
tuned on the sweep.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from hps_gym.analysis import statistics as st
from hps_gym.analysis import summary as qs
from hps_gym.analysis.frontier import efficient
from hps_gym.analysis.half_truck.rollout import env_config, run
from hps_gym.analysis.rollout import Policy
from hps_gym.analysis.suite import FAMILIES, Scenario

__all__ = ["FRONTIER_COLUMNS", "GRID", "POINT_COLUMNS", "best_point", "frontier_gains",
           "point_rows", "sweep", "sweep_policies"]

GRID: tuple[float, ...] = (-1.0, -0.5, 0.0, 0.5, 1.0)
"""Normalised openings of each valve in the sweep (0: the passive 7.5 mm orifice; -1 and
+1 the valve's ends): its 5 x 5 = 25 (front, rear) pairs."""
FRONTIER_COLUMNS: tuple[str, ...] = ("frontier_gain", "frontier_gain_lo", "frontier_gain_hi",
                                     "frontier_n")
"""``summary.csv``'s frontier columns (the quarter car's names; ``frontier_n`` the
episodes behind the interval)."""
POINT_COLUMNS: tuple[str, ...] = ("plant", "family", "front", "rear", "front_mm", "rear_mm",
                                  "dlc_change", "wk_change", "stops_s", "objective",
                                  "on_frontier")
"""Columns of ``frontier.csv`` (:func:`point_rows`): one row per swept pair, plant and
family."""
SWEEP = "sweep"
"""The ``controller`` of the sweep's episode rows (as the quarter car's)."""


def _diameter(area: float) -> float:
    return float(math.sqrt(4.0 * area / math.pi))


def sweep_policies(grid: Sequence[float] = GRID) -> list[Policy]:
    """One fixed-openings policy per (front, rear) pair of ``grid``."""
    from hps_gym.analysis.half_truck.policies import predictor

    return [Policy(f"{SWEEP} {a:+g} {b:+g}", "fixed openings", (
        lambda config, a=a, b=b: predictor("best_fixed", config, {"front": a, "rear": b})),
        kind="fixed", gains={"front": a, "rear": b}) for a in grid for b in grid]


def sweep(plant: str, scenarios: Sequence[Scenario], grid: Sequence[float] = GRID,
          progress: bool = False) -> list[dict[str, Any]]:
    """The sweep's episode rows on one plant: every pair of ``grid`` over ``scenarios``.

    Returns:
        :func:`hps_gym.analysis.half_truck.rollout.run`'s rows with ``controller`` =
        ``"sweep"``, ``front`` and ``rear`` (the actions), ``diameter`` = (front, rear)
        orifice diameters [m] (the opening :func:`hps_gym.analysis.summary.curves`
        sorts and groups by) and ``inside`` = True.
    """
    valve = env_config(plant, "full", 10.0).valve()
    pols = sweep_policies(grid)
    rows = run(pols, scenarios, plant, progress=progress)
    gains = {p.key: p.gains for p in pols}
    out = []
    for r in rows:
        g = gains[r["controller"]]
        d = tuple(_diameter(float(valve.area(g[k]))) for k in ("front", "rear"))
        out.append({**r, "controller": SWEEP, "label": "fixed openings", "front": g["front"],
                    "rear": g["rear"], "diameter": d, "inside": True})
    return out


def frontier_gains(rows: Sequence[Mapping[str, Any]]
                   ) -> dict[tuple[str, str, str], st.Estimate]:
    """Every controller's frontier gain per plant and family of the swept roads.

    Args:
        rows: Episode rows on the swept roads: the sweep's (:func:`sweep`), the passive
            truck's and the controllers'.

    Returns:
        (controller, plant, family) -> the gain [%] with its 95 % interval and n
        (:func:`hps_gym.analysis.summary.frontier_estimate`); families ``sine``, ``bump``
        and ``iso`` only.
    """
    out: dict[tuple[str, str, str], st.Estimate] = {}
    for (plant, fam), points in qs.curves(rows).items():
        prow = [r for r in rows if r["plant"] == plant and r["controller"] != SWEEP]
        cases = qs.family_cases(prow).get(fam, [])
        for ctrl in dict.fromkeys(r["controller"] for r in prow):
            out[(ctrl, plant, fam)] = qs.frontier_estimate(prow, ctrl, cases, points)
    return out


def point_rows(rows: Sequence[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """``frontier.csv``'s rows (:data:`POINT_COLUMNS`): each swept pair per plant and
    family, its tire-load and seat-Wk changes against passive [%] (geometric means over
    the seeds), seconds on the stops per episode, objective [%] and whether it is on the
    frontier (no other pair has both a smaller tire load and a smaller Wk RMS)."""
    out = []
    for (plant, fam), points in qs.curves(rows).items():
        ex, ey = efficient([p["dlc"] for p in points], [p["wk"] for p in points])
        front_set = set(zip(ex.tolist(), ey.tolist()))
        sweep_rows = [r for r in rows if r["plant"] == plant and r["controller"] == SWEEP]
        actions = {r["diameter"]: (r["front"], r["rear"]) for r in sweep_rows}
        for p in points:
            a, b = actions[p["diameter"]]
            out.append({"plant": plant, "family": fam, "front": a, "rear": b,
                        "front_mm": 1e3 * p["diameter"][0], "rear_mm": 1e3 * p["diameter"][1],
                        "dlc_change": 100.0 * (p["dlc"] - 1.0),
                        "wk_change": 100.0 * (p["wk"] - 1.0), "stops_s": p["stops"],
                        "objective": p["objective"],
                        "on_frontier": float((p["dlc"], p["wk"]) in front_set)})
    order = {f: k for k, f in enumerate(FAMILIES)}
    return sorted(out, key=lambda r: (r["plant"], order.get(r["family"], 9), r["front"],
                                      r["rear"]))


def best_point(points: Sequence[Mapping[str, Any]]) -> Mapping[str, Any]:
    """The swept pair with the highest objective among ``point_rows``' rows."""
    return max(points, key=lambda p: p["objective"] if np.isfinite(p["objective"]) else -1e300)
