"""The residual section of docs/agents/half_truck/README.md, rendered from committed records.

Between :data:`BEGIN` and :data:`END` the page holds tables built here: each run's
``summary.yml`` and ``curves.csv`` (``docs/agents/half_truck/records/``), the selection
rule's pick, the laws' validation objectives on the same roads (the half-truck report's
``run.json``), and each run's evaluation-suite comparisons (its ``evaluation/`` folder:
``hps-gym evaluate --model half_truck``) with the plant's best law and with the
wheelbase-preview law, per plant (:data:`GROUPS`).

    python -m agents.half_truck_runs --write docs/agents/half_truck/README.md  # or --check
"""

from __future__ import annotations

import csv
import json
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import yaml

from hps_gym.analysis.half_truck.policies import own_base
from hps_gym.bench.markdown import table

from .v3_report import page_parser, pick, run_rows, update

__all__ = ["BEGIN", "END", "FAMILIES", "GROUPS", "comparisons", "render"]

BEGIN = ("<!-- begin: half-truck residual runs (python -m agents.half_truck_runs --write "
         "docs/agents/half_truck/README.md) -->")
END = "<!-- end: half-truck residual runs -->"
GROUPS: dict[str, tuple[tuple[str, ...], str]] = {
    "paper": (tuple(f"residual-paper{c}-s{k}" for c in ("", "-l2", "-on-off")
                    for k in range(3)), "half-truck-residual-paper"),
    "field": (tuple(f"residual-field-s{k}" for k in range(3)), "half-truck-residual-field")}
"""Plant -> (its runs, records under ``records/``: ``configs/half_truck/residual_paper``,
``residual_paper_l2``, ``residual_paper_on_off`` and ``residual_field``, three seeds each;
the name its pick ships under in ``agents/pretrained/``). The pick is chosen among all of a
plant's runs."""
FAMILIES = ("sine", "bump", "iso", "heldout", "all")
ENV = "HPSHalfTruck-v0"


def comparisons(path: Path, agent: str, plant: str
                ) -> dict[tuple[str, str, str], Mapping[str, str]]:
    """(versus, metric, family) -> the row of ``agent`` (``agent:<name>``) on ``plant`` in a
    half-truck ``comparisons.csv`` (empty when the file is missing)."""
    if not path.exists():
        return {}
    with open(path, newline="") as fh:
        return {(r["versus"], r["metric"], r["family"]): r for r in csv.DictReader(fh)
                if r["controller"] == agent and r["plant"] == plant}


def _config_name(folder: Path) -> str:
    """The ``--config`` of a run's ``command.txt``."""
    words = (folder / "command.txt").read_text().split()
    return words[words.index("--config") + 1]


def _steps(folder: Path) -> tuple[int, int]:
    """(env steps the run made, its shipped config's ``n_timesteps``: a run resumed to
    export where it was stopped records the steps it made as its own budget)."""
    from .config import load_config

    summary = yaml.safe_load((folder / "summary.yml").read_text())
    return int(summary["num_timesteps"]), int(load_config(_config_name(folder)).n_timesteps)


def _cell(row: Mapping[str, str] | None) -> str:
    if row is None:
        return "-"
    return (f"{float(row['difference']):+.2f} [{float(row['difference_lo']):+.2f}, "
            f"{float(row['difference_hi']):+.2f}] {row['verdict']}")


def _rows(comps: Mapping[tuple[str, str, str], Mapping[str, str]], versus: str,
          metric: str) -> list[str]:
    return [_cell(comps.get((versus, metric, f))) for f in FAMILIES]


def _verdict(comps: Mapping[tuple[str, str, str], Mapping[str, str]], versus: str,
             label: str) -> str:
    a = comps.get((versus, "objective", "all"))
    if a is None:
        return f"No evaluation rows against {label} yet."
    low = [f for f in FAMILIES[:-1]
           if (r := comps.get((versus, "objective", f))) and float(r["difference_hi"]) < 0.0]
    high = [f for f in FAMILIES[:-1]
            if (r := comps.get((versus, "objective", f))) and float(r["difference_lo"]) > 0.0]
    return (f"Against {label} on `all`: {_cell(a)} (n = {a['n']}); better on "
            f"{', '.join(high) or 'no family'}; worse on {', '.join(low) or 'no family'}.")


def _plant(records: Path, evaluation: Path, run: Mapping[str, Any], plant: str) -> list[str]:
    runs, shipped = GROUPS[plant]
    tuning = run["tuning"][plant]
    best, (preview, _) = tuning["best_law"], run["preview"][plant]
    labels = run["labels"][plant]
    present = [r for r in runs if (records / r / "summary.yml").exists()]
    if not present:
        return []
    configs = ", ".join(f"`configs/{c}`" for c in dict.fromkeys(
        _config_name(records / r) for r in present))
    parts = [f"### {plant} plant ({configs})", "",
             f"Runs (validation: the {plant} half of the half-truck's validation roads, "
             f"{tuning['validation']['episodes']} episodes; step 0 is the untrained residual, "
             "i.e. the law):", ""]
    parts += table(("run", "steps", "updates", "wall [min]", "updates/s", "UTD", "step 0",
                    "best (step)", "final"), run_rows(records, present))
    chosen = pick(records, present)
    short = [f"{r} at {n:,} of {m:,}" for r in present
             if (n := _steps(records / r)[0]) < (m := _steps(records / r)[1])]
    if short:
        parts += ["", f"Stopped before the config's budget (steps): {'; '.join(short)}."]
    base = {str(yaml.safe_load((records / r / "config.yml").read_text())[ENV]["residual"]["law"])
            for r in present}
    parts += ["", f"Step 0 is the base law ({', '.join(f'`{b}`' for b in sorted(base))} per "
              "strut with the config's gains). The committed report's laws on the same "
              f"validation roads (`run.json`): the best law, {labels[best]}, "
              f"{tuning['laws'][best]['validation_objective']:+.2f}; {labels[preview]} "
              f"{tuning['preview']['validation_objective']:+.2f}.", "",
              f"Selection rule (fixed before any evaluation: the highest best validation "
              f"objective of the plant's runs): **{chosen}** of {', '.join(present)}, shipped as "
              f"`{shipped}`.", "",
              f"On the evaluation suite (`hps-gym evaluate --model half_truck --plants {plant} "
              "--agent <export> ... --no-frontier`, each run's `evaluation/`; agent - law "
              "[% points], 95 % interval, n = 5 road seeds per family and 15 strata on "
              f"`all`), against {labels[best]} (the best law), against {labels[preview]} "
              "(which reads the wheelbase preview too) and, where the run's evaluation has "
              "it, its own base (the config's law and gains without the correction):", ""]
    body = []
    for r in present:
        comps = comparisons(records / r / "evaluation" / "comparisons.csv", f"agent:{r}", plant)
        name = r + (" (pick)" if r == chosen else "")
        body.append((name, "best law", *_rows(comps, best, "objective")))
        body.append((name, "preview law", *_rows(comps, preview, "objective")))
        body.append((name, "preview law, rear axle", *_rows(comps, preview, "rear_objective")))
        own = own_base(f"agent:{r}")
        if (own, "objective", "all") in comps:  # where the run's evaluation had its base
            body.append((name, "own base", *_rows(comps, own, "objective")))
    parts += table(("run", "versus", *FAMILIES), body)
    mine = comparisons(evaluation / "comparisons.csv", f"agent:{shipped}", plant)
    own = own_base(f"agent:{shipped}")
    against_own = f" {_verdict(mine, own, f'its own base ({labels[own]})')}" \
        if own in labels else ""
    return [*parts, "", f"The shipped `{shipped}` in the committed half-truck report "
            f"(docs/evaluation/half_truck): {_verdict(mine, best, labels[best])} "
            f"{_verdict(mine, preview, labels[preview])}{against_own}", ""]


def render(records: Path, evaluation: Path) -> str:
    """The marked section (markers included).

    Args:
        records: The runs' records (``docs/agents/half_truck/records``).
        evaluation: The committed half-truck report's folder (``run.json``,
            ``comparisons.csv``: the shipped picks' rows).
    """
    run = json.loads((evaluation / "run.json").read_text())
    parts = [BEGIN, ""]
    for plant in GROUPS:
        parts += _plant(records, evaluation, run, plant)
    return "\n".join([*parts, END])


def main(argv: Sequence[str] | None = None) -> int:
    """Command line: ``--write PAGE`` rewrites the section, ``--check PAGE`` compares."""
    p = page_parser(__doc__.split("\n")[0], "docs/agents/half_truck/records")
    p.add_argument("--evaluation", type=Path, default=Path("docs/evaluation/half_truck"))
    args: Any = p.parse_args(argv)
    return update(args.write or args.check, render(args.records, args.evaluation),
                  bool(args.check), BEGIN, END)


if __name__ == "__main__":
    raise SystemExit(main())
