"""SBX (JAX) TD3 in the trainer: the residual rules, the export, the config checks."""

from __future__ import annotations

import copy

import numpy as np
import pytest

from hps_gym.controllers import make_controller
from hps_gym.controllers.residual import base_actions, residual_action

pytest.importorskip("stable_baselines3")
pytest.importorskip("sbx")

import jax  # noqa: E402

ENV = {"plant": "paper", "observation": "sensors", "strut_pressure": True}



def _cfg(**overrides):
    from agents.config import load_config

    return load_config("v3/sbx_paper", [f"{k}={v}" for k, v in overrides.items()])


def _model(cfg, seed: int = 0):
    from agents.build import build_model, make_vec_env, wrap_normalize

    venv = wrap_normalize(make_vec_env(cfg, seed=seed), cfg)
    model = build_model(cfg, venv, seed=seed)
    from stable_baselines3.common.logger import configure

    model.set_logger(configure(None, []))
    return model, venv


def _leaves(tree) -> list[np.ndarray]:
    return [np.asarray(x) for x in jax.tree_util.tree_leaves(tree)]


def _same(a, b) -> bool:
    return all(np.array_equal(x, y) for x, y in zip(_leaves(a), _leaves(b)))


def test_config_builds_the_sbx_class_of_its_actor_weight() -> None:
    from agents.build import algo_class
    from agents.residual_sbx import ResidualSbxTD3, residual_sbx_td3

    cfg = _cfg()
    assert cfg.jax and cfg.residual["actor_l2"] == 0.2
    cls = algo_class(cfg)
    assert issubclass(cls, ResidualSbxTD3) and cls.ACTOR_L2 == 0.2
    assert residual_sbx_td3(0.2) is cls and residual_sbx_td3(0.0) is ResidualSbxTD3
    plain = copy.deepcopy(cfg)
    plain.residual = {}
    import sbx

    assert algo_class(plain) is sbx.TD3


def test_a_wrong_actor_weight_and_unknown_keys_are_named() -> None:
    from agents.config import ConfigError
    from agents.residual_sbx import residual_sbx_td3

    with pytest.raises(ValueError, match="actor_l2=0.5"):
        residual_sbx_td3(0.2)("MlpPolicy", "Pendulum-v1", actor_l2=0.5)
    with pytest.raises(ValueError, match="actor_l2=0.1"):
        residual_sbx_td3(0.0)("MlpPolicy", "Pendulum-v1", actor_l2=0.1)
    with pytest.raises(ConfigError, match="ent_coef"):
        _cfg(**{"hyperparameters.ent_coef": 0.1})


def test_missing_package_is_a_config_error_naming_the_extra(monkeypatch) -> None:
    import importlib

    from agents.config import ConfigError
    from agents.config.sb3_kwargs import algorithm_class

    real = importlib.import_module

    def no_sbx(name, *args):
        if name == "sbx":
            raise ImportError("no sbx")
        return real(name, *args)

    monkeypatch.setattr(importlib, "import_module", no_sbx)
    with pytest.raises(ConfigError, match=r"sbx_td3.*\[sbx\]"):
        algorithm_class("sbx_td3")


def test_untrained_agent_drives_the_env_exactly_as_the_law() -> None:
    from agents.build import make_vec_env

    cfg = _cfg(n_envs=4)
    model, venv = _model(cfg)
    raw_cfg = copy.deepcopy(cfg)
    raw_cfg.residual = {}
    raw = make_vec_env(raw_cfg, seed=0)
    law = make_controller("mixed_sh_add", ENV)
    residual_env = venv.venv
    obs_r, obs = residual_env.reset(), raw.reset()
    for _ in range(30):
        a, _ = model.predict(venv.normalize_obs(obs_r), deterministic=True)
        assert np.array_equal(a, np.zeros_like(a))
        obs_r, *_ = residual_env.step(a)
        obs, *_ = raw.step(law.predict(obs)[0])
        assert np.array_equal(obs_r, obs)


def test_critic_warmup_holds_the_actor_still_then_releases_it() -> None:
    cfg = _cfg(n_envs=4, **{"hyperparameters.learning_starts": 64,
                            "hyperparameters.batch_size": 32,
                            "residual.critic_warmup": 10_000})
    model, _ = _model(cfg)
    actor0 = model.policy.actor_state
    critic0 = model.policy.qf_state.params
    model.learn(200)
    assert model._n_updates > 0
    assert _same(actor0.params, model.policy.actor_state.params)
    assert _same(actor0.target_params, model.policy.actor_state.target_params)
    assert not _same(critic0, model.policy.qf_state.params)
    model.critic_warmup = 0
    model.train(4, 32)
    assert not _same(actor0.params, model.policy.actor_state.params)


def _perturbed(model, scale: float = 0.3) -> None:
    state = model.policy.actor_state
    leaves, tree = jax.tree_util.tree_flatten(state.params)
    rng = np.random.default_rng(3)
    moved = [x + scale * rng.standard_normal(x.shape).astype(np.float32) for x in leaves]
    model.policy.actor_state = state.replace(params=jax.tree_util.tree_unflatten(tree, moved))


def test_a_saved_model_loads_with_its_trained_actor(tmp_path, sensor_obs) -> None:
    from agents.build import algo_class

    cfg = _cfg(n_envs=4)
    model, venv = _model(cfg)
    _perturbed(model)
    model.save(tmp_path / "m.zip")
    back = algo_class(cfg).load(tmp_path / "m.zip", env=venv, device="cpu")
    assert _same(model.policy.actor_state.params, back.policy.actor_state.params)
    obs = venv.normalize_obs(sensor_obs(32, seed=5))
    a, _ = model.predict(obs, deterministic=True)
    b, _ = back.predict(obs, deterministic=True)
    assert np.array_equal(a, b) and np.ptp(a) > 0.05


def test_export_is_self_contained_and_matches_sbx(tmp_path, sensor_obs) -> None:
    from agents.pretrained import ResidualExportedPolicy, export_policy, load
    from agents.train import shipped_env_kwargs

    cfg = _cfg(n_envs=4)
    model, venv = _model(cfg)
    venv.obs_rms.mean = np.linspace(-0.1, 0.5, 7)
    venv.obs_rms.var = np.linspace(0.5, 3.0, 7)
    spec = {k: cfg.residual[k] for k in ("law", "scale", "gains")}
    meta = {"name": "r", "residual": spec}
    law = make_controller("mixed_sh_add", ENV)
    obs = sensor_obs(256, seed=1)
    untrained = load(export_policy(model, venv, tmp_path / "u", shipped_env_kwargs(cfg), meta))
    assert isinstance(untrained, ResidualExportedPolicy)
    assert np.array_equal(untrained.predict(obs)[0], law.predict(obs)[0])

    _perturbed(model)
    agent = load(export_policy(model, venv, tmp_path / "t", shipped_env_kwargs(cfg), meta))
    r, _ = model.predict(venv.normalize_obs(obs), deterministic=True)
    want = residual_action(base_actions(law, obs), r, cfg.residual["scale"])
    got = agent.predict(obs)[0]
    assert np.abs(got - want).max() < 1e-5
    assert np.abs(got - law.predict(obs)[0]).max() > 0.05


def test_plain_sbx_td3_exports_its_actor(tmp_path, sensor_obs) -> None:
    from agents.pretrained import export_policy, load
    from agents.train import shipped_env_kwargs

    cfg = _cfg(n_envs=4)
    cfg.residual = {}
    model, venv = _model(cfg)
    _perturbed(model, 0.1)
    agent = load(export_policy(model, venv, tmp_path / "p", shipped_env_kwargs(cfg),
                               {"name": "p"}))
    obs = sensor_obs(128, seed=2)
    a, _ = model.predict(venv.normalize_obs(obs), deterministic=True)
    assert np.abs(agent.predict(obs)[0] - a).max() < 1e-5
    assert np.ptp(a) > 0.05


def test_tiny_training_run_starts_at_the_law_exports_and_resumes(tmp_path, sensor_obs) -> None:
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
    cfg.n_timesteps = 384
    again = train(cfg, tmp_path / "run", resume=True)
    assert again["num_timesteps"] == 384


def test_update_rate_counts_the_updates_of_the_timed_steps() -> None:
    from agents.update_rate import build, time_learn

    model = build("v3/sbx_paper", sets=["n_envs=4", "hyperparameters.learning_starts=64",
                                        "hyperparameters.batch_size=32"])
    first = time_learn(model, 64)
    assert first["env_steps"] == 64 and first["updates"] == 0  # all before learning_starts
    timed = time_learn(model, 32)
    # 8 gradient steps per step of the 4 cars: 2 updates per env step
    assert timed["env_steps"] == 32 and timed["updates"] == 64
    assert model._n_updates == 64 and timed["wall_s"] > 0

