"""docs/distillation.md is generated from committed files (agents.distill.report)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from agents.distill.report import RUNS

ROOT = Path(__file__).resolve().parents[1]


def test_page_is_the_report_of_the_committed_records():
    from agents.distill.report import render

    assert (ROOT / "docs" / "distillation.md").read_text() == render()


def _runs():
    base = ROOT / "docs" / "agents" / "distill"
    return [(name, base / folder, recipe) for name, folder, recipe in RUNS
            if (base / folder / "summary.yml").is_file()]


def test_every_recipe_run_is_on_the_page():
    names = [name for name, _, _ in _runs()]
    assert names[0] == "distill-preview" and len(names) >= 1
    page = (ROOT / "docs" / "distillation.md").read_text()
    assert all(f"### `{name}`" in page for name in names)


def _run(name: str):
    from agents.pretrained import PRETRAINED_DIR

    run = next((r for r in _runs() if r[0] == name), None)
    if run is None:
        pytest.skip(f"{name} has no committed run")
    if not (PRETRAINED_DIR / name / "agent.yml").is_file():
        pytest.skip(f"{name} is not shipped")
    return run


@pytest.mark.parametrize("run", [name for name, _, _ in RUNS])
def test_shipped_agent_is_the_recorded_pick(run):
    from agents import load_pretrained

    name, records, _ = _run(run)
    summary = yaml.safe_load((records / "summary.yml").read_text())
    policy = load_pretrained(name)
    assert policy.meta["training"]["best_round"] == summary["best_round"]
    assert policy.meta["round"] == summary["best_round"]
    assert policy.meta["training"]["labels"] == summary["labels"]
    config = yaml.safe_load((records / "config.yml").read_text())
    assert policy.frame_stack == config["frame_stack"]
    assert policy.env_kwargs == config["env_kwargs"]


@pytest.mark.parametrize("run", [name for name, _, _ in RUNS])
def test_shipped_agent_describes_what_it_was_trained_on(run):
    """The evaluation's `knows` column and its held-out caveat read this description."""
    from agents import load_pretrained
    from agents.describe import describe
    from agents.distill.config import load_recipe
    from agents.distill.run import trained_on

    name, _, recipe = _run(run)
    policy = load_pretrained(name)
    d = describe(policy.env_kwargs, policy.meta, policy.frame_stack)
    assert d.plants == ("paper", "field") and d.trained_payloads
    cfg = load_recipe(recipe)
    assert (f"history of {cfg.frame_stack} steps" in d.observes) == (cfg.frame_stack > 1)
    assert d.observes.startswith("full state" if cfg.env_kwargs["observation"] == "full"
                                 else "sensors")
    assert "paper and field" in d.trained_on
    assert policy.meta["trained_on"] == trained_on(load_recipe(recipe))


def test_the_main_job_evaluates_the_preview_sensor_students_only():
    """The sensors-only students are not default agents of the main job: its committed
    report was made without them."""
    from agents.distill.report import DIAGNOSTIC, RUNS, SENSORS_ONLY
    from hps_gym.analysis.main_job import DEFAULT_AGENTS

    for name, _, _ in RUNS:
        assert (name in DEFAULT_AGENTS) == (name not in DIAGNOSTIC | SENSORS_ONLY), name


def test_the_pick_between_the_preview_recipes_leaves_out_the_sensors_only_runs():
    from agents.distill.report import SENSORS_ONLY, _between

    base = ROOT / "docs" / "agents" / "distill"
    for sensors_only in sorted(SENSORS_ONLY):
        # the sensors-only name gets records that score above the preview run's
        runs = [("distill-preview", base / "mpc-preview", "distill/mpc_preview"),
                (sensors_only, base / "mpc-full", "distill/mpc_full")]
        text = "\n".join(_between(runs))
        assert "with preview is `distill-preview`" in text
        assert f"`{sensors_only}` reads the sensors without road preview" in text


def test_the_agents_v3_page_states_what_the_sensors_ar_pairs_show():
    """docs/agents-v3.md: the AR(2) teacher beats the paper plant's law on validation, and
    its sensors-only student is indistinguishable from the law on both plants."""
    import csv

    records = ROOT / "docs" / "agents" / "distill" / "mpc-sensors-ar"

    def all_rows(name):
        with open(records / name) as f:
            return {r["plant"]: r for r in csv.DictReader(f) if r["family"] == "all"}

    teacher, student = all_rows("teacher_pairs.csv"), all_rows("pairs.csv")
    assert float(teacher["paper"]["difference_lo"]) > 0
    for plant in ("paper", "field"):
        assert float(student[plant]["difference_lo"]) < 0 < float(student[plant]["difference_hi"])
    page = (ROOT / "docs" / "agents-v3.md").read_text()
    assert "it beats the paper plant's law on validation" in page
    assert "indistinguishable from the law on both\n  plants" in page


def test_the_agents_v3_page_states_what_the_refit_study_shows():
    """docs/agents-v3.md: the refits beat the DAgger pick only as the paper specialist,
    whose all-family interval reaches below zero and whose bump interval lies below it."""
    import csv

    from agents.distill.refit import pick

    records = ROOT / "docs" / "agents" / "distill" / "mpc-sensors-ar"
    with open(records / "refit.csv") as f:
        rows = list(csv.DictReader(f))
    picks = {s: pick(rows, s)["fit"] for s in ("both", "paper", "field")}
    assert picks["both"].startswith("dagger") and picks["field"].startswith("dagger")
    assert not picks["paper"].startswith("dagger")
    fits = [r for r in rows if not r["fit"].startswith("dagger") and r["scope"] == "both"]
    assert min(float(r["train_mse"]) for r in fits[1:]) < float(fits[0]["train_mse"])
    assert min(float(r["heldout_mse"]) for r in fits[1:]) >= float(fits[0]["heldout_mse"])
    with open(records / "refit_pairs_paper.csv") as f:
        pairs = {r["family"]: r for r in csv.DictReader(f)}
    assert float(pairs["all"]["difference_lo"]) < 0 < float(pairs["all"]["difference"])
    assert float(pairs["bump"]["difference_hi"]) < 0
    page = (ROOT / "docs" / "agents-v3.md").read_text()
    assert "beats the DAgger pick only as a\n  paper-plant specialist" in page


def _cell(r):
    return (f"{float(r['difference']):+.1f} [{float(r['difference_lo']):+.1f}, "
            f"{float(r['difference_hi']):+.1f}]")


STUDENTS = (
    ("`distill-sensors-ar` (both plants)", "paper", "mpc-sensors-ar/pairs.csv",
     "mpc-sensors-ar/evaluation", "distill-sensors-ar"),
    ("`distill-sensors-ar` (both plants)", "field", "mpc-sensors-ar/pairs.csv",
     "mpc-sensors-ar/evaluation", "distill-sensors-ar"),
    ("its paper refit (256x256x256)", "paper", "mpc-sensors-ar/refit_pairs_paper.csv",
     "mpc-sensors-ar/evaluation-refit-paper", "distill-sensors-ar-refit-paper"),
    ("`distill-sensors-ar-paper` (paper, 3x the episodes)", "paper",
     "mpc-sensors-ar-paper/pairs.csv", "mpc-sensors-ar-paper/evaluation",
     "distill-sensors-ar-paper"))
"""The sensors-only students of docs/agents-v3.md's validation-against-evaluation table:
(row name, plant, validation pairs file, evaluation folder, agent name)."""


def _student_rows():
    import csv

    base = ROOT / "docs" / "agents" / "distill"
    out = []
    for name, plant, pairs, evaluation, agent in STUDENTS:
        with open(base / pairs) as f:
            val = {r["family"]: r for r in csv.DictReader(f) if r["plant"] == plant}
        with open(base / evaluation / "comparisons.csv") as f:
            ev = {r["family"]: r for r in csv.DictReader(f)
                  if r["plant"] == plant and r["controller"] == f"agent:{agent}"}
        out.append((f"| {name} | {plant} | {_cell(val['all'])} | {_cell(val['sine'])} | "
                    f"{_cell(ev['all'])} | {_cell(ev['sine'])} | {_cell(ev['heldout'])} |",
                    val, ev))
    return out


def test_the_agents_v3_page_states_the_students_evaluation_from_their_records():
    """Every sensors-only student is below its law on the evaluation suite (all), though
    none is below it on validation; the 3x-episodes specialist is the least bad, and below
    the law on every evaluation family but bumps (which its interval does not separate)."""
    page = (ROOT / "docs" / "agents-v3.md").read_text()
    rows = _student_rows()
    for line, val, ev in rows:
        assert line in page
        assert float(ev["all"]["difference_hi"]) < 0 < float(val["all"]["difference_hi"])
    for _, val, ev in (r for r, s in zip(rows, STUDENTS) if s[1] == "paper"):
        assert float(val["sine"]["difference_lo"]) > 0 > float(ev["sine"]["difference_hi"])
    best = max(rows, key=lambda r: float(r[2]["all"]["difference"]))
    assert best is rows[-1]
    ev = best[2]
    assert float(ev["bump"]["difference_lo"]) < 0 < float(ev["bump"]["difference_hi"])
    assert all(float(ev[f]["difference_hi"]) < 0 for f in ("sine", "iso", "heldout"))


def test_the_agents_v3_page_states_the_residual_twin_and_the_field_horizon():
    import csv
    import json

    base = ROOT / "docs" / "agents" / "distill"

    def round0(folder):
        with open(base / folder / "curves.csv") as f:
            return next(csv.DictReader(f))

    residual, direct = round0("mpc-sensors-ar-paper-residual"), round0("mpc-sensors-ar-paper")
    assert residual["labels"] == direct["labels"]
    assert float(residual["heldout_mse"]) > float(direct["heldout_mse"])
    assert float(residual["train_mse"]) > float(direct["train_mse"])
    assert float(residual["val_objective"]) < float(direct["val_objective"])
    study = json.loads((base / "teacher_horizon_field.json").read_text())
    assert study["pick"] == "ar2 h80"
    law = float(np.mean([r["law_objective"] for r in study["rows"]]))
    mean = study["mean"]
    page = (ROOT / "docs" / "agents-v3.md").read_text()
    assert f"gains {mean['ar2 h80'] - mean['ar2 h20']:.1f} points" in page
    assert f"beats the hybrid law there by\n  {mean['ar2 h80'] - law:.1f}" in page
    paper = json.loads((base / "teacher_horizon_paper.json").read_text())
    assert paper["pick"] == "ar2 h80"
    pm, plaw = paper["mean"], float(np.mean([r["law_objective"] for r in paper["rows"]]))
    road = json.loads((base / "road_model.json").read_text())["per_plant_family"]
    drift = max(abs(v["ar2 h20"] - road[k]["ar2 100 0.001"])
                for k, v in paper["per_plant_family"].items())
    text = " ".join(page.split())
    assert f"horizon 80 {pm['ar2 h80'] - pm['ar2 h20']:.1f} points over horizon 20 and " \
        f"{pm['ar2 h80'] - plaw:.1f} over Mixed SH-ADD" in text
    assert f"differs from the road model study's by up to {drift:.1f} points" in text
    summary = yaml.safe_load((base / "mpc-sensors-ar-paper" / "summary.yml").read_text())
    assert f"{summary['labels']:,} labels" in page


def test_the_agents_v3_page_states_the_compiled_residual_step():
    import json

    rec = json.loads((ROOT / "docs" / "agents" / "distill" / "mpc-sensors-ar-paper-residual"
                      / "policy_step.json").read_text())
    c = rec["agents"]["distill-sensors-ar-paper-residual"]["compiled_us"]
    assert c["p50"] <= 20.0 < c["p99"]
    page = (ROOT / "docs" / "agents-v3.md").read_text()
    assert f"takes p50 {c['p50']:.1f} us, p99 {c['p99']:.1f} us there, at load " \
           f"{rec['load_1min']}" in page
    assert f"at p50 {rec['cartpole_step_us']['p50']:.1f} us in the same run" in page


def test_the_agents_v3_page_states_the_teachers_evaluation():
    """The AR(2) teacher beats the law on validation but not on the evaluation suite, and
    the best student's loss there is the imitation gap below that teacher."""
    import csv

    base = ROOT / "docs" / "agents" / "distill"

    def rows(path, **match):
        with open(base / path) as f:
            return {r["family"]: r for r in csv.DictReader(f)
                    if all(r[k] == v for k, v in match.items())}

    a = yaml.safe_load((base / "mpc-sensors-ar" / "config.yml").read_text())["teacher"]
    b = yaml.safe_load((base / "mpc-sensors-ar-paper" / "config.yml").read_text())["teacher"]
    assert a == b
    ev = rows("mpc-sensors-ar-paper/teacher_evaluation.csv", plant="paper")
    val = rows("mpc-sensors-ar/teacher_pairs.csv", plant="paper")
    student = rows("mpc-sensors-ar-paper/evaluation/comparisons.csv", plant="paper",
                   controller="agent:distill-sensors-ar-paper")
    assert float(ev["all"]["difference_lo"]) < 0 < float(ev["all"]["difference_hi"])
    assert float(val["all"]["difference_lo"]) > 0 and float(val["sine"]["difference_lo"]) > 0
    page = (ROOT / "docs" / "agents-v3.md").read_text()
    text = " ".join(page.split())
    for r, n in ((ev["all"], 15), (val["all"], 48)):
        assert f"{_cell(r)} on" in text and f"(n = {n}" in text
    assert f"evaluation sines it is {_cell(ev['sine'])} against {_cell(val['sine'])}" in text
    gap = float(ev["all"]["difference"]) - float(student["all"]["difference"])
    assert 0 < gap and f"{float(student['all']['difference']):.1f} for the best) is mostly " \
        f"the imitation gap, {gap:.1f} points below their teacher" in text


def test_the_agents_v3_page_states_the_teachers_sine_amplitude_diagnostic():
    """On the evaluation's sines the teacher leads the law at the validation amplitude and
    not at the evaluation's; its 0.05 m row is its evaluation-suite sine row."""
    import csv

    base = ROOT / "docs" / "agents" / "distill" / "mpc-sensors-ar-paper"
    with open(base / "teacher_sine_amplitude.csv") as f:
        amp = {r["amplitude"]: r for r in csv.DictReader(f) if r["family"] == "sine"}
    with open(base / "teacher_evaluation.csv") as f:
        ev = next(r for r in csv.DictReader(f) if r["family"] == "sine")
    assert {k: amp["0.05"][k] for k in ev} == ev
    assert float(amp["0.035"]["difference_lo"]) > 0
    assert float(amp["0.05"]["difference_lo"]) < 0 < float(amp["0.05"]["difference_hi"])
    text = " ".join((ROOT / "docs" / "agents-v3.md").read_text().split())
    assert f"leads the law by {_cell(amp['0.035'])} at 0.035 m and by {_cell(amp['0.05'])} " \
        "at 0.05 m" in text
    assert f"n = {amp['0.035']['n']} road seeds" in text
