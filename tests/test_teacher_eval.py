"""agents.distill.teacher_eval: the teacher's rows pair with the law's as the evaluation's do."""

from __future__ import annotations

import numpy as np
import pytest


def _rows(offset):
    """Episode rows of passive, a law and the teacher: two families, three seeds, two cases
    each; the teacher's return is the law's plus ``offset[family]`` x |passive| / 100."""
    rows = []
    rng = np.random.default_rng(0)
    for fam in ("sine", "iso"):
        for case in (f"{fam} a", f"{fam} b"):
            for seed in range(3):
                p = -100.0 - 50.0 * rng.random()
                law = p * (1 - rng.uniform(0.2, 0.5))
                for key, ret in (("passive", p), ("law", law),
                                 ("teacher", law + offset[fam] * abs(p) / 100)):
                    rows.append({"plant": "paper", "controller": key, "case": case,
                                 "seed": seed, "family": fam, "return": ret})
    return rows


def test_comparisons_pair_the_teacher_with_the_law_per_family_and_stratified():
    from agents.distill.teacher_eval import comparisons

    out = {r["family"]: r for r in comparisons(_rows({"sine": 2.0, "iso": -1.0}), "paper",
                                                 "law")}
    assert set(out) == {"sine", "iso", "all"}
    assert out["sine"]["difference"] == pytest.approx(2.0)
    assert out["iso"]["difference"] == pytest.approx(-1.0)
    assert out["all"]["difference"] == pytest.approx(0.5)  # equal weights per family
    assert out["sine"]["n"] == 3 and out["sine"]["verdict"] == "better"
    assert out["iso"]["verdict"] == "worse"
    assert out["sine"]["teacher_objective"] == pytest.approx(out["sine"]["law_objective"] + 2)


def test_a_single_env_episode_returns_what_the_vector_rollout_returns():
    """The teacher runs each episode in its own env; the law and the passive strut run in
    the batched rollout. Both give the same return for the same controller."""
    import gymnasium as gym

    from hps_gym.analysis import main_job, rollout

    scen = [s for s in main_job.scenarios(seeds=1, plant="field")
            if s.family in ("bump", "heldout")][:2]
    assert len(scen) == 2
    law = next(p for p in main_job.classical_policies("field", extras=False)
               if p.key == "hybrid")
    rows = rollout.run([law], scen, "field", replay=False, progress=False)
    for s in scen:
        env = gym.make("HPSQuarterCar-v0", **rollout.env_kwargs("field", s.axle, s.load,
                                                                 s.duration))
        obs, _ = env.reset(seed=s.seed, options={"road": s.road})
        ctrl = law.make(env)
        total, done = 0.0, False
        while not done:
            obs, r, terminated, truncated, _ = env.step(ctrl.predict(obs)[0])
            total, done = total + float(r), terminated or truncated
        want = next(r["return"] for r in rows if r["case"] == s.case and r["seed"] == s.seed
                    and r["controller"] == "hybrid")
        assert total == pytest.approx(want, rel=1e-9)
