"""The episode length is the env's own (duration / dt), and spec-based tools see it.

The registration holds no fixed ``max_episode_steps``: ``gym.make`` adds no
``TimeLimit``, the env truncates itself, and the made env's ``spec`` says its length.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.wrappers import TimeAwareObservation

import hps_gym
from hps_gym.envs.config import ConfigError, EnvConfig

ROAD = {"type": "sine", "amplitude": 0.02, "frequency": 2.0}


def _time_limit(env: gym.Env) -> int | None:
    while isinstance(env, gym.Wrapper):
        if isinstance(env, gym.wrappers.TimeLimit):
            return env.spec.max_episode_steps
        env = env.env
    return None


def test_the_registered_spec_holds_no_fixed_episode_length() -> None:
    """Before any make, the spec does not know the keywords, so it gives no length."""
    assert gym.spec(hps_gym.ENV_ID).max_episode_steps is None
    assert EnvConfig().n_steps == 1000


@pytest.mark.parametrize("kwargs, steps", [
    ({}, 1000), ({"duration": 20.0}, 2000), ({"duration": 0.5}, 50),
    ({"dt": 0.02, "substeps": 20}, 500), ({"config": EnvConfig(duration=3.0)}, 300),
    ({"config": {"duration": 2.0, "dt": 0.005, "substeps": 5}}, 400),
])
def test_the_made_spec_says_the_env_episode_length(kwargs, steps) -> None:
    env = gym.make(hps_gym.ENV_ID, road=ROAD, **kwargs)
    assert env.unwrapped.config.n_steps == steps
    assert _time_limit(env) is None  # nothing but the env itself truncates
    assert env.spec.max_episode_steps == steps
    assert env.unwrapped.spec.max_episode_steps == steps
    assert gym.spec(hps_gym.ENV_ID).max_episode_steps is None  # the registry is unchanged


@pytest.mark.parametrize("duration", [10.0, 0.3, 12.5, 20.0])
def test_the_env_truncates_on_its_last_step(duration) -> None:
    env = gym.make(hps_gym.ENV_ID, road=ROAD, duration=duration)
    env.reset(seed=0)
    n = round(duration / 0.01)
    for k in range(1, n + 1):
        _, _, terminated, truncated, info = env.step(np.zeros(1, np.float32))
        assert truncated == (k == n) and not terminated
    assert info["time"] == pytest.approx(duration)


@pytest.mark.parametrize("duration", [10.0, 0.25])
def test_time_aware_observation_counts_up_to_the_episode_length(duration) -> None:
    n = round(duration / 0.01)
    for normalize in (False, True):
        env = TimeAwareObservation(gym.make(hps_gym.ENV_ID, road=ROAD, duration=duration),
                                   normalize_time=normalize)
        assert env.max_timesteps == n
        obs, _ = env.reset(seed=0)
        assert obs.shape == (7,) and obs[-1] == 0.0
        truncated = False
        while not truncated:
            obs, _, _, truncated, _ = env.step(np.zeros(1, np.float32))
            assert env.observation_space.contains(obs)
        assert obs[-1] == pytest.approx(1.0 if normalize else n)


def test_make_from_the_env_spec_remakes_the_same_episode_length() -> None:
    env = gym.make(hps_gym.ENV_ID, road=ROAD, duration=4.0)
    again = gym.make(env.spec)
    assert again.unwrapped.config.n_steps == 400 and again.spec.max_episode_steps == 400
    assert _time_limit(again) in (None, 400)


def test_an_explicit_max_episode_steps_still_cuts_the_episode() -> None:
    env = gym.make(hps_gym.ENV_ID, road=ROAD, duration=4.0, max_episode_steps=100)
    assert _time_limit(env) == 100 and env.spec.max_episode_steps == 100
    env.reset(seed=0)
    for k in range(1, 101):
        truncated = env.step(np.zeros(1, np.float32))[3]
        assert truncated == (k == 100)


@pytest.mark.parametrize("mode", ["vector_entry_point", "sync"])
def test_make_vec_cars_truncate_at_the_episode_length(mode) -> None:
    venv = gym.make_vec(hps_gym.ENV_ID, num_envs=2, vectorization_mode=mode, road=ROAD,
                        duration=0.5)
    if mode == "vector_entry_point":
        assert venv.spec.max_episode_steps == 50
    else:  # gymnasium's SyncVectorEnv keeps the registered spec (no length); its envs know
        assert [s.max_episode_steps for s in venv.get_attr("spec")] == [50, 50]
    venv.reset(seed=0)
    for k in range(1, 51):
        truncated = venv.step(np.zeros((2, 1), np.float32))[3]
        assert truncated.all() == (k == 50) and truncated.any() == (k == 50)


def test_the_vector_env_rejects_a_disagreeing_max_episode_steps() -> None:
    with pytest.raises(ConfigError, match="max_episode_steps=1000 disagrees"):
        gym.make_vec(hps_gym.ENV_ID, num_envs=2, vectorization_mode="vector_entry_point",
                     duration=0.5, max_episode_steps=1000)
