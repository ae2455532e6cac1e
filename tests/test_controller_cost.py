"""hps_gym.optimal.study.cost: each controller kind timed step by step beside the env."""

from __future__ import annotations

import numpy as np

from hps_gym.optimal.study import cost


def test_a_law_is_timed_on_the_episode_beside_the_env_step():
    (c,) = cost.measure(["law"])
    assert c.kind == "law" and 0 < c.p50 <= c.p99 <= c.max and c.env_p50 > 0
    assert np.isfinite(c.episode_return) and c.model  # what the law reads, from the report
    lines = cost.table([c])
    assert lines[0].startswith("| controller | sensors | preview | model |")
    row = lines[2].split(" | ")
    assert row[0] == f"| {c.label}" and float(row[-1].rstrip(" |")) == round(c.p50 / c.env_p50, 1)
