"""The half-truck's passive frontier: a fixed (front, rear) opening sweep on the training roads.

Fast checks on hand-made episode rows (no rollout): the frontier gain is the quarter
car's (:mod:`hps_gym.analysis.frontier`) at the controller's own tire load, against the
sweep's best Wk RMS there; ``frontier.csv`` marks the non-dominated pairs; the half-truck
summary carries the gains in its frontier columns (none for ``all``). The sweep itself is
run on one short episode.
"""

from __future__ import annotations

import dataclasses
import math

import pytest

from hps_gym.analysis.half_truck import frontier, scenarios, tables
from hps_gym.analysis.half_truck import rollout as ht_rollout

# (front action, rear action) -> (tire-load ratio, Wk ratio) to passive; (0, 0) is passive
SWEEP = {(-1.0, -1.0): (0.8, 1.3), (0.0, 0.0): (1.0, 1.0), (1.0, 1.0): (1.2, 0.8),
         (1.0, -1.0): (1.3, 0.9)}  # the last is dominated by (1, 1)
CONTROLLERS = {"law": (1.2, 0.7), "stiff": (1.5, 0.8), "soft": (0.9, 1.0), "tiny": (0.7, 1.0)}


def _row(ctrl: str, fam: str, seed: int, x: float, y: float) -> dict:
    r = {"controller": ctrl, "label": ctrl, "plant": "paper", "family": fam,
         "case": f"{fam} road", "seed": seed, "return": -1000.0 * y, "aw_rms": y, "vdv": y,
         "dlc": x, "travel_peak": 1.0, "stops": 0.0, "lift_off": 0.0, "valve_activity": 0.0,
         "aw_rms_100hz": y, "pitch_acc_rms": 1.0, "aw_rms_front": y, "aw_rms_rear": y,
         "dlc_front": x, "dlc_rear": x, "travel_peak_rear": 1.0}
    for t in ht_rollout.TERMS:
        r[f"return_{t}"] = -100.0 * y
    return r


def _training_rows(fam: str = "bump") -> list[dict]:
    rows = []
    for seed in range(3):
        rows.append(_row("passive", fam, seed, 1.0, 1.0))
        for (a, b), (x, y) in SWEEP.items():
            rows.append({**_row("sweep", fam, seed, x, y), "front": a, "rear": b,
                         "diameter": (7.5e-3 * 2 ** a, 7.5e-3 * 2 ** b), "inside": True})
        for ctrl, (x, y) in CONTROLLERS.items():
            rows.append(_row(ctrl, fam, seed, x, y))
    return rows


def test_frontier_gain_is_against_the_sweeps_best_wk_at_the_controllers_tire_load():
    gains = frontier.frontier_gains(_training_rows())
    # on the frontier's segment (1.0, 1.0)-(1.2, 0.8): F(1.2) = 0.8
    assert gains[("law", "paper", "bump")].mean == pytest.approx(100.0 * (0.7 / 0.8 - 1.0))
    # past the sweep's largest tire load: the sweep's least Wk RMS (0.8), so gain 0
    assert gains[("stiff", "paper", "bump")].mean == pytest.approx(0.0, abs=1e-9)
    # between (0.8, 1.3) and (1.0, 1.0): F(0.9) = 1.15
    assert gains[("soft", "paper", "bump")].mean == pytest.approx(100.0 * (1.0 / 1.15 - 1.0))
    # below every swept tire load the frontier is undefined
    assert math.isnan(gains[("tiny", "paper", "bump")].mean)
    # passive is a swept pair on the frontier
    assert gains[("passive", "paper", "bump")].mean == pytest.approx(0.0, abs=1e-9)
    assert gains[("law", "paper", "bump")].n == 3


def test_point_rows_mark_the_non_dominated_pairs():
    points = {(p["front"], p["rear"]): p for p in frontier.point_rows(_training_rows())}
    assert set(points) == set(SWEEP)
    assert [points[k]["on_frontier"] for k in SWEEP] == [1.0, 1.0, 1.0, 0.0]
    assert points[(1.0, 1.0)]["wk_change"] == pytest.approx(-20.0)
    assert points[(-1.0, -1.0)]["dlc_change"] == pytest.approx(-20.0)
    best = frontier.best_point(list(points.values()))
    assert (best["front"], best["rear"]) == (1.0, 1.0)  # the least Wk: the best return


def test_summary_frontier_columns_hold_the_family_gain_and_none_for_all():
    train = _training_rows("bump")
    evaluation = [r for r in _training_rows("bump") + _training_rows("iso")
                  if r["controller"] != "sweep"]
    table = tables.summary_rows(evaluation, frontier.frontier_gains(train))
    by = {(r["controller"], r["family"]): r for r in table}
    assert by[("law", "bump")]["frontier_gain"] == pytest.approx(100.0 * (0.7 / 0.8 - 1.0))
    assert by[("law", "bump")]["frontier_n"] == 3
    assert math.isnan(by[("law", "iso")]["frontier_gain"])  # no sweep of iso roads here
    assert math.isnan(by[("law", "all")]["frontier_gain"])
    cols = tables.summary_columns(True)
    assert cols[:len(tables.SUMMARY_COLUMNS)] == tables.SUMMARY_COLUMNS
    assert set(cols) <= set(by[("law", "all")])  # withheld: on the all rows
    assert tables.summary_columns(False) == tables.SUMMARY_COLUMNS


def test_sweep_runs_every_pair_on_the_given_roads():
    scen = [s for s in scenarios.training() if s.family == "bump"][:1]
    scen = [dataclasses.replace(s, duration=2.0, warmup=0.5) for s in scen]
    rows = frontier.sweep("paper", scen, grid=(0.0, 1.0))
    assert len(rows) == 4 and {(r["front"], r["rear"]) for r in rows} == {
        (0.0, 0.0), (0.0, 1.0), (1.0, 0.0), (1.0, 1.0)}
    passive = next(r for r in rows if (r["front"], r["rear"]) == (0.0, 0.0))
    assert passive["diameter"] == pytest.approx((7.5e-3, 7.5e-3), rel=1e-9)
    soft = next(r for r in rows if (r["front"], r["rear"]) == (1.0, 1.0))
    assert soft["diameter"] == pytest.approx((15e-3, 15e-3), rel=1e-9)
    assert all(r["controller"] == "sweep" and r["inside"] for r in rows)
    assert all(r["case"] == scen[0].case and math.isfinite(r["dlc"]) for r in rows)
