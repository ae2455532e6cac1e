"""The native vector env: same physics call, bit-identical to N single envs, SAME_STEP reset."""

from __future__ import annotations

import math
import pickle

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode

import hps_gym  # noqa: F401  (registers the env)
from hps_gym.envs import core
from hps_gym.envs.quarter_car import HPSQuarterCarEnv
from hps_gym.envs.vector import HPSQuarterCarVectorEnv


def side_by_side(n: int, steps: int, seed: int, n_threads: int | None = None, **kw) -> int:
    """Step n seeded single envs and one vector env with the same actions; compare bits.

    Returns how often a car ran on while another car of the batch ended its episode.
    """
    venv = HPSQuarterCarVectorEnv(num_envs=n, n_threads=n_threads, **kw)
    envs = [HPSQuarterCarEnv(**kw) for _ in range(n)]
    obs, infos = venv.reset(seed=seed)
    for i, e in enumerate(envs):
        o, info = e.reset(seed=seed + i)
        assert np.array_equal(o, obs[i])
        assert info["reference_acceleration"] == infos["reference_acceleration"][i]
        assert info["road"] == infos["road"][i] and infos["_road"][i]
        assert infos["_reference_acceleration"][i] and infos["_reference_tire_load"][i]
    rng = np.random.default_rng(seed)
    resets = others_ended = 0
    for k in range(steps):
        if venv._discrete:
            acts = rng.integers(0, venv.single_action_space.n, n)
        else:
            acts = rng.uniform(-1.3, 1.3, (n, 1)).astype(np.float32)
        o, r, te, tr, inf = venv.step(acts)
        for i, e in enumerate(envs):
            so, sr, ste, sst, si = e.step(acts[i])
            assert sr == r[i] and ste == te[i] and sst == tr[i], (k, i)
            if ste or sst:
                resets += 1
                assert np.array_equal(inf["final_obs"][i], so) and inf["_final_obs"][i]
                assert all(si[key] == inf["final_info"][key][i] for key in si)
                so, si = e.reset()
                for key in ("road", "reference_acceleration", "reference_tire_load"):
                    assert inf["_" + key][i] and inf[key][i] == si[key], (k, i, key)
            elif np.any(te | tr):  # another car ended its episode: this one has no final
                others_ended += 1
                assert inf["final_obs"][i] is None and not inf["_final_obs"][i], (k, i)
                assert not inf["_final_info"][i] and not inf["_road"][i], (k, i)
            else:  # no car ended its episode: no final observation and no new road at all
                assert "final_obs" not in inf and "final_info" not in inf, k
                assert not inf.get("_road", np.zeros(n, bool)).any(), k
            assert np.array_equal(so, o[i]), (k, i)
            assert all(si[key] == inf[key][i] for key in core.INFO_KEYS), (k, i)
    assert resets > 0, "the comparison must cross an autoreset"
    return others_ended


def test_make_vec_uses_the_native_vector_env() -> None:
    venv = gym.make_vec("HPSQuarterCar-v0", num_envs=3, vectorization_mode="vector_entry_point",
                        axle="rear")
    assert isinstance(venv.unwrapped, HPSQuarterCarVectorEnv)
    assert venv.metadata["autoreset_mode"] == AutoresetMode.SAME_STEP
    assert venv.observation_space.shape == (3, 6) and venv.action_space.shape == (3, 1)
    assert venv.unwrapped.config.axle == "rear"
    obs, _ = venv.reset(seed=0)
    assert venv.observation_space.contains(obs)


def test_bit_identical_to_single_envs_across_autoresets() -> None:
    side_by_side(n=5, steps=130, seed=11, duration=0.5)


def test_bit_identical_with_noise_iso_roads_and_discrete_actions() -> None:
    side_by_side(n=3, steps=320, seed=3, duration=1.0, sensor_noise=0.05,
                 road={"type": "iso8608", "class": ["D", "E"], "speed": 10.0})
    staggered = side_by_side(n=3, steps=120, seed=5, duration=0.5, action_type="discrete",
                             observation="full", preview=(0.1,), terminate_on=("lift_off",),
                             axle="rear", load="empty", strut_pressure=True)
    assert staggered > 0, "lift-off must end some episodes while others run on"


def test_parallel_and_serial_kernels_agree_to_the_bit() -> None:
    kw = dict(duration=0.3, road={"type": "sine", "frequency": {"uniform": [1.0, 5.0]},
                                  "amplitude": 0.05})
    runs = []
    for threads in (1, 2):
        venv = HPSQuarterCarVectorEnv(num_envs=core.PARALLEL_MIN_CARS + 3, n_threads=threads,
                                      **kw)
        assert venv._core.parallel == (threads > 1)
        obs, _ = venv.reset(seed=2)
        rows = [obs]
        rng = np.random.default_rng(0)
        for _ in range(40):
            acts = rng.uniform(-1, 1, (venv.num_envs, 1))
            o, r, _, tr, inf = venv.step(acts)
            rows += [o, r, inf["body_acc_weighted"], tr]
        runs.append(rows)
    assert all(np.array_equal(a, b) for a, b in zip(*runs))


def test_same_step_autoreset_semantics() -> None:
    venv = HPSQuarterCarVectorEnv(num_envs=4, duration=0.05)
    venv.reset(seed=0)
    for _ in range(4):
        _, _, _, tr, inf = venv.step(np.zeros((4, 1)))
        assert not tr.any() and "final_obs" not in inf
    obs, rew, te, tr, inf = venv.step(np.zeros((4, 1)))
    assert tr.all() and not te.any()
    assert inf["_final_obs"].all() and inf["_final_info"].all()
    assert all(fo.shape == (6,) for fo in inf["final_obs"])
    assert np.all(inf["time"] == 0.0) and np.all(inf["final_info"]["time"] == 0.05)
    assert np.all(obs[:, :3] == 0.0)  # the new episodes start at rest (axle acc: tire damping)
    _, _, _, tr, inf = venv.step(np.zeros((4, 1)))
    assert not tr.any() and np.allclose(inf["time"], 0.01)


def test_seed_list_reset_mask_and_road_option() -> None:
    venv = HPSQuarterCarVectorEnv(num_envs=3)
    venv.reset(seed=[5, 6, 7])
    roads = [r.to_dict() for r in venv.roads]
    venv.reset(seed=5)
    assert [r.to_dict() for r in venv.roads] == roads
    sine = {"type": "sine", "frequency": 1.5, "amplitude": 0.02}
    _, infos = venv.reset(options={"road": sine, "reset_mask": np.array([False, True, False])})
    assert [r.to_dict()["type"] for r in venv.roads][1] == "sine"
    assert list(infos["_road"]) == [False, True, False]
    assert infos["road"][1]["type"] == "sine" and infos["road"][0] is None
    assert venv.roads[0].to_dict() == roads[0]
    with pytest.raises(ValueError, match="unknown reset option"):
        venv.reset(options={"mask": None})
    with pytest.raises(ValueError, match="3 seeds|seeds for"):
        venv.reset(seed=[1, 2])


def test_bad_actions_raise_naming_the_car() -> None:
    venv = HPSQuarterCarVectorEnv(num_envs=4)
    venv.reset(seed=0)
    acts = np.zeros((4, 1))
    acts[2] = math.nan
    with pytest.raises(ValueError, match="car 2.*not finite"):
        venv.step(acts)
    with pytest.raises(ValueError, match="shape"):
        venv.step(np.zeros((3, 1)))
    with pytest.raises(ValueError, match="real numbers.*complex"):
        venv.step(np.zeros((4, 1), dtype=complex))
    disc = HPSQuarterCarVectorEnv(num_envs=2, action_type="discrete")
    disc.reset(seed=0)
    with pytest.raises(ValueError, match="car 1"):
        disc.step(np.array([0, 9]))


def test_clipping_infos_and_pickle() -> None:
    venv = HPSQuarterCarVectorEnv(num_envs=2, road={"type": "sine", "frequency": 2.0,
                                                     "amplitude": 0.03})
    venv.reset(seed=0)
    o1 = venv.step(np.array([[4.0], [-9.0]]))
    clone = pickle.loads(pickle.dumps(venv))
    venv2 = HPSQuarterCarVectorEnv(num_envs=2, road={"type": "sine", "frequency": 2.0,
                                                      "amplitude": 0.03})
    venv2.reset(seed=0)
    o2 = venv2.step(np.array([[1.0], [-1.0]]))
    assert np.array_equal(o1[0], o2[0]) and np.array_equal(o1[1], o2[1])
    for key in core.INFO_KEYS:
        assert o1[4][key].shape == (2,) and o1[4]["_" + key].all()
    a = venv.step(np.zeros((2, 1)))
    b = clone.step(np.zeros((2, 1)))
    assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])


def test_render_gives_car_zero() -> None:
    venv = HPSQuarterCarVectorEnv(num_envs=2, render_mode="rgb_array")
    venv.reset(seed=0)
    (frame,) = venv.render()
    assert frame.dtype == np.uint8 and frame.ndim == 3
