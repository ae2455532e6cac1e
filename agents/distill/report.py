"""``docs/distillation.md``: the distilled agent's recipe, rounds and results, from files.

Every number comes from committed files: the run's records (``config.yml``,
``curves.csv``, ``summary.yml`` under ``docs/agents/distill/<run>/``), the evaluation's
``summary.csv`` and ``comparisons.csv`` (``docs/evaluation/``) and the ceiling study's
``ceiling.csv`` (package data). ``tests/test_distill_doc.py`` checks that the committed
page is this function's output.

    python -m agents.distill.report   # rewrites docs/distillation.md
"""

from __future__ import annotations

import argparse
import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from hps_gym.optimal.road_prediction import AR_RIDGE

from .report_studies import (
    csv_rows,
    evaluation_lines,
    horizon_section,
    pair_lines,
    refit_section,
    road_model_section,
    teacher_evaluation_section,
)

__all__ = ["render", "main"]

ROOT = Path(__file__).resolve().parents[2]
RUNS: tuple[tuple[str, str, str], ...] = (
    ("distill-preview", "mpc-preview", "distill/mpc_preview"),
    ("distill-preview-v2", "mpc-preview-v2", "distill/mpc_preview_v2"),
    ("distill-full", "mpc-full", "distill/mpc_full"),
    ("distill-sensors", "mpc-sensors", "distill/mpc_sensors"),
    ("distill-sensors-ar", "mpc-sensors-ar", "distill/mpc_sensors_ar"),
    ("distill-sensors-ar-paper", "mpc-sensors-ar-paper", "distill/mpc_sensors_ar_paper"),
    ("distill-sensors-ar-paper-residual", "mpc-sensors-ar-paper-residual",
     "distill/mpc_sensors_ar_paper_residual"))
"""(agent name, records folder under ``docs/agents/distill``, recipe) of each run; the
agent is in ``agents/pretrained`` when the run was shipped."""
DIAGNOSTIC = frozenset({"distill-full"})
"""Runs whose student reads what a truck cannot measure (the full state): they show what
the sensors cost and take no part in the pick between the recipes."""
SENSORS_ONLY = frozenset({"distill-sensors", "distill-sensors-ar", "distill-sensors-ar-paper",
                          "distill-sensors-ar-paper-residual"})
"""Runs whose student reads the sensors without road preview (taught by the MPC without
preview). Their bar is the laws and the sensors-only agents, not the preview students:
they are listed beside the pick between the preview recipes, outside it."""
TWINS = {"distill-sensors-ar-paper-residual": "distill-sensors-ar-paper"}
"""A residual run and the run of the same recipe without ``residual``: their round 0
labels the same episodes with the teacher alone, so the two fits of round 0 are paired."""
RECORDS = ROOT / "docs" / "agents" / "distill" / RUNS[0][1]
EVALUATION = ROOT / "docs" / "evaluation"
NAME = RUNS[0][0]


def _ceiling_csv() -> Path:
    from importlib import resources

    return Path(str(resources.files("hps_gym") / "data" / "optimal" / "ceiling.csv"))


def _shipped(name: str) -> bool:
    from ..pretrained import PRETRAINED_DIR

    return (PRETRAINED_DIR / name / "agent.yml").is_file()


def _reads(cfg: dict[str, Any]) -> str:
    if cfg["env_kwargs"].get("observation") == "full":
        return "the full state"
    return "sensors and preview" if cfg["env_kwargs"].get("preview") else "sensors, no preview"


def _recipe(cfg: dict[str, Any]) -> list[str]:
    t, f = cfg["teacher"], cfg["fit"]
    kw = cfg["env_kwargs"]
    tau, win = float(t.get("road_tau", 0.0)), int(t.get("road_window", 0))
    ridge = float(t.get("road_ridge", AR_RIDGE))
    road = "the road over the horizon" if t["preview"] else \
        "the road under the tire now, predicted flat over the horizon" if tau == 0 else \
        ("the road's height and rate under the tire now, the rate extrapolated over the "
         f"horizon with a decay time constant of {tau:g} s")
    args = "" if tau == 0 else f", road_tau={tau:g}"
    if win:
        road = ("the road under the tire now and behind it, predicted over the horizon by an "
                f"AR(2) fit of the last {win} steps driven (its prior a rate decaying with "
                f"{tau:g} s, ridge {ridge:g})")
        args += f", road_window={win}, road_ridge={ridge:g}"
    preview = f"`preview={kw['preview']}` [s]" if kw.get("preview") else "no road preview"
    return [
        f"- **Teacher**: `hps_gym.optimal.MPC(solver=\"{t['solver']}\", preview={t['preview']}, "
        f"horizon={t['horizon']}, iterations={t['iterations']}{args})`: full state, {road}, the "
        "env's own reward.",
        f"- **Student inputs**: `observation=\"{kw.get('observation')}\"`, "
        f"`strut_pressure={kw.get('strut_pressure')}`, {preview}, "
        f"the last {cfg['frame_stack']} observations side by side.",
        f"- **Student**: an MLP {cfg['net_arch']} (ReLU, tanh output), inputs normalised "
        "with round 0's mean and variance; behaviour cloning (mean squared action error, "
        f"Adam, learning rate {f['learning_rate']:g}, batch {f['batch_size']}, "
        f"{f['epochs']} epochs over the aggregate per round, warm-started).",
        f"- **Episodes per round**: the benchmark's training road set "
        f"(`training_scenarios(n_default={cfg['n_default']}, n_iso={cfg['n_iso']}, "
        f"seed={cfg['road_seed']} + round)`"
        + (f" and `stratified_sine_scenarios({cfg['n_sine']}, seed={cfg['road_seed']} + "
           f"round)`: one sine in each of {cfg['n_sine']} frequency strata of the training "
           "grid" if cfg.get("n_sine") else "")
        + f") on plants {cfg['plants']}, each strut, full and "
        f"empty, {cfg['payload_fraction']:.0%} of them with a payload drawn uniform in "
        f"[0, 1]; {cfg['duration']:g} s each.",
        *_residual(cfg),
        f"- **Mixing**: per round, the probability that a step plays the teacher's action: "
        f"{cfg['beta']} (DAgger; every visited state is labelled by the teacher).",
        f"- **Labelling processes**: {cfg['workers']}.",
    ]


def _residual(cfg: dict[str, Any]) -> list[str]:
    r = cfg.get("residual")
    if not r:
        return []
    return [f"- **Residual**: the student's action is `clip({r['law']}(obs) + {r['scale']:g} "
            "net(obs), -1, 1)`, the law with the plant's tuned gains on the current "
            f"observation; the network is fitted to (teacher - law) / {r['scale']:g} "
            "(`agents.distill.run.fit_targets`), and the mse below are in action units."]


def _round_table(curves: list[dict[str, str]]) -> list[str]:
    plants = [k[len("val_objective_"):] for k in curves[0] if k.startswith("val_objective_")]
    head = ("| round | beta | labels | teacher played | labelling wall [s] | load | MPC step "
            "p50 / p99 [ms] | fit updates | updates/s | held-out mse | validation objective "
            + " | ".join(plants) + " | mean |")
    lines = [head, "|" + "---|" * (11 + len(plants))]
    for r in curves:
        load = r.get("load_1min", "")
        load = "" if load in ("", "nan") else load
        lines.append(
            f"| {r['round']} | {float(r['beta']):g} | {int(r['labels']):,} | "
            f"{float(r['teacher_share']):.0%} | {float(r['label_wall_s']):.0f} | "
            f"{load or 'n/a'} | {float(r['mpc_step_p50_ms']):.1f} / "
            f"{float(r['mpc_step_p99_ms']):.1f} | {int(r['updates']):,} | "
            f"{float(r['updates_per_s']):.0f} | {float(r['heldout_mse']):.4f} | "
            + " | ".join(f"{float(r['val_objective_' + p]):+.2f}" for p in plants)
            + f" | {float(r['val_objective']):+.2f} |")
    return lines


def _step_cost(path: Path, heading: str = "## Step time") -> list[str]:
    """The table of a ``policy_step.json`` (``scripts/policy_step_cost.py``), under
    ``heading`` (empty: none)."""
    if not path.is_file():
        return []
    rec = json.loads(path.read_text())
    cp = rec["cartpole_step_us"]
    agents = ",".join(rec["agents"])
    named = "" if path.parent.name == "distill" else f" --agents {agents}"
    lines = [*([heading, ""] if heading else []),
             "Every `predict` on one observation of a 2 s episode, timed on its own, beside "
             "CartPole-v1's `step` in the same run (`python scripts/policy_step_cost.py"
             f"{named} --out {path.relative_to(ROOT)}`"
             + (", each agent a folder of that name holding its run's pick" if named else "")
             + f"; load average {rec['load_1min']} at "
             f"the start; CartPole-v1 p50 {cp['p50']:.1f} us, p99 {cp['p99']:.1f} us). "
             "`CompiledPolicy` (`agents.compiled_policy`) is the same function in one numba "
             "call; the largest action difference to the exported policy is listed:", "",
             "| agent | exported p50 / p99 [us] | compiled p50 / p99 [us] | compiled p50 in "
             "CartPole steps | largest difference |", "|---|---|---|---|---|"]
    for agent, r in rec["agents"].items():
        e, c = r["exported_us"], r["compiled_us"]
        lines.append(f"| {agent} | {e['p50']:.1f} / {e['p99']:.1f} | {c['p50']:.1f} / "
                     f"{c['p99']:.1f} | {c['p50'] / cp['p50']:.2f} | "
                     f"{r['max_action_difference']:.1e} |")
    return [*lines, ""]


def _bar(records: Path, best: dict[str, str]) -> list[str]:
    path = records / "laws.json"
    if not path.is_file():
        return []
    laws = json.loads(path.read_text())
    out = ["The bar on the same validation episodes (`laws.json`, written by `python "
           f"scripts/time_to_quality.py --out {records.relative_to(ROOT)}`): the validation "
           "best law of each plant, and the picked round against it:", "",
           "| plant | best law | its validation objective | picked round | difference |",
           "|---|---|---|---|---|"]
    for plant, law in laws["best_law"].items():
        key = f"val_objective_{plant}"
        if key not in best:
            continue
        score = laws["scores"][plant][law]
        mine = float(best[key])
        out.append(f"| {plant} | {law} | {score:+.2f} | {mine:+.2f} | {mine - score:+.2f} |")
    return [*out, ""]


def _pairs(name: str, records: Path) -> list[str]:
    """The picked round against each plant's validation-best law, paired per episode
    (``pairs.csv``, :mod:`agents.distill.pairs`)."""
    path = records / "pairs.csv"
    if not path.is_file():
        return []
    plants = yaml.safe_load((records / "config.yml").read_text())["plants"]
    only = f"--plants {','.join(plants)} " if len(plants) == 1 else ""
    out = ["The same comparison paired per validation episode, with its 95 % interval "
           f"(`pairs.csv`: `python -m agents.distill.pairs --agent "
           f"{name if _shipped(name) else '<run folder>/best'} {only}--records "
           f"{records.relative_to(ROOT)}`; n episodes, the struts and loads of "
           "a road seed share its road, so n overstates the independent draws):", "",
           "| plant | family | best law | law | picked round | difference [95 % CI] | n |",
           "|---|---|---|---|---|---|---|"]
    out += pair_lines(path)
    return [*out, "", *_teacher_pairs(records)]


def _teacher_pairs(records: Path) -> list[str]:
    """The recipe's teacher on the same episodes (``teacher_pairs.csv``), if scored."""
    path = records / "teacher_pairs.csv"
    if not path.is_file():
        return []
    out = ["The teacher itself (the recipe's MPC, full state), on the same validation "
           "episodes against the same law (`teacher_pairs.csv`: `python -m "
           f"agents.distill.pairs --teacher --records {records.relative_to(ROOT)}`): what a "
           "student of it could at best imitate:", "",
           "| plant | family | best law | law | teacher | difference [95 % CI] | n |",
           "|---|---|---|---|---|---|---|"]
    out += pair_lines(path)
    return [*out, ""]


def _evaluation_of(name: str, records: Path, evaluation: Path) -> list[str]:
    """A shipped run's rows of the committed evaluation; an unshipped one's own evaluation
    in its records (``evaluation/``, with the command that wrote it), if it has one."""
    if _shipped(name):
        return evaluation_lines(name, evaluation)
    own = records / "evaluation"
    if not (own / "summary.csv").is_file():
        return [f"`{name}` is not shipped."]
    command = (own / "command.txt").read_text().strip()
    return [f"`{name}` is not shipped; its own evaluation (`{command}`):", "",
            *evaluation_lines(name, own)]


def _ceiling(name: str, path: Path) -> list[str]:
    rows = csv_rows(path)
    key = f"agent:{name}"
    if not any(r["controller"] == key for r in rows):
        return [f"`{key}` has no rows in the ceiling study yet."]
    kinds = (key, "sqp_preview", "mpc_preview")
    lines = ["Mean headroom closed on the ceiling study's scenarios (1 = the ceiling, 0 = the "
             "best constant opening; n scenarios per cell), the student against its teacher "
             "(the fast MPC, `sqp_preview`) and the IPOPT MPC:", "",
             "| plant | family | n | " + " | ".join(f"`{k}`" for k in kinds)
             + " | student / fast MPC |", "|---|---|---|---|---|---|---|"]
    cells = sorted({(r["plant"], r["family"]) for r in rows})
    ratios = []
    for plant, fam in [*cells, ("all", "all")]:
        def mean(k: str, p: str = plant, f: str = fam) -> tuple[float, int]:
            v = [float(r["headroom_closed"]) for r in rows if r["controller"] == k
                 and r["headroom_closed"] not in ("", "nan")
                 and p in ("all", r["plant"]) and f in ("all", r["family"])]
            return (float(np.mean(v)) if v else float("nan")), len(v)

        vals = [mean(k) for k in kinds]
        ratio = vals[0][0] / vals[1][0]
        if plant == "all":
            ratios.append(ratio)
        lines.append(f"| {plant} | {fam} | {vals[0][1]} | "
                     + " | ".join(f"{v:.2f}" for v, _ in vals) + f" | {ratio:.2f} |")
    lines += ["", f"Over all {vals[0][1]} scenarios the student closes {ratios[0]:.2f} of its "
              "teacher's headroom (the issue's goal: at least 0.90)."]
    return lines


def _twin(name: str, records: Path) -> list[str]:
    """A residual run's round 0 beside its twin's (the same labels, fitted directly)."""
    folder = dict((n, f) for n, f, _ in RUNS).get(TWINS.get(name, ""))
    path = records.parent / folder / "curves.csv" if folder else None
    if path is None or not path.is_file():
        return []
    mine, theirs = csv_rows(records / "curves.csv")[0], csv_rows(path)[0]
    if mine["labels"] != theirs["labels"] or mine["label_wall_s"] != theirs["label_wall_s"]:
        raise ValueError(f"{name}'s round 0 is not {TWINS[name]}'s labels")
    return [f"Round 0 fits the labels of `{TWINS[name]}`'s round 0 (the teacher alone on the "
            "same episodes; the file was copied into this run's folder, which a rerun of the "
            "recipe labels anew), with the same network and fit: train / held-out mse "
            f"{float(mine['train_mse']):.4f} / {float(mine['heldout_mse']):.4f} against "
            f"{float(theirs['train_mse']):.4f} / {float(theirs['heldout_mse']):.4f} fitted "
            f"directly, validation objective {float(mine['val_objective']):+.2f} against "
            f"{float(theirs['val_objective']):+.2f}.", ""]


def _run_section(name: str, records: Path, recipe: str) -> list[str]:
    cfg = yaml.safe_load((records / "config.yml").read_text())
    summary = yaml.safe_load((records / "summary.yml").read_text())
    curves = csv_rows(records / "curves.csv")
    command = (records / "command.txt").read_text().strip()
    step = summary.get("step_us")
    lines = [f"### `{name}` (`configs/{recipe}.yml`)", "",
             "Regenerate the run, its records and the shipped agent (the labels are not "
             "committed; the recipe and its seeds regenerate them):", "", f"    {command}", "",
             *_recipe(cfg), "", *_round_table(curves), "",
             f"Selection rule (fixed before any evaluation): {summary['selection_rule']}. "
             f"Picked: round {summary['best_round']}. Labelled steps: "
             f"{int(summary['labels']):,}; wall time of the run: "
             f"{float(summary['wall_time_s']) / 60:.1f} min.", "", *_bar(records, summary["best"]),
             *_twin(name, records), *_pairs(name, records),
             *teacher_evaluation_section(records), *refit_section(records),
             *_step_cost(records / "policy_step.json", "")]
    if step:
        lines += [f"Step of the exported policy when it was shipped (`predict` on one "
                  f"observation, numpy, {step['n']:,} steps of the labels): p50 "
                  f"{step['p50']:.1f} us, p99 {step['p99']:.1f} us, max {step['max']:.1f} us.",
                  ""]
    return lines


def _road_phrase(records: Path) -> str:
    cfg = yaml.safe_load((records / "config.yml").read_text())
    teacher = cfg["teacher"]
    if teacher.get("road_window"):
        road = ", which predicts the road by an AR(2) fit of the road driven"
    else:
        road = "" if not teacher.get("road_tau") else ", which extrapolates the road's rate"
    if len(cfg["plants"]) == 1:
        road += f", on the {cfg['plants'][0]} plant only"
    if cfg.get("residual"):
        road += f", as a correction to {cfg['residual']['law']}"
    return road


def _and(names: Sequence[str]) -> str:
    quoted = [f"`{n}`" for n in names]
    return quoted[0] if len(quoted) == 1 else ", ".join(quoted[:-1]) + " and " + quoted[-1]


def _between(runs: Sequence[tuple[str, Path, str]]) -> list[str]:
    """The recipes' picked rounds side by side on validation (the pick between them)."""
    if len(runs) < 2 or all(n in DIAGNOSTIC for n, _, _ in runs):
        return []
    best = {name: yaml.safe_load((rec / "summary.yml").read_text())["best"]
            for name, rec, _ in runs}
    reads = {name: _reads(yaml.safe_load((rec / "config.yml").read_text()))
             for name, rec, _ in runs}
    sensors = [n for n in best if n not in DIAGNOSTIC | SENSORS_ONLY]
    plants = [k[len("val_objective_"):] for k in next(iter(best.values()))
              if k.startswith("val_objective_")]
    lines = ["## Between the recipes", "",
             "Each recipe's picked round on the same validation episodes (mean validation "
             "objective):", "", "| agent | student reads | labels | " + " | ".join(plants)
             + " | mean |", "|---|---|---|" + "---|" * (len(plants) + 1)]
    for name, b in best.items():
        lines.append(f"| `{name}` | {reads[name]} | {int(b['labels']):,} | "
                     + " | ".join(f"{float(b[f'val_objective_{p}']):+.2f}"
                                  if f"val_objective_{p}" in b else "" for p in plants)
                     + f" | {float(b['val_objective']):+.2f} |")
    if any(sum(k.startswith("val_objective_") for k in b) == 1 for b in best.values()):
        lines += ["", "A specialist (one plant) has that plant's score as its mean."]
    pick = max(sensors, key=lambda n: float(best[n]["val_objective"]))
    unshipped = [n for n in best if not _shipped(n)]
    lines += ["", f"The validation pick between the sensor recipes with preview is `{pick}`. "
              + ("Every recipe is shipped" if not unshipped else
                 f"Every recipe but {_and(unshipped)} is shipped")
              + "; `hps-gym evaluate` runs the preview sensor students (its default agents), "
              "the ceiling study every shipped one."]
    for name in best.keys() & DIAGNOSTIC:
        gap = float(best[name]["val_objective"]) - float(best[pick]["val_objective"])
        lines.append(f"`{name}` reads the plant's full state, which a truck does not "
                     f"measure: {gap:+.2f} points on validation against `{pick}`, what the "
                     "sensors cost this student.")
    blind = [n for n in best if n in SENSORS_ONLY]
    if blind:
        one = len(blind) == 1
        smaller = all(int(best[n]["labels"]) < min(int(best[m]["labels"]) for m in sensors)
                      for n in blind)
        lines.append(f"{_and(blind)} read{'s' if one else ''} the sensors without road preview, "
                     "as the sensors-only agents do: not a candidate of the pick between the "
                     "preview recipes (less to go on); the bar is the best law of each plant "
                     "(the sections above)." + (
                         f" {'Its recipe is' if one else 'Their picked rounds are'} smaller "
                         "than the preview recipes' (labels above), so the gap to them mixes "
                         "the preview with the budget." if smaller else ""))
    return [*lines, ""]


def render(records: Path | None = None, evaluation: Path = EVALUATION, name: str | None = None,
           ceiling: Path | None = None) -> str:
    """The page's Markdown: every run of :data:`RUNS` whose records exist (or the one run
    ``name`` with ``records``)."""
    base = ROOT / "docs" / "agents" / "distill"
    if records is not None:
        runs = [(name or NAME, records, "distill/mpc_preview")]
    else:
        runs = [(n, base / folder, recipe) for n, folder, recipe in RUNS
                if (base / folder / "summary.yml").is_file()]
    loads = [f"`agents.load_pretrained({n!r})`" for n, _, _ in runs if _shipped(n)]
    lines = [
        "# Policies distilled from the fast preview MPC",
        "",
        f"{', '.join(loads)}: small MLPs "
        "that imitate the fast MPC (`hps_gym.optimal.MPC(solver=\"sqp\")`). The MPC needs "
        "the plant's full state, a model and milliseconds a step. A sensor student needs "
        "only what a truck can measure, and its step takes microseconds. Each was made by "
        "DAgger (Ross et al., 2011): roll out the current student, label every state it "
        "visits with the MPC, aggregate, refit." + "".join(
            f" `{n}` reads the plant's full state instead, to show what the sensors cost."
            for n, _, _ in runs if n in DIAGNOSTIC) + "".join(
            f" `{n}` reads the sensors without road preview and imitates the MPC without "
            "preview" + _road_phrase(rec) + ("" if _shipped(n) else
                                             " (not shipped: see its section)") + "."
            for n, rec, _ in runs if n in SENSORS_ONLY),
        "",
        "This page: `python -m agents.distill.report`.",
        "",
        "## Recipes and rounds",
        "",
        "Every round is scored on the benchmark's validation split: both plants, each strut "
        "and load, the benchmark reward, objective score against the passive strut, as "
        "`hps-gym train` validates. \"Load\" is the 1-minute load average at the end of the "
        "round, on 2 cores (n/a: labels made before the load was recorded with them).",
        "",
    ]
    for n, rec, recipe in runs:
        lines += _run_section(n, rec, recipe)
    lines += road_model_section(base / "road_model.json")
    for plant in ("paper", "field"):
        lines += horizon_section(base / f"teacher_horizon_{plant}.json")
    lines += _between(runs)
    lines += _step_cost(base / "policy_step.json")
    lines += ["## Evaluation (`hps-gym evaluate`)", ""]
    for n, rec, _ in runs:
        lines += [f"### `{n}`", "", *_evaluation_of(n, rec, evaluation), ""]
    lines += ["## Ceiling scenarios (`hps-gym ceiling --add-agents`)", ""]
    for n, _, _ in runs:
        lines += [f"### `{n}`", "", *(_ceiling(n, ceiling or _ceiling_csv()) if _shipped(n)
                                      else [f"`{n}` is not shipped."]), ""]
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    """Write ``docs/distillation.md`` (or ``--out``)."""
    ap = argparse.ArgumentParser(prog="python -m agents.distill.report")
    ap.add_argument("--out", type=Path, default=ROOT / "docs" / "distillation.md")
    args = ap.parse_args(argv)
    from hps_gym.files import write_atomic

    write_atomic(args.out, render())
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
