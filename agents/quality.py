"""Time to quality of training runs: validation objective against wall time, and the bar.

The bar is the tuned classical laws' score on the same validation split that the
runs validate on (``eval.scenarios: suite``: :func:`hps_gym.analysis.suite.validation_scenarios`
on both plants, the benchmark reward): the objective score of
:func:`agents.callbacks.objective_score` (100 (R - R_passive) / |R_passive| per
episode), averaged over the episodes of both plants, as the runs' ``val_objective``.
"Best classical" is, on each plant, the law with the highest validation score there
(the strictest reading), averaged over the two plants with equal weight.

For each run folder (``curves.csv``) it reports the first wall time at which
``val_objective`` passes the bar, and it plots the objective against wall time per
algorithm, with the bar.

Usage (``python scripts/time_to_quality.py`` runs :func:`main`)::

    python scripts/time_to_quality.py --runs docs/agents/v3/runs/* --out docs/agents/v3
"""

from __future__ import annotations

import argparse
import csv
import json
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from hps_gym.cli import plain

PLANTS = ("paper", "field")
BAR_NAME = "laws.json"


def law_scores(seeds: int = 2) -> dict[str, dict[str, float]]:
    """Validation score of the passive strut, the best fixed opening and every tuned law:
    plant -> controller -> mean objective score over that plant's validation episodes."""
    from hps_gym.analysis import main_job as evaluate
    from hps_gym.analysis import rollout, suite

    from .callbacks import objective_score

    scenarios = suite.validation_scenarios(seeds)
    out: dict[str, dict[str, float]] = {}
    for plant in PLANTS:
        pols = evaluate.classical_policies(plant, extras=False)
        rows = rollout.run(pols, scenarios, plant, replay=False, progress=False)
        passive = {(r["case"], r["seed"]): r["return"] for r in rows
                   if r["controller"] == "passive"}
        by: dict[str, list[float]] = {}
        for r in rows:
            p = passive[(r["case"], r["seed"])]
            by.setdefault(r["controller"], []).append(
                float(objective_score(np.array([r["return"]]), np.array([p]))[0]))
        out[plant] = {k: float(np.mean(v)) for k, v in by.items()}
    return out


def bars(scores: dict[str, dict[str, float]]) -> dict[str, Any]:
    """The best law per plant and the two bars (mean over the plants)."""
    best = {p: max((k for k in s if k not in ("passive", "best_passive")), key=s.get)
            for p, s in scores.items()}
    every = {}
    laws = set.intersection(*(set(s) for s in scores.values())) - {"passive"}
    for k in sorted(laws):
        every[k] = float(np.mean([scores[p][k] for p in scores]))
    return {"best_law": best,
            "best_classical": float(np.mean([scores[p][best[p]] for p in scores])),
            "every": every}


def read_run(run: Path) -> dict[str, Any]:
    """A run's curve (wall time [s], steps, objective) and its algorithm and seed."""
    import yaml

    with open(run / "curves.csv", newline="", encoding="utf-8") as fh:
        rows = [r for r in csv.DictReader(fh) if r.get("val_objective") not in (None, "")]
    cfg = yaml.safe_load((run / "config.yml").read_text())
    entry = next(iter(cfg.values())) if "algo" not in cfg else cfg
    return {"name": run.name, "algo": entry["algo"], "seed": entry["seed"],
            "wall": np.array([float(r["wall_time_s"]) for r in rows]),
            "steps": np.array([float(r["timesteps"]) for r in rows]),
            "objective": np.array([float(r["val_objective"]) for r in rows])}


def time_to(curve: dict[str, Any], bar: float) -> tuple[float, float]:
    """(wall time [s], steps) of the first validation above ``bar``; NaN if never."""
    above = np.flatnonzero(curve["objective"] > bar)
    if not above.size:
        return math.nan, math.nan
    k = int(above[0])
    return float(curve["wall"][k]), float(curve["steps"][k])


def plot(curves: Sequence[dict[str, Any]], bar: dict[str, Any], path: Path) -> None:
    """Validation objective against wall time, one panel per algorithm."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from hps_gym.files import atomic_write

    algos = sorted({c["algo"] for c in curves})
    fig, axes = plt.subplots(1, len(algos), figsize=(5 * len(algos), 4), squeeze=False,
                             constrained_layout=True, sharey=True)
    for ax, algo in zip(axes[0], algos):
        for c in curves:
            if c["algo"] == algo:
                ax.plot(c["wall"] / 60.0, c["objective"], marker=".", label=c["name"])
        ax.axhline(bar["best_classical"], color="k", ls="--", lw=1,
                   label=f"best classical ({bar['best_classical']:+.1f})")
        if "best_passive" in bar["every"]:
            ax.axhline(bar["every"]["best_passive"], color="grey", ls=":", lw=1,
                       label=f"best fixed opening ({bar['every']['best_passive']:+.1f})")
        ax.axhline(0.0, color="grey", lw=0.8)
        ax.set_title(algo.upper())
        top = max([bar["best_classical"], *(float(c["objective"].max()) for c in curves
                                            if c["objective"].size)])
        ax.set_ylim(-10.0, top + 5.0)  # the first validations (often far below) are cut
        ax.set_xlabel("training wall time [min]")
        ax.legend(fontsize=7)
    axes[0][0].set_ylabel("validation objective [% vs passive]")
    with atomic_write(path) as fh:
        fig.savefig(fh, format="png", dpi=110)
    plt.close(fig)


def table(curves: Sequence[dict[str, Any]], bar: dict[str, Any]) -> str:
    """Markdown: the bar, and per run its best validation objective and time to quality."""
    lines = [f"Bar (best classical law per plant on the validation split, mean of the two "
             f"plants): **{bar['best_classical']:+.2f} %** "
             f"({', '.join(f'{p}: {k}' for p, k in bar['best_law'].items())}); every law and "
             "the best fixed opening, mean of the two plants: "
             + ", ".join(f"{k} {v:+.1f}" for k, v in sorted(bar["every"].items(),
                                                             key=lambda kv: -kv[1])) + ".", "",
             "| run | algo | seed | steps | wall [min] | best val objective [%] | at step "
             "| at wall [min] | passes the best fixed opening at [min] "
             "| passes the bar at [min] | (steps) |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for c in curves:
        if not c["objective"].size:
            continue
        k = int(np.argmax(c["objective"]))
        t, n = time_to(c, bar["best_classical"])
        t_fixed, _ = time_to(c, bar["every"].get("best_passive", math.inf))
        fixed = "not reached" if math.isnan(t_fixed) else f"{t_fixed / 60:.1f}"
        passes = "not reached" if math.isnan(t) else f"{t / 60:.1f}"
        steps = "" if math.isnan(n) else f"{n:,.0f}"
        lines.append(f"| {c['name']} | {c['algo']} | {c['seed']} | {c['steps'][-1]:,.0f} | "
                     f"{c['wall'][-1] / 60:.1f} | {c['objective'][k]:+.2f} | "
                     f"{c['steps'][k]:,.0f} | {c['wall'][k] / 60:.1f} | {fixed} | {passes} | "
                     f"{steps} |")
    return "\n".join(lines) + "\n"


FAMILIES = ("sine", "bump", "iso", "heldout", "all")


def _num(value: str) -> float:
    return float(value) if value not in ("", None) else math.nan


def _read(path: Path) -> list[dict[str, str]]:
    with open(path, newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


def agent_table(report_dir: Path) -> str:
    """Markdown: each agent against its plant's best law on the validation roads, per
    plant and family: the agent's objective [95 % CI] and the paired difference to the
    law [95 % CI] with its verdict (``hps-gym evaluate``'s ``comparisons.csv``; ``all``
    stratified over the families), with its frontier gain (``summary.csv``)."""
    summary = {(r["controller"], r["plant"], r["family"]): r
               for r in _read(report_dir / "summary.csv")}
    comp = {(r["controller"], r["plant"], r["family"]): r
            for r in _read(report_dir / "comparisons.csv")}
    agents = list(dict.fromkeys(c for c, _, _ in summary if c.startswith("agent:")))
    lines = ["| plant | family | best law (validation): objective [95 % CI] | "
             + " | ".join(f"`{a[6:]}`: objective; minus the law (paired)" for a in agents)
             + " |", "|---|---|---|" + "---|" * len(agents)]
    for plant in PLANTS:
        for fam in FAMILIES:
            law = next((r["versus"] for (c, p, f), r in comp.items()
                        if p == plant and f == fam and c in agents), None)
            if law is None or (law, plant, fam) not in summary:
                continue
            lr = summary[(law, plant, fam)]
            cells = [f"{law} {_num(lr['objective']):+.1f} [{_num(lr['objective_lo']):+.1f}, "
                     f"{_num(lr['objective_hi']):+.1f}]"]
            for a in agents:
                r, d = summary.get((a, plant, fam)), comp.get((a, plant, fam))
                if r is None or d is None:
                    cells.append("")
                    continue
                fg = _num(r.get("frontier_gain", ""))
                cells.append(
                    f"{_num(r['objective']):+.1f}; {_num(d['difference']):+.1f} "
                    f"[{_num(d['difference_lo']):+.1f}, {_num(d['difference_hi']):+.1f}] "
                    f"n = {d['n']}, {d['verdict']}"
                    + (f"; fg {fg:+.1f}" if fam != "all" and math.isfinite(fg) else ""))
            lines.append(f"| {plant} | {fam} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def main(argv: Sequence[str] | None = None, prog: str = "python scripts/time_to_quality.py"
         ) -> int:
    """Write the bar, the time-to-quality table and figure (or print ``--summary``)."""
    ap = argparse.ArgumentParser(prog=prog, description=plain(__doc__.split("\n")[0]))
    ap.add_argument("--runs", nargs="*", type=Path, default=[], help="training run folders")
    ap.add_argument("--out", type=Path, default=None, help="output folder")
    ap.add_argument("--summary", type=Path, default=None, metavar="REPORT_DIR",
                    help="a report folder of hps-gym evaluate (summary.csv, comparisons.csv): "
                         "print the agents against the best law on validation, paired, per "
                         "plant and family, then exit")
    ap.add_argument("--laws", type=Path, default=None,
                    help=f"a {BAR_NAME} written before (default: compute and write it)")
    args = ap.parse_args(argv)
    if args.summary is not None:
        print(agent_table(args.summary), end="")
        return 0
    if args.out is None:
        ap.error("--out is required (unless --summary)")
    args.out.mkdir(parents=True, exist_ok=True)
    from hps_gym.files import atomic_write

    if args.laws is not None:
        scores = json.loads(args.laws.read_text())["scores"]
    else:
        scores = law_scores()
    bar = bars(scores)
    with atomic_write(args.out / BAR_NAME, "w") as fh:
        json.dump({"scores": scores, **bar}, fh, indent=1)
    print(json.dumps(bar, indent=1))
    curves = [read_run(r) for r in args.runs if (r / "curves.csv").exists()]
    for c in curves:
        t, n = time_to(c, bar["best_classical"])
        best = int(np.argmax(c["objective"])) if c["objective"].size else -1
        print(f"{c['name']}: best {c['objective'][best]:+.2f} at {c['wall'][best] / 60:.1f} min;"
              f" passes best classical at {t / 60:.1f} min ({n:.0f} steps)")
    if curves:
        plot(curves, bar, args.out / "time_to_quality.png")
        with atomic_write(args.out / "time_to_quality.md", "w") as fh:
            fh.write(f"# Time to quality\n\nGenerated by `python scripts/time_to_quality.py "
                     f"--runs {' '.join(str(r) for r in args.runs)} --laws {args.laws} "
                     f"--out {args.out}`"
                     ".\n\n"
                     + table(curves, bar) + "\n![objective against wall time]"
                     "(time_to_quality.png)\n")
    return 0
