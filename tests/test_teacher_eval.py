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


def test_sine_scenarios_change_the_amplitude_only():
    from dataclasses import asdict

    from agents.distill.teacher_eval import sine_scenarios
    from hps_gym.analysis import main_job

    want = [s for s in main_job.scenarios(seeds=2, plant="paper") if s.family == "sine"]
    got = sine_scenarios("paper", 0.035, seeds=2)
    assert len(got) == len(want) > 0
    for g, w in zip(got, want):
        assert g.road == {**w.road, "amplitude": 0.035} and w.road["amplitude"] == 0.05
        assert g.road_name == f"{w.road_name} 0.035 m" and g.case != w.case
        same = ("family", "axle", "load", "seed", "duration", "warmup")
        assert {k: asdict(g)[k] for k in same} == {k: asdict(w)[k] for k in same}
    with pytest.raises(ValueError, match="amplitude=0.0"):
        sine_scenarios("paper", 0.0)


@pytest.mark.parametrize("text, words", [("0.05,x", ["0.05,x", "numbers"]),
                                         ("0.05,-1", ["[-1.0]", "positive"])])
def test_bad_sine_amplitudes_are_named(tmp_path, capsys, text, words):
    from agents.distill.teacher_eval import main

    with pytest.raises(SystemExit):
        main(["--records", str(tmp_path), "--sine-amplitudes", text])
    err = capsys.readouterr().err
    assert all(w in err for w in words)
