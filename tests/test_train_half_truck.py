"""``hps-gym train`` on HPSHalfTruck-v0: configs keyed by the half-truck's env id.

The config is validated against the half-truck's own keywords (an unknown one is named,
with the valid ones), trains on the half-truck's training roads and validates on its
validation roads (never the evaluation or held-out roads); the quarter-car path is
unchanged (its configs still resolve to a plain ``TrainConfig`` keyed by its env id).
The shipped agent ``half-truck-td3`` predicts two deterministic actions.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import hps_gym  # noqa: F401  (registers the envs)
from agents import load_pretrained
from agents.callbacks import validation_scenarios
from agents.config import (
    ENV_ID,
    HALF_TRUCK_ENV_ID,
    ConfigError,
    HalfTruckTrainConfig,
    TrainConfig,
    load_config,
    variant_kwargs,
)
from hps_gym.analysis.half_truck import scenarios
from hps_gym.analysis.suite import road_shape


def test_half_truck_config_resolves_to_the_half_truck_training_env():
    cfg = load_config("half_truck/td3")
    assert type(cfg) is HalfTruckTrainConfig and cfg.env_id == HALF_TRUCK_ENV_ID
    assert list(cfg.to_file_dict()) == [HALF_TRUCK_ENV_ID]
    assert cfg.env_variants == [dict(v) for v in scenarios.TRAINING_VARIANTS]
    assert cfg.env_kwargs["road"] == scenarios.training_roads()
    assert cfg.policy_kwargs["net_arch"] == [64, 64]
    assert cfg.eval["scenarios"] == "suite"
    # the resolved config reloads to the same config
    again = load_config(data=cfg.to_dict(), env_id=HALF_TRUCK_ENV_ID)
    assert again.to_dict() == cfg.to_dict()


def test_quarter_car_configs_are_unchanged():
    cfg = load_config("td3")
    assert type(cfg) is TrainConfig and cfg.env_id == ENV_ID
    assert list(cfg.to_file_dict()) == [ENV_ID]
    assert "env_id" not in cfg.to_dict()


def test_unknown_half_truck_env_key_is_named_with_the_valid_ones():
    # observation is a quarter-car keyword: the half-truck has none
    with pytest.raises(ConfigError) as err:
        load_config("half_truck/td3", ["env_kwargs.observation=sensors"])
    msg = str(err.value)
    assert "'observation'" in msg and HALF_TRUCK_ENV_ID in msg
    assert "wheelbase_preview" in msg and "strut_pressure" in msg


def test_half_truck_config_rejects_quarter_car_only_keys():
    with pytest.raises(ConfigError, match="randomize"):
        load_config("half_truck/td3", ["benchmark_env=false", "randomize.n_plants=8"])
    with pytest.raises(ConfigError, match="eval.scenarios='validation'"):
        load_config("half_truck/td3", ["eval.scenarios=validation"])


def test_validation_uses_the_half_truck_validation_roads_only():
    cfg = load_config("half_truck/td3")
    scen = validation_scenarios(variant_kwargs(cfg), cfg.eval["scenarios"], cfg.env_kwargs,
                                env_id=cfg.env_id)
    val = scenarios.validation()
    assert len(scen) == 2 * len(val)
    assert {road_shape(s["road"]) for s in scen} == {road_shape(s.road) for s in val}
    held = {road_shape(s.road) for s in (*scenarios.evaluation(), *scenarios.heldout())}
    assert not {road_shape(s["road"]) for s in scen} & held
    for kw in scen:  # what the policy observes, nothing of the training reward or roads
        assert kw["wheelbase_preview"] == [0.03, 0.1, 0.2] and kw["strut_pressure"] is True
        gym.make(HALF_TRUCK_ENV_ID, **kw)  # valid half-truck keywords


def test_shipped_half_truck_agent_predicts_two_deterministic_actions():
    agent = load_pretrained("half-truck-td3")
    assert agent.meta["env_id"] == HALF_TRUCK_ENV_ID
    env = gym.make(HALF_TRUCK_ENV_ID, **agent.env_kwargs)
    obs, _ = env.reset(seed=3)
    assert obs.shape == (agent.obs_dim,)
    a1, state = agent.predict(obs)
    a2, _ = agent.predict(obs.copy())
    assert state is None and a1.shape == (2,) and a1.dtype == np.float32
    assert np.array_equal(a1, a2) and np.all(np.abs(a1) <= 1.0)
    batch, _ = agent.predict(np.stack([obs, obs]))
    assert batch.shape == (2, 2) and np.array_equal(batch[0], batch[1])
    np.testing.assert_allclose(batch[0], a1, rtol=1e-5)  # a batched matmul: last-bit rounding
    env.step(a1)


@pytest.mark.slow
def test_tiny_half_truck_training_exports_a_two_action_agent(tmp_path):
    from agents.pretrained import load
    from agents.train import main

    out = tmp_path / "run"
    argv = ["--config", "half_truck/td3", "--total-timesteps", "64", "--out", str(out),
            "--set", "eval.freq=0", "--set", "eval.scenarios=suite_paper",
            "--set", "hyperparameters.learning_starts=16", "--no-progress",
            "--records", str(tmp_path / "records")]
    assert main(argv) == 0
    agent = load(out)
    assert agent.meta["env_id"] == HALF_TRUCK_ENV_ID
    assert agent.predict(np.zeros(agent.obs_dim, np.float32))[0].shape == (2,)
    assert (tmp_path / "records" / "summary.yml").is_file()
    assert "HPSHalfTruck-v0" in (tmp_path / "records" / "config.yml").read_text()
