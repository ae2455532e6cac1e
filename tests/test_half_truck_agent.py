"""The agent row of the half-truck evaluation (``agent:<name>``).

The shipped half-truck agent runs in an env that observes what it was trained to (its
strut pressures and wheelbase preview; the evaluation's reward, truck and valve), gets
a summary row per plant and family with every column of the others, and is compared with
the best law, paired by road and seed. Short episodes of one family keep it fast.
"""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

import pytest

from hps_gym.analysis.half_truck import policies, scenarios, tables
from hps_gym.analysis.half_truck import rollout as ht_rollout
from hps_gym.analysis.rollout import Policy

ROOT = Path(__file__).resolve().parents[1]
AGENT = ROOT / "agents" / "pretrained" / "half-truck-td3"


def _loaders():
    from agents.pretrained import load

    return [load]


def test_agent_policy_observes_what_it_was_trained_to():
    pol = policies.agent_policy(str(AGENT), _loaders())
    assert pol.key == "agent:half-truck-td3" and pol.kind == "agent"
    assert pol.env_kwargs == {"wheelbase_preview": [0.03, 0.1, 0.2], "strut_pressure": True}
    config = ht_rollout.policy_config(pol, ht_rollout.env_config("paper", "full", 10.0))
    assert config.strut_pressure and config.wheelbase_preview == (0.03, 0.1, 0.2)
    assert config.reward == ht_rollout.env_config("paper", "full", 10.0).reward
    bad = Policy("x", "x", lambda c: None, env_kwargs={"plant": "field"})
    with pytest.raises(ValueError, match="plant"):
        ht_rollout.policy_config(bad, config)


def test_a_quarter_car_agent_is_refused():
    from agents.pretrained import PRETRAINED_DIR

    with pytest.raises(ValueError, match="HPSHalfTruck-v0"):
        policies.load_agent(str(PRETRAINED_DIR / "td3"), _loaders())


def test_agent_row_has_the_columns_of_the_others_and_is_paired_with_the_best_law():
    run = json.loads((ROOT / "docs/evaluation/half_truck/run.json").read_text())
    record = run["tuning"]["paper"]
    pols = [p for p in policies.policies(record, [str(AGENT)], _loaders())
            if p.key in ("passive", record["best_law"]) or p.kind == "agent"]
    assert [p.kind for p in pols][-1] == "agent"
    scen = [dataclasses.replace(s, duration=4.0, warmup=1.0) for s in
            scenarios.evaluation(1) if s.family == "bump" and s.load == "full"]
    rows = ht_rollout.run(pols, scen, "paper", progress=False)
    table = {(r["controller"], r["family"]): r for r in tables.summary_rows(rows)}
    agent = table[("agent:half-truck-td3", "bump")]
    law = table[(record["best_law"], "bump")]
    cols = set(tables.SUMMARY_COLUMNS) - {"withheld"}  # withheld: set by the sign rule
    assert cols <= set(agent) and cols <= set(law)
    assert agent["n_episodes"] == len(scen) and math.isfinite(agent["objective"])
    comps = tables.comparison_rows(rows, {"paper": pols}, {})
    mine = [c for c in comps if c["controller"] == "agent:half-truck-td3"]
    assert {c["family"] for c in mine} == {"bump", "all"}
    assert all(c["versus"] == record["best_law"] and c["metric"] == "objective" for c in mine)
    bump = next(c for c in mine if c["family"] == "bump")
    assert bump["difference"] == pytest.approx(agent["objective"] - law["objective"], abs=1e-6)


def test_job_refuses_a_quarter_car_agent_before_tuning():
    from agents.pretrained import PRETRAINED_DIR
    from hps_gym.analysis.half_truck import job

    with pytest.raises(ValueError, match="not trained on HPSHalfTruck-v0"):
        job.main(["--agent", str(PRETRAINED_DIR / "td3"), "--plants", "paper", "--quiet"])


def test_agent_is_paired_with_the_wheelbase_preview_law_too():
    run = json.loads((ROOT / "docs/evaluation/half_truck/run.json").read_text())
    record = run["tuning"]["paper"]
    key, base = run["preview"]["paper"]
    pols = [p for p in policies.policies(record, [str(AGENT)], _loaders())
            if p.key in ("passive", base, key) or p.kind == "agent"]
    scen = [dataclasses.replace(s, duration=4.0, warmup=1.0) for s in
            scenarios.evaluation(1) if s.family == "bump" and s.load == "full"]
    rows = ht_rollout.run(pols, scen, "paper", progress=False)
    table = {(r["controller"], r["family"]): r for r in tables.summary_rows(rows)}
    comps = tables.comparison_rows(rows, {"paper": pols}, {"paper": (key, base)})
    mine = {(c["family"], c["metric"]): c for c in comps
            if c["controller"] == "agent:half-truck-td3" and c["versus"] == key}
    assert set(mine) == {(f, m) for f in ("bump", "all") for m, *_ in tables.AGENT_METRICS}
    want = table[("agent:half-truck-td3", "bump")]["objective"] - table[(key, "bump")]["objective"]
    assert mine[("bump", "objective")]["difference"] == pytest.approx(want, abs=1e-6)
    assert mine[("bump", "objective")]["n"] == len({s.seed for s in scen})  # road seeds
