"""The half-truck report: Markdown generated from its own ``summary.csv``,
``comparisons.csv`` and ``run.json`` (nothing else), so that every number in the text is
one of the files' (``tests/test_half_truck_evaluation.py`` regenerates the committed
report from the committed files).

Words follow the quarter car's rules (:mod:`hps_gym.analysis.phrases`): "better" or
"worse" only when the 95 % interval of a paired difference excludes zero, n beside every
interval, and a finding is stated only where its row exists.
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from hps_gym.analysis.half_truck.policies import own_base
from hps_gym.analysis.phrases import FAMILY_LABELS, fmt, md_table, num
from hps_gym.analysis.suite import FAMILIES

__all__ = ["TEXT_COLUMNS", "headline", "markdown", "parse_csv", "read_csv"]

Row = Mapping[str, Any]
TEXT_COLUMNS = frozenset({"controller", "label", "plant", "family", "withheld", "versus",
                          "metric", "unit", "verdict"})
"""CSV columns kept as text; every other non-empty field is a number (empty: NaN)."""
FAMILY_ORDER = (*FAMILIES, "heldout", "all")
METRIC_LABELS = {"objective": "objective", "rear_objective": "rear axle's objective",
                 "aw_rms_rear": "rear body-point Wk RMS", "dlc_rear": "rear dynamic tire load",
                 "travel_peak_rear": "rear peak travel", "aw_rms": "seat Wk RMS",
                 "pitch_acc_rms": "RMS pitch acceleration"}


def parse_csv(text: str) -> list[dict[str, Any]]:
    """Rows of a CSV written by :func:`hps_gym.analysis.report.csv_text`, numbers as floats
    (NaN for an empty field), :data:`TEXT_COLUMNS` as text."""
    out = []
    for r in csv.DictReader(io.StringIO(text)):
        out.append({k: v if k in TEXT_COLUMNS else (float(v) if v != "" else math.nan)
                    for k, v in r.items()})
    return out


def read_csv(path: str | Path) -> list[dict[str, Any]]:
    """:func:`parse_csv` of a file."""
    return parse_csv(Path(path).read_text())


def _est(r: Row, col: str) -> tuple[float, float, float]:
    return r[col], r.get(f"{col}_lo", math.nan), r.get(f"{col}_hi", math.nan)


def _diff(r: Row) -> str:
    if not math.isfinite(r["difference"]):
        return f"n/a ({r['verdict']}; see the families)"
    unit = " points" if r["unit"] == "% points" else " %"
    return f"{fmt(_est(r, 'difference'))}{unit} (n = {int(r['n'])}, {r['verdict']})"


def _gains(gains: Mapping[str, Any]) -> str:
    return ", ".join(f"{k} = {v:.4g}" for k, v in gains.items()) or "-"


def _controllers(run: Mapping[str, Any]) -> list[str]:
    body = []
    for plant, rec in run["tuning"].items():
        items = [("passive", "Passive (paper's 7.5 mm, both struts)", {}, None, None)]
        fx = rec["fixed"]
        items.append(("best_fixed", "Best fixed openings (front, rear)", fx["gains"],
                      fx["objective"], fx["validation_objective"]))
        for key, law in rec["laws"].items():
            label = run["labels"][plant][key] + (" (best law)" if key == rec["best_law"] else "")
            items.append((key, label, law["gains"], law["objective"],
                          law["validation_objective"]))
        pv = rec["preview"]
        items.append((run["preview"][plant][0], run["labels"][plant][run["preview"][plant][0]],
                      pv["gains"], pv["objective"], pv["validation_objective"]))
        for key, label in (run.get("agents") or {}).items():
            if key in run["labels"][plant]:  # a specialist has rows on its plant only
                items.append((key, label, {}, None, None))
                own = own_base(key)
                if own in run["labels"][plant]:
                    items.append((own, run["labels"][plant][own],
                                  (run.get("bases") or {}).get(own, {}), None, None))
        for key, label, gains, train, val in items:
            body.append([plant, f"`{key}`", label, _gains(gains),
                         "-" if train is None else f"{train:+.2f}",
                         "-" if val is None else f"{val:+.2f}"])
    return md_table(["plant", "key", "controller", "gains / openings",
                     "training objective [%]", "validation objective [%]"], body)


def _absent(run: Mapping[str, Any], mpc: bool = False) -> list[str]:
    """The paragraph naming what the report has no rows for."""
    study = run.get("ceiling_study")
    where = ("its study on short episodes from rest gives the headroom closed per plant and "
             "family in the section \"The ceiling\" below" if study else
             "its study on short episodes is docs/optimal/half_truck_ceiling.md (not given "
             "to this run: `--ceiling`)")
    out = ["**The MPC and the ceiling**: the two-valve MPC with and without wheelbase "
           "preview is evaluated by its own stage (`--mpc`, at tens of milliseconds a control "
           "step), on "
           "one road seed of each family it ran, in the section \"Two-valve MPC\" "
           "below" + ("" if mpc else " (not run for this report)") + ". The offline "
           "ceiling is not computed on these 13-23 s episodes (an episode-long IPOPT "
           f"problem); {where}, so the ceiling columns of the quarter car's summary are left "
           "out of `summary.csv`."]
    skipped = [what for what, key in (("SB3 agents", "agents"),
                                      ("the passive frontier (the fixed-opening sweep and "
                                       "the frontier-gain columns)", "frontier"))
               if not run.get(key)]
    if skipped:
        out.append(f"Not in this run: {' and '.join(skipped)} (`--agent`, the sweep "
                   "unless `--no-frontier`; a run of the current command has them).")
    return [" ".join(out), ""]


def _agents_paragraph(run: Mapping[str, Any]) -> list[str]:
    if not run.get("agents"):
        return []
    names = ", ".join(f"`{k}`" for k in run["agents"])
    return [f"**Agents** ({names}): SB3 policies trained with `hps-gym train` on the "
            "half-truck's training roads (both plants, full and empty; the best model chosen "
            "on the validation roads), shipped numpy-only (`agents.load_pretrained`). Each "
            "runs deterministically in an env that observes what it was trained to (the "
            "reward, truck and valve are the evaluation's); its rows are paired with the "
            "others' by road and seed, and `comparisons.csv` holds it against the best "
            "law and against the wheelbase-preview law. A plant's specialist (a residual "
            "over that plant's law) has rows on that plant only, beside a row `base:<name>`: "
            "the law it corrects, with the agent's own gains and without the correction, "
            "which `comparisons.csv` pairs it with too.", ""]


def _frontier_paragraph(run: Mapping[str, Any]) -> list[str]:
    fr = run.get("frontier")
    if not fr:
        return []
    grid = ", ".join(f"{g:g}" for g in fr["grid"])
    return [f"**Passive frontier**: a sweep of {fr['pairs']} fixed (front, rear) openings "
            f"(each valve's normalised opening in {{{grid}}}; 0 is the passive 7.5 mm) over "
            f"the {fr['roads']} roads ({fr['episodes']} episodes per plant; `frontier.csv`). "
            "Per plant and road family, the frontier is the least seat Wk RMS a fixed pair "
            "reaches at a dynamic tire load no larger than a controller's (the quarter "
            "car's `hps_gym.analysis.frontier`); a controller's **frontier gain** is "
            "100 (its Wk RMS / the frontier at its tire load - 1) [%], negative when it is "
            "more comfortable than every fixed pair with the same road holding. It is "
            "measured on the family's training roads (every controller is run there too), "
            "so the evaluation roads stay unseen by the sweep; it is in-sample for the tuned "
            "laws and the agents, which were chosen on those roads. There is none for the "
            "held-out family and `all`.", ""]


def _family_table(summary: Sequence[Row], plant: str, fam: str) -> list[str]:
    rows = [r for r in summary if r["plant"] == plant and r["family"] == fam]
    body = [[r["label"], fmt(_est(r, "objective")), fmt(_est(r, "wk_change")),
             fmt(_est(r, "pitch_change")), fmt(_est(r, "dlc_change")),
             fmt(_est(r, "wk_rear_change")), fmt(_est(r, "dlc_rear_change")),
             fmt(_est(r, "rear_objective")), num(r["stops_s"], 3),
             num(r["valve_activity"], 2)] for r in rows]
    head = ["controller", "objective [%]", "seat Wk RMS [%]", "pitch acc. [%]",
            "dyn. tire load [%]", "rear Wk RMS [%]", "rear dyn. tire load [%]",
            "rear axle's objective [%]", "stops [s]", "valve activity [1/s]"]
    if any(math.isfinite(r.get("frontier_gain", math.nan)) for r in rows):
        head.append("frontier gain, training roads [%]")
        for b, r in zip(body, rows):
            b.append(fmt(_est(r, "frontier_gain")))
    out = md_table(head, body)
    if rows:
        n = int(rows[0]["n_seeds"])
        what = (f"n = {n} road seeds in all, stratified over {', '.join(FAMILIES)}"
                if fam == "all" else f"n = {n} road seeds")
        out += [f"Intervals: 95 % Student-t, {what}; changes in % of the passive truck "
                "(geometric means), paired by road and seed.", ""]
        withheld = sorted({w for r in rows for w in str(r.get("withheld") or "").split(";")
                           if w})
        if withheld:
            out += ["n/a: a change whose sign differs between the families is not averaged "
                    f"across them ({', '.join(withheld)}).", ""]
    return out


def _best_line(summary: Sequence[Row], comparisons: Sequence[Row], plant: str, fam: str,
               best_law: str, label: str) -> str:
    rows = [r for r in summary if r["plant"] == plant and r["family"] == fam
            and r["controller"] != "passive"]
    top = max(rows, key=lambda r: r["objective"] if math.isfinite(r["objective"]) else -1e300)
    text = (f"- **{label}**: highest objective: {top['label']}, "
            f"{fmt(_est(top, 'objective'))} %")
    if top["controller"] != best_law:
        c = [r for r in comparisons if r["plant"] == plant and r["family"] == fam
             and r["controller"] == top["controller"] and r["versus"] == best_law
             and r["metric"] == "objective"]
        if c:
            text += f"; against the best law: {_diff(c[0])}"
    return text + "."


def _preview_lines(comparisons: Sequence[Row], plant: str, key: str, base: str,
                   labels: Mapping[str, str]) -> list[str]:
    out = []
    for fam in FAMILY_ORDER:
        rows = {r["metric"]: r for r in comparisons if r["plant"] == plant
                and r["family"] == fam and r["controller"] == key and r["versus"] == base}
        if not rows:
            continue
        items = "; ".join(f"{METRIC_LABELS[m]} {_diff(r)}" for m, r in rows.items())
        out.append(f"- **{labels[fam]}**: {items}.")
    return out


def _feed_forward(run: Mapping[str, Any], plant: str) -> str:
    """What the tuned feed-forward does, from its gain's sign."""
    g = run["tuning"][plant]["preview"]["gains"]
    if g["gain"] == 0.0:
        return "the tuning chose no feed-forward (gain 0: the preview law is the base law)"
    what = "closes (stiffens)" if g["gain"] < 0 else "opens (softens)"
    return (f"the tuned feed-forward {what} the rear valve (gain {g['gain']:+.3g}, look-ahead "
            f"{g['lookahead']:g} s) when the front strut has just moved fast where the rear "
            "axle is about to be")


def headline(comparisons: Sequence[Row], run: Mapping[str, Any], plant: str) -> str:
    """One plant's finding: what the wheelbase preview buys the rear axle on the evaluation
    suite (``all``) against the same law without it, from ``comparisons.csv``."""
    key, base = run["preview"][plant]
    by = {r["metric"]: r for r in comparisons if r["plant"] == plant and r["family"] == "all"
          and r["controller"] == key and r["versus"] == base}
    wk, tire, ro, obj = (by[m] for m in ("aw_rms_rear", "dlc_rear", "rear_objective",
                                         "objective"))
    fams = {r["family"]: r["verdict"] for r in comparisons if r["plant"] == plant
            and r["controller"] == key and r["versus"] == base and r["metric"] == "objective"
            and r["family"] != "all"}
    per = ", ".join(f"{f} {fams[f]}" for f in (*FAMILIES, "heldout") if f in fams)
    return (f"**{plant} plant**: {_feed_forward(run, plant)}. Against "
            f"{run['labels'][plant][base]} without it, on the evaluation suite: rear "
            f"body-point Wk RMS {_diff(wk)}, rear dynamic tire load {_diff(tire)}, the rear "
            f"axle's objective {_diff(ro)}; the whole truck's objective {_diff(obj)}; per "
            f"family, the whole truck's objective is {per}.")


def _ceiling_section(study: Mapping[str, Any]) -> list[str]:
    """The section of the ceiling study's headroom per plant and family."""
    from hps_gym.optimal.study.half_truck_ceiling import EPISODES, HELDOUT_EPISODES, family_table
    from hps_gym.optimal.study.half_truck_ceiling import FAMILIES as FAMILIES_OF

    have = {r["episode"] for r in study["rows"]}
    names = "; ".join(f"{name} ({duration:g} s)" for name, _, duration in
                      (*EPISODES, *HELDOUT_EPISODES) if name in have)
    added = "".join(f" and `{c}`" for c in study["added"])
    tables = Path(study["source"]).with_suffix(".md")
    held = ", the held-out family's at its mid payload" if any(
        FAMILIES_OF[name] == "heldout" for name in have) else ""
    return ["## The ceiling, per plant and family", "",
            f"From the ceiling study `{study['source']}` (`{study['command']}`{added}; its "
            f"tables: {tables}). Its episodes are short and start from rest: {names}; the "
            f"evaluation families' at the full and the empty truck{held}. On them the "
            "ceiling is the best two-valve schedule IPOPT finds over the whole episode "
            "with the road known (a local optimum, and at least every controller's return). "
            "**Headroom closed** beyond the best fixed (front, rear) pair of each episode, "
            "(R - R_fixed) / (R_ceiling - R_fixed): 0 is the best fixed pair, 1 the ceiling; "
            "the mean over the family's episodes, their range and n episodes (`law`: the "
            "plant's best law per strut, `law_wheelbase` its wheelbase-preview law):", "",
            *family_table(study["rows"]), ""]


def markdown(summary: Sequence[Row], comparisons: Sequence[Row], run: Mapping[str, Any],
             mpc: tuple[Sequence[Row], Mapping[str, Any]] | None = None) -> str:
    """The report's Markdown from the parsed ``summary.csv`` and ``comparisons.csv``
    (:func:`read_csv`) and ``run.json`` (command, times, tuning records, labels); ``mpc``:
    the MPC stage's episode rows and record (:mod:`hps_gym.analysis.half_truck.mpc`), if
    it ran."""
    plants = list(run["tuning"])
    labels = {**FAMILY_LABELS, "sine": f"sine (the paper's, driven at {run['sine_speed']:g} m/s)"}
    times = ", ".join(f"{p} {t[0]:.0f} s ({t[1]:.0f} s CPU)"
                      for p, t in run["plant_times"].items())
    out = [
        "# Evaluation: the half-truck (HPSHalfTruck-v0)", "",
        f"Generated by `{run['command']}` ({run['wall_time']:.0f} s wall time in "
        f"{run['jobs']} process{'es' if run['jobs'] > 1 else ''}: {times}; suite version "
        f"{run['suite_version']}, {run['seeds']} road seeds per road). Generated file: rerun "
        "the command rather than editing it; `summary.csv`, `comparisons.csv` and "
        "`run.json` beside it hold every number."
        + (f" The laws' gains are the tuning records of `{run['tuning_from']}` (`--tuning`: "
           "no search in this run; the records name the roads they were tuned on)."
           if run.get("tuning_from") else ""), "",
        "**Objective**: the env's default reward (docs/objective.md: ISO 2631-1 Wk comfort "
        "at the operator's seat, bounce plus pitch lever arm, and each axle's travel, tire "
        "load and chatter), normalised per episode as 100 (R - R_passive) / |R_passive|: "
        "the passive truck (both struts at the paper's 7.5 mm) scores 0, higher is better. "
        "**The rear axle's objective** is the same score of the rear axle's own terms "
        "(travel, tire load, chatter; the seat's comfort left out). Changes are in % of the "
        "passive truck (geometric means); the rear Wk RMS is that of the body point above "
        "the rear strut. Metrics are from a 1 kHz replay of each episode's commands. "
        "Intervals: 95 % Student-t over the road seeds, paired by road and seed; `all` "
        "stratifies the three evaluation families (equal weights); n beside every "
        "interval.", "",
        "**Roads**: the quarter car's splits (`hps_gym.analysis.suite`), each road for the "
        f"whole truck at the loads {', '.join(run['loads'])} (held-out: also the mid "
        "payload). The quarter car's sines by frequency (rig inputs) are driven at "
        f"{run['sine_speed']:g} m/s, so the rear tire meets every road a wheelbase later. "
        f"Tuning saw only the training roads ({run['training_episodes']} episodes of 10 s); "
        f"the best law is the law with the highest objective on the validation roads "
        f"({run['validation_episodes']} episodes); no tuning saw the evaluation families "
        "or the held-out family.", "",
        "**Gains**: retuned on the half-truck (not the quarter car's): one gain set per "
        "plant for both struts and both payloads, each law scaling it with its strut's "
        "quarter car, by the quarter car's routine (`hps_gym.analysis.tuning.tune`) with a "
        f"smaller budget ({run['budget']}). The best fixed openings: one (front, rear) pair "
        "per plant, a 3 x 3 grid then Powell. The wheelbase-preview law "
        "(`hps_gym.half_truck.controllers.WheelbasePreview`) is the best law plus a rear "
        "feed-forward gain x min(|front deflection rate where the rear axle will be| / "
        "0.3 m/s, 1) on the rear valve's action, its gain (in [-1, 2]; negative closes the "
        "rear valve) and look-ahead (0.03, 0.1 or 0.2 s) chosen on the training roads; the "
        "same best law without it is its paired reference.", "",
        *_absent(run, mpc is not None), *_agents_paragraph(run), *_frontier_paragraph(run),
        "## Controllers", "", *_controllers(run),
    ]
    for plant in plants:
        key, base = run["preview"][plant]
        out += [f"## {plant} plant", "", "What the wheelbase preview buys the rear axle: "
                + headline(comparisons, run, plant), "",
                "### Wheelbase preview against the same law without it", "",
                f"{run['labels'][plant][key]} against {run['labels'][plant][base]}, paired "
                "differences (objectives in % points, higher is better; the others in % of "
                "the law without preview, lower is better):", "",
                *_preview_lines(comparisons, plant, key, base, labels), ""]
        for agent in (a for a in (run.get("agents") or {}) if a in run["labels"][plant]):
            out += [f"### {run['labels'][plant][agent]} against the wheelbase-preview law", "",
                    f"{run['labels'][plant][agent]} against {run['labels'][plant][key]} "
                    "(which uses the front axle's measurement too), paired differences in % "
                    "points, higher is better:", "",
                    *_preview_lines(comparisons, plant, agent, key, labels), ""]
            own = own_base(agent)
            if own in run["labels"][plant]:
                out += [f"### {run['labels'][plant][agent]} against its own base", "",
                        f"{run['labels'][plant][agent]} against {run['labels'][plant][own]} "
                        "(the law it corrects, with its gains, without the learned "
                        "correction), paired differences in % points, higher is better:", "",
                        *_preview_lines(comparisons, plant, agent, own, labels), ""]
        out += ["### Highest objective per family", ""]
        best = run["tuning"][plant]["best_law"]
        for fam in FAMILY_ORDER:
            if any(r["plant"] == plant and r["family"] == fam for r in summary):
                out.append(_best_line(summary, comparisons, plant, fam, best, labels[fam]))
        out.append("")
        for fam in FAMILY_ORDER:
            if any(r["plant"] == plant and r["family"] == fam for r in summary):
                extra = " (robustness)" if fam == "heldout" else ""
                out += [f"### {labels[fam]}{extra}", "",
                        *_family_table(summary, plant, fam)]
    if mpc is not None:
        from hps_gym.analysis.half_truck.mpc import section

        out += section(*mpc)
    if run.get("ceiling_study"):
        out += _ceiling_section(run["ceiling_study"])
    stages = [s["command"] for s in mpc[1]["stages"]] if mpc else []
    out += ["## Regenerate", "", "```", run["command"], *stages, "```", ""]
    return "\n".join(out)
