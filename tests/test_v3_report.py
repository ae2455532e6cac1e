"""docs/agents-v3.md's SBX section is the rendering of the committed records."""

from __future__ import annotations

import csv
import math
import shutil
from pathlib import Path

import pytest
import yaml

from agents import v3_report

ROOT = Path(__file__).resolve().parents[1]
RECORDS = ROOT / "docs" / "agents" / "v3" / "records"


def test_the_page_holds_the_rendered_section() -> None:
    page = (ROOT / "docs" / "agents-v3.md").read_text()
    section = v3_report.render(RECORDS)
    assert section in page
    assert v3_report.splice(page, section) == page


@pytest.mark.parametrize("runs, name, law", [(v3_report.SBX_RUNS, "residual-paper", "mixed_sh_add"),
                                             (v3_report.FIELD_RUNS, "residual-field", "hybrid")])
def test_the_shipped_residual_agent_is_the_rules_pick(runs, name, law) -> None:
    chosen = v3_report.pick(RECORDS, runs)
    meta = yaml.safe_load((ROOT / "agents" / "pretrained" / name / "agent.yml").read_text())
    summary = yaml.safe_load((RECORDS / chosen / "summary.yml").read_text())
    assert meta["training"] == summary
    assert meta["seed"] == int((RECORDS / chosen / "seed.txt").read_text())
    assert meta["residual"]["law"] == law


def _copy(tmp_path: Path) -> Path:
    records = tmp_path / "records"
    for run in v3_report.SBX_RUNS:
        shutil.copytree(RECORDS / run, records / run)
    return records


def test_pick_follows_the_best_validation_objective(tmp_path) -> None:
    records = _copy(tmp_path)
    last = records / v3_report.SBX_RUNS[-1] / "summary.yml"
    s = yaml.safe_load(last.read_text())
    s["best"]["val_objective"] = 99.0
    last.write_text(yaml.safe_dump(s))
    assert v3_report.pick(records, v3_report.SBX_RUNS) == v3_report.SBX_RUNS[-1]
    assert f"**{v3_report.SBX_RUNS[-1]}**" in v3_report.render(records)


def test_verdict_reads_the_evaluation_rows(tmp_path) -> None:
    records = _copy(tmp_path)
    chosen = v3_report.pick(records, v3_report.SBX_RUNS)
    path = records / chosen / "evaluation" / "comparisons.csv"
    with open(path, newline="") as fh:
        rows = list(csv.DictReader(fh))
    for r in rows:
        if r["controller"].startswith("agent:") and r["family"] == "iso":
            r.update(difference="-2.0", difference_lo="-3.0", difference_hi="-1.0",
                     verdict="worse")
        if r["controller"].startswith("agent:") and r["family"] == "all":
            r.update(difference="-0.5", difference_lo="-1.0", difference_hi="0.1",
                     verdict="not distinguishable")
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    text = v3_report.render(records)
    assert f"{chosen}, is not distinguishable from Mixed SH-ADD" in text
    assert "its interval is not above zero" in text
    assert "wholly below zero on iso" in text
    assert "-2.00 [-3.00, -1.00] worse" in text


def test_splice_needs_the_markers() -> None:
    with pytest.raises(ValueError, match="no section"):
        v3_report.splice("a page without markers", "x")


def _agent_rows(run: str) -> dict[str, dict[str, str]]:
    with open(RECORDS / run / "evaluation" / "comparisons.csv", newline="") as fh:
        return {r["family"]: r for r in csv.DictReader(fh) if r["controller"].startswith("agent:")}


def test_the_pages_claims_about_the_sbx_runs_hold() -> None:
    """The sentences of docs/agents-v3.md's issue list on the SBX runs."""
    import json

    for run in v3_report.SBX_RUNS:  # 'for each of the three seeds ... above zero ...'
        ev = _agent_rows(run)
        assert float(ev["all"]["difference_lo"]) > 0.0, run
        assert all(float(ev[f]["difference_hi"]) >= 0.0 for f in v3_report.FAMILIES), run
        unseen = json.loads((RECORDS / run / "compare_best.json").read_text())["unseen_seeds"]
        iv = unseen["paired_difference_over_episodes"]
        assert iv["lo"] <= 0.0 <= iv["hi"], run  # 'every interval contains zero'
    chosen = v3_report.pick(RECORDS, v3_report.SBX_RUNS)
    assert float(_agent_rows(chosen)["iso"]["difference"]) < 0.0  # 'mean on iso below zero'
    scratch = [r for r in v3_report.SCRATCH_RUNS if (RECORDS / r / "evaluation").exists()]
    assert scratch
    for run in scratch:  # 'worse than the law on every family'
        assert all(_agent_rows(run)[f]["verdict"] == "worse" for f in v3_report.FAMILIES)


def test_the_pages_claims_about_the_field_runs_hold() -> None:
    """The sentences of docs/agents-v3.md's field-plant item."""
    import json

    sizes = []
    for run in v3_report.FIELD_RUNS:  # 'each of the three seeds is better ... on all'
        ev = _agent_rows(run)
        assert ev["all"]["verdict"] == "better" and float(ev["all"]["difference_lo"]) > 0.0
        assert 0.07 <= round(float(ev["all"]["difference"]), 2) <= 0.17, run
        c = json.loads((RECORDS / run / "compare_best.json").read_text())
        assert c["unseen_seeds"]["paired_difference_over_episodes"]["lo"] > 0.0, run
        assert c["unseen_seeds"]["paired_difference_over_episodes"]["n"] == 96
        sizes.append(c["residual_size"]["rms"])
    assert (min(sizes), max(sizes)) == (0.0105, 0.0175)  # 'RMS 0.011-0.018'
    chosen = v3_report.pick(RECORDS, v3_report.FIELD_RUNS)
    assert chosen == "sbx-field-s2"
    ev = _agent_rows(chosen)
    assert all(float(ev[f]["difference_hi"]) >= 0.0 for f in v3_report.FAMILIES)
    assert all(float(ev[f]["difference"]) > 0.0 for f in v3_report.FAMILIES)
    bump = _agent_rows("sbx-field-s1")["bump"]  # 'one seed (s1) is worse on bump'
    assert bump["verdict"] == "worse" and float(bump["difference_hi"]) < 0.0
    others = [r for r in v3_report.FIELD_RUNS if r != "sbx-field-s1"]
    assert all(float(_agent_rows(r)[f]["difference_hi"]) >= 0.0
               for r in others for f in v3_report.FAMILIES)
    hybrid = [r for r in csv.DictReader(open(RECORDS / chosen / "evaluation" / "summary.csv"))
              if r["controller"] == "hybrid" and r["family"] == "all"]
    assert abs(float(hybrid[0]["objective"]) - 48.0) < 1.0  # 'the hybrid scores about +48'


def test_the_pages_claims_about_the_quick_field_recipe_hold() -> None:
    import json

    alone = yaml.safe_load((RECORDS / "fast-field-s0-alone" / "summary.yml").read_text())
    assert f"{alone['wall_time_s'] / 60:.1f}" == "5.6" and alone["wall_time_s"] == 335.6
    assert alone["gradient_updates"] == 198_000
    with open(RECORDS / "fast-field-s0-alone" / "curves.csv", newline="") as fh:
        alone_curve = [r["val_objective"] for r in csv.DictReader(fh)]
    with open(RECORDS / "fast-field-s0" / "curves.csv", newline="") as fh:
        assert alone_curve == [r["val_objective"] for r in csv.DictReader(fh)]
    walls = [yaml.safe_load((RECORDS / r / "summary.yml").read_text())["wall_time_s"] / 60
             for r in v3_report.FAST_FIELD_RUNS]
    assert (f"{min(walls):.1f}", f"{max(walls):.1f}") == ("10.5", "10.8")
    for run in v3_report.FAST_FIELD_RUNS:
        c = json.loads((RECORDS / run / "compare_best.json").read_text())
        assert c["unseen_seeds"]["paired_difference_over_episodes"]["lo"] > 0.0, run
    chosen = v3_report.pick(RECORDS, v3_report.FAST_FIELD_RUNS)
    c = json.loads((RECORDS / chosen / "compare_best.json").read_text())
    iv = c["unseen_seeds"]["paired_difference_over_episodes"]
    page = " ".join((ROOT / "docs" / "agents-v3.md").read_text().split())
    assert f"the pick, {chosen}, by {v3_report._iv(iv)} (n = {iv['n']})" in page
    ev = _agent_rows(chosen)
    assert ev["all"]["verdict"] == "better" and ev["bump"]["verdict"] == "worse"


def test_the_pages_ceiling_headroom_of_the_shipped_agents_is_the_study() -> None:
    from hps_gym.analysis import ceiling

    c = ceiling.load()
    page = " ".join((ROOT / "docs" / "agents-v3.md").read_text().split())
    for plant, agent, law, label in (("paper", "residual-paper", "mixed_sh_add", "Mixed SH-ADD"),
                                     ("field", "residual-field", "hybrid", "the hybrid")):
        cells = {k: " / ".join(f"{c.yardsticks(key, plant, f).headroom_closed:+.2f}"
                               for f in ("sine", "bump", "iso"))
                 for k, key in (("agent", f"agent:{agent}"), ("law", law))}
        assert f"`{agent}`: {cells['agent']}; {label}: {cells['law']}" in page
        other = "field" if plant == "paper" else "paper"  # --own-plant: no rows elsewhere
        assert math.isnan(c.yardsticks(f"agent:{agent}", other, "sine").fraction_of_ceiling)
    field = [c.yardsticks("agent:residual-field", "field", f).headroom_closed
             - c.yardsticks("hybrid", "field", f).headroom_closed for f in ("sine", "bump", "iso")]
    assert round(max(field), 2) == 0.03  # 'the residual adds at most 0.03 there'
    assert all(c.yardsticks(f"agent:{a}", p, "iso").headroom_closed < 0.30
               for a, p in (("residual-paper", "paper"), ("residual-field", "field")))


def test_the_pages_step_cost_of_the_shipped_agent_is_the_record() -> None:
    import json

    rec = json.loads((ROOT / "docs" / "agents" / "v3" / "policy_step.json").read_text())
    a = rec["agents"]["residual-paper"]
    text = " ".join((ROOT / "docs" / "agents-v3.md").read_text().split())
    want = (f"`residual-paper`: p50 {a['compiled_us']['p50']:.2f} us, p99 "
            f"{a['compiled_us']['p99']:.2f} us, "
            f"against CartPole-v1's step at p50 {rec['cartpole_step_us']['p50']:.2f} us in the "
            f"same run (load {rec['load_1min']:.2f}); its numpy export takes p50 "
            f"{a['exported_us']['p50']:.2f} us")
    assert want in text
    assert a["compiled_us"]["p99"] <= 20.0 and a["max_action_difference"] < 1e-6
    f = rec["agents"]["residual-field"]
    assert (f"`residual-field`: p50 {f['compiled_us']['p50']:.2f} us, p99 "
            f"{f['compiled_us']['p99']:.2f} us; its numpy export p50 "
            f"{f['exported_us']['p50']:.2f} us") in text
    assert f["compiled_us"]["p99"] <= 20.0 and f["max_action_difference"] < 1e-6


def test_the_pages_claims_about_the_paper_hybrid_recipe_hold() -> None:
    import json

    runs = v3_report.FAST_PAPER_HYBRID_RUNS
    walls = [yaml.safe_load((RECORDS / r / "summary.yml").read_text())["wall_time_s"] / 60
             for r in runs]
    assert (f"{min(walls):.1f}", f"{max(walls):.1f}") == ("14.8", "15.2")
    chosen = v3_report.pick(RECORDS, runs)
    page = " ".join((ROOT / "docs" / "agents-v3.md").read_text().split())
    base = json.loads((RECORDS / chosen / "compare_base.json").read_text())
    best = json.loads((RECORDS / chosen / "compare_best.json").read_text())
    assert base["law"] == "hybrid" and best["law"] == "mixed_sh_add"
    up = base["unseen_seeds"]["paired_difference_over_episodes"]
    down = best["unseen_seeds"]["paired_difference_over_episodes"]
    assert f"the pick, {chosen}, is {v3_report._iv(up)} (n = {up['n']}) above the hybrid" in page
    assert f"below Mixed SH-ADD, {v3_report._iv(down)} (n = {down['n']})" in page
    for run in runs:
        c = json.loads((RECORDS / run / "compare_best.json").read_text())
        assert c["unseen_seeds"]["paired_difference_over_episodes"]["hi"] < 0.0, run
    with open(RECORDS / chosen / "curves.csv", newline="") as fh:
        step0 = float(next(csv.DictReader(fh))["val_objective"])
    with open(RECORDS / "sbx-paper-s0" / "curves.csv", newline="") as fh:
        law = float(next(csv.DictReader(fh))["val_objective"])
    assert f"{law - step0:.2f} points below Mixed SH-ADD on validation ({step0:+.2f} against " \
           f"{law:+.2f})" in page
