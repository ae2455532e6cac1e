"""The evaluation report: Markdown, ``summary.csv`` and figures, filled from numbers.

Every sentence of the report comes from a template (:data:`TEMPLATES`) whose
words are chosen by the numbers: a controller is called "better" than another
only when the 95 % interval of the paired difference excludes zero
(:func:`verdict`), more comfortable than the passive frontier only when the
frontier gain's interval lies below zero (:func:`frontier_verdict`). Files are
written atomically.
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from string import Template
from typing import Any

from hps_gym.analysis import ceiling as cl
from hps_gym.analysis import statistics as st
from hps_gym.analysis.suite import SUITE_VERSION
from hps_gym.analysis.summary import (
    FAMILY_ORDER,
    LATER_COLUMNS,
    REFERENCE,
    STRATA,
    SUMMARY_COLUMNS,
    family_cases,
    strata,
    summarise,
)
from hps_gym.files import write_atomic

__all__ = ["TEMPLATES", "frontier_verdict", "markdown", "verdict", "write"]

Row = Mapping[str, Any]

FAMILY_LABELS = {"sine": "sine (paper)", "bump": "half-sine bumps", "iso": "ISO 8608 C-E",
                 "heldout": "held-out", "all": "evaluation suite (sine + bump + iso)"}

TEMPLATES: dict[str, Template] = {
    "best": Template("- **$family**: highest objective: $best, $objective. Against the best "
                     "fixed opening it is $verdict ($diff points of objective, paired by "
                     "seed)."),
    "only_fixed": Template("- **$family**: highest objective: the best fixed opening, "
                           "$objective."),
    "frontier": Template("  - Frontier gain (against the openings the valve can make): "
                         "$groups."),
    "hypothetical": Template("  - An orifice past the valve's range (a hypothetical "
                             "opening the valve cannot make) would be more comfortable "
                             "than the valve's frontier at the tire load of: $labels."),
    "blind": Template("- Load-blind $law (strut model of the full truck) against the same law "
                      "scheduled on the exact payload: $items."),
    "agent": Template("- $label against the best law on the validation roads ($law): "
                      "$items."),
    "resolution": Template("- The best fixed opening's own frontier gains: $gains. A fixed "
                           "opening on the efficient part of the valve's curve scores about "
                           "zero (a small negative value is the interpolation error of the "
                           "sweep); one dominated by another opening (less tire load and less "
                           "Wk RMS) scores above zero."),
    "ceiling_family": Template("- **$plant plant, $family** ($n scenarios on $roads): $items."),
    "headroom": Template("$label closes $headroom of the headroom ($fraction of the ceiling's "
                         "gain over passive)"),
    "headroom_negative": Template("$label closes $headroom of the headroom, so it is worse than "
                                  "the best constant opening ($fraction of the ceiling's gain "
                                  "over passive)"),
    "headroom_small": Template("$label reaches $fraction of the ceiling's gain over passive "
                               "(headroom closed n/a: $reason)"),
    "ceiling_absent": Template("- Not in the committed results (no yardsticks): $labels."),
    "wk100": Template("- A 100 Hz estimate of the Wk-weighted RMS (the filter at the control "
                      "rate, as an earlier version of the reward used) differs from the 1 kHz "
                      "value by at most $max % over every episode of the $plant plant "
                      "($worst_family); the objective and every comfort metric here are at "
                      "1 kHz."),
    "dropped": Template("(n = $n of $full) the interval stands on $n of the $full seeds: on "
                        "the others the controller's tire load is below that of every opening "
                        "the valve can make, where the frontier is undefined."),
}
"""The report's sentence templates (filled by :func:`markdown`)."""

WORDS = {"better": "better", "worse": "worse", "tie": "not distinguishable"}
"""A difference is "not distinguishable" when its 95 % interval includes zero."""


def verdict(diff: st.Estimate) -> str:
    """"better" / "worse" only when the interval of a difference (higher is better)
    excludes zero; otherwise "not distinguishable ..."."""
    if diff.excludes(0.0):
        return WORDS["better"] if diff.low > 0 else WORDS["worse"]
    return WORDS["tie"]


def frontier_verdict(gain: st.Estimate) -> str:
    """The phrase for a frontier gain [%] and its interval (negative = more comfort)."""
    if not math.isfinite(gain.mean):
        return "no fixed opening reaches its tire load, so no frontier there"
    if not math.isfinite(gain.low):
        return "a frontier at its tire load on one seed only, so no interval"
    if gain.excludes(0.0):
        return ("more comfortable than any fixed opening with the same tire load"
                if gain.high < 0 else "less comfortable than the best fixed opening with "
                "the same tire load")
    return "on the passive frontier (the interval includes zero)"


def fmt(e: Sequence[float], digits: int = 1, unit: str = "") -> str:
    """``mean [low, high]`` (or the mean alone without an interval, ``n/a`` for NaN)."""
    m, lo, hi = e[0], e[1], e[2]
    if not math.isfinite(m):
        return "n/a"
    s = f"{m:+.{digits}f}{unit}"
    return s if not math.isfinite(lo) else f"{s} [{lo:+.{digits}f}, {hi:+.{digits}f}]"


def _num(v: float, digits: int = 2) -> str:
    return f"{v:.{digits}f}" if math.isfinite(v) else "n/a"


def paired_objective_difference(rows: Sequence[Row], a: str, b: str, cases: st.Cases
                                ) -> st.Estimate:
    """Objective of a minus that of b [% points], paired by case and seed, with its
    interval (stratified over families when ``cases`` are strata)."""
    return st.paired_difference(rows, a, b, cases, REFERENCE)


def _table(header: Sequence[str], body: Sequence[Sequence[str]]) -> list[str]:
    return ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|",
            *["| " + " | ".join(r) + " |" for r in body], ""]


def _est(r: Row, col: str) -> tuple[float, float, float]:
    return r[col], r.get(f"{col}_lo", math.nan), r.get(f"{col}_hi", math.nan)


def _fmt_n(e: Sequence[float], n: int, full: int) -> str:
    """:func:`fmt` with ``(n = k)`` appended when the interval stands on fewer seeds."""
    text = fmt(e)
    return text if text == "n/a" or n >= full else f"{text} (n = {n})"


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
        fg = _fmt_n(_est(r, "frontier_gain"), int(r.get("frontier_n", full)), full)
        dropped |= "(n = " in fg
        fg = _mark_inside(fg, r)
        hypothetical |= fg.endswith("†")
        body.append([r["label"], fmt(_est(r, "objective")), fg,
                     fmt(_est(r, "wk_change")), fmt(_est(r, "dlc_change")),
                     _num(r["stops_s"], 3), _num(r["liftoff_s"], 3),
                     fmt((r["peak_travel_change"], math.nan, math.nan)),
                     _num(r["valve_activity"], 2)])
    head = ["controller", "objective [%]", "frontier gain [%]", "Wk RMS [%]",
            "dyn. tire load [%]", "stops [s]", "lift-off [s]", "peak travel [%]",
            "valve activity [1/s]"]
    out = _table(head, body)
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


FRONTIER_GROUPS = ("more comfortable than any fixed opening with the same tire load",
                   "on the passive frontier (the interval includes zero)",
                   "less comfortable than the best fixed opening with the same tire load",
                   "a frontier at its tire load on one seed only, so no interval",
                   "no fixed opening reaches its tire load, so no frontier there")


def _frontier_line(cand: Sequence[Any], by: Mapping[tuple[str, str], Row], fam: str) -> str:
    groups: dict[str, list[str]] = {}
    for p in cand:
        r = by[(p.key, fam)]
        g = st.Estimate(r["frontier_gain"], r["frontier_gain_lo"], r["frontier_gain_hi"],
                        int(r.get("frontier_n", r["n_seeds"])))
        text = _fmt_n(g, g.n, int(r["n_seeds"]))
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


def _prose(rows: Sequence[Row], table: Sequence[Row], policies: Sequence[Any], plant: str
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


def _controllers_table(policies: Mapping[str, Sequence[Any]]) -> list[str]:
    body, seen = [], set()
    for plant, pols in policies.items():
        for p in pols:
            gains = ", ".join(f"{k} = {v:.4g}" for k, v in p.gains.items()
                              if isinstance(v, (int, float)))
            body.append([plant, f"`{p.key}`", p.label, p.knows or "-", gains or "-"])
            seen.add(p.key)
    return _table(["plant", "key", "controller", "knows", "gains / opening"], body)


CEILING_TITLE = "Against the ceiling (offline optimum, committed results)"

MPC_KNOWS = (
    "What the MPC rows know: the plant's exact state at every step (positions, velocities, "
    "the valve's actual area, the Wk filter state and the last command; full-state MPC), "
    "the env's own equations (a smoothed copy), and the road the tire will feel over its "
    "horizon (preview) or the road under the tire now, held flat (no preview). Both also "
    "read the episode's reward scales 1/a_ref and 1/F_ref, which the env computes at "
    "reset from a passive run over the whole episode's road, and scale their NLP's states "
    "by the magnitudes of a full passive rollout of the episode: information about the "
    "episode's future that a controller on a truck does not have (the no-preview MPC "
    "included).")
"""What the committed MPC rows are given (``hps_gym.optimal.mpc``), stated in the report."""


def _ceiling_controllers(pols: Sequence[Any]) -> list[tuple[str, str]]:
    """(key, label) of the section's rows: passive, the per-episode best constant opening
    (the headroom's reference), the best fixed opening, the best law, MPC, the agents."""
    labels = {p.key: p.label for p in pols}
    best = next((p.key for p in pols if p.best), None)
    out = [("passive", labels.get("passive", "Passive")),
           ("best_constant", cl.OFFLINE["best_constant"])]
    if "best_passive" in labels:
        out.append(("best_passive", f"{labels['best_passive']} (tuned on the training roads)"))
    if best is not None:
        out.append((best, f"{labels[best]} (the best law on the validation roads)"))
    out += [(k, cl.OFFLINE[k]) for k in ("mpc_preview", "mpc_flat")]
    return out + [(p.key, p.label) for p in pols if p.kind == "agent"]


def _cell(y: cl.Yardsticks) -> str:
    hc = "n/a" if y.small_headroom else _num(y.headroom_closed)
    return f"{_num(y.fraction_of_ceiling)} / {hc}"


def _headroom_item(label: str, y: cl.Yardsticks) -> str:
    if not math.isfinite(y.fraction_of_ceiling):
        return f"{label}: not in the committed results"
    if y.small_headroom:
        return TEMPLATES["headroom_small"].substitute(
            label=label, fraction=_num(y.fraction_of_ceiling), reason=cl.SMALL_HEADROOM)
    key = "headroom_negative" if y.headroom_closed < 0 else "headroom"
    return TEMPLATES[key].substitute(label=label, headroom=_num(y.headroom_closed),
                                     fraction=_num(y.fraction_of_ceiling))


def ceiling_section(ceiling: cl.Ceiling | None, policies: Mapping[str, Sequence[Any]]
                    ) -> list[str]:
    """The section on the committed offline optimum: per plant a table of the yardsticks
    of every ceiling set, one sentence per set, and a table per road and case."""
    out = [f"## {CEILING_TITLE}", ""]
    if ceiling is None:
        return out + ["No committed ceiling results are installed with this package "
                      f"(`hps_gym/data/optimal/{cl.CSV_NAME}`).", ""]
    dur = ", ".join(f"{d:g}" for d in ceiling.durations)
    meta = ceiling.meta
    out += [
        f"Not from the rollouts above: these numbers are committed results of "
        f"`{meta.get('command', 'scripts/optimal_ceiling.py')}` at code version "
        f"`{meta.get('code_version', 'unknown')}`, on {len(ceiling.scenarios)} short "
        f"scenarios ({dur} s episodes from rest, the whole episode counted; "
        "docs/optimal/ceiling.md). A *ceiling set* is the scenarios of one plant and family: "
        "a few roads of that family, each on the struts and payloads it was solved for. "
        "These are short episodes, not the family's evaluation roads above. The ceiling is "
        "the best valve schedule that a local optimiser (direct multiple shooting with IPOPT "
        "from several starts, replayed on the exact env) found for each episode: a feasible "
        "schedule, not a proven global bound. `fraction_of_ceiling` = (J - J_passive) / "
        "(J_ceiling - J_passive); `headroom_closed` = (J - J_best_constant) / (J_ceiling - "
        "J_best_constant), where the best constant opening is the best fixed action of each "
        "episode (a 1-D scan on that episode, an offline oracle) and negative means worse "
        "than it; `headroom` = 100 (J_ceiling - J_best_constant) / |J_passive|, in % of the "
        "passive strut's cost: where it is below "
        f"{cl.MIN_HEADROOM_PCT:g} %, headroom closed is n/a ({cl.SMALL_HEADROOM}). J is the "
        "episode return of the env's default reward, averaged over the set's scenarios. The "
        "best fixed opening of the tables above (one orifice per plant and axle, tuned on "
        "the training roads) is scored on the same episodes, so its headroom closed is at "
        "most zero; the classical rows are matched by controller key and ran with the gains "
        "of that code version. Cells: fraction of ceiling / headroom closed.", "",
        MPC_KNOWS, ""]
    sets = ceiling.sets()
    for plant, pols in policies.items():
        fams = [f for f in FAMILY_ORDER if (plant, f) in sets]
        if not fams:
            continue
        ctrls = _ceiling_controllers(pols)
        head = [cl.set_name(f) for f in fams]
        body = [[label, *(_cell(ceiling.yardsticks(key, plant, f)) for f in fams)]
                for key, label in ctrls]
        pct = [_num(ceiling.yardsticks("ceiling", plant, f).headroom_pct_passive, 1)
               for f in fams]
        body.append(["headroom [% of passive's cost]", *pct])
        out += [f"### {plant} plant", "", *_table(["controller", *head], body)]
        for f in fams:
            items = [_headroom_item(label, ceiling.yardsticks(key, plant, f))
                     for key, label in ctrls if key not in ("passive", "best_constant")]
            roads = ceiling.roads(plant, f)
            out.append(TEMPLATES["ceiling_family"].substitute(
                plant=plant, family=f, n=len(sets[(plant, f)]),
                roads=f"{len(roads)} road{'s' if len(roads) != 1 else ''} "
                      f"({', '.join(roads)})", items="; ".join(items)))
        out.append("")
        names = [n for f in fams for n in sets[(plant, f)]]
        sc = ceiling.scenarios
        rows = [[sc[n].road, sc[n].case, _num(ceiling.scenario_yardsticks(
                    "ceiling", n).headroom_pct_passive, 1),
                 *(_cell(ceiling.scenario_yardsticks(key, n)) for key, _ in ctrls[2:])]
                for n in names]
        out += [f"Per road and case ({plant} plant; headroom in % of the passive strut's "
                "cost):", "",
                *_table(["road", "case", "headroom [%]", *(label for _, label in ctrls[2:])],
                        rows)]
        absent = [p.label for p in pols
                  if all(not math.isfinite(ceiling.yardsticks(p.key, plant, f)
                                           .fraction_of_ceiling) for f in fams)]
        if absent:
            out += [TEMPLATES["ceiling_absent"].substitute(labels=", ".join(absent)), ""]
    return out


def _agents_sentence(policies: Mapping[str, Sequence[Any]]) -> str:
    """What the report says of the agents, from their own metadata (``knows``)."""
    agents = {p.key: p for pols in policies.values() for p in pols if p.kind == "agent"}
    if not agents:
        return "No agent is evaluated in this run."
    items = "; ".join(f"`{p.key}`: {p.knows}" for p in agents.values())
    return f"The agents, as their metadata states it (the `knows` column): {items}."


def _heldout_sentence(policies: Mapping[str, Sequence[Any]]) -> str:
    saw = sorted({p.key for pols in policies.values() for p in pols
                  if p.kind == "agent" and p.trained_payloads})
    base = ("the held-out family (ISO B and F, speeds outside the training range, higher "
            "and longer bumps, mid payload) was seen by no tuning of the fixed openings and "
            "laws")
    if saw:
        return (base + "; the agents " + ", ".join(f"`{k}`" for k in saw) + " were "
                "trained on randomised payloads, so a mid payload is not held out for them "
                "(its roads are)")
    return base


def markdown(rows: Sequence[Row], table: Sequence[Row], policies: Mapping[str, Sequence[Any]],
             figures: Sequence[tuple[str, str]], command: str, wall_time: float,
             plant_times: Mapping[str, tuple[float, float]], quick: bool, fingerprint: str,
             jobs: int = 1, ceiling: cl.Ceiling | None = None) -> str:
    """The Markdown text of the report (``ceiling``: the committed offline optimum for
    the section :data:`CEILING_TITLE`)."""
    n_ep = {p: len({(r["case"], r["seed"]) for r in rows if r["plant"] == p
                    and r["controller"] == REFERENCE}) for p in policies}
    times = ", ".join(f"{p} {t[0]:.0f} s ({t[1]:.0f} s CPU)" for p, t in plant_times.items())
    out = [
        "# Evaluation: control quality on the declared objective", "",
        f"Generated by `{command}` (suite version {SUITE_VERSION}, fingerprint "
        f"`{fingerprint}`{', QUICK subset' if quick else ''}; rollouts {wall_time:.0f} s "
        f"wall time in {jobs} process{'es' if jobs > 1 else ''}: {times}). Generated file: "
        "rerun the command rather than editing it.", "",
        "**Objective** (the env's default reward, docs/objective.md, its comfort term "
        "measured at the integration rate, 1 kHz): the episode return normalised per "
        "episode as 100 (R - R_passive) / |R_passive|, so the paper's passive strut "
        "(7.5 mm) scores 0 and higher is better; per family the mean over its episodes "
        "with a Student-t 95 % interval over the road seeds (random draws of the ISO "
        "profile, the sine phase and the bump period; n beside every interval); `all` "
        "combines the three evaluation families by stratification (equal weights, each "
        "family's mean and variance over its own seeds). **Frontier gain**: the "
        "controller's Wk-weighted RMS against the best fixed opening the valve can make "
        "with at most the same RMS dynamic tire load (the passive frontier of a sweep of "
        "fixed openings inside the valve's range), in %; negative = more comfort than any "
        "fixed opening with the same road holding; the sweep's openings past the range "
        "are a hypothetical frontier, marked where it would be lower. Changes are in % of "
        "the paper's passive strut on the same plant (geometric means); stops, lift-off "
        "and valve activity are the controller's own means per episode. Comfort and "
        "road-holding metrics are from signals at the integration step (1 kHz).", "",
        "Every fixed opening and law was tuned on the training roads only, for this "
        "objective (`scripts/tune_classical.py`); the best law of every comparison is the "
        "one with the highest objective on the validation roads (never on the roads of "
        f"this report); {_heldout_sentence(policies)}. The best fixed opening is one "
        "orifice per plant and axle, the same full and empty (a fixed orifice cannot "
        "follow the payload), from a 1-D search over the valve's range. The laws have one "
        "gain set per plant; those that read the plant scale it with the exact axle and "
        "payload (load-scheduled), and a load-blind row runs the best of them with the "
        "full truck's model; a row with the other plant's gains tests a law tuned on one "
        f"plant on the other. {_agents_sentence(policies)}", "",
        "## Controllers", "", *_controllers_table(policies),
    ]
    for plant, pols in policies.items():
        out += [f"## {plant} plant ({n_ep[plant]} episodes per controller)", "",
                "### Findings", "", *_prose(rows, table, pols, plant), ""]
        for name, title in figures:
            if name.endswith(f"_{plant}.png"):
                out += [f"*{title}*", "", f"![{title}]({name})", ""]
        for fam in FAMILY_ORDER:
            if any(r["plant"] == plant and r["family"] == fam for r in table):
                extra = " (robustness)" if fam == "heldout" else ""
                out += [f"### {FAMILY_LABELS[fam]}{extra}", "", *family_table(table, plant, fam)]
    out += ceiling_section(ceiling, policies)
    out += [
        "## Method", "",
        "Rollouts: batched in the vector env (`hps_gym.analysis.rollout`), every car of a "
        "batch on its own road and seed; the same valve, lag, sensors and noise for every "
        "controller. Return and objective: the env's own reward, its comfort term from "
        "the Wk filter at the RK4 rate inside the compiled step. Metrics: each episode's "
        "commands are replayed through `hps_gym.physics.simulate` at the RK4 step with the "
        "valve's lag and rate limit substep by substep, which reproduces the env's "
        "trajectory (tested), and the metrics are computed from that 1 kHz record after "
        "the warm-up (3 s on sine and ISO roads, 0.5 s on bumps). Statistics: "
        "`hps_gym.analysis.statistics` (paired by scenario and seed, Student-t over seeds "
        "per family, stratified across families). Frontier: `hps_gym.analysis.frontier`. "
        "Sign rule: a change whose sign differs between the families is not averaged into "
        "the `all` row.", "",
        "Regenerate:", "", "```",
        "python scripts/tune_classical.py                 # gains, best fixed openings",
        "hps-gym evaluate --out docs/evaluation           # this report",
        "python scripts/optimal_ceiling.py --all --out docs/optimal  # the ceiling "
        "section's committed results (optimal extra)",
        "```", "",
    ]
    return "\n".join(out)


def csv_text(rows: Sequence[Row], columns: Sequence[str]) -> str:
    """CSV of rows (floats to 6 significant digits, NaN as an empty field)."""
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=list(columns), extrasaction="ignore", lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow({k: ("" if isinstance(v, float) and not math.isfinite(v) else
                        f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})
    return buf.getvalue()


CSV_COLUMNS: tuple[str, ...] = (*SUMMARY_COLUMNS, *cl.COLUMNS, *LATER_COLUMNS,
                                 cl.HEADROOM_COLUMN)
"""Columns of ``summary.csv``, in order."""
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
FRONTIER_COLUMNS = ("plant", "family", "diameter_mm", "inside", "dlc_change", "wk_change",
                    "stops_s", "objective")


def write(out: str | Path, rows: Sequence[Row], policies: Mapping[str, Sequence[Any]],
          command: str, wall_time: float, plant_times: Mapping[str, tuple[float, float]],
          quick: bool, plots: bool, fingerprint: str, jobs: int = 1) -> Path:
    """Write ``evaluation.md``, ``summary.csv``, ``comparisons.csv``, ``frontier.csv`` and the
    figures.

    ``summary.csv`` (:data:`CSV_COLUMNS`) holds the rows of :func:`summarise` and, after
    them, the rows of the ceiling sets of the committed offline optimum
    (:func:`hps_gym.analysis.ceiling.summary_rows`, family ``ceiling:<family>``) with only
    the yardsticks filled.

    Returns:
        The path of the Markdown report.
    """
    out = Path(out)
    table, curves = summarise(rows)
    ceiling = cl.load()
    write_atomic(out / "summary.csv", csv_text([*table, *cl.summary_rows(table, ceiling)],
                                               CSV_COLUMNS))
    write_atomic(out / "comparisons.csv", csv_text(comparisons(rows, policies),
                                                   COMPARISON_COLUMNS))
    pts = [{"plant": p, "family": f, "diameter_mm": 1e3 * c["diameter"], "inside": c["inside"],
            "dlc_change": 100 * (c["dlc"] - 1), "wk_change": 100 * (c["wk"] - 1),
            "stops_s": c["stops"], "objective": c["objective"]}
           for (p, f), cs in curves.items() for c in cs]
    write_atomic(out / "frontier.csv", csv_text(pts, FRONTIER_COLUMNS))
    figures: list[tuple[str, str]] = []
    if plots:
        from hps_gym.analysis import figures as fg

        for plant in policies:
            name = f"frontier_{plant}.png"
            write_atomic(out / name, fg.png(fg.frontier_figure(curves, table, plant)))
            figures.append((name, f"{plant} plant: Wk RMS against RMS dynamic tire load and "
                                  "time on the stops, fixed openings and controllers"))
            name = f"objective_{plant}.png"
            write_atomic(out / name, fg.png(fg.objective_figure(table, plant)))
            figures.append((name, f"{plant} plant: objective per family, 95 % intervals"))
    path = out / "evaluation.md"
    write_atomic(path, markdown(rows, table, policies, figures, command, wall_time,
                                plant_times, quick, fingerprint, jobs, ceiling))
    return path
