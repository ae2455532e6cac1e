"""The distillation page's studies on a run's labels and on its teacher.

Sections of ``docs/distillation.md`` (:mod:`agents.distill.report`): the refit of a run's
labels (:mod:`agents.distill.refit`), the no-preview teacher's road model and its horizon
(:mod:`agents.distill.road_model`).
"""

from __future__ import annotations

import csv
import json
from collections.abc import Mapping
from pathlib import Path

__all__ = ["csv_rows", "evaluation_lines", "horizon_section", "pair_lines", "refit_section",
           "road_model_section", "teacher_evaluation_section"]

ROOT = Path(__file__).resolve().parents[2]
FAMILIES = ("sine", "bump", "iso", "heldout", "all")
"""The evaluation's road families, and all of them."""


def csv_rows(path: Path) -> list[dict[str, str]]:
    """The rows of a CSV file with a header."""
    with open(path, newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


def evaluation_lines(name: str, evaluation: Path) -> list[str]:
    """``agent:<name>``'s rows of an evaluation folder (``summary.csv``,
    ``comparisons.csv``): objective and the paired difference to the best law."""
    summary, comp = evaluation / "summary.csv", evaluation / "comparisons.csv"
    key = f"agent:{name}"
    rows = [r for r in csv_rows(summary) if r["controller"] == key and r["family"] in FAMILIES
            ] if summary.is_file() else []
    if not rows:
        return [f"`{key}` has no rows in `{summary.relative_to(ROOT)}` yet."]
    pairs = {(r["plant"], r["family"]): r for r in csv_rows(comp) if r["controller"] == key}
    verdicts: dict[tuple[str, str], list[str]] = {}
    for (plant, fam), c in pairs.items():
        if fam != "all":
            verdicts.setdefault((plant, c["verdict"]), []).append(fam)
    lines = ["Objective (% of the passive strut's cost saved) per plant and family, and the "
             "paired difference to the plant's validation best law (95 % interval, n road "
             "seeds):", "",
             "| plant | family | objective [95 % CI] | vs best law | difference [95 % CI] | n "
             "| verdict |", "|---|---|---|---|---|---|---|"]
    for r in rows:
        c = pairs.get((r["plant"], r["family"]))
        diff = (f"{c['versus']} | {float(c['difference']):+.1f} [{float(c['difference_lo']):+.1f}"
                f", {float(c['difference_hi']):+.1f}] | {c['n']} | {c['verdict']}") if c \
            else "n/a | n/a | | "
        lines.append(f"| {r['plant']} | {r['family']} | {float(r['objective']):+.1f} "
                     f"[{float(r['objective_lo']):+.1f}, {float(r['objective_hi']):+.1f}] | "
                     f"{diff} |")
    lines.append("")
    for plant in sorted({p for p, _ in verdicts}, key=lambda p: p != "paper"):
        parts = [f"{v} on {', '.join(verdicts[(plant, v)])}"
                 for v in ("better", "not distinguishable", "worse") if (plant, v) in verdicts]
        lines.append(f"- {plant}: against the best law, {'; '.join(parts)}.")
    return lines


def _paired_row(r: Mapping[str, str], key: str, objective: str) -> str:
    """``| key | family | law | law's objective | objective | difference [95 % CI] | n |``."""
    return (f"| {key} | {r['family']} | {r['law']} | {float(r['law_objective']):+.2f} | "
            f"{float(r[objective]):+.2f} | {float(r['difference']):+.2f} "
            f"[{float(r['difference_lo']):+.2f}, {float(r['difference_hi']):+.2f}] | {r['n']} |")


def pair_lines(path: Path) -> list[str]:
    """The table rows of a ``pairs.csv`` or ``teacher_pairs.csv``
    (:mod:`agents.distill.pairs`)."""
    return [_paired_row(r, r["plant"], "student_objective") for r in csv_rows(path)]


def refit_section(records: Path) -> list[str]:
    """The study's Markdown (from ``records/refit.csv`` and the picks' pairs files), or
    nothing when the run has no refit record."""
    from .refit import CSV, pairs_file, pick, read

    rows = read(records / CSV)
    if not rows:
        return []
    out = ["Refits of the run's labels (`python -m agents.distill.refit --run <run folder> "
           f"--records {records.relative_to(ROOT)}`, "
           "`refit.csv`): fresh students fitted on every round's labels at once, per scope "
           "the generalist (`both`: both plants' labels, scored on both) and a specialist "
           "per plant (its labels only, scored on it); the run's own pick a candidate. "
           "Rule, fixed before the study: per scope, the highest validation objective "
           "(in bold). Updates/s at the load shown (1-minute load average at the fit's end, "
           "2 cores); the run's pick's mse are on its own round's labels and split:", "",
           "| scope | fit | labels | updates | updates/s | load | train / held-out mse | "
           "validation paper | field | scope's score |", "|" + "---|" * 10]
    for scope in dict.fromkeys(r["scope"] for r in rows):
        best = pick(rows, scope)
        for r in (r for r in rows if r["scope"] == scope):
            b = "**" if r is best else ""
            fit = (f"{r['net_arch']}, {r['epochs']} epochs" if r["net_arch"] else
                   f"the run's pick (round {r['fit'].rsplit('-', 1)[-1]}, both plants)")
            cells = [f"{float(r[k]):+.2f}" if r[k] not in ("", "nan") else "n/a"
                     for k in ("val_objective_paper", "val_objective_field")]
            if scope != "both":
                cells = [c if k == scope else "" for c, k in zip(cells, ("paper", "field"))]
            out.append(f"| {scope} | {fit} | {int(r['labels']):,} | {int(r['updates']):,} | "
                       f"{float(r['updates_per_s']):.0f} | {r['load_1min']} | "
                       f"{float(r['train_mse']):.4f} / {float(r['heldout_mse']):.4f} | "
                       + " | ".join(cells) + f" | {b}{float(r['val_objective']):+.2f}{b} |")
    for scope in dict.fromkeys(r["scope"] for r in rows):
        path = records / pairs_file(scope)
        if path.is_file():
            out += ["", f"The `{scope}` pick against each plant's validation-best law, paired "
                    f"per validation episode (`{path.name}`: `python -m agents.distill.pairs "
                    f"--agent <run folder>/refit/best-{scope} "
                    f"{'' if scope == 'both' else f'--plants {scope} '}--name {path.name} "
                    "--records "
                    f"{records.relative_to(ROOT)}`):", "",
                    "| plant | family | best law | law | pick | difference [95 % CI] | n |",
                    "|---|---|---|---|---|---|---|", *pair_lines(path)]
        own = records / f"evaluation-refit-{scope}"
        if (own / "summary.csv").is_file():
            name = f"{records.name.replace('mpc-', 'distill-')}-refit-{scope}"
            out += ["", f"The `{scope}` pick on the evaluation suite (not shipped; "
                    f"`{(own / 'command.txt').read_text().strip()}`):", "",
                    *evaluation_lines(name, own)]
    return [*out, ""]


def road_model_section(path: Path) -> list[str]:
    if not path.is_file():
        return []
    from .road_model import render as road_table

    result = json.loads(path.read_text())
    return ["## The no-preview teacher's road model", "",
            "Without preview the MPC predicts the road over its horizon from the road under "
            "the tire now and the road it has driven (`hps_gym.optimal.road_prediction`). "
            "Each road model below drove the no-preview teacher on training roads only (per "
            "strut and load: one default-distribution road, one ISO 8608 road, four "
            "stratified sines; 5 s each), scored against the passive strut on the same "
            "episode; the rule, fixed before the study, picks the highest mean over both "
            "plants (in bold). `rate T`: the rate now, decaying with time constant T [s]; "
            "`ar2 W R`: an AR(2) fit of the last W steps, ridge R towards the 0.1 s decay. "
            f"Command: `{result['command']}`.", "", *road_table(result), ""]




def horizon_section(path: Path) -> list[str]:
    """A plant's teacher over three horizons (``teacher_horizon_<plant>.json``)."""
    if not path.is_file():
        return []
    from .road_model import render as table

    result = json.loads(path.read_text())
    road = json.loads((path.parent / "road_model.json").read_text())["per_plant_family"]
    h20 = result["per_plant_family"]
    drift = max(abs(h20[k]["ar2 h20"] - road[k]["ar2 100 0.001"]) for k in h20)
    plant = next(iter(h20)).split()[0]
    return [f"## The no-preview teacher's horizon on the {plant} plant", "",
            f"The same training episodes on the {plant} plant, the picked road model (AR(2) "
            "over 100 steps, ridge 0.001) with a horizon of 20, 40 and 80 control steps; the "
            "rule, fixed before the study, picks the highest mean (in bold). "
            f"Command: `{result['command']}`. The horizon-20 row is the recipes' teacher, run "
            "again at a later commit than the road model study: it differs from that "
            f"study's row by at most {drift:.2f} points per family.", "",
            *table(result, "teacher"), ""]


def _teacher_table(rows: list[dict[str, str]], first: str, text: str) -> list[str]:
    """``text`` and a table of teacher-minus-law rows; ``first`` names the first column
    (``plant``, or ``plant, amplitude [m]`` for rows with an ``amplitude``)."""
    def row(r: dict[str, str]) -> str:
        key = r["plant"] if "amplitude" not in r else f"{r['plant']}, {float(r['amplitude']):g}"
        return f"{_paired_row(r, key, 'teacher_objective')} {r['verdict']} |"

    return [text, "", f"| {first} | family | best law | law | teacher | difference [95 % CI] "
            "| n | verdict |", "|---|---|---|---|---|---|---|---|", *map(row, rows), ""]


def teacher_evaluation_section(records: Path) -> list[str]:
    """The recipe's teacher on the evaluation suite (``teacher_evaluation.csv``,
    :mod:`agents.distill.teacher_eval`) and on its sines at other amplitudes
    (``teacher_sine_amplitude.csv``), where scored."""
    out: list[str] = []
    command = f"python -m agents.distill.teacher_eval --records {records.relative_to(ROOT)}"
    path = records / "teacher_evaluation.csv"
    if path.is_file():
        rows = csv_rows(path)
        plants = ",".join(dict.fromkeys(r["plant"] for r in rows))
        out += _teacher_table(rows, "plant", (
            "The teacher on the evaluation suite, against the same law, with the evaluation's "
            f"statistics (`teacher_evaluation.csv`: `{command} --plants {plants}`; n road "
            "seeds, `all` stratified over the evaluation families):"))
    path = records / "teacher_sine_amplitude.csv"
    if path.is_file():
        rows = [r for r in csv_rows(path) if r["family"] == "sine"]
        plants = ",".join(dict.fromkeys(r["plant"] for r in rows))
        amps = ",".join(dict.fromkeys(r["amplitude"] for r in rows))
        out += _teacher_table(rows, "plant, amplitude [m]", (
            "The same on the evaluation's sines with only their amplitude changed "
            f"(`teacher_sine_amplitude.csv`: `{command} --plants {plants} --sine-amplitudes "
            f"{amps}`; the validation sines are 0.035 m, the evaluation's 0.05 m):"))
    return out
