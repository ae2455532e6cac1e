"""The fast MPC's latency record on the suite's episodes (hps_gym.optimal.study.suite_latency)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from hps_gym.optimal.study import suite_latency as sl

ROOT = Path(__file__).resolve().parents[1]
RECORD = ROOT / "docs" / "optimal" / "fast_mpc_latency.json"


def test_two_episodes_per_family_with_distinct_struts():
    eps = sl.episodes(2)
    assert [e.family for e in eps] == [f for f in sl.FAMILIES for _ in range(2)]
    for fam in sl.FAMILIES:
        cases = [(e.axle, e.load) for e in eps if e.family == fam]
        assert len(set(cases)) == 2
    with pytest.raises(ValueError, match="per_family=0"):
        sl.episodes(0)
    with pytest.raises(ValueError, match="duration=-1"):
        sl.measure(duration=-1)


def test_render_pools_every_step_and_scores_against_passive():
    record = {"controller": "MPC", "duration_s": 1.0, "per_family": 1, "load_1min_start": 0.5,
              "load_1min_end": 0.6, "episodes": [
                  {"plant": "paper", "family": "sine", "road": "r", "axle": "front",
                   "load": "full", "passive_return": -200.0, "mpc_return": -150.0,
                   "failed_steps": 0, "dt_ms": 10.0, "step_ms": [1.0, 2.0, 3.0, 30.0]},
                  {"plant": "field", "family": "iso", "road": "q", "axle": "rear",
                   "load": "empty", "passive_return": -100.0, "mpc_return": -120.0,
                   "failed_steps": 1, "dt_ms": 10.0, "step_ms": [4.0, 5.0]}]}
    md = sl.render(record)
    assert "| paper | sine | r | front full | -200.0 | -150.0 | +25.0 | 0 |" in md
    assert "| field | iso | q | rear empty | -100.0 | -120.0 | -20.0 | 1 |" in md
    assert "All 6 steps of the 2 episodes: p50 3.50 ms" in md
    assert "max 30.00 ms; 1 steps over the control interval." in md


def test_committed_table_is_the_render_of_the_committed_record():
    record = json.loads(RECORD.read_text())
    assert RECORD.with_suffix(".md").read_text() == sl.render(record)
    assert len(record["episodes"]) == 2 * len(sl.FAMILIES) * 2  # two plants
    assert all(len(e["step_ms"]) == round(record["duration_s"] / 0.01) - 1
               for e in record["episodes"])
