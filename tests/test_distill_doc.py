"""docs/distillation.md is generated from committed files (agents.distill.report)."""

from __future__ import annotations

from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]


def test_page_is_the_report_of_the_committed_records():
    from agents.distill.report import render

    assert (ROOT / "docs" / "distillation.md").read_text() == render()


def test_shipped_agent_is_the_recorded_pick():
    from agents import load_pretrained
    from agents.distill.report import NAME, RECORDS

    summary = yaml.safe_load((RECORDS / "summary.yml").read_text())
    policy = load_pretrained(NAME)
    assert policy.meta["training"]["best_round"] == summary["best_round"]
    assert policy.meta["round"] == summary["best_round"]
    assert policy.meta["training"]["labels"] == summary["labels"]
    config = yaml.safe_load((RECORDS / "config.yml").read_text())
    assert policy.frame_stack == config["frame_stack"]
    assert policy.env_kwargs == config["env_kwargs"]


def test_shipped_agent_describes_what_it_was_trained_on():
    """The evaluation's `knows` column and its held-out caveat read this description."""
    from agents import load_pretrained
    from agents.describe import describe
    from agents.distill.config import load_recipe
    from agents.distill.report import NAME
    from agents.distill.run import trained_on

    policy = load_pretrained(NAME)
    d = describe(policy.env_kwargs, policy.meta, policy.frame_stack)
    assert d.plants == ("paper", "field") and d.trained_payloads
    assert "history of 4 steps" in d.observes and "paper and field" in d.trained_on
    assert policy.meta["trained_on"] == trained_on(load_recipe("distill/mpc_preview"))
