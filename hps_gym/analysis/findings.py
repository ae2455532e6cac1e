"""The report's findings per plant: the family tables, the prose, the paired comparisons.

Every sentence comes from a template of :mod:`hps_gym.analysis.phrases` whose words the
numbers choose; every comparison between two controllers is paired by scenario and seed
(stratified over the families for ``all``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

from hps_gym.analysis import statistics as st
from hps_gym.analysis.phrases import (
    FAMILY_LABELS,
    FRONTIER_GROUPS,
    TEMPLATES,
    fmt,
    fmt_n,
    frontier_verdict,
    md_table,
    num,
    verdict,
)
from hps_gym.analysis.summary import REFERENCE, STRATA, family_cases, strata

__all__ = ["COMPARISON_COLUMNS", "comparisons", "family_table", "paired_objective_difference",
           "prose"]

Row = Mapping[str, Any]


def paired_objective_difference(rows: Sequence[Row], a: str, b: str, cases: st.Cases
                                ) -> st.Estimate:
    """Objective of a minus that of b [% points], paired by case and seed, with its
    interval (stratified over families when ``cases`` are strata)."""
    return st.paired_difference(rows, a, b, cases, REFERENCE)


def _est(r: Row, col: str) -> tuple[float, float, float]:
    return r[col], r.get(f"{col}_lo", math.nan), r.get(f"{col}_hi", math.nan)


def _mark_inside(text: str, r: Row) -> str:
    inside = r.get("frontier_inside", math.nan)
    return f"{text} †" if isinstance(inside, float) and inside == 0.0 else text


def family_table(table: Sequence[Row], plant: str, fam: str) -> list[str]:
    """The per-family table: objective, frontier gain and the cost metrics."""
    body = []
    dropped = False
    hypothetical = False
    for r in table:
        if r["plant"] != plant or r["family"] != fam:
            continue
        full = int(r["n_seeds"])
        fg = fmt_n(_est(r, "frontier_gain"), int(r.get("frontier_n", full)), full)
        dropped |= "(n = " in fg
        fg = _mark_inside(fg, r)
        hypothetical |= fg.endswith("†")
        body.append([r["label"], fmt(_est(r, "objective")), fg,
                     fmt(_est(r, "wk_change")), fmt(_est(r, "dlc_change")),
                     num(r["stops_s"], 3), num(r["liftoff_s"], 3),
                     fmt((r["peak_travel_change"], math.nan, math.nan)),
                     num(r["valve_activity"], 2)])
    head = ["controller", "objective [%]", "frontier gain [%]", "Wk RMS [%]",
            "dyn. tire load [%]", "stops [s]", "lift-off [s]", "peak travel [%]",
            "valve activity [1/s]"]
    out = md_table(head, body)
    rows = [r for r in table if r["plant"] == plant and r["family"] == fam]
    if rows:
        n = int(rows[0]["n_seeds"])
        what = (f"n = {n} road seeds in all, stratified over {', '.join(STRATA)} (equal "
                "weights, each family's seeds on their own)" if fam == "all"
                else f"n = {n} road seeds (random draws); intervals are 95 % Student-t")
        out += [f"Intervals: {what}.", ""]
    if dropped:
        out += ["Frontier gain " + TEMPLATES["dropped"].substitute(n="k", full="N")
                .replace("$", ""), ""]
    if hypothetical:
        out += ["† At this controller's tire load, an orifice past the valve's range (a "
                "hypothetical opening) would be more comfortable than every opening the valve "
                "can make; the gain is against the valve's openings.", ""]
    if fam == "all":
        out += ["n/a in this table: a change whose sign differs between the families is not "
                "averaged across them; the frontier gain is per family.", ""]
    return out


def _frontier_line(cand: Sequence[Any], by: Mapping[tuple[str, str], Row], fam: str) -> str:
    groups: dict[str, list[str]] = {}
    for p in cand:
        r = by[(p.key, fam)]
        g = st.Estimate(r["frontier_gain"], r["frontier_gain_lo"], r["frontier_gain_hi"],
                        int(r.get("frontier_n", r["n_seeds"])))
        text = fmt_n(g, g.n, int(r["n_seeds"]))
        groups.setdefault(frontier_verdict(g), []).append(f"{p.label} {text} %")
    parts = [f"{v}: {', '.join(groups[v])}" for v in FRONTIER_GROUPS if v in groups]
    return TEMPLATES["frontier"].substitute(groups="; ".join(parts))


def _versus(prow: Sequence[Row], a: str, b: str, fams: Mapping[str, Sequence[str]],
            by: Mapping[tuple[str, str], Row]) -> str:
    items = []
    for fam in fams:
        if (a, fam) in by and (b, fam) in by:
            d = paired_objective_difference(prow, a, b, strata(fams, fam))
            items.append(f"{fam} {verdict(d)} ({fmt(d)}, n = {d.n})")
    return "; ".join(items)


def prose(rows: Sequence[Row], table: Sequence[Row], policies: Sequence[Any], plant: str
           ) -> list[str]:
    prow = [r for r in rows if r["plant"] == plant and r["controller"] != "sweep"]
    fams = family_cases(prow)
    by = {(r["controller"], r["family"]): r for r in table if r["plant"] == plant}
    ctrls = [p for p in policies if p.key != REFERENCE]
    shown = [p for p in ctrls if p.kind in ("law", "agent")]
    out = []
    for fam in fams:
        cand = [p for p in ctrls if (p.key, fam) in by]
        if not cand:
            continue
        best = max(cand, key=lambda p: _finite(by[(p.key, fam)]["objective"]))
        r = by[(best.key, fam)]
        label = FAMILY_LABELS.get(fam, fam)
        if best.key == "best_passive" or ("best_passive", fam) not in by:
            out.append(TEMPLATES["only_fixed"].substitute(family=label,
                                                          objective=fmt(_est(r, "objective"))))
        else:
            d = paired_objective_difference(prow, best.key, "best_passive",
                                            strata(fams, fam))
            out.append(TEMPLATES["best"].substitute(
                family=label, best=best.label, objective=fmt(_est(r, "objective")),
                verdict=verdict(d), diff=fmt(d)))
        with_frontier = [p for p in shown if by.get((p.key, fam), {}).get("has_frontier")]
        if fam != "all" and with_frontier:
            out.append(_frontier_line(with_frontier, by, fam))
            past = [p.label for p in with_frontier
                    if by[(p.key, fam)].get("frontier_inside") == 0.0]
            if past:
                out.append(TEMPLATES["hypothetical"].substitute(labels=", ".join(past)))
    labels = {p.key: p.label for p in ctrls}
    for p in ctrls:
        if p.key.endswith("_load_blind"):
            base = p.key[: -len("_load_blind")]
            out.append(TEMPLATES["blind"].substitute(
                law=labels.get(base, base), items=_versus(prow, p.key, base, fams, by)))
    law_key = next((p.key for p in ctrls if p.best), None)
    for p in ctrls:
        if p.kind == "agent" and law_key is not None:
            out.append(TEMPLATES["agent"].substitute(
                label=p.label, law=labels.get(law_key, law_key),
                items=_versus(prow, p.key, law_key, fams, by)))
    fixed = [f"{fam} {fmt(_est(r, 'frontier_gain'))} %" for (k, fam), r in by.items()
             if k == "best_passive" and r.get("has_frontier") and fam != "all"]
    if fixed:
        out.append(TEMPLATES["resolution"].substitute(gains="; ".join(fixed)))
    errs = [(r["wk_100hz_error_max"], r["family"]) for r in table
            if r["plant"] == plant and r["family"] != "all"
            and math.isfinite(r["wk_100hz_error_max"])]
    if errs:
        worst, fam = max(errs)
        out.append(TEMPLATES["wk100"].substitute(max=f"{worst:.2f}", plant=plant,
                                                 worst_family=fam))
    return out


def _finite(v: Any) -> float:
    return v if isinstance(v, float) and math.isfinite(v) else -math.inf


COMPARISON_COLUMNS = ("plant", "family", "controller", "versus", "difference",
                      "difference_lo", "difference_hi", "n", "verdict")
"""Columns of ``comparisons.csv``: each controller against its plant's best law (chosen on
the validation roads), the objective difference paired by scenario and seed [% points]."""


def comparisons(rows: Sequence[Row], policies: Mapping[str, Sequence[Any]]
                ) -> list[dict[str, Any]]:
    """Every controller of a plant against that plant's best law on the validation roads
    (``Policy.best``), per family: the paired objective difference with its interval and
    n (``all``: stratified), and its verdict."""
    out = []
    for plant, pols in policies.items():
        law = next((p.key for p in pols if p.best), None)
        if law is None:
            continue
        prow = [r for r in rows if r["plant"] == plant and r["controller"] != "sweep"]
        fams = family_cases(prow)
        have = {c: {r["case"] for r in prow if r["controller"] == c} for c in
                dict.fromkeys(r["controller"] for r in prow)}
        for p in pols:
            if p.key == law or p.key not in have:
                continue
            for fam in fams:
                cs = strata(fams, fam, have[p.key] & have[law])
                if not cs:
                    continue
                d = paired_objective_difference(prow, p.key, law, cs)
                out.append({"plant": plant, "family": fam, "controller": p.key, "versus": law,
                            "difference": d.mean, "difference_lo": d.low,
                            "difference_hi": d.high, "n": d.n, "verdict": verdict(d)})
    return out

