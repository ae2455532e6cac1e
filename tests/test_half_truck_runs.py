"""docs/agents/half_truck/README.md's residual section is the rendering of the committed
records, and each shipped half-truck residual agent is its plant's pick."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from agents import half_truck_runs as htr
from agents.v3_report import pick, splice

ROOT = Path(__file__).resolve().parents[1]
RECORDS = ROOT / "docs" / "agents" / "half_truck" / "records"
EVALUATION = ROOT / "docs" / "evaluation" / "half_truck"


def test_the_page_holds_the_rendered_section() -> None:
    page = (ROOT / "docs" / "agents" / "half_truck" / "README.md").read_text()
    section = htr.render(RECORDS, EVALUATION)
    assert section in page
    assert splice(page, section, htr.BEGIN, htr.END) == page


@pytest.mark.parametrize("plant", sorted(htr.GROUPS))
def test_the_shipped_agent_is_the_rules_pick_and_a_row_of_the_report(plant) -> None:
    runs, name = htr.GROUPS[plant]
    chosen = pick(RECORDS, runs)
    meta = yaml.safe_load((ROOT / "agents" / "pretrained" / name / "agent.yml").read_text())
    summary = yaml.safe_load((RECORDS / chosen / "summary.yml").read_text())
    assert meta["training"] == summary and meta["env_id"] == "HPSHalfTruck-v0"
    assert meta["seed"] == int((RECORDS / chosen / "seed.txt").read_text())
    assert meta["env_kwargs"]["plant"] == plant
    rows = htr.comparisons(EVALUATION / "comparisons.csv", f"agent:{name}", plant)
    assert {f for _, m, f in rows if m == "objective"} == set(htr.FAMILIES)
    # paired with its own base: the config's law and gains, without the correction
    assert {f for v, m, f in rows if v == f"base:{name}" and m == "objective"} \
        == set(htr.FAMILIES)
    import json

    run = json.loads((EVALUATION / "run.json").read_text())
    assert run["bases"][f"base:{name}"] == meta["residual"]["gains"]
    other = "field" if plant == "paper" else "paper"
    assert not htr.comparisons(EVALUATION / "comparisons.csv", f"agent:{name}", other)


def test_the_section_names_the_pick_and_its_yardsticks(tmp_path) -> None:
    import shutil

    runs, name = htr.GROUPS["paper"]
    for r in runs:
        shutil.copytree(RECORDS / r, tmp_path / r)
    last = tmp_path / runs[-1] / "summary.yml"
    s = yaml.safe_load(last.read_text())
    s["best"]["val_objective"] = 99.0
    last.write_text(yaml.safe_dump(s))
    text = htr.render(tmp_path, EVALUATION)
    assert f"**{runs[-1]}** of {', '.join(runs)}, shipped as `{name}`" in text
    import json

    run = json.loads((EVALUATION / "run.json").read_text())
    tuned = run["tuning"]["paper"]
    best = tuned["best_law"]
    assert (f"the best law, {run['labels']['paper'][best]}, "
            f"{tuned['laws'][best]['validation_objective']:+.2f}") in text
    assert "Step 0 is the base law (`skyhook_continuous`, `skyhook_on_off` per strut" in text


def test_the_pages_account_of_the_paper_tuning_is_the_committed_report() -> None:
    import json

    run = json.loads((EVALUATION / "run.json").read_text())
    paper, field = run["tuning"]["paper"], run["tuning"]["field"]
    page = " ".join((ROOT / "docs" / "agents" / "half_truck" / "README.md").read_text().split())
    assert paper["best_law"] == "skyhook_on_off"
    assert f"{paper['laws']['skyhook_on_off']['gains']['off_action']:.4f} now" in page
    assert f"+{paper['laws']['skyhook_on_off']['validation_objective']:.2f} on validation" in page
    assert f"zeta at {paper['laws']['skyhook_continuous']['gains']['zeta']:.4f}" in page
    assert field["laws"]["mixed_sh_add"]["gains"] == {"crossover_hz": 1.4399, "on_action": -1.0,
                                                       "off_action": 1.0}
    with open(RECORDS / "residual-paper-s0" / "curves.csv") as fh:
        step0 = float(fh.readlines()[1].split(",")[8])
    assert f"validation +{step0:.2f} (every paper run's step 0)" in page
    sky, on_off = paper["laws"]["skyhook_continuous"], paper["laws"]["skyhook_on_off"]
    assert f"+{sky['objective']:.2f} at {sky['gains']['zeta']:.4f} in today's" in page
    pair = (on_off["gains"]["on_action"], on_off["gains"]["off_action"])
    assert f"the on-off pair ({pair[0]:.4f}, {pair[1]:.4f}), the current record" in page
    assert "--tuning docs/evaluation/half_truck/run.json" in run["command"]


def test_the_pages_account_of_the_paper_margin_is_the_data() -> None:
    import csv

    from agents.v3_report import pick

    with open(EVALUATION / "comparisons.csv", newline="") as fh:
        rows = {(r["plant"], r["family"], r["controller"], r["versus"], r["metric"]): r
                for r in csv.DictReader(fh)}
    c = rows[("paper", "all", "skyhook_continuous", "skyhook_on_off", "objective")]
    page = " ".join((ROOT / "docs" / "agents" / "half_truck" / "README.md").read_text().split())
    want = (f"{float(c['difference']):+.2f} [{float(c['difference_lo']):+.2f}, "
            f"{float(c['difference_hi']):+.2f}] points (n = {c['n']})")
    assert want in page and c["verdict"] == "better"
    chosen = pick(RECORDS, htr.GROUPS["paper"][0])
    s = yaml.safe_load((RECORDS / chosen / "summary.yml").read_text())
    with open(RECORDS / chosen / "curves.csv") as fh:
        step0 = float(fh.readlines()[1].split(",")[8])
    assert f"the pick is +{s['best']['val_objective'] - step0:.2f} points above it" in page


def test_the_pages_account_of_the_paper_picks_sine_is_the_data() -> None:
    import csv

    from hps_gym.analysis.half_truck import scenarios

    def sines(scen):
        return ({s.road["frequency"] for s in scen if s.road["type"] == "sine"},
                {s.road["amplitude"] for s in scen if s.road["type"] == "sine"})

    assert sines(scenarios.validation()) == ({1.6, 3.4}, {0.035})
    assert sines(scenarios.evaluation()) == ({1.0, 2.0, 3.0, 4.0}, {0.05})
    with open(EVALUATION / "summary.csv", newline="") as fh:
        rows = {(r["plant"], r["family"], r["controller"]): r for r in csv.DictReader(fh)}
    name = htr.GROUPS["paper"][1]
    agent = rows[("paper", "sine", f"agent:{name}")]
    base = rows[("paper", "sine", f"base:{name}")]
    page = " ".join((ROOT / "docs" / "agents" / "half_truck" / "README.md").read_text().split())
    assert float(base["stops_s"]) == 0.0
    assert f"({float(agent['stops_s']):.2f} s in the stops per sine episode, its base none" \
        in page
    assert ("validation sines are 1.6 and 3.4 Hz at 0.035 m, the evaluation's 1, 2, 3 and 4 "
            "Hz at 0.05 m") in page
