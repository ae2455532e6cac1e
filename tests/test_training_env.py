"""The benchmark's training env: declared once, disjoint from every held-out road, used by
the configs, and an env keyword (variants) that draws a car per episode."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
import yaml

import hps_gym  # noqa: F401 - registers the env
from hps_gym.analysis import benchmark_env_kwargs, suite
from hps_gym.analysis.training_env import TRAINING_VARIANTS, training_roads
from hps_gym.envs.config import ConfigError, EnvConfig
from hps_gym.envs.road_dist import RoadSampler


def test_no_training_road_has_the_shape_of_a_held_out_road():
    sampler = RoadSampler(training_roads(), 10.0)
    rng = np.random.default_rng(0)
    taken = suite.held_out_shapes()
    kinds = set()
    for _ in range(4000):
        road = sampler.sample(rng).to_dict()
        kinds.add(road["type"])
        assert suite.road_shape(road) not in taken, road
    assert kinds == {"sine", "half_sine", "iso8608"}


def test_the_variants_are_the_training_split_s_plants_struts_and_payloads():
    kw = benchmark_env_kwargs()
    assert "reward" not in kw  # the default reward: the declared objective
    cases = {(v["plant"], v["axle"], v["load"]) for v in kw["variants"]}
    assert cases == {(p, a, lo) for p in ("paper", "field") for a, lo in suite.AXLE_LOADS}
    assert suite.MID_PAYLOAD not in {v["load"] for v in TRAINING_VARIANTS}  # held out


def test_the_env_draws_a_variant_per_episode_from_its_generator():
    env = gym.make("HPSQuarterCar-v0", **benchmark_env_kwargs(), duration=0.1)
    seen = set()
    for seed in range(40):
        _, info = env.reset(seed=seed)
        v = info["variant"]
        seen.add((v["plant"], v["axle"], v["load"]))
        base = env.unwrapped
        assert (base.config.plant, base.config.axle, base.config.load) == \
            (v["plant"], v["axle"], v["load"])
        assert base.car.name.startswith(f"{v['axle']}-{v['load']}")
    assert len(seen) == len(TRAINING_VARIANTS)
    assert env.reset(seed=3)[1]["variant"] == env.reset(seed=3)[1]["variant"]
    assert env.unwrapped.base_config.variants  # the config as made keeps them


def test_a_variant_env_plays_the_variant_s_car_to_the_bit():
    variant = {"plant": "field", "axle": "rear", "load": "empty"}
    road = {"type": "sine", "frequency": 2.0, "amplitude": 0.03}
    both = gym.make("HPSQuarterCar-v0", variants=[variant], road=road, duration=0.3)
    plain = gym.make("HPSQuarterCar-v0", **variant, road=road, duration=0.3)
    o1, _ = both.reset(seed=1)
    o2, _ = plain.reset(seed=1)
    assert np.array_equal(o1, o2)
    for a in np.linspace(-1, 1, 30, dtype=np.float32):
        r1 = both.step(np.array([a], np.float32))
        r2 = plain.step(np.array([a], np.float32))
        assert np.array_equal(r1[0], r2[0]) and r1[1] == r2[1]


def test_bad_variants_name_the_key():
    with pytest.raises(ConfigError, match=r"variants\[0\]: unknown key\(s\) \['plnt'\]"):
        EnvConfig(variants=[{"plnt": "field"}])
    with pytest.raises(ConfigError, match=r"variants\[1\]: plant='moon'"):
        EnvConfig(variants=[{"plant": "field"}, {"plant": "moon"}])
    with pytest.raises(ConfigError, match="non-empty mapping"):
        EnvConfig(variants=[{}])
    from hps_gym.envs.vector import HPSQuarterCarVectorEnv

    with pytest.raises(ConfigError, match="variants: the native vector env"):
        HPSQuarterCarVectorEnv(num_envs=2, variants=[{"plant": "field"}])


def test_our_configs_and_the_zoo_files_train_on_it():
    from agents.config import load_config

    for algo in ("ppo", "sac", "td3"):
        cfg = load_config(algo)
        assert cfg.env_kwargs["road"] == training_roads() and "reward" not in cfg.env_kwargs
        assert cfg.env_variants == [dict(v) for v in TRAINING_VARIANTS]
        assert cfg.eval["scenarios"] == "suite"
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    for algo in ("ppo", "sac", "td3"):
        zoo = yaml.safe_load((root / "configs" / "zoo" / f"{algo}.yml").read_text())
        assert zoo["HPSQuarterCar-v0"]["env_kwargs"] == {"observation": "sensors",
                                                         **benchmark_env_kwargs()}


def test_benchmark_env_refuses_what_it_would_override():
    from agents.config import ConfigError as TrainConfigError
    from agents.config import load_config

    with pytest.raises(TrainConfigError, match="benchmark_env: true sets"):
        load_config(data={"algo": "ppo", "n_envs": 8, "benchmark_env": True,
                          "env_kwargs": {"road": {"type": "flat"}}})
