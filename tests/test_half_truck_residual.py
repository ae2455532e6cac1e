"""A residual agent on HPSHalfTruck-v0: a correction per valve to a quarter-car law on each
strut.

The untrained agent is the per-strut law action for action, on every truck it is bound
to; training builds each variant's law for its own truck; validation rows run their own
truck's law; the export is self-contained and bound by the half-truck evaluation, which
scores a plant's specialist on its plant only.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from hps_gym.controllers.residual import base_actions, residual_action
from hps_gym.half_truck.controllers import PerStrut, car_key, residual_over

ROOT = Path(__file__).resolve().parents[1]
PAPER = {"plant": "paper", "wheelbase_preview": [0.03, 0.1, 0.2], "strut_pressure": True}
SPEC = {"law": "skyhook_continuous", "scale": 0.5, "gains": {"zeta": 0.9317}}


def _obs(n: int, seed: int = 0) -> np.ndarray:
    """Observations of half-truck episodes on a 1.5 Hz sine (both payloads) driven by the
    law with a random correction, so that the law's command is not saturated."""
    import gymnasium as gym

    import hps_gym  # noqa: F401

    rng = np.random.default_rng(seed)
    road = {"type": "sine", "frequency": 1.5, "amplitude": 0.04, "speed": 10.0}
    rows = []
    for load in ("full", "empty"):
        env = gym.make("HPSHalfTruck-v0", load=load, duration=4.0, road=road, **PAPER)
        law = residual_over(SPEC, {**PAPER, "load": load})
        obs, _ = env.reset(seed=seed)
        for _ in range(n // 2):
            rows.append(obs)
            a = law.predict(obs)[0] + rng.uniform(-0.3, 0.3, 2).astype(np.float32)
            obs, *_ = env.step(np.clip(a, -1, 1))
    return np.asarray(rows)


def test_untrained_residual_is_the_per_strut_law_and_corrects_each_valve() -> None:
    obs = _obs(64)
    for load in ("full", "empty"):
        env = {**PAPER, "load": load}
        law = residual_over(SPEC, env)
        want = PerStrut("skyhook_continuous", env, zeta=0.9317).predict(obs)[0]
        assert np.array_equal(law.predict(obs)[0], want) and want.shape == (64, 2)
        assert np.mean(np.abs(want) < 0.999) > 0.2  # the law is not saturated here
        assert law.bound and law.base.label == "Skyhook per strut"
    corr = np.tile([[0.4, -1.0]], (64, 1))
    moved = residual_over(SPEC, PAPER, residual=lambda o: corr[:len(o)])
    base = base_actions(moved.base, obs)
    assert base.shape == (64, 2)
    assert np.array_equal(moved.predict(obs)[0], residual_action(base, corr, 0.5))
    assert np.array_equal(moved.predict(obs[5])[0], moved.predict(obs)[0][5])


def test_for_env_builds_the_law_of_each_truck() -> None:
    obs = _obs(64, seed=1)
    full = residual_over(SPEC, {**PAPER, "load": "full"})
    empty = full.for_env({**PAPER, "load": "empty"})
    assert np.array_equal(empty.predict(obs)[0],
                          residual_over(SPEC, {**PAPER, "load": "empty"}).predict(obs)[0])
    assert not np.array_equal(empty.predict(obs)[0], full.predict(obs)[0])
    assert car_key({**PAPER, "load": "full", "road": {"type": "flat"}}) == \
        car_key({**PAPER, "load": "full"}) != car_key({**PAPER, "load": "empty"})


def test_the_law_names_what_it_reads_of_the_car() -> None:
    from hps_gym.controllers.residual import ResidualLaw

    half = residual_over({"law": "mixed_sh_add", "scale": 0.5}, PAPER)
    quarter_on_off = ResidualLaw.from_spec({"law": "mixed_sh_add", "scale": 0.5},
                                           {"plant": "paper"})
    quarter_sky = ResidualLaw.from_spec(SPEC, {"plant": "paper"})
    assert half.bound and not quarter_on_off.bound and quarter_sky.bound
    assert half.phrase.endswith("per strut (which reads the plant and payload)")
    assert quarter_on_off.phrase == f"a residual over {quarter_on_off.base.label}"
    assert quarter_sky.phrase.endswith("(which reads the exact plant, axle and payload)")
    assert half.car({**PAPER, "load": "empty"}) == car_key({**PAPER, "load": "empty"})
    assert quarter_sky.car({"plant": "paper", "load": "full"}) != \
        quarter_sky.car({"plant": "paper", "load": "empty"})


def test_validation_rows_each_run_their_own_trucks_law() -> None:
    from agents.residual import ScenarioLaws

    cases = [{**PAPER, "load": ld, "duration": d}
             for ld, d in (("full", 2.0), ("empty", 2.0), ("full", 5.0))]
    laws = ScenarioLaws(residual_over(SPEC, PAPER), cases)
    assert len(laws.groups) == 2
    obs = _obs(6, seed=2)[:3]
    corr = np.array([[0.0, 0.3], [0.5, -0.2], [-1.0, 1.0]])
    got = laws.actions(obs, corr)
    for i, kw in enumerate(cases):
        want = residual_action(base_actions(residual_over(SPEC, kw).base, obs[i:i + 1]),
                               corr[i:i + 1], 0.5)
        assert np.array_equal(got[i:i + 1], want)


@pytest.mark.parametrize("name", ["residual_paper", "residual_paper_l2", "residual_paper_on_off",
                                  "residual_field"])
def test_config_is_a_tuned_half_truck_law_and_what_its_runs_used(name) -> None:
    import yaml

    from agents.config import load_config

    cfg = load_config(f"half_truck/{name}")
    plant = "field" if name.endswith("field") else "paper"
    record = json.loads((ROOT / "docs/evaluation/half_truck/run.json").read_text())
    tuned = record["tuning"][plant]
    assert cfg.residual["law"] in tuned["laws"]
    assert {v["plant"] for v in cfg.env_variants} == {plant}
    assert cfg.eval["scenarios"] == f"suite_{plant}"
    runs = sorted((ROOT / "docs/agents/half_truck/records").glob(
        name.replace("_", "-") + "-s[0-9]"))
    assert len(runs) == 3
    for run in runs:
        used = yaml.safe_load((run / "config.yml").read_text())["HPSHalfTruck-v0"]["residual"]
        assert used == cfg.residual, run.name
    if name in ("residual_field", "residual_paper_on_off"):  # the committed best law
        assert cfg.residual["law"] == tuned["best_law"]
        assert cfg.residual["gains"] == tuned["laws"][tuned["best_law"]]["gains"]


def test_a_half_truck_residual_config_is_checked() -> None:
    from agents.config import ConfigError, load_config

    with pytest.raises(ConfigError, match="one plant"):
        load_config("half_truck/residual_paper", ["benchmark_env=true"])
    with pytest.raises(ConfigError, match="randomize"):
        load_config("half_truck/residual_paper", ["randomize={payload: true}"])


def test_export_is_bound_per_truck_and_scored_on_its_plant_only(tmp_path) -> None:
    """An untrained export through the half-truck evaluation: each truck's law exactly;
    no row on the other plant."""
    from agents.build import build_model, make_vec_env, wrap_normalize
    from agents.config import load_config
    from agents.pretrained import ResidualExportedPolicy, export_policy, load
    from agents.train import shipped_env_kwargs
    from hps_gym.analysis.half_truck import policies
    from hps_gym.analysis.half_truck import rollout as ht_rollout

    cfg = load_config("half_truck/residual_paper",
                      ["algo=td3", "n_envs=2", "hyperparameters.n_steps=1"])
    venv = wrap_normalize(make_vec_env(cfg, seed=0), cfg)
    model = build_model(cfg, venv, seed=0)
    parts = venv.venv.venv.venvs  # VecNormalize(VecMonitor(ConcatVecEnv(variants)))
    obs = _obs(32, seed=3)
    for part, variant in zip(parts, cfg.env_variants):
        want = residual_over(SPEC, {**PAPER, **variant}).predict(obs)[0]
        assert np.array_equal(part.law.predict(obs)[0], want)
    meta = {"name": "r", "env_id": "HPSHalfTruck-v0",
            "residual": {k: cfg.residual[k] for k in ("law", "scale", "gains")}}
    folder = export_policy(model, venv, tmp_path / "r", shipped_env_kwargs(cfg), meta)
    agent = load(folder)
    assert isinstance(agent, ResidualExportedPolicy) and agent.plants == ("paper",)
    record = json.loads((ROOT / "docs/evaluation/half_truck/run.json").read_text())["tuning"]
    pol, base = policies.policies(record["paper"], [str(folder)], [load])[-2:]
    assert pol.key == "agent:r" and pol.plants == ("paper",)
    assert "a residual over Skyhook per strut" in pol.knows
    assert (base.key, base.plants, base.gains) == ("base:r", ("paper",), SPEC["gains"])
    assert base.env_kwargs == pol.env_kwargs
    assert not [p for p in policies.policies(record["field"], [str(folder)], [load])
                if p.key in ("agent:r", "base:r")]
    for load_ in ("full", "empty"):
        config = ht_rollout.policy_config(pol, ht_rollout.env_config("paper", load_, 2.0))
        want = residual_over(SPEC, {**PAPER, "load": load_}).predict(obs)[0]
        assert np.array_equal(pol.make(config).predict(obs)[0], want)
        assert np.array_equal(base.make(config).predict(obs)[0], want)
