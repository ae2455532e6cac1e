"""HPSQuarterCar-v0, the single environment: API, checks, determinism, physics, reward."""

from __future__ import annotations

import math
import pickle
import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from hypothesis import given, settings
from hypothesis import strategies as st

import hps_gym
from hps_gym import comfort, params, physics
from hps_gym.envs import core
from hps_gym.envs.config import ConfigError, EnvConfig
from hps_gym.envs.quarter_car import HPSQuarterCarEnv
from hps_gym.rewards import REWARD_TERMS

REQUIRED_INFO = ("deflection", "deflection_rate", "orifice_area", "elastic_force",
                 "damping_force", "suspension_force", "tire_force", "body_acc", "axle_acc",
                 "body_acc_weighted", "road_height") + tuple(f"reward_{t}" for t in REWARD_TERMS)
SINE2 = {"type": "sine", "frequency": 2.0, "amplitude": 0.03}


def make(**kw) -> HPSQuarterCarEnv:
    return HPSQuarterCarEnv(**kw)


def rollout(env, actions, seed=0, options=None):
    obs, info = env.reset(seed=seed, options=options)
    rows = [(obs, 0.0, False, False, info)]
    for a in actions:
        rows.append(env.step(a))
        if rows[-1][2] or rows[-1][3]:
            break
    return rows


def same_rows(r1, r2) -> bool:
    for a, b in zip(r1, r2, strict=True):
        if not np.array_equal(a[0], b[0]) or a[1:4] != b[1:4]:
            return False
        if a[4].keys() != b[4].keys() or any(a[4][k] != b[4][k] for k in a[4]):
            return False
    return True


# --- registration and checkers ----------------------------------------------------------


def test_registered_with_both_entry_points() -> None:
    hps_gym.register_envs()  # idempotent
    hps_gym.register_envs()
    spec = gym.spec("HPSQuarterCar-v0")
    assert spec.entry_point == "hps_gym.envs.quarter_car:HPSQuarterCarEnv"
    assert spec.vector_entry_point == "hps_gym.envs.vector:HPSQuarterCarVectorEnv"
    env = gym.make("HPSQuarterCar-v0")
    assert isinstance(env.unwrapped, HPSQuarterCarEnv)


def test_gym_make_with_module_prefix_registers_in_a_fresh_interpreter() -> None:
    """Gymnasium 1.x's entry point for packages: "module:EnvId" imports the module."""
    import subprocess
    import sys

    code = ("import gymnasium as gym\n"
            "assert 'HPSQuarterCar-v0' not in gym.registry\n"
            "env = gym.make('hps_gym:HPSQuarterCar-v0')\n"
            "venv = gym.make_vec('hps_gym:HPSQuarterCar-v0', num_envs=2, "
            "vectorization_mode='vector_entry_point')\n"
            "print(type(env.unwrapped).__name__, type(venv).__name__)\n")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert res.stdout.split() == ["HPSQuarterCarEnv", "HPSQuarterCarVectorEnv"]


def _no_warnings(fn) -> None:
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        fn()
    assert [str(w.message) for w in caught] == []


PRESETS = [dict()] + [dict(axle=a, load=ld) for a in params.AXLES for ld in params.LOADS]
VARIANTS = [dict(action_type="discrete"), dict(observation="full", preview=(0.05, 0.2)),
            dict(sensor_noise=0.05, terminate_on=("stop_hit", "lift_off")),
            dict(reward={"normalization": "fixed"},
                 road={"type": "iso8608", "class": "D", "speed": 10.0})]


@pytest.mark.parametrize("kw", PRESETS + VARIANTS, ids=lambda kw: ",".join(
    f"{k}={v}" for k, v in kw.items()) or "default")
def test_gymnasium_and_sb3_check_env_without_warnings(kw) -> None:
    from stable_baselines3.common.env_checker import check_env as sb3_check_env

    _no_warnings(lambda: check_env(gym.make("HPSQuarterCar-v0", render_mode="rgb_array",
                                            **kw).unwrapped, skip_render_check=False))
    _no_warnings(lambda: sb3_check_env(gym.make("HPSQuarterCar-v0", **kw), warn=True))


def test_spaces_and_observation_names() -> None:
    env = make()
    assert env.action_space == gym.spaces.Box(-1.0, 1.0, (1,), np.float32)
    assert env.observation_space.dtype == np.float32 and env.observation_space.shape == (6,)
    assert np.all(np.isfinite(env.observation_space.low))
    assert env.observation_names == ("deflection", "deflection_rate", "body_acc", "axle_acc",
                                     "valve_opening", "body_vel_est")
    full = make(observation="full", preview=(0.1, 0.5))
    assert full.observation_space.shape == (14,)
    assert full.observation_names[6:] == ("body_pos", "axle_pos", "body_vel", "axle_vel",
                                          "road_height", "road_rate", "road_preview_0.1s",
                                          "road_preview_0.5s")
    disc = make(action_type="discrete", discrete_levels=7)
    assert disc.action_space == gym.spaces.Discrete(7)
    press = make(preview=(0.1,), strut_pressure=True)
    assert press.observation_names[-2:] == ("road_preview_0.1s", "strut_pressure")


@pytest.mark.parametrize("plant, axle, load", [("paper", "front", "full"),
                                               ("field", "rear", "empty"),
                                               ("field", "rear", 0.4)])
def test_strut_pressure_is_the_gas_law_at_the_deflection(plant, axle, load) -> None:
    env = make(plant=plant, axle=axle, load=load, strut_pressure=True)
    base = make(plant=plant, axle=axle, load=load)
    obs, _ = env.reset(seed=4)
    ref, _ = base.reset(seed=4)
    strut = params.preset(axle, load, plant=plant).strut
    assert obs[-1] == pytest.approx(strut.p_static * 1e-6, rel=1e-6)  # at rest: p_0
    rng = np.random.default_rng(0)
    seen = []
    for _ in range(300):
        a = rng.uniform(-1, 1, 1).astype(np.float32)
        obs, *_, info = env.step(a)
        ref, *_ = base.step(a)
        assert np.array_equal(obs[:-1], ref)  # the other entries do not move
        v0, vol = strut.v_static, strut.v_static + strut.rod_area * info["deflection"]
        p_gas = strut.p_static * (v0 / vol) ** strut.polytropic_index
        assert obs[-1] == pytest.approx(p_gas * 1e-6, rel=1e-5)
        seen.append(obs[-1])
    assert np.ptp(seen) > 0.05 * strut.p_static * 1e-6  # it moves with the stroke


def test_strut_pressure_must_be_a_bool() -> None:
    with pytest.raises(ConfigError, match="strut_pressure"):
        make(strut_pressure="yes")


# --- action mapping and valve ------------------------------------------------------------


def test_action_zero_is_the_papers_passive_orifice_exactly() -> None:
    env = make(road=SINE2)
    passive = params.preset().strut.orifice_area
    assert env.a_passive == passive
    assert env.action_to_area(0.0) == passive
    assert env.a_min == pytest.approx(params.circle_area(3.75e-3), rel=1e-14)
    assert env.a_max == pytest.approx(params.circle_area(15e-3), rel=1e-14)
    assert env.action_to_area(1.0) == pytest.approx(env.a_max, rel=1e-13)
    assert env.action_to_area(-1.0) == pytest.approx(env.a_min, rel=1e-13)
    # log-linear: equal action steps are equal area factors
    a = env.action_to_area(np.array([-1.0, -0.5, 0.0, 0.5, 1.0]))
    assert np.allclose(a[1:] / a[:-1], 2.0, rtol=1e-13)
    assert np.allclose(env.area_to_action(a), [-1, -0.5, 0, 0.5, 1], atol=1e-13)
    env.reset(seed=0)
    for _ in range(20):
        _, _, _, _, info = env.step(np.zeros(1, np.float32))
        assert info["orifice_area"] == passive


def test_valve_lag_and_rate_limit_follow_the_documented_model() -> None:
    env = make(road=SINE2)
    env.reset(seed=0)
    _, _, _, _, info = env.step(np.ones(1, np.float32))
    h, tau, rate = 1e-3, 0.015, 20.0
    alpha = 1 - math.exp(-h / tau)
    max_da = rate * (env.a_max - env.a_min) * h
    a, cmd = env.a_passive, env.action_to_area(1.0)
    for _ in range(10):
        a += min(alpha * (cmd - a), max_da)
    assert info["orifice_area"] == pytest.approx(a, rel=1e-12)
    # the full range takes ~50 ms of rate limit, then the lag
    for _ in range(30):
        _, _, _, _, info = env.step(np.ones(1, np.float32))
    assert info["orifice_area"] == pytest.approx(env.a_max, rel=1e-6)
    ideal = make(road=SINE2, valve_tau=0.0, valve_rate=math.inf)
    ideal.reset(seed=0)
    _, _, _, _, info = ideal.step(np.array([0.3], np.float32))
    assert info["orifice_area"] == ideal.action_to_area(np.float32(0.3))


def test_discrete_levels_map_to_openings() -> None:
    env = make(action_type="discrete", road=SINE2, valve_tau=0.0, valve_rate=math.inf)
    env.reset(seed=0)
    areas = []
    for k in range(5):
        areas.append(env.step(k)[4]["orifice_area"])
    assert areas[2] == env.a_passive
    assert np.allclose(areas, env.action_to_area(np.linspace(-1, 1, 5)), rtol=1e-13)
    for bad in (-1, 5, 1.5, "2"):
        with pytest.raises(ValueError, match="action"):
            env.step(bad)


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_nan_or_infinite_action_raises_naming_it(bad: float) -> None:
    env = gym.make("HPSQuarterCar-v0")
    env.reset(seed=0)
    for action in (np.array([bad], np.float32), bad, [bad]):
        with pytest.raises(ValueError, match="action.*not finite"):
            env.step(action)
    with pytest.raises(ValueError, match="an action is one number or an array of shape"):
        env.step(np.zeros(2))


@pytest.mark.parametrize("bad", [10**400, 1j, np.array([1j]), "x", "0.5", b"0.5",
                                 np.array(["0.5"]), True, np.array([True]),
                                 np.array([1], dtype=object), None, object()])
def test_non_numeric_or_overflowing_action_is_a_value_error(bad) -> None:
    env = HPSQuarterCarEnv()
    env.reset(seed=0)
    with pytest.raises(ValueError, match="action"):
        env.step(bad)


def test_finite_actions_outside_the_box_are_clipped() -> None:
    big = rollout(make(road=SINE2), [np.array([v], np.float32) for v in (5.0, -7.0, 1e30)])
    edge = rollout(make(road=SINE2), [np.array([v], np.float32) for v in (1.0, -1.0, 1.0)])
    assert same_rows(big, edge)


# --- determinism, seeding, pickling -----------------------------------------------------


def random_actions(n: int, seed: int = 0) -> list[np.ndarray]:
    rng = np.random.default_rng(seed)
    return [a.astype(np.float32) for a in rng.uniform(-1, 1, (n, 1))]


def test_seeded_determinism_to_the_bit() -> None:
    acts = random_actions(400)
    r1 = rollout(make(), acts, seed=7)
    r2 = rollout(make(), acts, seed=7)
    assert same_rows(r1, r2)
    env = make()
    assert same_rows(rollout(env, acts, seed=7), rollout(env, acts, seed=7))


def test_different_seeds_give_different_roads() -> None:
    env = make()
    roads = {repr(sorted(env.reset(seed=s)[1]["road"].items())) for s in range(12)}
    assert len(roads) >= 8
    iso = make(road={"type": "iso8608", "class": "D", "speed": 10.0})
    seeds = {iso.reset(seed=s)[1]["road"]["seed"] for s in range(5)}
    assert len(seeds) == 5
    assert iso.reset(seed=3)[1]["road"] == iso.reset(seed=3)[1]["road"]


def test_pickle_round_trip_continues_identically() -> None:
    env = make(sensor_noise=0.02)
    acts = random_actions(60)
    env.reset(seed=3)
    for a in acts[:30]:
        env.step(a)
    clone = pickle.loads(pickle.dumps(env))
    for a in acts[30:]:
        o1, r1, _, _, i1 = env.step(a)
        o2, r2, _, _, i2 = clone.step(a)
        assert np.array_equal(o1, o2) and r1 == r2 and i1 == i2


# --- physics consistency ------------------------------------------------------------------


@pytest.mark.parametrize("axle", params.AXLES)
def test_passive_env_equals_physics_simulate_to_the_bit(axle: str) -> None:
    """Action 0 is the fixed passive orifice: the env must be physics.simulate exactly.

    This also catches stale numba caches of the env kernel after a physics change.
    """
    road = {"type": "half_sine", "height": 0.065, "length": 0.64, "speed": 6.0, "start": 3.0}
    env = make(axle=axle, road=road, duration=2.0)
    env.reset(seed=0)
    infos = [env.step(np.zeros(1, np.float32))[4] for _ in range(200)]
    ref = physics.simulate(env.car, road, 2.0, dt=0.01, substeps=10)
    for key in ("deflection", "deflection_rate", "elastic_force", "damping_force",
                "suspension_force", "tire_force", "body_acc", "axle_acc", "road_height"):
        assert np.array_equal([i[key] for i in infos], ref[key][1:]), key
    # the comfort signal: Wk at the RK4 rate on the acceleration of every RK4 step
    fine = physics.simulate(env.car, road, 2.0, dt=0.001, substeps=1)
    aw = comfort.apply_weighting(fine["body_acc"][:-1], 1000.0).reshape(200, 10)
    np.testing.assert_allclose([i["body_acc_weighted"] for i in infos], aw[:, -1],
                               rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose([i["body_acc_weighted_ms"] for i in infos],
                               np.mean(aw * aw, axis=1), rtol=1e-9, atol=1e-15)


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 10_000), axle=st.sampled_from(params.AXLES),
       load=st.sampled_from(params.LOADS), mode=st.sampled_from(["random", "bang", "hold"]))
def test_damper_is_dissipative_at_every_step(seed: int, axle: str, load: str, mode: str) -> None:
    env = make(axle=axle, load=load, duration=1.0)
    env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    hold = rng.uniform(-1, 1)
    for k in range(100):
        a = {"random": rng.uniform(-1, 1), "bang": (-1.0) ** (k // 3), "hold": hold}[mode]
        _, _, _, _, info = env.step(np.array([a], np.float32))
        assert info["damping_force"] * info["deflection_rate"] <= 0.0


# --- reward ------------------------------------------------------------------------------


def test_reward_is_the_sum_of_its_named_terms() -> None:
    env = make(terminate_on=("lift_off",), axle="rear", load="empty",
               road={"type": "sine", "frequency": 4.0, "amplitude": 0.05})
    env.reset(seed=1)
    for a in random_actions(1000, seed=1):
        _, reward, terminated, truncated, info = env.step(a)
        assert set(REQUIRED_INFO) <= set(info)
        total = 0.0
        for term in REWARD_TERMS:
            total += info[f"reward_{term}"]
        assert reward == total
        if terminated or truncated:
            break
    assert terminated, "lift-off expected on a 4 Hz, 5 cm sine with the empty rear strut"
    steps_left = env.config.n_steps - round(info["time"] / env.dt)
    assert info["reward_termination"] == pytest.approx(-2.0 * steps_left)


@pytest.mark.parametrize("road", [SINE2, {"type": "half_sine", "speed": 9.0, "count": 2,
                                          "spacing": 30.0, "start": 9.0},
                                  {"type": "iso8608", "class": "E", "speed": 8.0, "seed": 4}])
def test_passive_strut_scores_minus_the_weights_on_every_road(road) -> None:
    env = make(road=road, reward={"comfort": 1.5, "tire_load": 0.5})
    _, info0 = env.reset(seed=0)
    rows = [env.step(np.zeros(1, np.float32))[4] for _ in range(env.config.n_steps)]
    assert np.mean([r["reward_comfort"] for r in rows]) == pytest.approx(-1.5, rel=1e-9)
    assert np.mean([r["reward_tire_load"] for r in rows]) == pytest.approx(-0.5, rel=1e-9)
    ms = np.array([r["body_acc_weighted_ms"] for r in rows])
    assert info0["reference_acceleration"] == pytest.approx(np.sqrt(np.mean(ms)), rel=1e-12)


def test_flat_road_uses_the_reference_floor_and_fixed_normalisation() -> None:
    env = make(road={"type": "flat"})
    _, info = env.reset(seed=0)
    assert info["reference_acceleration"] == 0.05
    assert info["reference_tire_load"] == pytest.approx(0.01 * env.car.static_tire_load)
    fixed = make(road=SINE2, reward={"normalization": "fixed", "a_ref": 2.0, "tire_ref": 0.5})
    _, info = fixed.reset(seed=0)
    assert info["reference_acceleration"] == 2.0
    for a in random_actions(50):
        _, _, _, _, info = fixed.step(a)
        assert info["reward_comfort"] == pytest.approx(-info["body_acc_weighted_ms"] / 4.0,
                                                       rel=1e-15)


def test_travel_and_chatter_terms() -> None:
    env = make(road=SINE2)
    env.reset(seed=0)
    _, _, _, _, info = env.step(np.ones(1, np.float32))
    assert info["reward_chatter"] == pytest.approx(-0.1 * 0.5**2)  # from the passive 0.5 to 1
    _, _, _, _, info = env.step(-np.ones(1, np.float32))
    assert info["reward_chatter"] == pytest.approx(-0.1)
    from hps_gym.rewards import travel_term

    assert travel_term(1.0, -0.15, 0.15, 0.10, 0.7) == pytest.approx(-1.0)
    assert travel_term(1.0, 0.10, 0.15, 0.10, 0.7) == pytest.approx(-1.0)
    assert travel_term(1.0, -0.10, 0.15, 0.10, 0.7) == 0.0
    assert travel_term(1.0, 0.085, 0.15, 0.10, 0.7) == pytest.approx(-0.25)


# --- roads, options, config --------------------------------------------------------------


@pytest.mark.parametrize("road, kind", [
    ({"type": "sine", "frequency": 2.0, "amplitude": 0.05}, "sine"),
    ({"type": "half_sine", "height": 0.065, "length": 0.64, "speed": 5.0}, "half_sine"),
    ({"type": "iso8608", "class": "D", "speed": 10.0}, "iso8608"),
    ({"type": "mixture", "roads": [SINE2], "weights": [1.0]}, "sine"),
])
def test_reset_option_fixes_the_road(road, kind) -> None:
    env = make()
    _, info = env.reset(seed=0, options={"road": road})
    assert info["road"]["type"] == kind
    _, info2 = env.reset()
    assert info2["road"]["type"] in ("sine", "half_sine")  # back to the default distribution
    with pytest.raises(ValueError, match="unknown reset option"):
        env.reset(options={"raod": road})


def test_default_distribution_draws_paper_roads() -> None:
    env = make()
    kinds = {"sine": 0, "half_sine": 0}
    for s in range(60):
        road = env.reset(seed=s)[1]["road"]
        kinds[road["type"]] += 1
        if road["type"] == "sine":
            assert 0.5 <= road["frequency"] <= 5.0 and 0.0 < road["amplitude"] <= 0.05
        else:
            assert road["height"] == 0.065 and road["length"] == 0.64
            assert 2.0 <= road["speed"] <= 12.0 and road["count"] == 3
    assert min(kinds.values()) > 10


@pytest.mark.parametrize("kw, match", [
    (dict(axel="front"), "unknown keyword.*axel"),
    (dict(axle="middle"), "axle='middle'"),
    (dict(load="half"), "load='half'"),
    (dict(dt=-0.01), "dt=-0.01"),
    (dict(dt=0.01, duration=1.005), "duration=1.005"),
    (dict(substeps=0), "substeps=0"),
    (dict(substeps=2), "substeps >= "),
    (dict(reward={"comfrt": 1.0}), "comfrt"),
    (dict(reward={"comfort": -1.0}), "reward.comfort"),
    (dict(sensor_noise={"speed": 0.1}), "speed"),
    (dict(preview=(-0.1,)), "preview"),
    (dict(terminate_on=("crash",)), "terminate_on"),
    (dict(valve_min_diameter=0.02), "valve_max_diameter"),
    (dict(valve_tau=math.nan), "valve_tau"),
    (dict(discrete_levels=1), "discrete_levels"),
    (dict(car_overrides={"sprung_mas": 1.0}), "sprung_mas"),
    (dict(road={"type": "sine", "frequncy": 2.0}), "frequncy"),
    (dict(road={"type": "sine", "frequency": {"uniform": [3.0, 1.0]}}), "frequency"),
    (dict(road={"type": "cobbles"}), "cobbles"),
    (dict(action_type="binary"), "action_type"),
])
def test_bad_config_raises_naming_the_key(kw, match) -> None:
    with pytest.raises(ConfigError, match=match):
        make(**kw)


def test_config_as_dataclass_mapping_or_keywords() -> None:
    cfg = EnvConfig(axle="rear", road=SINE2, duration=1.0)
    envs = [make(config=cfg), make(config={"axle": "rear", "road": SINE2, "duration": 1.0}),
            make(axle="rear", road=SINE2, duration=1.0),
            gym.make("HPSQuarterCar-v0", config=cfg, duration=1.0).unwrapped]
    acts = random_actions(100)
    rows = [rollout(e, acts) for e in envs]
    assert all(same_rows(rows[0], r) for r in rows[1:])
    assert envs[0].config == envs[1].config
    assert cfg.replace(load="empty").load == "empty"


def test_random_road_fields() -> None:
    spec = {"type": "half_sine", "speed": {"uniform": [3.0, 4.0]}, "height": [0.03, 0.06],
            "start_time": 0.5, "period": 2.0}
    env = make(road=spec, duration=5.0)
    for s in range(10):
        road = env.reset(seed=s)[1]["road"]
        assert 3.0 <= road["speed"] <= 4.0 and road["height"] in (0.03, 0.06)
        assert road["start"] == pytest.approx(0.5 * road["speed"])
        assert road["spacing"] == pytest.approx(2.0 * road["speed"]) and road["count"] == 3


def test_road_callable_draws_from_np_random() -> None:
    env = make(road=lambda rng: {"type": "sine", "frequency": float(rng.uniform(1, 2)),
                                 "amplitude": 0.02})
    f1 = env.reset(seed=5)[1]["road"]["frequency"]
    assert env.reset(seed=5)[1]["road"]["frequency"] == f1


# --- observation options, noise, render, termination ----------------------------------


def test_full_observation_and_preview_are_the_state_and_road_ahead() -> None:
    env = make(observation="full", preview=(0.05, 0.2), road=SINE2)
    env.reset(seed=0)
    for _ in range(30):
        obs, _, _, _, info = env.step(np.zeros(1, np.float32))
    assert np.array_equal(obs[6:10], env._core.state[0].astype(np.float32))
    assert obs[0] == np.float32(info["deflection"]) and obs[10] == np.float32(info["road_height"])
    t = info["time"]
    q = 0.03 * np.sin(2 * np.pi * 2.0 * (t + np.array([0.05, 0.2])))
    assert np.allclose(obs[12:], q, atol=1e-7)


def test_plant_state_is_a_copy_of_the_exact_state_matching_obs_and_info() -> None:
    env = make(observation="full", road=SINE2)
    with pytest.raises(RuntimeError, match="reset"):
        env.plant_state()
    _, info = env.reset(seed=0)
    ps = env.plant_state()
    assert (ps.step, ps.time, ps.z_b, ps.dz_a, ps.last_action) == (0, 0.0, 0.0, 0.0, 0.0)
    assert ps.orifice_area == ps.commanded_area == env.a_passive
    assert ps.reference_acceleration == info["reference_acceleration"]
    assert ps.reference_tire_load == info["reference_tire_load"]
    n_filter = 2 * len(comfort.weighting_sos("Wk", env.config.substeps / env.dt))
    assert ps.comfort_filter == (0.0,) * n_filter
    for k, a in enumerate((0.7, 1.5, -0.3, -0.3), start=1):
        obs, _, _, _, info = env.step(np.array([a], np.float32))
        ps = env.plant_state()
        played = min(float(np.float32(a)), 1.0)
        assert ps.step == k and ps.time == info["time"]
        assert np.array_equal(np.float32([ps.z_b, ps.z_a, ps.dz_b, ps.dz_a]), obs[6:10])
        assert ps.deflection == pytest.approx(info["deflection"], abs=1e-15)
        assert ps.orifice_area == info["orifice_area"]
        assert ps.last_action == pytest.approx(played, abs=1e-12)
        assert ps.commanded_area == pytest.approx(env.action_to_area(played), rel=1e-12)
    assert ps.orifice_area != ps.commanded_area  # the valve lags the command
    assert any(v != 0.0 for v in ps.comfort_filter)
    before = env.plant_state()
    with pytest.raises(AttributeError):
        before.z_b = 1.0  # frozen
    object.__setattr__(before, "z_b", 1.0)  # forced: the env keeps its own state
    assert env.plant_state() == ps and env.plant_state().z_b != 1.0
    env.step(np.zeros(1, np.float32))
    assert ps.step == 4 and env.plant_state().step == 5  # an earlier copy does not move


def test_sensor_noise_is_seeded_and_has_the_configured_level() -> None:
    noisy = make(road=SINE2, sensor_noise={"deflection": 1e-3, "body_acc": 0.1})
    clean = make(road=SINE2)
    acts = random_actions(999)
    rn, rc = rollout(noisy, acts, seed=2), rollout(clean, acts, seed=2)
    assert all(a[4] == b[4] for a, b in zip(rn, rc))  # true signals unaffected
    obs_n = np.array([r[0] for r in rn])
    obs_c = np.array([r[0] for r in rc])
    d = obs_n - obs_c
    assert np.std(d[:, 0]) == pytest.approx(1e-3, rel=0.1)
    assert np.std(d[:, 2]) == pytest.approx(0.1, rel=0.1)
    assert np.all(d[:, [1, 3, 4]] == 0.0)
    assert same_rows(rn, rollout(noisy, acts, seed=2))


def test_render_rgb_array_gives_an_image() -> None:
    env = gym.make("HPSQuarterCar-v0", render_mode="rgb_array", road=SINE2)
    env.reset(seed=0)
    for _ in range(10):
        env.step(np.zeros(1, np.float32))
    frame = env.render()
    assert frame.dtype == np.uint8 and frame.ndim == 3 and frame.shape[2] == 3
    assert len(np.unique(frame.reshape(-1, 3), axis=0)) > 4
    with pytest.raises(ValueError, match="render_mode"):
        make(render_mode="ansi")


def test_truncation_at_the_time_limit_only_by_default() -> None:
    env = make(duration=0.5, road={"type": "sine", "frequency": 5.0, "amplitude": 0.05})
    env.reset(seed=0)
    flags = [env.step(-np.ones(1, np.float32))[2:4] for _ in range(50)]
    assert flags[-1] == (False, True) and all(f == (False, False) for f in flags[:-1])


def test_stop_hit_termination() -> None:
    env = make(terminate_on="stop_hit", axle="rear", load="empty", stop_hit_load=0.1,
               road={"type": "sine", "frequency": 5.0, "amplitude": 0.05})
    env.reset(seed=0)
    for _ in range(1000):
        _, _, terminated, truncated, info = env.step(np.ones(1, np.float32))
        if terminated or truncated:
            break
    assert terminated
    assert abs(info["stop_force"]) > 0.1 * env.car.sprung_mass * params.G


def test_reset_info_and_step_info_share_keys() -> None:
    env = make()
    _, info = env.reset(seed=0)
    _, _, _, _, step_info = env.step(np.zeros(1, np.float32))
    assert set(step_info) == set(core.INFO_KEYS)
    assert set(core.INFO_KEYS) | {"road", "reference_acceleration", "reference_tire_load"} \
        == set(info)
    assert all(isinstance(v, float) for v in step_info.values())


def test_human_render_uses_matplotlib_lazily() -> None:
    pytest.importorskip("matplotlib")
    import matplotlib

    matplotlib.use("Agg", force=True)  # no display needed for the test
    env = make(render_mode="human", road=SINE2)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # Agg is non-interactive: pause() warns
        env.reset(seed=0)
        env.step(np.zeros(1, np.float32))
    assert env._viewer is not None
    env.close()
    assert env._viewer is None


def test_iso_road_and_reward_scale_do_not_depend_on_preview() -> None:
    """The same ISO road gives the same heights and passive reference with or without
    a road preview (the preview lengthens the simulated span, not the road)."""
    road = {"type": "iso8608", "class": "D", "speed": 10.0, "seed": 3}
    runs = []
    for preview in ((), (0.5,)):
        env = HPSQuarterCarEnv(road=road, preview=preview)
        _, info = env.reset(seed=0)
        q = [env.step(np.zeros(1, np.float32))[4]["road_height"] for _ in range(300)]
        runs.append((info["reference_acceleration"], np.array(q), env.road))
    assert runs[0][0] == runs[1][0]
    assert np.array_equal(runs[0][1], runs[1][1])
    t = (np.arange(300) + 1) * 0.01
    assert np.array_equal(runs[0][2].height(t), runs[0][1])  # what Road.height and render see


def test_reference_cache_keeps_no_road_profiles() -> None:
    env = HPSQuarterCarEnv(road={"type": "iso8608", "class": "C", "speed": 8.0})
    for seed in range(3):
        env.reset(options={"road": {"type": "iso8608", "class": "C", "speed": 8.0,
                                    "seed": 1000 + seed}})
    assert core._REFERENCE_CACHE
    from hps_gym.roads import Road

    for key in core._REFERENCE_CACHE:
        road_key = key[0]
        assert not isinstance(road_key, Road)
        parts = road_key if isinstance(road_key, tuple) else (road_key,)
        assert not any(isinstance(p, (np.ndarray, dict, Road)) for p in parts)


def test_a_bump_the_episode_never_reaches_warns_once_naming_it() -> None:
    env = HPSQuarterCarEnv()
    slow = {"type": "half_sine", "height": 0.065, "length": 0.64, "speed": 0.4}
    with pytest.warns(UserWarning, match=r"start=5 m.*speed=0.4 m/s.*duration=10 s.*flat"):
        env.reset(seed=0, options={"road": slow})
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        env.reset(seed=0, options={"road": slow})  # once per env
        fresh = HPSQuarterCarEnv()
        fresh.reset(seed=0, options={"road": dict(slow, speed=0.6)})  # reached at 8.3 s


def test_random_iso_roads_are_scored_by_their_own_passive_run_and_not_memoised() -> None:
    """Drawn-seed ISO roads: every episode's passive comfort term averages exactly -w
    (the reference is that road's passive run), and the sampler keeps no road
    (each holds its profile; a drawn seed never recurs)."""
    env = HPSQuarterCarEnv(road={"type": "iso8608", "class": ["C", "E"],
                                 "speed": {"uniform": [6.0, 14.0]}}, duration=2.0)
    seeds = set()
    for k in range(3):
        env.reset(seed=k)
        seeds.add(env.road.seed)
        rc = [env.step(np.zeros(1, np.float32))[4]["reward_comfort"]
              for _ in range(env.config.n_steps)]
        assert np.mean(rc) == pytest.approx(-1.0, rel=1e-9)
    assert len(seeds) == 3
    node = env._sampler._node
    params_ = [p for p in _walk(node) if hasattr(p, "_memo")]
    assert params_ and all(not p._memo for p in params_)


def _walk(node):
    """Every object inside a RoadSampler node tree."""
    if isinstance(node, (list, tuple)):
        for part in node:
            yield from _walk(part)
    else:
        yield node


def test_an_iso_road_repeating_within_the_episode_warns_once() -> None:
    env = HPSQuarterCarEnv(duration=30.0)
    road = {"type": "iso8608", "class": "D", "speed": 10.0, "seed": 1}  # 204.8 m period
    with pytest.warns(UserWarning, match=r"repeats every 204.8 m \(20.5 s.*duration=30 s"):
        env.reset(seed=0, options={"road": road})
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        env.reset(seed=0, options={"road": road})
        HPSQuarterCarEnv(duration=30.0).reset(seed=0, options={"road": dict(road, length=400.0)})
