"""The no-preview MPC's road prediction (hps_gym.optimal.road_prediction): held flat, a
constant or decaying rate, or an AR(2) fit of the road driven; and the MPC is given exactly
that, from the road under the tire now and behind it."""

from __future__ import annotations

import importlib.util
import math

import numpy as np
import pytest

needs_casadi = pytest.mark.skipif(importlib.util.find_spec("casadi") is None,
                                  reason="needs the optimal extra (CasADi)")

SINE = {"type": "sine", "frequency": 2.0, "amplitude": 0.05}


def test_the_decaying_rate_lies_between_holding_the_road_and_a_constant_rate():
    from hps_gym.optimal.road_prediction import extrapolated_road

    s = np.linspace(0.0, 0.2, 21)
    flat = extrapolated_road(0.03, 0.4, s, 0.0)
    line = extrapolated_road(0.03, 0.4, s, math.inf)
    decay = extrapolated_road(0.03, 0.4, s, 0.05)
    np.testing.assert_array_equal(flat, np.stack([np.full(21, 0.03), np.zeros(21)], -1))
    np.testing.assert_allclose(line[:, 0], 0.03 + 0.4 * s, rtol=0, atol=1e-15)
    np.testing.assert_array_equal(line[:, 1], 0.4)
    assert np.all(flat[1:, 0] < decay[1:, 0]) and np.all(decay[1:, 0] < line[1:, 0])
    # the height's slope is the predicted rate, and the rise is bounded by rate * tau
    np.testing.assert_allclose(np.gradient(decay[:, 0], s)[1:-1], decay[1:-1, 1], rtol=1e-2)
    far = extrapolated_road(0.03, 0.4, np.array([10.0]), 0.05)
    assert far[0, 0] == pytest.approx(0.03 + 0.4 * 0.05) and far[0, 1] == pytest.approx(0.0)
    # a large tau tends to the constant rate, a small one to the held road
    np.testing.assert_allclose(extrapolated_road(0.03, 0.4, s, 1e6), line, atol=1e-7)
    np.testing.assert_allclose(extrapolated_road(0.03, 0.4, s, 1e-9)[1:], flat[1:], atol=1e-9)


def test_the_ar2_fit_predicts_a_sine_and_falls_back_to_its_prior():
    from hps_gym.optimal.road_prediction import (
        ar2_coefficients,
        ar2_road,
        decaying_rate_coefficients,
    )

    dt, w = 0.01, 2 * math.pi * 3.4
    t = np.arange(-50, 1) * dt
    prior = decaying_rate_coefficients(dt, 0.1)
    np.testing.assert_allclose(prior, [1 + math.exp(-0.1), -math.exp(-0.1)])
    exact = np.array([2 * math.cos(w * dt), -1.0])
    np.testing.assert_allclose(ar2_coefficients(0.035 * np.sin(w * t), prior, 1e-6), exact,
                               atol=1e-4)
    # the ridge pulls the fit from the data's coefficients towards the prior
    gaps = [np.abs(ar2_coefficients(0.035 * np.sin(w * t), prior, r) - exact).max()
            for r in (1e-4, 1e-2, 1.0)]
    assert gaps[0] < gaps[1] < gaps[2]
    np.testing.assert_allclose(ar2_coefficients(0.035 * np.sin(w * t), prior, 1e6), prior,
                               atol=1e-5)
    s = np.linspace(0.0, 0.2, 41)
    pred = ar2_road(0.035 * np.sin(w * t), 0.035 * w, s, dt, 0.1, ridge=1e-6)
    np.testing.assert_allclose(pred[:, 0], 0.035 * np.sin(w * s), atol=2e-3)
    np.testing.assert_allclose(pred[:, 1], 0.035 * w * np.cos(w * s), atol=0.1 * 0.035 * w)
    # a flat road carries no information: the prior predicts (a constant level stays)
    np.testing.assert_allclose(ar2_coefficients(np.zeros(51), prior), prior, atol=1e-9)
    flat = ar2_road(np.full(51, 0.02), 0.0, s, dt, 0.1)
    np.testing.assert_allclose(flat, np.stack([np.full(41, 0.02), np.zeros(41)], -1),
                               atol=1e-12)
    # a growing oscillation would be extrapolated without bound: the prior instead
    grow = 1e-3 * 1.2 ** np.arange(51) * np.cos(0.5 * np.arange(51))
    np.testing.assert_array_equal(ar2_coefficients(grow, prior), prior)


@needs_casadi
@pytest.mark.parametrize("tau, window", [(0.0, 0), (0.05, 0), (math.inf, 0), (0.1, 30)])
@pytest.mark.parametrize("ridge", [1e-3])
def test_the_no_preview_mpc_is_given_the_road_now_and_behind_only(tau, window, ridge):
    import gymnasium as gym

    from hps_gym.optimal import MPC
    from hps_gym.optimal.road_prediction import ar2_road, extrapolated_road

    env = gym.make("HPSQuarterCar-v0", duration=0.3, road=SINE)
    mpc = MPC(env, horizon=4, preview=False, compiled=False, road_tau=tau,
              road_window=window, road_ridge=ridge)
    obs, _ = env.reset(seed=0)
    for _ in range(7):
        obs, *_ = env.step(mpc.predict(obs)[0])
    k = env.unwrapped.plant_state().step
    sc = mpc.scenario
    m = 2 * sc.substeps
    height, rate = sc.tire_road[k * m]
    assert rate != 0.0  # a sine: the rate is there to extrapolate
    windows = mpc._windows(k)
    assert windows.shape == (4, m + 1, 2)
    s = (np.arange(4)[:, None] + np.arange(m + 1)[None] / m) * sc.config.dt
    if window:
        driven = sc.tire_road[max(0, k - window) * m: k * m + 1: m, 0]
        assert driven.size == k + 1 and driven[-1] == height
        np.testing.assert_allclose(windows, ar2_road(driven, rate, s, sc.config.dt, tau, ridge),
                                   rtol=1e-12, atol=1e-15)
        np.testing.assert_allclose(windows[0, 0], [height, rate], rtol=1e-12)
        assert mpc.key == "sqp_ar2"
    else:
        np.testing.assert_allclose(windows, extrapolated_road(height, rate, s, tau),
                                   rtol=1e-12, atol=1e-15)
        np.testing.assert_array_equal(windows[0, 0], [height, rate if tau > 0 else 0.0])
        assert mpc.key == ("sqp_flat" if tau == 0 else "sqp_rate")
    env.close()


@needs_casadi
@pytest.mark.parametrize("kwargs, words", [
    ({"preview": False, "road_tau": -0.1}, ["road_tau=-0.1", ">= 0"]),
    ({"preview": False, "road_tau": float("nan")}, ["road_tau=nan"]),
    ({"preview": True, "road_tau": 0.1}, ["road_tau=0.1", "without preview"]),
    ({"preview": False, "road_window": 2.5}, ["road_window=2.5", "whole number"]),
    ({"preview": False, "road_window": -3}, ["road_window=-3"]),
    ({"preview": True, "road_window": 30}, ["road_window=30", "without preview"]),
    ({"preview": False, "road_window": 30, "road_ridge": -1.0}, ["road_ridge=-1.0"]),
])
def test_a_bad_road_tau_is_named(kwargs, words):
    import gymnasium as gym

    from hps_gym.optimal import MPC

    env = gym.make("HPSQuarterCar-v0", duration=0.1, road=SINE)
    with pytest.raises(ValueError) as err:
        MPC(env, compiled=False, **kwargs)
    for w in words:
        assert w in str(err.value)


def test_the_recipe_checks_its_teacher_road_tau():
    from agents.config import ConfigError
    from agents.distill.config import recipe_from_mapping

    base = {"env_kwargs": {"observation": "sensors"}, "rounds": 1, "beta": [1.0]}
    ok = recipe_from_mapping({**base, "teacher": {"preview": False, "road_tau": math.inf}})
    assert ok.teacher.road_tau == math.inf
    for teacher in ({"preview": False, "road_tau": -1.0}, {"preview": True, "road_tau": 0.1},
                    {"preview": False, "road_tau": float("nan")}):
        with pytest.raises(ConfigError, match="teacher.road_tau"):
            recipe_from_mapping({**base, "teacher": teacher})
    for teacher in ({"preview": False, "road_window": -1}, {"preview": True, "road_window": 5},
                    {"preview": False, "road_window": 1.5}):
        with pytest.raises(ConfigError, match="teacher.road_window"):
            recipe_from_mapping({**base, "teacher": teacher})


def test_the_road_model_study_picks_the_best_mean_and_renders_it():
    from agents.distill.road_model import pick, render

    rows = [{"plant": p, "family": f, "case": f"{p} {f} {i}", "law": "x",
             "law_objective": 10.0 + i, "teacher": {"hold": -5.0 + i, "rate 0.1": 12.0 + i,
                                                    "ar2 50 0.01": 12.5 + i}}
            for p in ("field", "paper") for f in ("bump", "sine") for i in range(3)]
    result = pick(rows)
    assert result["pick"] == "ar2 50 0.01"
    assert result["mean"] == {"hold": -4.0, "rate 0.1": 13.0, "ar2 50 0.01": 13.5}
    assert result["per_plant_family"]["paper sine"] == {
        "n": 3, "law": 11.0, "hold": -4.0, "rate 0.1": 13.0, "ar2 50 0.01": 13.5}
    lines = render({**result, "rows": rows})
    assert lines[2] == "| best law | +11.00 | +11.00 | +11.00 | +11.00 | +11.00 |"
    assert lines[5] == "| **ar2 50 0.01** | +13.50 | +13.50 | +13.50 | +13.50 | +13.50 |"
    assert render({**result, "rows": rows}, what="teacher")[0].startswith("| teacher | ")


def test_the_horizon_study_varies_only_the_picked_road_model_s_horizon():
    from agents.distill.road_model import HORIZONS, MODELS, STUDIES

    assert STUDIES == {"road": MODELS, "horizon": HORIZONS}
    assert [v["horizon"] for v in HORIZONS.values()] == [20, 40, 80]
    for v in HORIZONS.values():
        assert {k: x for k, x in v.items() if k != "horizon"} == MODELS["ar2 100 0.001"]


def test_the_road_model_study_names_an_unknown_plant(capsys):
    from agents.distill.road_model import main

    with pytest.raises(SystemExit):
        main(["--plants", "field,moon", "--out", "unused.json"])
    assert "moon" in capsys.readouterr().err


def test_the_shipped_ar_road_model_is_the_study_s_pick_and_the_recipe_s_teacher():
    import json
    from pathlib import Path

    from agents.distill.config import load_recipe
    from agents.distill.road_model import MODELS
    from hps_gym.optimal.road_prediction import AR_ROAD

    root = Path(__file__).resolve().parents[1]
    study = json.loads((root / "docs" / "agents" / "distill" / "road_model.json").read_text())
    assert MODELS[study["pick"]] == AR_ROAD
    teacher = load_recipe("distill/mpc_sensors_ar").teacher
    assert {k: getattr(teacher, k) for k in AR_ROAD} == AR_ROAD and not teacher.preview


def test_the_study_s_laws_are_the_validation_best_laws():
    import json
    from pathlib import Path

    from agents.distill.road_model import LAWS

    laws = Path(__file__).resolve().parents[1] / "docs" / "agents" / "distill" / \
        "mpc-sensors-ar" / "laws.json"
    assert json.loads(laws.read_text())["best_law"] == LAWS
