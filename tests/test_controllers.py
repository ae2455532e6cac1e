"""Classical semi-active laws: switching logic, valve mapping, predict, gains file, dissipation."""

from __future__ import annotations

import math
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import hps_gym  # noqa: F401 - registers the env
from hps_gym import controllers as C
from hps_gym.params import circle_area

# Sign pattern shared by the product laws: (signal, v_rel) over the four quadrants and zero.
A = np.array([1.0, 1.0, -1.0, -1.0, 0.0, 2.0])
V = np.array([1.0, -1.0, 1.0, -1.0, 1.0, 0.0])


@pytest.fixture(scope="module")
def env():
    e = gym.make("HPSQuarterCar-v0", duration=2.0,
                 road={"type": "iso8608", "class": "D", "speed": 10.0, "seed": 1})
    yield e
    e.close()


@pytest.fixture(scope="module")
def model(env):
    return C.strut_model(env)


def _obs(env, **values: float) -> np.ndarray:
    """An observation vector with the named sensor entries set (others zero)."""
    idx = C.observation_indices(env)
    obs = np.zeros(env.observation_space.shape, dtype=np.float32)
    for name, v in values.items():
        obs[idx[name]] = v
    return obs


# --------------------------------------------------------------------------- switching logic


def test_skyhook_switching():
    # hard when the body velocity and the deflection rate have the same sign
    assert C.skyhook_on(A, V).tolist() == [True, False, False, True, False, False]


def test_groundhook_switching():
    # hard when -v_a v_rel > 0: axle moving against the deflection rate
    assert C.groundhook_on(A, V).tolist() == [False, True, True, False, False, False]


def test_add_switching():
    # hard when body acceleration and deflection rate have the same sign
    assert C.add_on(A, V).tolist() == [True, False, False, True, False, False]


def test_mixed_sh_add_selects_skyhook_below_and_add_above_crossover():
    # v_b = +1, v_rel = +1 (skyhook: hard), a_b = -1 (ADD: soft): the rules disagree
    vb, vr, acc = np.array([1.0]), np.array([1.0]), np.array([-1.0])
    assert C.skyhook_on(vb, vr)[0] and not C.add_on(acc, vr)[0]
    # a_b^2 - alpha^2 v_b^2 <= 0 (large alpha): low-frequency body motion -> skyhook
    assert C.mixed_sh_add_on(acc, vb, vr, alpha=10.0)[0]
    # > 0 (small alpha): high-frequency body motion -> ADD
    assert not C.mixed_sh_add_on(acc, vb, vr, alpha=0.1)[0]
    # on the boundary (a_b^2 = alpha^2 v_b^2) skyhook applies
    assert C.mixed_sh_add_on(acc, vb, vr, alpha=1.0)[0]


def test_continuous_skyhook_and_groundhook_forces():
    f = C.skyhook_force(A, V, 100.0)
    np.testing.assert_array_equal(f, [100.0, 0.0, 0.0, 100.0, 0.0, 0.0])
    g = C.groundhook_force(A, V, 50.0)
    np.testing.assert_array_equal(g, [0.0, 50.0, 50.0, 0.0, 0.0, 0.0])


def test_hybrid_force_interpolates_skyhook_and_groundhook():
    vb = np.array([0.3, -0.2, 0.5, 0.1])
    va = np.array([-0.4, 0.1, 0.2, 0.3])
    vr = vb - va
    np.testing.assert_allclose(C.hybrid_force(vb, va, vr, 7.0, 1.0), C.skyhook_force(vb, vr, 7.0))
    np.testing.assert_allclose(C.hybrid_force(vb, va, vr, 7.0, 0.0),
                               C.groundhook_force(va, vr, 7.0))
    mid = C.hybrid_force(vb, va, vr, 7.0, 0.25)
    np.testing.assert_allclose(mid, 0.25 * C.skyhook_force(vb, vr, 7.0)
                               + 0.75 * C.groundhook_force(va, vr, 7.0))
    assert np.all(mid >= 0.0)


@pytest.mark.parametrize("key, signal, expect_on", [
    ("skyhook_on_off", {"body_vel_est": 0.2, "deflection_rate": 0.1}, True),
    ("skyhook_on_off", {"body_vel_est": -0.2, "deflection_rate": 0.1}, False),
    ("groundhook_on_off", {"body_vel_est": 0.0, "deflection_rate": 0.1}, True),  # v_a = -0.1
    ("groundhook_on_off", {"body_vel_est": 0.3, "deflection_rate": 0.1}, False),  # v_a = 0.2
    ("add", {"body_acc": 1.0, "deflection_rate": 0.1}, True),
    ("add", {"body_acc": -1.0, "deflection_rate": 0.1}, False),
])
def test_on_off_controllers_pick_their_two_openings(env, key, signal, expect_on):
    ctl = C.make_controller(key, env, on_action=-0.8, off_action=0.9)
    action, state = ctl.predict(_obs(env, **signal))
    assert state is None
    assert action.shape == (1,) and action.dtype == np.float32
    assert action[0] == pytest.approx(-0.8 if expect_on else 0.9)


def test_mixed_sh_add_controller_uses_the_crossover(env):
    # v_b = 0.1, v_rel = 0.1 (skyhook hard), a_b = -0.5 (ADD soft); |a_b / v_b| = 5 rad/s
    obs = _obs(env, body_vel_est=0.1, deflection_rate=0.1, body_acc=-0.5)
    low = C.MixedSHADD(env, crossover_hz=5.0 / (2 * math.pi) * 1.01, on_action=-1.0,
                       off_action=1.0)
    high = C.MixedSHADD(env, crossover_hz=5.0 / (2 * math.pi) * 0.99, on_action=-1.0,
                        off_action=1.0)
    assert low.predict(obs)[0][0] == -1.0   # skyhook zone: hard
    assert high.predict(obs)[0][0] == 1.0   # ADD zone: soft


def test_continuous_skyhook_opens_fully_when_it_would_have_to_push(env):
    ctl = C.Skyhook(env, zeta=1.0)
    push = _obs(env, body_vel_est=-0.2, deflection_rate=0.1)
    assert ctl.predict(push)[0][0] == 1.0
    pull = _obs(env, body_vel_est=0.2, deflection_rate=0.1)
    assert ctl.predict(pull)[0][0] < 1.0


def test_continuous_skyhook_delivers_the_wanted_force(env, model):
    ctl = C.Skyhook(env, zeta=0.5)
    for vb, vr in ((0.05, 0.08), (-0.05, -0.08), (0.1, 0.3), (-0.1, -0.3)):
        a = ctl.predict(_obs(env, body_vel_est=vb, deflection_rate=vr))[0][0]
        want = ctl.c_sky * abs(vb)
        area = model.area(a)
        got = model.damping_force(area, vr)
        assert np.sign(got) == -np.sign(vr)  # opposes the relative motion: dissipative
        if model.a_min < area < model.a_max:
            assert abs(got) == pytest.approx(want, rel=1e-4)


# --------------------------------------------------------------------------- valve mapping


def test_action_area_round_trip_and_env_agreement(env, model):
    a = np.linspace(-1.0, 1.0, 41)
    np.testing.assert_allclose(model.action(model.area(a)), a, atol=1e-12)
    np.testing.assert_allclose(model.area(a), env.unwrapped.action_to_area(a), rtol=1e-12)
    assert model.area(-1.0) == pytest.approx(circle_area(3.75e-3))
    assert model.area(0.0) == pytest.approx(circle_area(7.5e-3))
    assert model.area(1.0) == pytest.approx(circle_area(15e-3))
    assert model.action(model.a_min / 10) == -1.0 and model.action(model.a_max * 10) == 1.0


@pytest.mark.parametrize("v", [-0.5, -0.05, 0.05, 0.5])
def test_area_for_force_inverts_the_orifice_law(model, v):
    for area in np.geomspace(model.a_min, model.a_max, 7)[1:-1]:
        force = abs(float(model.damping_force(area, v)))
        assert model.area_for_force(force, v) == pytest.approx(area, rel=1e-9)
    assert model.area_for_force(0.0, v) == model.a_max
    assert model.area_for_force(1e-3, v) == model.a_max  # below the seal friction
    # beyond the relief force: the largest opening that already saturates (or A_min)
    hard = model.area_for_force(1e12, v)
    assert model.a_min <= hard < model.a_max
    f_max = model.relief_force + model.friction * abs(v)
    assert abs(float(model.damping_force(hard, v))) == pytest.approx(
        min(f_max, abs(float(model.damping_force(model.a_min, v)))))


def test_compression_inversion_accounts_for_the_check_valve(model):
    v = -0.2
    area = 5e-5
    f = abs(float(model.damping_force(area, v)))
    expected = model.damping_constant * v * v / (area + model.check_area) ** 2 \
        + model.friction * abs(v)
    assert f == pytest.approx(expected)
    assert model.area_for_force(f, v) == pytest.approx(area)


# --------------------------------------------------------------------------- predict


@pytest.mark.parametrize("key", C.CONTROLLER_KEYS)
def test_predict_single_and_batch_agree(env, key):
    ctl = C.make_controller(key, env)
    rng = np.random.default_rng(0)
    obs = rng.normal(0, 1, (16, env.observation_space.shape[0])).astype(np.float32)
    obs[:, C.observation_indices(env)["body_vel_est"]] *= 0.2
    batch, _ = ctl.predict(obs)
    assert batch.shape == (16, 1) and batch.dtype == np.float32
    assert np.all((batch >= -1) & (batch <= 1))
    single = np.stack([ctl.predict(o)[0] for o in obs])
    np.testing.assert_array_equal(single, batch)
    assert env.action_space.contains(single[0])


def test_default_construction_for_each_class(env):
    for key, cls in C.CONTROLLERS.items():
        ctl = cls(env)
        assert ctl.key == key and isinstance(repr(ctl), str)
        assert set(ctl.gains) <= set(C.GAIN_SCHEMA.get(key, {"action": None}))
        assert ctl.predict(env.observation_space.sample())[0].shape == (1,)
    assert C.Passive(env).predict(env.observation_space.sample())[0][0] == 0.0
    assert set(C.CONTROLLERS) == set(C.CONTROLLER_KEYS) and set(C.CLASSICAL) < set(C.CONTROLLERS)
    with pytest.raises(KeyError, match="unknown controller.*valid"):
        C.make_controller("fuzzy", env)


def test_construct_from_config_mapping_and_none():
    for spec in (None, {"axle": "rear", "load": "empty"}, hps_gym.EnvConfig(axle="rear")):
        ctl = C.Skyhook(spec, zeta=0.5)
        assert ctl.c_sky > 0


def test_gains_scale_with_the_car():
    front = C.Skyhook({"axle": "front"}, zeta=1.0)
    rear = C.Skyhook({"axle": "rear"}, zeta=1.0)
    assert rear.c_sky > front.c_sky  # heavier, stiffer rear body


def test_discrete_env_gets_level_indices():
    e = gym.make("HPSQuarterCar-v0", action_type="discrete", discrete_levels=5, duration=1.0)
    ctl = C.ADD(e, on_action=-1.0, off_action=1.0)
    hard = _obs(e, body_acc=1.0, deflection_rate=0.1)
    soft = _obs(e, body_acc=-1.0, deflection_rate=0.1)
    assert ctl.predict(hard)[0] == 0 and ctl.predict(soft)[0] == 4
    batch, _ = ctl.predict(np.stack([hard, soft]))
    assert batch.tolist() == [0, 4]
    obs, _ = e.reset(seed=0)
    e.step(ctl.predict(obs)[0])
    e.close()


# --------------------------------------------------------------------------- gains file


def test_repository_gains_file_is_valid():
    gains = C.load_gains()
    assert set(gains) == set(C.GAIN_SCHEMA)
    for section, keys in C.GAIN_SCHEMA.items():
        assert set(gains[section]) == set(keys)


def test_tuned_gains_are_package_data_and_differ_from_the_defaults():
    package = Path(hps_gym.__file__).resolve().parent
    assert Path(str(C.GAINS_PATH)).resolve().parent == package / "data"
    assert C.load_gains()["hybrid"] != C.DEFAULT_GAINS["hybrid"]
    assert C.Hybrid(None).alpha == C.load_gains()["hybrid"]["alpha"]


def test_missing_package_gains_file_is_an_error(tmp_path, monkeypatch):
    from hps_gym.controllers import gains

    monkeypatch.setattr(gains, "GAINS_PATH", tmp_path / "classical_gains.yaml")
    with pytest.raises(FileNotFoundError, match="classical_gains.yaml"):
        C.load_gains()
    with pytest.raises(FileNotFoundError, match="classical_gains.yaml"):
        C.Hybrid(None)


def test_gains_file_rejects_unknown_keys_and_bad_values(tmp_path):
    f = tmp_path / "g.yaml"
    f.write_text("version: 1\ngains:\n  add:\n    on_action: -0.5\n")
    assert C.load_gains(f)["add"] == {"on_action": -0.5, "off_action": 1.0}
    assert C.ADD(None, gains_file=f).on_action == -0.5
    for text, match in (("gains:\n  add:\n    on_level: 1\n", "unknown key 'on_level'"),
                        ("gains:\n  fuzzy: {}\n", "unknown gains section"),
                        ("gains:\n  add:\n    on_action: 3\n", "must be a number in"),
                        ("gains:\n  add:\n    on_action: yes\n", "must be a number in"),
                        ("extra: 1\n", "unknown top-level"),
                        ("version: 2\n", "version")):
        f.write_text(text)
        with pytest.raises(ValueError, match=match):
            C.load_gains(f)


def test_explicit_gain_out_of_range_is_rejected():
    with pytest.raises(ValueError, match="alpha"):
        C.Hybrid(None, alpha=1.5)


# --------------------------------------------------------------------------- dissipation


@pytest.mark.parametrize("key", C.CONTROLLER_KEYS)
def test_controlled_rollout_never_adds_energy(key):
    e = gym.make("HPSQuarterCar-v0", duration=3.0,
                 road={"type": "sine", "frequency": 3.0, "amplitude": 0.05})
    ctl = C.make_controller(key, e)
    obs, _ = e.reset(seed=0)
    power = []
    areas = []
    for _ in range(300):
        obs, _, _, _, info = e.step(ctl.predict(obs)[0])
        power.append(info["damping_force"] * info["deflection_rate"])
        areas.append(info["orifice_area"])
    assert max(power) <= 0.0
    assert min(areas) >= C.strut_model(e).a_min * (1 - 1e-12)
    e.close()
