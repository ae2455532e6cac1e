"""HPSHalfTruck-v0: registration, spaces, check_env, the reward at the seat, the
wheelbase preview, the vector env, and the env-level decoupling into two HPSQuarterCar-v0
runs."""

from __future__ import annotations

import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from scipy import signal

import hps_gym
from hps_gym.comfort import weighting_sos
from hps_gym.envs.config import ConfigError
from hps_gym.half_truck import params as hparams
from hps_gym.half_truck import physics as hphys
from hps_gym.half_truck.env import HPSHalfTruckEnv
from hps_gym.half_truck.vector import HPSHalfTruckVectorEnv
from hps_gym.roads import BumpRoad

BUMP = {"type": "half_sine", "height": 0.065, "length": 0.64, "speed": 6.0, "start": 3.0013}


@pytest.mark.parametrize("plant", ["paper", "field"])
def test_make_and_check_env_clean(plant):
    env = gym.make(hps_gym.HALF_TRUCK_ENV_ID, plant=plant, preview=(0.1,),
                   wheelbase_preview=(0.0, 0.2), strut_pressure=True, duration=2.0)
    assert env.spec.max_episode_steps == 200
    assert gym.spec(hps_gym.HALF_TRUCK_ENV_ID).max_episode_steps is None
    assert env.action_space.shape == (2,)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env.unwrapped, skip_render_check=True)
    names = env.unwrapped.observation_names
    assert names[:13] == tuple(f"{s}_{ax}" for ax in ("front", "rear") for s in (
        "deflection", "deflection_rate", "body_acc", "axle_acc", "valve_opening",
        "body_vel_est")) + ("pitch_rate",)
    assert names[13:] == ("road_preview_0.1s", "wheelbase_preview_0s_deflection_rate",
                          "wheelbase_preview_0s_axle_acc",
                          "wheelbase_preview_0.2s_deflection_rate",
                          "wheelbase_preview_0.2s_axle_acc", "strut_pressure_front",
                          "strut_pressure_rear")
    obs, info = env.reset(seed=1)
    assert obs.shape == (20,)
    # static gas pressure of each strut [MPa]: it carries its share of the body
    truck = env.unwrapped.truck
    for k, car in enumerate((truck.front, truck.rear)):
        assert obs[18 + k] == pytest.approx(car.strut.p_static * 1e-6, rel=1e-6)


def test_config_errors_name_the_key_and_list_the_valid_ones():
    with pytest.raises(ConfigError, match=r"unknown keyword\(s\) \['axle'\].*valid: .*'load'"):
        HPSHalfTruckEnv(axle="rear")
    with pytest.raises(ConfigError, match=r"unknown truck_overrides key\(s\) \['mass'\]; "
                                          r"valid: \['pitch_inertia'"):
        HPSHalfTruckEnv(truck_overrides={"mass": 1.0})
    with pytest.raises(ConfigError, match="wheelbase_preview"):
        HPSHalfTruckEnv(wheelbase_preview=(-0.1,))
    with pytest.raises(ConfigError, match="plant"):
        HPSHalfTruckEnv(plant="mine")
    env = HPSHalfTruckEnv(duration=1.0)
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"shape \(2,\)"):
        env.step(np.zeros(1))
    with pytest.raises(ValueError, match="not finite"):
        env.step(np.array([0.0, np.nan]))


def run(env, actions, road):
    obs, _ = env.reset(seed=0, options={"road": road})
    rows, infos = [obs], []
    for a in actions:
        obs, r, term, trunc, info = env.step(a)
        info["reward"] = r
        rows.append(obs)
        infos.append(info)
    return np.array(rows), infos


def test_passive_scores_minus_the_weights_and_terms_sum_to_the_reward():
    env = HPSHalfTruckEnv(plant="field", duration=4.0)
    _, infos = run(env, np.zeros((400, 2)), BUMP)
    total = sum(i["reward"] for i in infos)
    assert total == pytest.approx(-400 * (1.0 + 0.5), rel=1e-9)
    for i in infos:
        terms = sum(i[f"reward_{t}"] for t in ("comfort", "travel", "tire_load", "chatter",
                                               "termination"))
        assert i["reward"] == pytest.approx(terms, abs=1e-12)
        assert i["reward_tire_load"] == pytest.approx(
            0.5 * (i["reward_tire_load_front"] + i["reward_tire_load_rear"]))


def test_comfort_is_wk_on_the_seat_point_acceleration():
    """The step's mean square weighted acceleration is sosfilt(Wk at 1 kHz) of the seat
    point's acceleration (bounce + lever x pitch) of an offline 1 kHz run."""
    env = HPSHalfTruckEnv(plant="paper", duration=3.0, valve_tau=0.0, valve_rate=np.inf)
    _, infos = run(env, np.zeros((300, 2)), BUMP)
    truck = env.truck
    res = hphys.simulate(truck, BumpRoad(0.065, 0.64, 6.0, 3.0013), 3.0, dt=1e-3)
    seat = res["bounce_acc"] + truck.seat_lever * res["pitch_acc"]
    np.testing.assert_allclose(seat, res["seat_acc"])
    aw = signal.sosfilt(weighting_sos("Wk", 1000.0), seat[:-1])
    ms = (aw.reshape(300, 10) ** 2).mean(axis=1)
    got = np.array([i["seat_acc_weighted_ms"] for i in infos])
    np.testing.assert_allclose(got, ms, rtol=1e-7, atol=1e-12 * ms.max())
    # pitch comfort is reported beside it, and the seat is not the centre of gravity
    assert max(i["pitch_acc_ms"] for i in infos) > 0
    assert truck.seat_lever > 2.0
    body = signal.sosfilt(weighting_sos("Wk", 1000.0), res["bounce_acc"][:-1])
    assert abs(np.sqrt(np.mean(aw ** 2)) / np.sqrt(np.mean(body ** 2)) - 1) > 0.05


def test_wheelbase_preview_is_the_front_measurement_delayed():
    env = HPSHalfTruckEnv(plant="field", duration=3.0, wheelbase_preview=(0.0, 0.1))
    rng = np.random.default_rng(0)
    obs, _ = run(env, rng.uniform(-1, 1, (300, 2)), BUMP)
    names = env.observation_names
    lag0 = round(env.truck.wheelbase / 6.0 / 0.01)  # tau = 0.7025 s -> 70 steps
    lag1 = round((env.truck.wheelbase / 6.0 - 0.1) / 0.01)
    acc = obs[:, names.index("axle_acc_front")]
    rate = obs[:, names.index("deflection_rate_front")]
    assert np.max(np.abs(acc)) > 1.0
    np.testing.assert_array_equal(obs[lag0:, names.index("wheelbase_preview_0s_axle_acc")],
                                  acc[:-lag0])
    np.testing.assert_array_equal(obs[lag1:, names.index("wheelbase_preview_0.1s_axle_acc")],
                                  acc[:-lag1])
    np.testing.assert_array_equal(
        obs[lag0:, names.index("wheelbase_preview_0s_deflection_rate")], rate[:-lag0])
    assert np.all(obs[:lag0, names.index("wheelbase_preview_0s_axle_acc")] == 0.0)


def test_dynamic_index_one_env_matches_two_quarter_car_envs():
    """HPSHalfTruck-v0 with I = M a b against two HPSQuarterCar-v0 envs whose cars are its
    struts (the rear on the bump moved back by the wheelbase), under the same random valve
    commands (with lag and rate limit): every strut signal to 1e-9 of its peak."""
    truck = hparams.preset(0.7, plant="field")
    dec = truck.decoupled()
    half = HPSHalfTruckEnv(plant="field", load=0.7, duration=4.0,
                           truck_overrides={"pitch_inertia": dec.pitch_inertia})
    actions = np.random.default_rng(3).uniform(-1, 1, (400, 2))
    _, hinfo = run(half, actions, BUMP)
    for k, (axle, car) in enumerate((("front", truck.front), ("rear", truck.rear))):
        road = dict(BUMP, start=BUMP["start"] + (truck.wheelbase if k else 0.0))
        qc = gym.make(hps_gym.ENV_ID, plant="field", axle=axle, duration=4.0,
                      car_overrides={"sprung_mass": car.sprung_mass,
                                     "p_static": car.strut.p_static,
                                     "contact_length": car.contact_length}).unwrapped
        assert qc.car == car
        _, qinfo = run(qc, actions[:, k:k + 1], road)
        for name, scale in (("deflection", 1), ("deflection_rate", 1), ("axle_acc", 1),
                            ("tire_force", 2), ("orifice_area", 1), ("body_acc", 1)):
            a = np.array([i[f"{name}_{axle}"] for i in hinfo])
            b = scale * np.array([i[name] for i in qinfo])
            assert np.max(np.abs(b)) > 0
            err = np.max(np.abs(a - b)) / np.max(np.abs(b))
            assert err < 1e-9, (axle, name, err)


def test_vector_env_matches_single_envs():
    n = 3
    venv = gym.make_vec(hps_gym.HALF_TRUCK_ENV_ID, num_envs=n,
                        vectorization_mode="vector_entry_point", duration=0.5,
                        wheelbase_preview=(0.1,))
    assert isinstance(venv.unwrapped, HPSHalfTruckVectorEnv)
    assert venv.unwrapped.spec.max_episode_steps == 50
    rng = np.random.default_rng(7)
    actions = rng.uniform(-1, 1, (60, n, 2))
    vobs, _ = venv.reset(seed=10)
    singles = [HPSHalfTruckEnv(duration=0.5, wheelbase_preview=(0.1,)) for _ in range(n)]
    sobs = [env.reset(seed=10 + i)[0] for i, env in enumerate(singles)]
    np.testing.assert_array_equal(vobs, np.array(sobs))
    for k in range(60):
        vobs, vr, vterm, vtrunc, vinfo = venv.step(actions[k])
        for i, env in enumerate(singles):
            o, r, term, trunc, info = env.step(actions[k, i])
            if trunc:
                assert vtrunc[i] and k == 49
                np.testing.assert_array_equal(vinfo["final_obs"][i], o)
                o, _ = env.reset()
            assert vr[i] == r
            np.testing.assert_array_equal(vobs[i], o)
