"""Residual policies over a tuned law (hps_gym.controllers.residual, agents.residual)."""

from __future__ import annotations

import copy

import numpy as np
import pytest

from hps_gym.controllers import make_controller
from hps_gym.controllers.residual import (
    ResidualLaw,
    base_actions,
    check_base,
    residual_action,
    resolved_gains,
)

pytest.importorskip("stable_baselines3")
pytest.importorskip("torch")

ENV = {"plant": "paper", "observation": "sensors", "strut_pressure": True}
FIELD = {**ENV, "plant": "field"}



def _cfg(**overrides):
    from agents.config import load_config

    sets = [f"{k}={v}" for k, v in overrides.items()]
    return load_config("v3/fast_paper", sets)


# --- the library ---------------------------------------------------------------------


def test_residual_action_adds_scales_and_clips() -> None:
    a = residual_action(np.array([0.2, 0.9, -0.8]), np.array([0.5, 1.0, -1.0]), 0.4)
    np.testing.assert_allclose(a.reshape(-1), [0.4, 1.0, -1.0], atol=1e-7)
    assert a.shape == (3, 1) and a.dtype == np.float32


def test_zero_residual_is_the_law_exactly(sensor_obs) -> None:
    law = make_controller("mixed_sh_add", ENV)
    res = ResidualLaw(law, lambda o: np.zeros(len(o)), 0.5)
    obs = sensor_obs()
    assert np.array_equal(res.predict(obs)[0], law.predict(obs)[0])
    assert np.array_equal(res.predict(obs[0])[0], law.predict(obs[0])[0])


def test_base_is_any_classical_law_and_names_the_valid_ones() -> None:
    check_base("mixed_sh_add")
    check_base("hybrid")
    with pytest.raises(ValueError, match="'hybird'.*'hybrid'"):
        check_base("hybird")
    with pytest.raises(ValueError, match="best_passive"):
        check_base("best_passive")


def test_a_law_bound_to_the_car_is_rebuilt_for_each_env(sensor_obs) -> None:
    spec = {"law": "hybrid", "scale": 0.5, "gains": resolved_gains("hybrid", FIELD)}
    law = ResidualLaw.from_spec(spec, FIELD)
    obs = sensor_obs()
    for case in ({"axle": "rear", "load": "empty"}, {"axle": "front", "load": "full"}):
        env = {**FIELD, **case}
        bound = law.for_env(env)
        assert bound.spec == law.spec and bound.scale == law.scale
        assert np.array_equal(bound.predict(obs)[0], make_controller("hybrid", env).predict(obs)[0])
    rear = law.for_env({**FIELD, "axle": "rear", "load": "empty"})
    assert not np.array_equal(rear.predict(obs)[0], law.predict(obs)[0])
    on_off = ResidualLaw.from_spec({"law": "mixed_sh_add", "scale": 0.5}, ENV)
    assert on_off.for_env({**ENV, "axle": "rear"}) is on_off


def test_resolved_gains_are_the_plants_tuned_file() -> None:
    from hps_gym.controllers import load_gains

    assert resolved_gains("mixed_sh_add", ENV) == load_gains(None, "paper")["mixed_sh_add"]
    assert resolved_gains("mixed_sh_add", {**ENV, "plant": "field"}) == \
        load_gains(None, "field")["mixed_sh_add"]


# --- the config ------------------------------------------------------------------------


def test_config_resolves_the_law_and_one_plant() -> None:
    from agents.config import ConfigError

    cfg = _cfg()
    assert cfg.residual["law"] == "mixed_sh_add"
    assert cfg.residual["gains"] == resolved_gains("mixed_sh_add", ENV)
    assert {v["plant"] for v in cfg.env_variants} == {"paper"} and len(cfg.env_variants) == 4
    with pytest.raises(ConfigError, match="'hybird'"):
        _cfg(**{"residual.law": "hybird"})
    field = _cfg(benchmark_env="field", **{"residual.law": "hybrid"})
    assert field.residual["gains"] == resolved_gains("hybrid", FIELD)
    with pytest.raises(ConfigError, match="one plant"):
        _cfg(benchmark_env="true")
    from agents.residual import check_residual

    with pytest.raises(ValueError, match="td3"):
        check_residual({"law": "mixed_sh_add"}, "sac", {"paper"}, ENV)
    with pytest.raises(ValueError, match="unknown residual key"):
        check_residual({"law": "mixed_sh_add", "sclae": 1.0}, "td3", {"paper"}, ENV)


# --- training pieces -------------------------------------------------------------------


def _model(cfg, seed: int = 0):
    from agents.build import build_model, make_vec_env, wrap_normalize

    venv = wrap_normalize(make_vec_env(cfg, seed=seed), cfg)
    return build_model(cfg, venv, seed=seed), venv


def test_untrained_agent_drives_the_env_exactly_as_the_law() -> None:
    from agents.build import make_vec_env

    cfg = _cfg(n_envs=4)
    model, venv = _model(cfg)
    raw_cfg = copy.deepcopy(cfg)
    raw_cfg.residual = {}
    raw = make_vec_env(raw_cfg, seed=0)  # the same cars, no residual: the law by hand
    law = make_controller("mixed_sh_add", ENV)
    residual_env = venv.venv  # under VecNormalize
    obs_r, obs = residual_env.reset(), raw.reset()
    for _ in range(50):
        a, _ = model.predict(venv.normalize_obs(obs_r), deterministic=True)
        assert np.array_equal(a, np.zeros_like(a))
        obs_r, *_ = residual_env.step(a)
        law_a = law.predict(obs)[0]
        obs, *_ = raw.step(law_a)
        assert np.array_equal(obs_r, obs)


def test_critic_warmup_holds_the_actor_still() -> None:
    import torch

    cfg = _cfg(n_envs=4, **{"hyperparameters.learning_starts": 64,
                            "hyperparameters.batch_size": 32,
                            "residual.critic_warmup": 10_000})
    model, _ = _model(cfg)
    from stable_baselines3.common.logger import configure

    model.set_logger(configure(None, []))
    actor0 = [p.detach().clone() for p in model.actor.parameters()]
    critic0 = [p.detach().clone() for p in model.critic.parameters()]
    model.learn(200)
    assert all(torch.equal(a, b) for a, b in zip(actor0, model.actor.parameters()))
    assert not all(torch.equal(a, b) for a, b in zip(critic0, model.critic.parameters()))
    model.critic_warmup = 0
    model.train(4, 32)
    assert not all(torch.equal(a, b) for a, b in zip(actor0, model.actor.parameters()))


def test_export_is_self_contained_and_matches_torch(tmp_path, sensor_obs) -> None:
    import torch

    from agents.pretrained import ResidualExportedPolicy, export_policy, load
    from agents.train import shipped_env_kwargs

    cfg = _cfg(n_envs=4)
    model, venv = _model(cfg)
    venv.obs_rms.mean = np.linspace(-0.1, 0.5, 7)  # a normaliser that is not the identity
    venv.obs_rms.var = np.linspace(0.5, 3.0, 7)
    spec = {k: cfg.residual[k] for k in ("law", "scale", "gains")}
    meta = {"name": "r", "residual": spec}
    law = make_controller("mixed_sh_add", ENV)
    obs = sensor_obs(256, seed=1)

    untrained = load(export_policy(model, venv, tmp_path / "u", shipped_env_kwargs(cfg), meta))
    assert isinstance(untrained, ResidualExportedPolicy)
    assert np.array_equal(untrained.predict(obs)[0], law.predict(obs)[0])

    with torch.no_grad():  # move the actor off zero
        for p in model.actor.parameters():
            p.add_(0.3 * torch.randn_like(p))
    agent = load(export_policy(model, venv, tmp_path / "t", shipped_env_kwargs(cfg), meta))
    r, _ = model.predict(venv.normalize_obs(obs), deterministic=True)
    want = residual_action(base_actions(law, obs), r, cfg.residual["scale"])
    got = agent.predict(obs)[0]
    assert np.abs(got - want).max() < 1e-5
    assert np.abs(got - law.predict(obs)[0]).max() > 0.05  # it really corrects
    one = agent.predict(obs[3])[0]
    assert one.shape == (1,) and abs(float(one[0] - want[3, 0])) < 1e-5


def test_a_residual_over_a_law_bound_to_the_car_runs_each_cars_law(tmp_path,
                                                                    sensor_obs) -> None:
    """Training: each variant's env runs the law of its own car; the export, bound to an
    env by the evaluation (``policy_from(...).make(env)``), is that env's law."""
    from agents.pretrained import export_policy, load
    from agents.train import shipped_env_kwargs
    from hps_gym.analysis.candidates import policy_from

    cfg = _cfg(n_envs=4, benchmark_env="field", **{"residual.law": "hybrid"})
    model, venv = _model(cfg)
    parts = venv.venv.venv.venvs  # VecNormalize(VecMonitor(ConcatVecEnv(variants)))
    assert len(parts) == len(cfg.env_variants) == 4
    models = [p.law.base.model for p in parts]
    assert len({m.c_body for m in models}) == 4
    for model_k, variant in zip(models, cfg.env_variants):
        assert model_k == make_controller("hybrid", {**FIELD, **variant}).model
    spec = {k: cfg.residual[k] for k in ("law", "scale", "gains")}
    agent = load(export_policy(model, venv, tmp_path / "u", shipped_env_kwargs(cfg),
                               {"name": "r", "residual": spec}))
    obs = sensor_obs(64, seed=2)
    pol = policy_from(agent, "r")
    assert "Hybrid SH-GH (which reads the exact plant, axle and payload)" in pol.knows
    for variant in cfg.env_variants:
        env = {**FIELD, **variant}
        bound = pol.make(env)
        assert np.array_equal(bound.predict(obs)[0], make_controller("hybrid", env).predict(obs)[0])
    rear = {**FIELD, "axle": "rear", "load": "empty"}
    short = agent.for_env({"axle": "rear", "load": "empty"})  # the agent's plant is kept
    assert np.array_equal(short.predict(obs)[0], make_controller("hybrid", rear).predict(obs)[0])
    assert not np.array_equal(pol.make(rear).predict(obs)[0],
                              pol.make({**FIELD, "axle": "front", "load": "full"}).predict(obs)[0])


def test_validation_rows_each_run_their_own_cars_law(sensor_obs) -> None:
    from agents.residual import ScenarioLaws

    cases = [{**FIELD, "axle": a, "load": ld, "duration": d}
             for a, ld, d in (("rear", "empty", 2.0), ("front", "full", 2.0),
                              ("rear", "empty", 5.0), ("front", "empty", 2.0))]
    spec = {"law": "hybrid", "scale": 0.5, "gains": resolved_gains("hybrid", FIELD)}
    laws = ScenarioLaws(ResidualLaw.from_spec(spec, FIELD), cases)
    assert len(laws.groups) == 3  # two scenarios share a car
    obs = sensor_obs(4, seed=3)
    corr = np.array([0.0, 0.5, -0.4, 1.0])
    got = laws.actions(obs, corr)
    for i, kw in enumerate(cases):
        base = base_actions(make_controller("hybrid", kw), obs[i:i + 1])
        assert got[i, 0] == residual_action(base, corr[i:i + 1], 0.5)[0, 0]
    on_off = ScenarioLaws(ResidualLaw.from_spec({"law": "mixed_sh_add", "scale": 0.5}, ENV),
                          cases)
    assert on_off.groups == []


def test_tiny_training_run_starts_at_the_law_and_exports(tmp_path, sensor_obs) -> None:
    from agents.callbacks import read_curves
    from agents.pretrained import load
    from agents.train import train

    cfg = _cfg(n_envs=4, n_timesteps=256, **{
        "env_kwargs.duration": 1.0, "eval.freq": 0, "eval.scenarios": "validation_small",
        "hyperparameters.learning_starts": 64, "hyperparameters.batch_size": 32,
        "hyperparameters.gradient_steps": 4, "residual.critic_warmup": 16})
    summary = train(cfg, tmp_path / "run")
    rows = read_curves(tmp_path / "run" / "curves.csv")
    assert int(rows[0]["timesteps"]) == 0 and len(rows) == 2
    assert summary["update_to_data"] == pytest.approx((256 - 64) / 256, abs=0.02)
    agent = load(tmp_path / "run")
    assert agent.residual_spec["law"] == "mixed_sh_add"
    assert agent.predict(sensor_obs(5))[0].shape == (5, 1)
