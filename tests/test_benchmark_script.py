"""scripts/benchmark.py keeps working and its API floor stays the real env's API.

No timing is asserted here (speed targets live in the script and its recorded
results, docs/benchmarks.md); these tests only keep the script honest.
"""

from __future__ import annotations

import importlib.util
import math
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import hps_gym  # noqa: F401

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def bench():
    spec = importlib.util.spec_from_file_location("benchmark", ROOT / "scripts" / "benchmark.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_api_floor_env_has_the_real_envs_spaces_wrappers_and_info(bench):
    floor = bench.make_floor_env()
    real = gym.make("HPSQuarterCar-v0")
    assert floor.observation_space == real.observation_space
    assert floor.action_space == real.action_space
    assert [type(w) for w in _wrappers(floor)] == [type(w) for w in _wrappers(real)]
    floor.reset(seed=0)
    real.reset(seed=0)
    action = np.array([0.3], dtype=np.float32)
    f_obs, f_rew, *_, f_info = floor.step(action)
    r_obs, r_rew, *_, r_info = real.step(action)
    assert f_obs.dtype == r_obs.dtype and f_obs.shape == r_obs.shape
    assert floor.observation_space.contains(f_obs)
    assert list(f_info) == list(r_info)
    assert all(type(v) is float for v in f_info.values())
    obs2 = floor.step(action)[0]
    assert obs2 is not f_obs  # a fresh array each step, like the real env
    with pytest.raises(ValueError, match="not finite"):
        floor.step(np.array([np.nan], dtype=np.float32))


def _wrappers(env):
    out = []
    while isinstance(env, gym.Wrapper):
        out.append(env)
        env = env.env
    return out


def test_physics_bound_reports_every_road(bench):
    figures = bench.bench_physics_one_car(steps=20, repeats=1)
    assert set(figures) == set(bench.BOUND_ROADS)
    assert all(math.isfinite(us) and us > 0 for us in figures.values())
