"""Agents: config loading and validation, export round trip, shipped agent."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from agents.config import ConfigError, config_names, config_path, load_config, parse_override

ROOT = Path(__file__).resolve().parents[1]
CONFIGS = [ROOT / "configs" / f"{a}.yml" for a in ("ppo", "sac", "td3")]


# --- configs --------------------------------------------------------------------------


@pytest.mark.parametrize("path", CONFIGS, ids=lambda p: p.stem)
def test_shipped_configs_load(path):
    cfg = load_config(path)
    assert cfg.algo == path.stem
    assert cfg.n_envs % max(1, len(cfg.env_variants)) == 0


@pytest.mark.parametrize("name", ["ppo", "sac", "td3"])
def test_configs_load_by_name_as_by_path(name):
    assert load_config(name) == load_config(ROOT / "configs" / f"{name}.yml")
    assert config_path(name) == (ROOT / "configs" / f"{name}.yml").resolve()
    assert config_path(f"search/{name}") == config_path(name, folder="search")


def test_config_names_list_the_shipped_files():
    assert config_names() == sorted(p.stem for p in (ROOT / "configs").glob("*.yml"))
    assert config_names("search") == sorted(
        p.stem for p in (ROOT / "configs" / "search").glob("*.yml"))


def test_unknown_config_name_lists_the_available_names():
    with pytest.raises(ConfigError, match=r"unknown config name 'ppx'.*'ppo', 'sac', 'td3'"):
        load_config("ppx")
    with pytest.raises(ConfigError, match=r"'nothere\.yml' does not exist.*'ppo'"):
        load_config("nothere.yml")


def _entry(**changes):
    entry = {"algo": "ppo", "n_timesteps": 100, "n_envs": 2}
    entry.update(changes)
    return entry


@pytest.mark.parametrize("entry, key", [
    (_entry(n_timestep=5), "n_timestep"),
    (_entry(hyperparameters={"learning_rat": 1e-3}), "learning_rat"),
    (_entry(hyperparameters={"buffer_size": 10}), "buffer_size"),  # SAC-only key on PPO
    (_entry(policy_kwargs={"net_arc": [8]}), "net_arc"),
    (_entry(env_kwargs={"axel": "front"}), "axel"),
    (_entry(env_kwargs={"reward": {"comfrt": 1.0}}), "comfrt"),
    (_entry(normalize={"norm_ob": True}), "norm_ob"),
    (_entry(eval={"frq": 3}), "frq"),
    (_entry(hyperparameters={"learning_rate": {"schedule": "linear", "inital": 1e-3}}),
     "inital"),
])
def test_unknown_keys_are_errors_naming_the_key(entry, key):
    with pytest.raises(ConfigError, match=key):
        load_config(data=entry)


@pytest.mark.parametrize("entry, key", [
    (_entry(algo="dqn"), "algo"),
    (_entry(n_envs=0), "n_envs"),
    (_entry(policy_kwargs={"activation_fn": "torch.nn.Tanh"}), "activation_fn"),
    (_entry(hyperparameters={"learning_rate": "lambda x: x"}), "learning_rate"),
    (_entry(hyperparameters={"seed": 3}), "seed"),
    (_entry(env_kwargs={"axle": "middle"}), "axle"),
    (_entry(n_envs=6, env_variants=[{"axle": "front"}, {"axle": "rear"},
                                    {"load": "empty"}, {"load": "full"}]), "n_envs"),
])
def test_bad_values_are_errors_naming_the_key(entry, key):
    with pytest.raises(ConfigError, match=key):
        load_config(data=entry)


def test_overrides_are_parsed_as_yaml_and_validated():
    cfg = load_config(CONFIGS[0], ["hyperparameters.learning_rate=3e-4", "n_envs=8",
                                   "env_kwargs.reward.tire_load=0.5", "eval.freq=0"], seed=7)
    assert cfg.hyperparameters["learning_rate"] == pytest.approx(3e-4)
    assert cfg.n_envs == 8 and cfg.seed == 7 and cfg.eval["freq"] == 0
    assert cfg.env_kwargs["reward"]["tire_load"] == 0.5
    assert parse_override("a.b=[1, 2]") == (["a", "b"], [1, 2])
    with pytest.raises(ConfigError, match="n_env"):
        load_config(CONFIGS[0], ["n_env=8"])
    with pytest.raises(ConfigError, match="gamm"):
        load_config(CONFIGS[0], ["hyperparameters.gamm=0.9"])
    with pytest.raises(ConfigError, match="key=value"):
        parse_override("n_envs")


def test_resolved_config_round_trips(tmp_path):
    import yaml

    cfg = load_config(CONFIGS[1], ["hyperparameters.train_freq=[2, step]"])
    path = tmp_path / "c.yml"
    path.write_text(yaml.safe_dump(cfg.to_file_dict()))
    assert load_config(path) == cfg


def test_schedules_and_activations_by_name():
    from agents.build import LinearSchedule, resolve_hyperparameters, resolve_policy_kwargs

    cfg = load_config(CONFIGS[0])
    hp = resolve_hyperparameters(cfg)
    assert isinstance(hp["learning_rate"], LinearSchedule)
    assert hp["learning_rate"](1.0) == pytest.approx(3e-4)
    assert hp["learning_rate"](0.0) == pytest.approx(3e-5)
    import torch.nn as nn

    assert resolve_policy_kwargs(cfg)["activation_fn"] is nn.Tanh
    td3 = resolve_hyperparameters(load_config(CONFIGS[2]))
    assert type(td3["action_noise"]).__name__ == "NormalActionNoise"


# --- save / load / export ---------------------------------------------------------------


@pytest.fixture(scope="module")
def tiny_models(tmp_path_factory):
    """A briefly trained PPO and SAC with VecNormalize, and observations to act on."""
    from agents.build import build_model, make_vec_env, wrap_normalize

    out = {}
    for algo, sets in (("ppo", ["hyperparameters.n_steps=32", "hyperparameters.batch_size=64"]),
                       ("sac", ["hyperparameters.learning_starts=50"]),
                       ("td3", ["hyperparameters.learning_starts=50"])):
        cfg = load_config(ROOT / "configs" / f"{algo}.yml",
                          ["n_envs=4", "benchmark_env=false", "vec_env=dummy", *sets])
        venv = wrap_normalize(make_vec_env(cfg, seed=1), cfg)
        model = build_model(cfg, venv, seed=1)
        model.learn(128)
        out[algo] = (cfg, model, venv)
    rng = np.random.default_rng(0)
    obs = (rng.standard_normal((64, 6)) * [0.05, 0.3, 2.0, 20.0, 0.5, 0.2]).astype(np.float32)
    return out, obs


@pytest.mark.parametrize("algo", ["ppo", "sac", "td3"])
def test_save_load_round_trip_gives_identical_actions(tiny_models, tmp_path, algo):
    import pickle

    from agents.build import algo_class
    from agents.callbacks import save_model_atomic, save_pickle_atomic

    models, obs = tiny_models
    cfg, model, venv = models[algo]
    save_model_atomic(model, tmp_path / "m.zip")
    save_pickle_atomic(venv, tmp_path / "n.pkl")
    loaded = algo_class(cfg).load(tmp_path / "m.zip", device="cpu")
    with open(tmp_path / "n.pkl", "rb") as fh:
        norm = pickle.load(fh)
    a0, _ = model.predict(venv.normalize_obs(obs), deterministic=True)
    a1, _ = loaded.predict(norm.normalize_obs(obs), deterministic=True)
    np.testing.assert_array_equal(a0, a1)


@pytest.mark.parametrize("algo", ["ppo", "sac", "td3"])
def test_export_matches_sb3(tiny_models, tmp_path, algo):
    from agents.pretrained import export_policy, load

    models, obs = tiny_models
    cfg, model, venv = models[algo]
    export_policy(model, venv, tmp_path, {"observation": "sensors"}, {"name": algo})
    policy = load(tmp_path)
    ref, _ = model.predict(venv.normalize_obs(obs), deterministic=True)
    got, state = policy.predict(obs)
    assert state is None and got.shape == ref.shape and got.dtype == np.float32
    np.testing.assert_allclose(got, ref, atol=2e-6)
    one, _ = policy.predict(obs[0])
    assert one.shape == (1,)
    assert policy.env_kwargs == {"observation": "sensors"}


# --- the shipped agent ------------------------------------------------------------------


def test_import_agents_is_light():
    code = ("import sys, agents; p = agents.load_pretrained(); "
            "assert 'torch' not in sys.modules and 'stable_baselines3' not in sys.modules; "
            "print(p.name)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         cwd=ROOT, timeout=60)
    assert out.returncode == 0, out.stderr


def test_shipped_agent_runs_on_any_road():
    import gymnasium as gym

    import agents
    import hps_gym  # noqa: F401

    policy = agents.load_pretrained()
    assert callable(policy.predict) and isinstance(policy.env_kwargs, dict)
    for road in ({"type": "sine", "frequency": 2.0, "amplitude": 0.05},
                 {"type": "iso8608", "class": "D", "speed": 10.0, "seed": 3}):
        env = gym.make("HPSQuarterCar-v0", **{**policy.env_kwargs, "road": road,
                                               "duration": 1.0})
        obs, _ = env.reset(seed=0)
        policy.reset()  # a policy with an observation history starts each episode afresh
        done = False
        while not done:
            action, _ = policy.predict(obs, state=None, episode_start=None, deterministic=True)
            assert env.action_space.contains(action)
            obs, _, term, trunc, _ = env.step(action)
            done = term or trunc


def test_shipped_agent_in_the_evaluation_harness():
    """The shipped agent is found through the registered agent loaders and runs in the
    batched evaluation with the benchmark reward (its own training reward dropped)."""
    from hps_gym.analysis import main_job as evaluate
    from hps_gym.analysis import rollout, suite

    pol = evaluate.agent_policy("td3-long")
    assert pol is not None and "reward" not in pol.env_kwargs
    passive = evaluate.classical_policies("paper", [], extras=False)
    scen = suite.evaluation_suite(quick=True, seeds=1)
    rows = rollout.run([*passive, pol], scen, progress=False)
    agent = [r for r in rows if r["controller"] == pol.key]
    ref = [r for r in rows if r["controller"] == "passive"]
    assert all(np.isfinite(r["aw_rms"]) and np.isfinite(r["return"]) for r in agent)
    # the shipped agent rides more comfortably than the paper's passive strut
    assert np.mean([r["aw_rms"] for r in agent]) < np.mean([r["aw_rms"] for r in ref])


def test_the_default_agent_is_the_v2_sensors_agent_and_v2_agents_name_no_plant():
    from agents import load_pretrained
    from agents.pretrained import available

    assert {"sensors-v2", "preview-v2", "td3-long", "td3"} <= set(available())
    default = load_pretrained()
    assert default.name == "sensors-v2"
    for name in ("sensors-v2", "preview-v2"):
        p = load_pretrained(name)
        assert "plant" not in p.env_kwargs and "reward" not in p.env_kwargs
        assert p.env_kwargs["strut_pressure"] is True
        assert p.meta["config"]["randomize"]["n_plants"] == 32
    assert load_pretrained("preview-v2").env_kwargs["preview"] == [0.0, 0.05, 0.1, 0.15, 0.2]


def test_shipped_agents_and_exports_name_their_plant():
    from agents import load_pretrained
    from agents.config import load_config
    from agents.train import shipped_env_kwargs

    for name in ("td3-long", "td3"):
        assert load_pretrained(name).env_kwargs["plant"] == "paper"
    cfg = load_config("configs/td3.yml", overrides=["env_kwargs.plant=field"])
    assert shipped_env_kwargs(cfg)["plant"] == "field"
