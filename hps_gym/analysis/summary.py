"""The report's numbers: per (controller, plant, family) summary rows and passive curves.

Input: episode rows of :func:`hps_gym.analysis.rollout.run` and
:func:`~hps_gym.analysis.rollout.sweep` (every plant), the paper's passive strut
(controller ``"passive"``) among them as the reference. Output: plain dicts, the
rows of ``summary.csv`` (:data:`SUMMARY_COLUMNS`) and the frontier curves the
figures draw. Families: ``sine``, ``bump``, ``iso``, ``heldout`` and ``all`` (the
three evaluation families together; the held-out family is never in ``all``).

``all`` is a stratified estimate (:func:`hps_gym.analysis.statistics.stratified`):
each evaluation family's mean and variance over its own seeds, combined with equal
weights (one third each); seeds of different families are not paired. Its ``n_seeds``
is the total over the families.

The frontier gain is per family (there is no frontier of ``all``: the fixed
openings' trade-off differs between families) and is measured against the openings
the valve can make (:func:`curves` marks each swept opening ``inside`` or not); the
sweep's openings past the range give a hypothetical frontier, and ``frontier_inside``
says whether the valve's frontier is the whole frontier at the controller's tire load.
The sign rule: a change metric is reported for ``all`` only when its mean change has
the same sign in every evaluation family; otherwise the ``all`` value is left empty
and the metric is named in the ``withheld`` column (averaging +47 % and -61 % into a
small number would hide both). The objective is the declared benchmark score and is
always reported. ``n_used`` is the smallest number of seeds behind any interval of a
row (below ``n_seeds`` where a seed's frontier is undefined at the controller's tire
load).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from hps_gym.analysis import statistics as st
from hps_gym.analysis.frontier import frontier_at, frontier_gain
from hps_gym.analysis.metrics import KINDS
from hps_gym.analysis.suite import FAMILIES

__all__ = ["FAMILY_ORDER", "LATER_COLUMNS", "SUMMARY_COLUMNS", "apply_sign_rule", "curves",
           "frontier_estimate", "frontier_inside", "strata", "summarise"]

Row = Mapping[str, Any]
REFERENCE = "passive"
FAMILY_ORDER = (*FAMILIES, "heldout", "all")
CHANGES = (("wk_change", "aw_rms"), ("dlc_change", "dlc"), ("peak_travel_change", "travel_peak"),
           ("vdv_change", "vdv"))
"""(column, metric) of the % changes against the paper's passive strut."""
VALUES = (("stops_s", "stops"), ("liftoff_s", "lift_off"), ("valve_activity", "valve_activity"))
"""(column, metric) reported as the controller's own mean per episode."""
SUMMARY_COLUMNS: tuple[str, ...] = (
    "controller", "label", "plant", "family",
    "objective", "objective_lo", "objective_hi",
    "wk_change", "dlc_change", "stops_s", "liftoff_s", "peak_travel_change",
    "frontier_gain", "frontier_gain_lo", "frontier_gain_hi",
    "wk_change_lo", "wk_change_hi", "dlc_change_lo", "dlc_change_hi", "vdv_change",
    "valve_activity", "wk_100hz_error_max", "n_seeds", "n_episodes", "withheld",
)
"""Columns of :func:`summarise`'s rows in ``summary.csv``'s order; the file then has the
ceiling's ``fraction_of_ceiling`` and ``headroom_closed`` (:mod:`hps_gym.analysis.ceiling`),
:data:`LATER_COLUMNS` and ``headroom_pct_passive``."""
LATER_COLUMNS: tuple[str, ...] = ("n_used", "frontier_inside")
"""Columns of :func:`summarise`'s rows that ``summary.csv`` writes after the ceiling's."""
STRATA = FAMILIES
"""The families the ``all`` row combines (equal weights)."""


def family_cases(rows: Sequence[Row]) -> dict[str, list[str]]:
    """The cases of each family present in ``rows`` (``all``: the evaluation families)."""
    out: dict[str, list[str]] = {}
    for r in rows:
        out.setdefault(r["family"], [])
        if r["case"] not in out[r["family"]]:
            out[r["family"]].append(r["case"])
    evals = [c for f in FAMILIES for c in out.get(f, [])]
    if evals:
        out["all"] = evals
    return {f: out[f] for f in FAMILY_ORDER if f in out}


def strata(fams: Mapping[str, Sequence[str]], fam: str,
           have: set[str] | None = None) -> dict[str, list[str]]:
    """The cases an estimate of family ``fam`` averages over, as strata: ``{fam: cases}``,
    or for ``all`` one stratum per evaluation family (:data:`STRATA`). ``have``: keep only
    these cases (those a controller ran)."""
    keys = [f for f in STRATA if f in fams] if fam == "all" else [fam]
    out = {f: [c for c in fams[f] if have is None or c in have] for f in keys}
    return {f: c for f, c in out.items() if c}


def _seed_point(rows: Sequence[Row], controller: str, cases: Sequence[str]
                ) -> dict[int, tuple[float, float, float]]:
    """Per seed (tire-load ratio, Wk ratio, seconds on the stops) over the cases."""
    dlc = st.per_seed(rows, controller, REFERENCE, st.log_ratio("dlc"), cases)
    wk = st.per_seed(rows, controller, REFERENCE, st.log_ratio("aw_rms"), cases)
    stops = st.per_seed(rows, controller, controller, lambda r, _: r["stops"], cases)
    return {s: (math.exp(dlc[s]), math.exp(wk[s]), stops.get(s, math.nan))
            for s in dlc if s in wk}


def curves(rows: Sequence[Row]) -> dict[tuple[str, str], list[dict[str, Any]]]:
    """The passive curve per (plant, family): one point per swept opening.

    A sweep row's ``diameter`` is its opening: a diameter [m] (the quarter car), or any
    sortable value, e.g. the half-truck's (front, rear) pair of diameters.

    Each point: ``diameter`` [m], ``inside`` (an opening the valve can make), ``dlc`` and
    ``wk`` (geometric-mean ratios to the paper's strut, means over seeds), ``stops``
    [s per episode], ``objective`` [%] (NaN past the range) and ``per_seed``
    {seed: (dlc, wk)} for the intervals.
    """
    out: dict[tuple[str, str], list[dict[str, Any]]] = {}
    for plant in dict.fromkeys(r["plant"] for r in rows):
        prow = [r for r in rows if r["plant"] == plant]
        sweep = [r for r in prow if r["controller"] == "sweep"]
        if not sweep:
            continue
        base = [r for r in prow if r["controller"] == REFERENCE]
        for fam, cases in family_cases(sweep).items():
            if fam == "all":
                continue  # the frontier is a property of one family's roads
            pts = []
            for d in sorted({r["diameter"] for r in sweep}):
                key = f"sweep {d!r}"
                sub = [{**r, "controller": key} for r in sweep if r["diameter"] == d]
                both = base + sub
                seeds = _seed_point(both, key, cases)
                obj = st.objective(both, key, REFERENCE, cases)
                inside = all(r["inside"] for r in sub)
                pts.append({"diameter": d, "inside": inside,
                            "dlc": float(np.mean([v[0] for v in seeds.values()])),
                            "wk": float(np.mean([v[1] for v in seeds.values()])),
                            "stops": float(np.mean([v[2] for v in seeds.values()])),
                            "objective": obj.mean if inside else math.nan,
                            "per_seed": {s: v[:2] for s, v in seeds.items()}})
            out[(plant, fam)] = pts
    return out


def frontier_estimate(rows: Sequence[Row], controller: str, cases: Sequence[str],
                      points: Sequence[Mapping[str, Any]]) -> st.Estimate:
    """A controller's frontier gain [%] over ``cases`` against the sweep's ``points``
    (one (plant, family) curve of :func:`curves`): per seed, its Wk RMS against the
    frontier at its own tire load (:func:`hps_gym.analysis.frontier.frontier_gain`), with
    the interval over seeds.

    Args:
        rows: Episode rows of one plant: the controller and the passive reference.
        controller: The controller's key.
        cases: The cases the point averages over (those the curve was swept on).
        points: The curve.
    """
    return _frontier_estimate(points, _seed_point(rows, controller, cases))


def _frontier_estimate(points: Sequence[Mapping[str, Any]],
                       seeds: Mapping[int, tuple[float, float, float]]) -> st.Estimate:
    """The frontier gain per seed against the valve's openings (``inside`` points only),
    with its interval; a seed whose tire load is below every opening's is dropped."""
    inside = [p for p in points if p["inside"]]
    gains = []
    for s, (x_c, y_c, _) in seeds.items():
        xy = [p["per_seed"][s] for p in inside if s in p["per_seed"]]
        if xy:
            gains.append(frontier_gain([p[0] for p in xy], [p[1] for p in xy], x_c, y_c))
    return st.t_interval(gains)


def frontier_inside(points: Sequence[Mapping[str, Any]], x_c: float) -> float:
    """1.0 if at tire load ratio ``x_c`` the frontier of the valve's openings is the
    frontier of every swept opening (no hypothetical orifice past the range is more
    comfortable there), 0.0 if one is, NaN where the valve's frontier is undefined."""
    inside = [p for p in points if p["inside"]]
    if not inside:
        return math.nan
    f_in = frontier_at([p["dlc"] for p in inside], [p["wk"] for p in inside], x_c)
    if not math.isfinite(f_in):
        return math.nan
    f_all = frontier_at([p["dlc"] for p in points], [p["wk"] for p in points], x_c)
    return 0.0 if math.isfinite(f_all) and f_all < f_in * (1.0 - 1e-12) else 1.0


def _row(rows: Sequence[Row], ctrl: str, label: str, plant: str, fam: str,
         cases: Mapping[str, Sequence[str]], points: Sequence[Mapping[str, Any]] | None
         ) -> dict[str, Any]:
    obj = st.objective(rows, ctrl, REFERENCE, cases)
    out: dict[str, Any] = {"controller": ctrl, "label": label, "plant": plant, "family": fam,
                           "objective": obj.mean, "objective_lo": obj.low,
                           "objective_hi": obj.high, "n_seeds": obj.n}
    used = [obj.n]
    for col, metric in CHANGES:
        e = st.change(rows, ctrl, metric, KINDS[metric], REFERENCE, cases)
        out[col], out[f"{col}_lo"], out[f"{col}_hi"] = e
        used.append(e.n)
    for col, metric in VALUES:
        out[col] = st.mean_value(rows, ctrl, metric, cases).mean
    out["has_frontier"] = bool(points)
    flat = [c for cs in cases.values() for c in cs]
    out["frontier_n"], out["frontier_inside"] = 0, math.nan
    if points:
        seeds = _seed_point(rows, ctrl, flat)
        fg = _frontier_estimate(points, seeds)
        out["frontier_gain"], out["frontier_gain_lo"], out["frontier_gain_hi"] = fg
        out["frontier_n"] = fg.n
        if seeds:
            out["frontier_inside"] = frontier_inside(
                points, float(np.mean([v[0] for v in seeds.values()])))
        if math.isfinite(fg.mean):
            used.append(fg.n)
    else:
        out["frontier_gain"] = out["frontier_gain_lo"] = out["frontier_gain_hi"] = math.nan
    sel = [r for r in rows if r["controller"] == ctrl and r["case"] in set(flat)]
    out["n_episodes"] = len(sel)
    out["n_used"] = min(used)
    errs = [abs(r["aw_rms_100hz"] / r["aw_rms"] - 1.0) * 100.0 for r in sel
            if r.get("aw_rms", 0) > 0]
    out["wk_100hz_error_max"] = max(errs) if errs else math.nan
    return out


SIGNED = ("wk_change", "dlc_change", "peak_travel_change", "vdv_change")
"""Columns the sign rule applies to (with their ``_lo``/``_hi``)."""


def apply_sign_rule(table: list[dict[str, Any]], columns: Sequence[str] = SIGNED) -> None:
    """Empty the ``all`` rows' change ``columns`` (and their ``_lo``/``_hi``) whose mean has
    different signs in different evaluation families, naming them in ``withheld``
    (appended to what is there)."""
    by_key = {(r["controller"], r["plant"], r["family"]): r for r in table}
    for r in table:
        if r["family"] != "all":
            continue
        withheld = [w for w in str(r.get("withheld") or "").split(";") if w]
        for col in columns:
            signs = {np.sign(by_key[(r["controller"], r["plant"], f)][col]) for f in FAMILIES
                     if (r["controller"], r["plant"], f) in by_key}
            signs = {s for s in signs if np.isfinite(s)}
            if len(signs - {0.0}) > 1:
                withheld.append(col)
                for c in (col, f"{col}_lo", f"{col}_hi"):
                    if c in r:
                        r[c] = math.nan
        r["withheld"] = ";".join(withheld)


def summarise(rows: Sequence[Row], labels: Mapping[str, str] | None = None
              ) -> tuple[list[dict[str, Any]], dict[tuple[str, str], list[dict[str, Any]]]]:
    """Summary rows (one per controller, plant and family) and the passive curves.

    Args:
        rows: Episode rows of every plant, the passive reference and (for the frontier
            gain) the sweep among them.
        labels: Controller labels (default: each row's ``label``).

    Returns:
        ``(table, curves)``: rows with :data:`SUMMARY_COLUMNS` and :data:`LATER_COLUMNS`
        (the sweep itself is not a row) and :func:`curves`.
    """
    crv = curves(rows)
    table: list[dict[str, Any]] = []
    for plant in dict.fromkeys(r["plant"] for r in rows):
        prow = [r for r in rows if r["plant"] == plant and r["controller"] != "sweep"]
        names = dict((r["controller"], r["label"]) for r in prow)
        names.update(labels or {})
        fams = family_cases(prow)
        for ctrl in dict.fromkeys(r["controller"] for r in prow):
            have = {r["case"] for r in prow if r["controller"] == ctrl}
            for fam in fams:
                cs = strata(fams, fam, have)
                if cs:
                    table.append(_row(prow, ctrl, names[ctrl], plant, fam, cs,
                                      crv.get((plant, fam))))
    apply_sign_rule(table)
    return table, crv
