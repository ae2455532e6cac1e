"""The half-truck's ``summary.csv`` and ``comparisons.csv`` rows (numbers, no I/O).

``summary.csv`` has the quarter car's columns where they apply
(:func:`hps_gym.analysis.summary.summarise` on the half-truck's episode rows: ``wk_change``
and ``vdv_change`` at the seat, ``dlc_change`` the mean of the axles', ...; no frontier
gain and no ceiling columns: the half-truck has no fixed-opening sweep or offline
optimum yet), then :data:`EXTRA_COLUMNS`: the pitch, each axle's body-point Wk RMS and
tire load, and the rear axle's objective (:func:`rear_objective_pair`). The sign rule of
the ``all`` row applies to every change column.

``comparisons.csv``: each controller against the plant's best law (the quarter car's
:func:`hps_gym.analysis.findings.comparisons`, metric ``objective``), then the
wheelbase-preview law against the same base law without it on :data:`PREVIEW_METRICS`.
Every difference is paired by scenario and seed, ``all`` stratified over the evaluation
families, with its 95 % interval and n.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

from hps_gym.analysis import statistics as st
from hps_gym.analysis import summary as qs
from hps_gym.analysis.findings import comparisons as qc_comparisons
from hps_gym.analysis.half_truck.policies import AGENT_PREFIX, own_base
from hps_gym.analysis.phrases import verdict
from hps_gym.analysis.suite import FAMILIES

__all__ = ["AGENT_METRICS", "COMPARISON_COLUMNS", "EXTRA_COLUMNS", "PREVIEW_METRICS",
           "SUMMARY_COLUMNS",
           "WITHHELD", "apply_sign_rule", "comparison_rows", "rear_objective_pair",
           "summary_columns", "summary_rows"]

Row = Mapping[str, Any]
REFERENCE = qs.REFERENCE
AXLE_TERMS = ("travel", "tire_load", "chatter")
"""The reward terms each axle has its own share of."""
RATIO_EXTRAS = (("pitch_change", "pitch_acc_rms"), ("wk_front_change", "aw_rms_front"),
                ("wk_rear_change", "aw_rms_rear"), ("dlc_front_change", "dlc_front"),
                ("dlc_rear_change", "dlc_rear"))
"""(column, metric): % changes against passive (geometric means), with ``_lo``/``_hi``."""
EXTRA_COLUMNS: tuple[str, ...] = (
    *(c for col, _ in RATIO_EXTRAS for c in (col, f"{col}_lo", f"{col}_hi")),
    "rear_objective", "rear_objective_lo", "rear_objective_hi")
FRONTIER = ("frontier_gain", "frontier_gain_lo", "frontier_gain_hi")
SUMMARY_COLUMNS: tuple[str, ...] = (
    *(c for c in qs.SUMMARY_COLUMNS if c not in FRONTIER), "n_used", *EXTRA_COLUMNS)
"""Columns of the half-truck's ``summary.csv``, in order (then, when the job ran the
fixed-opening sweep, :data:`hps_gym.analysis.half_truck.frontier.FRONTIER_COLUMNS`:
:func:`summary_columns`)."""


def summary_columns(frontier: bool) -> tuple[str, ...]:
    """``summary.csv``'s columns: :data:`SUMMARY_COLUMNS`, then the frontier columns when
    the job ran the sweep (``frontier``)."""
    from hps_gym.analysis.half_truck.frontier import FRONTIER_COLUMNS

    return (*SUMMARY_COLUMNS, *FRONTIER_COLUMNS) if frontier else SUMMARY_COLUMNS
COMPARISON_COLUMNS = ("plant", "family", "controller", "versus", "metric", "unit",
                      "difference", "difference_lo", "difference_hi", "n", "verdict")
"""Columns of the half-truck's ``comparisons.csv``."""
PREVIEW_METRICS: tuple[tuple[str, str, str], ...] = (
    ("objective", "% points", "higher"),
    ("rear_objective", "% points", "higher"),
    ("aw_rms_rear", "%", "lower"),
    ("dlc_rear", "%", "lower"),
    ("travel_peak_rear", "%", "lower"),
    ("aw_rms", "%", "lower"),
    ("pitch_acc_rms", "%", "lower"),
)
"""(metric, unit, better) of the preview comparison: the objective and the rear axle's
objective as paired differences [% points], the others as paired % changes (geometric
means) of the preview law against its base law."""
AGENT_METRICS = PREVIEW_METRICS[:2]
"""What an agent is paired with the preview law on: the whole truck's and the rear axle's
objective [% points]."""


def rear_return(r: Row) -> float:
    """The rear axle's own return: the sum of its travel, tire-load and chatter terms."""
    return sum(r[f"return_{t}_rear"] for t in AXLE_TERMS)


def rear_objective_pair(r: Row, ref: Row) -> float:
    """100 (R_rear - R_rear,ref) / |R_rear,ref| of one episode [%] (:func:`rear_return`):
    the objective of the rear axle's road holding and travel, the seat's comfort left out."""
    return 100.0 * (rear_return(r) - rear_return(ref)) / abs(rear_return(ref))


def summary_rows(rows: Sequence[Row], frontier: Mapping[tuple[str, str, str], st.Estimate]
                 | None = None) -> list[dict[str, Any]]:
    """One row per controller, plant and family (:data:`SUMMARY_COLUMNS`).

    Args:
        rows: Episode rows of every plant (the evaluation and held-out families).
        frontier: (controller, plant, family) -> its frontier gain on that family's
            training roads (:func:`hps_gym.analysis.half_truck.frontier.frontier_gains`);
            given, every row gets the frontier columns (NaN where there is none: the
            ``heldout`` and ``all`` rows).
    """
    table, _ = qs.summarise(rows)
    for out in table:
        prow = [r for r in rows if r["plant"] == out["plant"]]
        fams = qs.family_cases(prow)
        have = {r["case"] for r in prow if r["controller"] == out["controller"]}
        cases = qs.strata(fams, out["family"], have)
        for col, metric in RATIO_EXTRAS:
            e = st.change(prow, out["controller"], metric, "ratio", REFERENCE, cases)
            out[col], out[f"{col}_lo"], out[f"{col}_hi"] = e
        e = st.estimate(prow, out["controller"], REFERENCE, rear_objective_pair, cases)
        out["rear_objective"], out["rear_objective_lo"], out["rear_objective_hi"] = e
        if frontier is not None:
            g = frontier.get((out["controller"], out["plant"], out["family"]))
            g = g if g is not None else st.Estimate(math.nan, math.nan, math.nan, 0)
            out["frontier_gain"], out["frontier_gain_lo"], out["frontier_gain_hi"] = \
                g.mean, g.low, g.high
            out["frontier_n"] = g.n
    qs.apply_sign_rule(table, [col for col, _ in RATIO_EXTRAS])
    return table


def _lower_is_better(e: st.Estimate) -> st.Estimate:
    return st.Estimate(-e.mean, -e.high, -e.low, e.n)


def preview_difference(rows: Sequence[Row], a: str, b: str, metric: str,
                       cases: st.Cases) -> st.Estimate:
    """Controller a against b on one of :data:`PREVIEW_METRICS`, paired by case and seed."""
    if metric == "objective":
        return st.paired_difference(rows, a, b, cases, REFERENCE)
    if metric == "rear_objective":
        return st.paired_difference(rows, a, b, cases, REFERENCE, pair=rear_objective_pair)
    return st.change(rows, a, metric, "ratio", b, cases)


WITHHELD = "withheld: the sign differs between the families"
"""The verdict of an ``all`` change whose family means have different signs."""


def apply_sign_rule(comparisons: list[dict[str, Any]]) -> None:
    """The summary's sign rule on ``comparisons.csv``: an ``all`` row of a % change (unit
    ``%``) whose evaluation families' mean changes have different signs gets no value
    (averaging +80 % and -15 % would hide both) and the verdict :data:`WITHHELD`. The
    objectives (unit ``% points``) are the declared scores and are always reported."""
    fam = {(r["plant"], r["controller"], r["versus"], r["metric"], r["family"]): r
           for r in comparisons}
    for r in comparisons:
        if r["family"] != "all" or r["unit"] != "%":
            continue
        signs = {math.copysign(1.0, x["difference"]) for f in FAMILIES
                 if (x := fam.get((r["plant"], r["controller"], r["versus"], r["metric"], f)))
                 and math.isfinite(x["difference"]) and x["difference"] != 0.0}
        if len(signs) > 1:
            r["difference"] = r["difference_lo"] = r["difference_hi"] = math.nan
            r["verdict"] = WITHHELD


def _paired(rows: Sequence[Row], plant: str, a: str, b: str,
            metrics: Sequence[tuple[str, str, str]]) -> list[dict[str, Any]]:
    """Controller a against b on one plant's rows, per family and ``all``, on ``metrics``."""
    out = []
    fams = qs.family_cases(rows)
    for fam in fams:
        cases = qs.strata(fams, fam)
        for metric, unit, better in metrics:
            d = preview_difference(rows, a, b, metric, cases)
            word = verdict(d if better == "higher" else _lower_is_better(d))
            out.append({"plant": plant, "family": fam, "controller": a, "versus": b,
                        "metric": metric, "unit": unit, "difference": d.mean,
                        "difference_lo": d.low, "difference_hi": d.high, "n": d.n,
                        "verdict": word})
    return out


def comparison_rows(rows: Sequence[Row], policies: Mapping[str, Sequence[Any]],
                    preview: Mapping[str, tuple[str, str]]) -> list[dict[str, Any]]:
    """The rows of ``comparisons.csv`` (:data:`COMPARISON_COLUMNS`).

    Args:
        rows: Episode rows of every plant.
        policies: Plant -> its policies (``best`` marks the best law).
        preview: Plant -> (the preview law's key, its base law's key). Each agent
            (``agent:<name>``) of a plant is also paired with that plant's preview law on
            :data:`AGENT_METRICS`: the law that uses the wheelbase preview too; a residual
            agent also with its own base (``base:<name>``), the same law without the
            learned correction.
    """
    out = [{**r, "metric": "objective", "unit": "% points"}
           for r in qc_comparisons(rows, policies)]
    for plant, (a, b) in preview.items():
        prow = [r for r in rows if r["plant"] == plant]
        out += _paired(prow, plant, a, b, PREVIEW_METRICS)
        agents = dict.fromkeys(r["controller"] for r in prow
                               if str(r["controller"]).startswith(AGENT_PREFIX))
        have = {r["controller"] for r in prow}
        for agent in agents:
            out += _paired(prow, plant, agent, a, AGENT_METRICS)
            own = own_base(agent)
            if own in have:
                out += _paired(prow, plant, agent, own, AGENT_METRICS)
    apply_sign_rule(out)
    return out
