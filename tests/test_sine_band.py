"""agents.sine_band: an agent against its reference on sines across the frequency band."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
RECORDS = ROOT / "docs" / "agents" / "sine_band"


def _records() -> list[Path]:
    return sorted(RECORDS.glob("*.json"))


def test_the_scenarios_are_every_strut_and_payload_at_the_validation_phases():
    from agents.sine_band import scenarios
    from hps_gym.analysis import suite

    scen = scenarios(1.0, 0.05)
    assert len(scen) == len(suite.AXLE_LOADS) * 2
    assert {(s.axle, s.load) for s in scen} == set(suite.AXLE_LOADS)
    val = {s.road["phase"] for s in suite.validation_scenarios() if s.road["type"] == "sine"}
    assert {s.road["phase"] for s in scen} == val
    assert all(s.road["frequency"] == 1.0 and s.road["amplitude"] == 0.05 for s in scen)


@pytest.mark.parametrize("path", _records(), ids=lambda p: p.stem)
def test_each_committed_table_is_its_record_rendered(path):
    from agents.sine_band import AMPLITUDES, FREQUENCIES, render

    record = json.loads(path.read_text())
    assert render(record, record["command"]) == path.with_suffix(".md").read_text()
    assert {(r["amplitude"], r["frequency"]) for r in record["rows"]} == {
        (a, f) for a in AMPLITUDES for f in FREQUENCIES}


@pytest.mark.parametrize("name, model", [("residual-paper", "quarter_car"),
                                         ("half-truck-residual-paper", "half_truck")])
def test_a_committed_cell_is_what_a_fresh_run_gives(name, model):
    from agents.sine_band import measure

    record = json.loads((RECORDS / f"{name}.json").read_text())
    tuning = json.loads((ROOT / "docs" / "evaluation" / "half_truck" / "run.json").read_text())
    fresh = measure(model, name, "paper", tuning, frequencies=(1.6,), amplitudes=(0.05,))
    want = next(r for r in record["rows"] if r["frequency"] == 1.6 and r["amplitude"] == 0.05)
    assert fresh["versus"] == record["versus"]
    assert fresh["rows"][0] == pytest.approx(want, abs=0.011)


def test_the_half_truck_readme_quotes_the_band_it_fails_in():
    record = json.loads((RECORDS / "half-truck-residual-paper.json").read_text())
    cell = {(r["amplitude"], r["frequency"]): r for r in record["rows"]}
    text = (ROOT / "docs" / "agents" / "half_truck" / "README.md").read_text()
    for a, f in ((0.035, 1.6), (0.05, 1.6), (0.05, 1.0)):
        c = cell[a, f]
        assert f"{c['difference']:+.1f} [{c['low']:+.1f}, {c['high']:+.1f}]" in text, (a, f)


def test_agents_v3_quotes_the_shipped_student_s_band():
    record = json.loads((RECORDS / "distill-preview-v2.json").read_text())
    cell = {(r["amplitude"], r["frequency"]): r for r in record["rows"]}
    text = (ROOT / "docs" / "agents-v3.md").read_text()
    for f in (1.6, 0.75, 1.0):
        c = cell[0.05, f]
        assert f"{c['difference']:+.1f}\n  [{c['low']:+.1f}, {c['high']:+.1f}]" in text \
            or f"{c['difference']:+.1f} [{c['low']:+.1f}, {c['high']:+.1f}]" in text, f
    rows = json.loads((RECORDS / "residual-paper.json").read_text())["rows"]
    outside = [r for r in rows if abs(r["difference"]) >= 1.5]
    assert [(r["frequency"], r["amplitude"]) for r in outside] == [(4.0, 0.05)]
    c = outside[0]
    assert f"({c['difference']:+.1f} [{c['low']:+.1f}, {c['high']:+.1f}])" in text
