"""DAgger distillation (agents.distill): the recipe's checks, one labelled episode, the fit
and its export, and a two-round run end to end on tiny budgets."""

from __future__ import annotations

import importlib.util
from dataclasses import replace

import numpy as np
import pytest

needs_casadi = pytest.mark.skipif(importlib.util.find_spec("casadi") is None,
                                  reason="needs the optimal extra (CasADi)")

TINY = {"env_kwargs": {"observation": "sensors", "strut_pressure": True, "preview": [0.0, 0.1]},
        "teacher": {"horizon": 5, "compiled": False}, "frame_stack": 2, "plants": ["paper"],
        "rounds": 2, "beta": [1.0, 0.0], "n_default": 1, "n_iso": 0, "duration": 0.3,
        "net_arch": [8], "fit": {"epochs": 2, "validation_fraction": 0.0}, "workers": 1,
        "validation_seeds": 1}


def _recipe(**over):
    from agents.distill.config import recipe_from_mapping

    return recipe_from_mapping({**TINY, **over})


def test_shipped_recipe_loads():
    from agents.distill.config import load_recipe

    cfg = load_recipe("distill/mpc_preview")
    assert cfg.teacher.solver == "sqp" and cfg.teacher.preview
    assert len(cfg.beta) == cfg.rounds and cfg.beta[0] == 1.0


@pytest.mark.parametrize("entry, words", [
    ({"roundz": 3}, ["roundz", "rounds"]),
    ({"teacher": {"horizn": 3}}, ["horizn", "horizon"]),
    ({"fit": {"epoch": 3}}, ["epoch", "epochs"]),
    ({"env_kwargs": {"plant": "field"}}, ["plant", "observation"]),
    ({"beta": [1.0]}, ["beta", "rounds=2"]),
    ({"beta": [1.0, 1.5]}, ["beta"]),
    ({"plants": ["moon"]}, ["moon", "paper"]),
    ({"teacher": {"solver": "osqp"}}, ["osqp", "sqp"]),
    ({"payload_fraction": 2.0}, ["payload_fraction"]),
    ({"n_sine": -2}, ["n_sine=-2"]),
    ({"residual": {"law": "hybrid"}}, ["residual.law", "hybrid", "mixed_sh_add"]),
    ({"residual": {"scale": 0.0}}, ["residual.scale=0.0"]),
    ({"residual": {"lawz": "add"}}, ["lawz", "scale"]),
    ({"residual": {}, "plants": ["paper", "field"]}, ["residual", "one plant"]),
])
def test_recipe_errors_name_the_key(entry, words):
    from agents.config import ConfigError

    with pytest.raises(ConfigError) as err:
        _recipe(**entry)
    for w in words:
        assert w in str(err.value)


def test_round_tasks_follow_the_recipe():
    from agents.distill.run import round_tasks

    cfg = _recipe(plants=["paper", "field"], payload_fraction=1.0, n_iso=1)
    tasks = round_tasks(cfg, 1, "somewhere")
    assert len(tasks) == 2 * 4 * 2  # plants x struts/loads x (default + ISO)
    assert {t.plant for t in tasks} == {"paper", "field"}
    assert all(isinstance(t.load, float) and 0.0 <= t.load <= 1.0 for t in tasks)
    assert all(t.beta == 0.0 and t.student == "somewhere" for t in tasks)
    again = round_tasks(cfg, 1, "somewhere")
    assert again == tasks  # the recipe and its seeds fix the episodes
    assert round_tasks(cfg, 0, None)[0].road != tasks[0].road or \
        round_tasks(cfg, 0, None)[0].mix_seed != tasks[0].mix_seed
    sines = round_tasks(_recipe(plants=["paper"], n_iso=1, n_sine=3), 1, None)
    assert len(sines) == 4 * (2 + 3)
    extra = [t.road for t in sines[4 * 2:]]
    assert {r["type"] for r in extra} == {"sine"}
    assert min(r["frequency"] for r in extra) < 2.0 < max(r["frequency"] for r in extra)


def test_fit_learns_and_exports_the_same_function(tmp_path):
    from agents.distill.config import FitConfig
    from agents.distill.fit import fit_student
    from agents.pretrained import load_exported, write_exported

    rng = np.random.default_rng(0)
    x = rng.normal(3.0, 2.0, (2000, 6)).astype(np.float32)
    y = np.tanh(0.4 * (x[:, 0] - 3.0) - 0.3 * (x[:, 3] - 3.0)).astype(np.float32)
    ep = np.repeat(np.arange(40), 50)
    fit = FitConfig(epochs=60, batch_size=128, learning_rate=3e-3, validation_fraction=0.2)
    student, rec = fit_student(x, y, ep, (32, 32), fit, seed=0)
    assert rec["heldout_mse"] < 0.01 * float(np.var(y))
    assert 0 < rec["train_samples"] < len(y)  # whole episodes held out
    assert rec["updates"] == 60 * int(np.ceil(rec["train_samples"] / 128))
    folder = write_exported(tmp_path / "s", student.layers, student.activations, "tanh",
                            np.array([-1.0]), np.array([1.0]), student.normaliser.as_tuple(),
                            {"observation": "sensors"}, {"name": "s"}, frame_stack=1)
    policy = load_exported(folder)
    got, _ = policy.predict(x[:50])
    np.testing.assert_allclose(got[:, 0], student.act(x[:50]), atol=1e-6)
    again, rec2 = fit_student(x, y, ep, (32, 32), replace(fit, epochs=1), seed=1, start=student)
    assert again.normaliser is student.normaliser  # rounds keep round 0's normaliser
    _, fresh = fit_student(x, y, ep, (32, 32), replace(fit, epochs=1), seed=1)
    assert rec2["train_mse"] < 0.5 * fresh["train_mse"]  # it refines, not restarts


@needs_casadi
def test_teacher_episode_labels_are_the_mpc_actions():
    import gymnasium as gym

    from agents.distill.labels import label_episode
    from agents.distill.run import round_tasks
    from hps_gym.analysis.rollout import env_kwargs
    from hps_gym.optimal import MPC

    cfg = _recipe()
    task = round_tasks(cfg, 0, None)[0]
    out = label_episode(task)
    n = int(round(cfg.duration / 0.01))
    kw = env_kwargs(task.plant, task.axle, task.load, task.duration, extra=task.env_kwargs)
    env = gym.make("HPSQuarterCar-v0", **kw)
    d = env.observation_space.shape[0]
    assert out["obs"].shape == (n, 2 * d) and out["label"].shape == (n,)
    assert out["teacher_played"].all()
    # the same episode driven by the MPC directly gives the same actions
    obs, _ = env.reset(seed=task.seed, options={"road": task.road})
    mpc = MPC(env, **task.teacher)
    acts = []
    for _ in range(n):
        a, _ = mpc.predict(obs)
        acts.append(a[0])
        obs, *_ = env.step(a)
    np.testing.assert_allclose(out["label"], acts, atol=1e-6)
    # the stacked inputs: the newest observation last, zeros before the first
    assert np.all(out["obs"][0, :d] == 0.0)
    np.testing.assert_array_equal(out["obs"][1, :d], out["obs"][0, d:])


@needs_casadi
def test_two_rounds_end_to_end(tmp_path):
    import yaml

    from agents.distill.run import run, ship
    from agents.pretrained import PRETRAINED_DIR, load_exported

    cfg = _recipe()
    summary = run(cfg, tmp_path / "r", ["--config", "tiny"])
    rows = (tmp_path / "r" / "curves.csv").read_text().splitlines()
    assert len(rows) == 3 and "val_objective" in rows[0]
    assert summary["labels"] == 2 * 4 * 30
    second = rows[2].split(",")
    assert float(second[rows[0].split(",").index("teacher_share")]) == 0.0  # beta 0: student
    picked = load_exported(tmp_path / "r" / "best")
    assert picked.frame_stack == 2 and picked.env_kwargs["preview"] == [0.0, 0.1]
    # a rerun into the same folder reuses the labels (no labelling process needed)
    again = run(replace(cfg, workers=1), tmp_path / "r", [])
    assert again["labels"] == summary["labels"]
    # a run stopped after its first round picks among the rounds run, and says so
    first = run(replace(cfg, workers=1), tmp_path / "r", [], rounds=1)
    assert first["best_round"] == 0 and first["labels"] == summary["labels"] // 2
    assert "stopped after 1 of the recipe's 2 rounds" in first["selection_rule"]
    assert len((tmp_path / "r" / "curves.csv").read_text().splitlines()) == 2
    with pytest.raises(ValueError, match=r"rounds=3 must be an integer in \[1, 2\]"):
        run(cfg, tmp_path / "r", [], rounds=3)
    name = "test-distill-tmp"
    try:
        dest = ship(tmp_path / "r", name, summary)
        info = yaml.safe_load((dest / "agent.yml").read_text())
        assert info["training"]["best_round"] == summary["best_round"]
        step = info["training"]["step_us"]
        assert 0 < step["p50"] <= step["p99"] <= step["max"] and step["n"] > 0
        assert load_exported(dest).meta["name"] == name
    finally:
        import shutil

        shutil.rmtree(PRETRAINED_DIR / name, ignore_errors=True)


def test_paired_rows_pair_the_student_with_the_law_per_episode():
    from agents.distill.pairs import _family, paired_rows

    assert [_family(n) for n in ("val sine 1.6 Hz", "val bump 3.5 m/s", "val ISO C 13 m/s")] \
        == ["sine", "bump", "iso"]
    eps = [{"plant": "paper", "family": fam, "law": "hybrid", "law_objective": 10.0 + k,
            "student_objective": 10.0 + k + d}
           for fam, d in (("sine", 1.0), ("sine", 3.0), ("bump", -2.0), ("bump", -2.0))
           for k in range(1)]
    rows = {r["family"]: r for r in paired_rows(eps)}
    assert list(rows) == ["sine", "bump", "all"]
    assert rows["sine"]["difference"] == 2.0 and rows["sine"]["n"] == 2
    assert rows["sine"]["difference_lo"] < 2.0 < rows["sine"]["difference_hi"]
    assert rows["all"]["difference"] == 0.0 and rows["all"]["n"] == 4
    assert rows["bump"]["law_objective"] == 10.0 and rows["bump"]["student_objective"] == 8.0


def test_pairs_takes_exactly_one_of_a_student_and_the_teacher(tmp_path):
    from agents.distill.pairs import main

    with pytest.raises(SystemExit):
        main(["--records", str(tmp_path)])
    with pytest.raises(SystemExit):
        main(["--agent", "x", "--teacher", "--records", str(tmp_path)])


def _fake_labels(folder, cfg, extra=0):
    from agents.distill.run import round_tasks

    for r in range(cfg.rounds):
        n = len(round_tasks(cfg, r, None)) + extra
        length = np.arange(1, n + 1)
        (folder / "labels").mkdir(parents=True, exist_ok=True)
        np.savez(folder / "labels" / f"round_{r}.npz", obs=np.zeros((length.sum(), 3)),
                 label=np.full(length.sum(), float(r)), length=length)


def test_refit_reads_the_plant_of_every_label_from_the_round_tasks(tmp_path):
    from agents.distill.refit import episode_plants
    from agents.distill.run import round_tasks

    cfg = _recipe(plants=["paper", "field"])
    _fake_labels(tmp_path, cfg)
    x, y, e, plant = episode_plants(cfg, tmp_path)
    tasks = [t for r in range(cfg.rounds) for t in round_tasks(cfg, r, None)]
    n = len(tasks) // cfg.rounds
    want = np.concatenate([np.repeat([t.plant for t in tasks[r * n:(r + 1) * n]],
                                     np.arange(1, n + 1)) for r in range(cfg.rounds)])
    np.testing.assert_array_equal(plant, want)
    assert {"paper", "field"} == set(plant)
    assert len(np.unique(e)) == len(tasks) and np.all(np.diff(e) >= 0)
    np.testing.assert_array_equal(np.unique(y), np.arange(cfg.rounds))
    _fake_labels(tmp_path, cfg, extra=1)
    with pytest.raises(ValueError, match="round_0.npz"):
        episode_plants(cfg, tmp_path)


def test_refit_picks_per_scope_with_the_run_pick_a_candidate():
    from agents.distill.refit import pick

    rows = [{"scope": "both", "fit": "dagger-round-1", "val_objective": "44.0"},
            {"scope": "both", "fit": "a", "val_objective": "43.0"},
            {"scope": "paper", "fit": "dagger-round-1", "val_objective": "45.5"},
            {"scope": "paper", "fit": "b", "val_objective": "47.0"}]
    assert pick(rows, "both")["fit"] == "dagger-round-1"
    assert pick(rows, "paper")["fit"] == "b"


def test_pairs_rejects_a_plant_the_recipe_has_not(tmp_path, capsys):
    import json

    import yaml

    from agents.distill.pairs import main

    (tmp_path / "laws.json").write_text(json.dumps({"best_law": {"paper": "mixed_sh_add"}}))
    (tmp_path / "config.yml").write_text(yaml.safe_dump({"plants": ["paper"],
                                                        "validation_seeds": 1}))
    with pytest.raises(SystemExit):
        main(["--agent", "x", "--plants", "feild", "--records", str(tmp_path)])
    assert "'feild'" in capsys.readouterr().err


def test_residual_targets_are_the_teacher_minus_the_law_over_the_scale():
    from agents.distill.run import fit_targets, residual_spec
    from hps_gym.controllers.residual import base_actions, make_controller

    cfg = _recipe(residual={"law": "mixed_sh_add", "scale": 2.0})
    spec = residual_spec(cfg)
    assert spec["law"] == "mixed_sh_add" and spec["scale"] == 2.0
    assert set(spec["gains"]) >= {"crossover_hz", "on_action", "off_action"}
    rng = np.random.default_rng(0)
    n_obs = 6 + 1 + 2  # sensors, strut pressure, two preview points
    obs = rng.normal(size=(50, cfg.frame_stack * n_obs)).astype(np.float32)
    law = base_actions(make_controller("mixed_sh_add", {"plant": "paper", **cfg.env_kwargs},
                                       **spec["gains"]), obs[:, -n_obs:])
    label = np.clip(law + rng.uniform(-0.5, 0.5, 50), -1, 1).astype(np.float32)
    target = fit_targets(obs, label, cfg, spec)
    np.testing.assert_allclose(target, (label - law) / 2.0, atol=1e-6)
    one = fit_targets(obs, label, replace(cfg, residual=replace(cfg.residual, scale=0.1)),
                      {**spec, "scale": 0.1})
    assert one.min() >= -1.0 and one.max() <= 1.0 and np.abs(one).max() == 1.0
    assert fit_targets(obs, label, _recipe(), None) is label


def test_residual_agent_with_a_history_adds_the_law_on_the_current_observation(tmp_path):
    from agents.pretrained import (
        ExportedPolicy,
        ResidualExportedPolicy,
        load_exported,
        write_exported,
    )
    from hps_gym.controllers.residual import base_actions, make_controller

    rng = np.random.default_rng(1)
    n_obs, stack = 7, 3
    layers = [(rng.normal(size=(4, n_obs * stack)).astype(np.float32),
               rng.normal(size=4).astype(np.float32)),
              (rng.normal(size=(1, 4)).astype(np.float32), np.zeros(1, np.float32))]
    gains = {"crossover_hz": 1.4, "on_action": -0.2, "off_action": 0.7}
    env_kwargs = {"observation": "sensors", "strut_pressure": True}
    args = (layers, ["relu", "identity"], "tanh", np.array([-1.0], np.float32),
            np.array([1.0], np.float32), None, env_kwargs)
    write_exported(tmp_path / "net", *args, {}, stack)
    write_exported(tmp_path / "res", *args,
                   {"residual": {"law": "mixed_sh_add", "scale": 0.5, "gains": gains}}, stack)
    net, res = load_exported(tmp_path / "net"), load_exported(tmp_path / "res")
    assert isinstance(res, ResidualExportedPolicy) and type(net) is ExportedPolicy
    law = make_controller("mixed_sh_add", env_kwargs, **gains)
    obs = rng.normal(size=(6, 2, n_obs)).astype(np.float32)
    for t in range(len(obs)):
        start = np.array([t == 3, False])
        want = np.clip(base_actions(law, obs[t]) + 0.5 * net.predict(obs[t], None, start)[0][:, 0],
                       -1, 1)
        np.testing.assert_allclose(res.predict(obs[t], None, start)[0][:, 0], want, atol=1e-6)


@needs_casadi
@pytest.mark.slow
def test_residual_run_exports_residual_agents_that_fit_the_teacher_minus_the_law(tmp_path):
    from agents.distill.run import residual_spec, run
    from agents.pretrained import ResidualExportedPolicy, load_exported

    cfg = _recipe(rounds=1, beta=[1.0], residual={"scale": 2.0})
    run(cfg, tmp_path / "r", [])
    picked = load_exported(tmp_path / "r" / "best")
    assert isinstance(picked, ResidualExportedPolicy)
    assert picked.residual_spec == residual_spec(cfg) and picked.frame_stack == 2
    with np.load(tmp_path / "r" / "labels" / "round_0.npz") as data:
        x, label = data["obs"], data["label"]
    # replay the labelled inputs step by step (30 steps an episode): the law plus the
    # scaled correction, before the valve's clip, is what the fit's error (in action
    # units) measures; the clipped action is no further from the teacher
    n_obs = x.shape[1] // 2
    law = picked.law.base
    unclipped, acts = [], []
    picked.reset()
    for t in range(len(x)):
        obs, start = x[t, -n_obs:], np.array([t % 30 == 0])
        corr = picked.correction(obs, start)[0]
        unclipped.append(float(law.predict(obs[None])[0][0, 0]) + 2.0 * float(corr))
        acts.append(float(np.clip(unclipped[-1], -1.0, 1.0)))
    curves = (tmp_path / "r" / "curves.csv").read_text().splitlines()
    train_mse = float(curves[1].split(",")[curves[0].split(",").index("train_mse")])
    assert float(np.mean((np.array(unclipped) - label) ** 2)) == pytest.approx(train_mse,
                                                                                rel=1e-3)
    assert float(np.mean((np.array(acts) - label) ** 2)) <= train_mse * (1 + 1e-6)


def test_distill_names_a_rounds_value_the_recipe_has_not(tmp_path, capsys):
    from agents.distill.run import main

    with pytest.raises(SystemExit):
        main(["--config", "distill/mpc_preview", "--rounds", "9", "--out", str(tmp_path)])
    assert "--rounds 9" in capsys.readouterr().err and not any(tmp_path.iterdir())
