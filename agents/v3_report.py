"""The SBX section of docs/agents-v3.md, rendered from the committed records.

Between :data:`BEGIN` and :data:`END` the page holds tables built here from
``docs/agents/v3/``: the update-rate benchmark (``update_rate.json``), each SBX run's
``summary.yml`` and ``curves.csv``, its paired validation comparison with the law
(``compare_best.json``, ``scripts/residual_compare.py``) and its evaluation-suite rows
(``evaluation/comparisons.csv``, ``hps-gym evaluate``). The pick is the selection rule's
(the seed whose best validation objective is highest), computed here from the records.

    python -m agents.v3_report --write docs/agents-v3.md   # or --check (exit 1 if stale)
"""

from __future__ import annotations

import argparse
import csv
import json
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from hps_gym.bench.markdown import table

__all__ = ["BEGIN", "END", "FAMILIES", "FAST_FIELD_RUNS", "FAST_PAPER_HYBRID_RUNS", "FIELD_RUNS",
           "GROUPS", "SBX_RUNS",
           "Group", "pick", "render", "run_rows", "splice", "update"]

BEGIN = "<!-- begin: SBX runs (python -m agents.v3_report --write docs/agents-v3.md) -->"
END = "<!-- end: SBX runs -->"
SBX_RUNS = ("sbx-paper-s0", "sbx-paper-s1", "sbx-paper-s2")
"""The residual runs of ``configs/v3/sbx_paper`` (records under ``records/``)."""
SCRATCH_RUNS = ("sbx-scratch-paper-s0", "sbx-scratch-paper-s1", "sbx-scratch-paper-s2")
"""The from-scratch runs of ``configs/v3/sbx_scratch_paper``."""
FIELD_RUNS = ("sbx-field-s0", "sbx-field-s1", "sbx-field-s2")
"""The residual runs of ``configs/v3/sbx_field`` (over the hybrid, on the field plant)."""
FAST_FIELD_RUNS = ("fast-field-s0", "fast-field-s1", "fast-field-s2")
"""The runs of the quick field recipe ``configs/v3/fast_field`` (200k updates)."""
FAST_PAPER_HYBRID_RUNS = ("fast-paper-hybrid-s0", "fast-paper-hybrid-s1", "fast-paper-hybrid-s2")
"""The runs of ``configs/v3/fast_paper_hybrid`` (the quick field recipe, over the hybrid,
on the paper plant), compared with the paper plant's best law and with their base."""
FAMILIES = ("sine", "bump", "iso", "heldout", "all")
"""The evaluation suite's families, ``all`` last."""


@dataclass(frozen=True)
class Group:
    """The seeds of one config, the plant they train on and the law they are compared with."""

    runs: tuple[str, ...]
    plant: str
    law: str
    """The law's controller key (``hps-gym evaluate --controllers``)."""
    label: str
    """The law's name in the prose."""


GROUPS = (Group(SBX_RUNS, "paper", "mixed_sh_add", "Mixed SH-ADD"),
          Group(SCRATCH_RUNS, "paper", "mixed_sh_add", "Mixed SH-ADD"),
          Group(FIELD_RUNS, "field", "hybrid", "Hybrid SH-GH"),
          Group(FAST_FIELD_RUNS, "field", "hybrid", "Hybrid SH-GH"),
          Group(FAST_PAPER_HYBRID_RUNS, "paper", "mixed_sh_add", "Mixed SH-ADD"))
"""Every config the section reports, in order."""


def _summary(folder: Path) -> dict[str, Any]:
    return yaml.safe_load((folder / "summary.yml").read_text())


def _curves(folder: Path) -> list[dict[str, float]]:
    with open(folder / "curves.csv", newline="") as fh:
        return [{k: float(v) for k, v in r.items()} for r in csv.DictReader(fh)]


def _iv(d: dict[str, Any]) -> str:
    return f"{d['mean']:+.2f} [{d['lo']:+.2f}, {d['hi']:+.2f}]"


def pick(records: Path, runs: Sequence[str] = SBX_RUNS) -> str:
    """The selection rule's run: the highest best validation objective (first on ties)."""
    present = [r for r in runs if (records / r / "summary.yml").exists()]
    return max(present, key=lambda r: _summary(records / r)["best"]["val_objective"])


def _rate_table(rate: dict[str, Any]) -> list[str]:
    rows = [(f"`{r['config']}`", r["algo"], f"{r['updates_per_s']:.0f}",
             f"{r['env_steps_per_s']:.0f}", f"{r['update_to_data']:.2f}",
             ", ".join(f"{u:.0f}" for u in r["rounds_updates_per_s"]))
            for r in rate["rows"]]
    base = rate["rows"][0]["updates_per_s"]
    lines = table(("config", "algo", "updates/s", "env steps/s", "UTD", "rounds"), rows)
    ratios = ", ".join(f"{r['algo']} {r['updates_per_s'] / base:.2f}x" for r in rate["rows"][1:])
    m = rate["machine"]
    return lines + ["", f"Against SB3's TD3 in the same run: {ratios}. Machine: {m['cpu']}, "
                    f"{m['cores']} cores, {m['date']}; load {m['load_before']} before and "
                    f"{rate['load_after']} after; CartPole-v1 through `gym.make` "
                    f"{rate['cartpole_sps']:,.0f} steps/s in the same rounds "
                    f"({rate['rounds']} rounds of {rate['steps']:,} env steps each; medians)."]


def run_rows(records: Path, runs: Sequence[str]) -> list[tuple[str, ...]]:
    """One row per run with a ``summary.yml``: steps, updates, wall time [min], updates/s,
    update-to-data ratio, validation objective at step 0, best (its step) and final."""
    rows = []
    for r in runs:
        folder = records / r
        if not (folder / "summary.yml").exists():
            continue
        s, curves = _summary(folder), _curves(folder)
        law = curves[0]["val_objective"]
        rows.append((r, f"{s['num_timesteps']:,}", f"{s['gradient_updates']:,}",
                     f"{s['wall_time_s'] / 60:.1f}", f"{s['updates_per_s']:.0f}",
                     f"{s['update_to_data']:.3f}", f"{law:+.2f}",
                     f"{s['best']['val_objective']:+.2f} ({s['best']['timesteps']:,.0f})",
                     f"{s['final']['val_objective']:+.2f}"))
    return rows


def _compare_rows(records: Path, runs: Sequence[str], name: str = "compare_best.json"
                  ) -> list[tuple[str, ...]]:
    rows = []
    for r in runs:
        path = records / r / name
        if not path.exists():
            continue
        c = json.loads(path.read_text())
        sel, unseen = c["selection_seeds_0_1"], c["unseen_seeds"]
        by = unseen["by_road_type"]
        size = c.get("residual_size")
        rows.append((r, _iv(sel["paired_difference_over_episodes"]) +
                     f" (n = {sel['paired_difference_over_episodes']['n']})",
                     _iv(unseen["paired_difference_over_episodes"]) +
                     f" (n = {unseen['paired_difference_over_episodes']['n']})",
                     _iv(unseen["paired_difference_over_seeds"]) +
                     f" (n = {unseen['paired_difference_over_seeds']['n']})",
                     " / ".join(_iv(by[k]) for k in ("sine", "bump", "ISO")),
                     f"{size['rms']:.3f} / {size['p95_abs']:.3f}" if size else "-"))
    return rows


def _law_label(compare: Path) -> str:
    """The name of the law a comparison file pairs the agent with."""
    from hps_gym.controllers import make_controller

    return make_controller(json.loads(compare.read_text())["law"], {}).label


def _evaluation(records: Path, run: str) -> dict[str, dict[str, str]]:
    path = records / run / "evaluation" / "comparisons.csv"
    if not path.exists():
        return {}
    with open(path, newline="") as fh:
        return {r["family"]: r for r in csv.DictReader(fh)
                if r["controller"].startswith("agent:")}


def _evaluation_rows(records: Path, runs: Sequence[str], chosen: Sequence[str]
                     ) -> list[tuple[str, ...]]:
    rows = []
    for r in runs:
        ev = _evaluation(records, r)
        if not ev:
            continue
        cells = [f"{float(ev[f]['difference']):+.2f} [{float(ev[f]['difference_lo']):+.2f}, "
                 f"{float(ev[f]['difference_hi']):+.2f}] {ev[f]['verdict']}" for f in FAMILIES]
        rows.append((r + (" (pick)" if r in chosen else ""), *cells))
    return rows


def _verdict(records: Path, chosen: str, label: str) -> str:
    ev = _evaluation(records, chosen)
    if not ev:
        return f"The pick, {chosen}, has no evaluation-suite rows yet."
    low = [f for f in FAMILIES[:-1] if float(ev[f]["difference_hi"]) < 0.0]
    below_mean = [f for f in FAMILIES[:-1] if float(ev[f]["difference"]) < 0.0]
    a = ev["all"]
    above = float(a["difference_lo"]) > 0.0
    relation = {"better": "better than", "worse": "worse than"}.get(
        a["verdict"], f"{a['verdict']} from")
    text = (f"On the evaluation suite the pick, {chosen}, is {relation} {label} "
            f"on `all` ({float(a['difference']):+.2f} [{float(a['difference_lo']):+.2f}, "
            f"{float(a['difference_hi']):+.2f}], n = {a['n']}): its interval is "
            f"{'above' if above else 'not above'} zero; ")
    text += ("no family's interval lies wholly below zero" if not low else
             "the interval lies wholly below zero on " + ", ".join(low))
    text += ("; its mean difference is below zero on " + ", ".join(below_mean) + "."
             if below_mean else "; its mean difference is above zero on every family.")
    return text


def _present(records: Path, runs: Sequence[str]) -> bool:
    return any((records / r / "summary.yml").exists() for r in runs)


def render(records: Path) -> str:
    """The marked section (markers included) from the records under ``records``."""
    root = records.parent
    groups = [(g, pick(records, g.runs)) for g in GROUPS if _present(records, g.runs)]
    every = tuple(r for g, _ in groups for r in g.runs)
    parts = [BEGIN, "", "Update rate of the training loop (`python scripts/update_rate.py "
             "--out docs/agents/v3/update_rate.json`):", ""]
    rate_path = root / "update_rate.json"
    if rate_path.exists():
        parts += _rate_table(json.loads(rate_path.read_text()))
    parts += ["", "Runs (validation: the plant's half of the validation split, `suite_paper` "
              "or `suite_field`; a residual run's step 0 is the untrained residual, i.e. the "
              "law; a from-scratch run's step 0 is its untrained actor):", ""]
    parts += table(("run", "steps", "updates", "wall [min]", "updates/s", "UTD",
                    "step 0", "best (step)", "final"), run_rows(records, every))
    picks = "; ".join(f"**{c}** of {', '.join(g.runs)}" for g, c in groups)
    parts += ["", f"Selection rule (per config, the highest best validation objective of its "
              f"seeds): {picks}.", "",
              "Paired with the plant's law on validation (`scripts/residual_compare.py "
              "--seeds 6`; agent - law [% points], 95 % t-interval):", ""]
    parts += table(("selected model", "law", "selection seeds 0-1", "unseen seeds 2-5",
                    "unseen, over seed means", "unseen by family: sine / bump / ISO",
                    "residual RMS / 95th pct."),
                   [(r[0], g.label, *r[1:]) for g, _ in groups
                    for r in _compare_rows(records, g.runs)])
    base = [r for g, _ in groups for r in _compare_rows(records, g.runs, "compare_base.json")]
    if base:
        parts += ["", "A residual over another law than the plant's best, paired with its own "
                  "base on the same episodes (`compare_base.json`: `scripts/residual_compare.py "
                  "--law <its base> --seeds 6`): what the correction adds to the law it "
                  "corrects:", ""]
        parts += table(("selected model", "its base", "selection seeds 0-1", "unseen seeds 2-5",
                        "unseen, over seed means", "unseen by family: sine / bump / ISO",
                        "residual RMS / 95th pct."),
                       [(r[0], _law_label(records / r[0] / "compare_base.json"), *r[1:])
                        for r in base])
    for plant in dict.fromkeys(g.plant for g, _ in groups):
        mine = [(g, c) for g, c in groups if g.plant == plant]
        law = mine[0][0]
        parts += ["", f"On the evaluation suite, {plant} plant (`hps-gym evaluate --plants "
                  f"{plant} --controllers {law.law} --agent <export> --no-frontier --no-plots "
                  f"--jobs 1`, each run's `evaluation/`; agent - {law.label} [% points], 95 % "
                  "interval, n = 5 road seeds per family and 15 strata on `all`):", ""]
        parts += table(("run", *FAMILIES), _evaluation_rows(
            records, tuple(r for g, _ in mine for r in g.runs), [c for _, c in mine]))
        for g, c in mine:
            parts += ["", _verdict(records, c, g.label)]
    parts += ["", END]
    return "\n".join(parts)


def splice(text: str, section: str, begin: str = BEGIN, end: str = END) -> str:
    """``text`` with its section marked by ``begin`` and ``end`` replaced by ``section``.

    Raises:
        ValueError: the page has no marked section.
    """
    i, j = text.find(begin), text.find(end)
    if i < 0 or j < i:
        raise ValueError(f"no section between {begin!r} and {end!r}")
    return text[:i] + section + text[j + len(end):]


def page_parser(description: str, records: str) -> argparse.ArgumentParser:
    """The command line of a rendered page section: ``--write PAGE`` or ``--check PAGE``
    (:func:`update`), and ``--records`` (default ``records``)."""
    p = argparse.ArgumentParser(description=description)
    g = p.add_mutually_exclusive_group(required=True)
    g.add_argument("--write", type=Path)
    g.add_argument("--check", type=Path)
    p.add_argument("--records", type=Path, default=Path(records))
    return p


def main(argv: list[str] | None = None) -> int:
    """Command line: ``--write PAGE`` rewrites the section, ``--check PAGE`` compares."""
    args = page_parser(__doc__.split("\n")[0], "docs/agents/v3/records").parse_args(argv)
    return update(args.write or args.check, render(args.records), bool(args.check))


def update(page: Path, section: str, check: bool, begin: str = BEGIN, end: str = END) -> int:
    """Write ``section`` into ``page`` between the markers (0), or with ``check`` only
    compare: 1 (and a message) if the page's section differs."""
    text = page.read_text()
    new = splice(text, section, begin, end)
    if check:
        if new != text:
            print(f"{page}: the generated section is stale; rerun with --write",
                  file=sys.stderr)
            return 1
        return 0
    page.write_text(new)
    return 0


if __name__ == "__main__":
    sys.exit(main())
