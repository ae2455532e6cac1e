"""Classical laws on the half-truck: one quarter-car law per strut, the wheelbase-preview
feed-forward."""

from __future__ import annotations

import numpy as np
import pytest

from hps_gym.controllers import make_controller
from hps_gym.half_truck.controllers import PerStrut, WheelbasePreview, quarter_car_config
from hps_gym.half_truck.env import HPSHalfTruckEnv
from hps_gym.half_truck.rollout import episode_costs

BUMP = {"type": "half_sine", "height": 0.065, "length": 0.64, "speed": 6.0, "start": 3.0}


@pytest.mark.parametrize("key", ["skyhook_continuous", "groundhook", "hybrid", "add"])
def test_per_strut_law_is_the_quarter_car_law_on_each_block(key):
    env = HPSHalfTruckEnv(plant="field", load="empty", duration=2.0)
    obs, _ = env.reset(seed=0, options={"road": BUMP})
    rng = np.random.default_rng(1)
    rows = [obs]
    for _ in range(150):
        obs, *_ = env.step(rng.uniform(-1, 1, 2))
        rows.append(obs)
    batch = np.array(rows, dtype=np.float64)
    law = PerStrut(key, env)
    got = law.actions(batch)
    for k, axle in enumerate(("front", "rear")):
        qc_law = make_controller(key, quarter_car_config(env.config, axle))
        assert qc_law.model.car_vector.tobytes() == (env.truck.front if k == 0 else
                                                      env.truck.rear).to_vector().tobytes()
        block = batch[:, 6 * k: 6 * k + 6]
        np.testing.assert_array_equal(got[:, k], qc_law.actions(qc_law.sensors(block)))
    assert np.std(got[:, 0]) > 0 and np.std(got[:, 1]) > 0
    a, _ = law.predict(batch[10])
    assert a.shape == (2,) and a.dtype == np.float32


def test_wheelbase_preview_adds_the_feed_forward_to_the_rear_only():
    env = HPSHalfTruckEnv(plant="paper", duration=2.0, wheelbase_preview=(0.05,))
    obs, _ = env.reset(seed=0, options={"road": BUMP})
    rows = [obs]
    for _ in range(150):
        obs, *_ = env.step(np.zeros(2))
        rows.append(obs)
    batch = np.array(rows, dtype=np.float64)
    base = PerStrut("skyhook_continuous", env).actions(batch)
    ff = WheelbasePreview("skyhook_continuous", env, gain=0.7, lookahead=0.05, v_ref=0.2)
    got = ff.actions(batch)
    np.testing.assert_array_equal(got[:, 0], base[:, 0])
    rate = batch[:, env.observation_names.index("wheelbase_preview_0.05s_deflection_rate")]
    assert np.max(np.abs(rate)) > 0.2  # the front's bump reaches the preview
    np.testing.assert_allclose(got[:, 1] - base[:, 1],
                               0.7 * np.minimum(np.abs(rate) / 0.2, 1.0), atol=1e-15)
    with pytest.raises(ValueError, match="wheelbase_preview_0.1s_deflection_rate"):
        WheelbasePreview("skyhook_continuous", env, lookahead=0.1)


def test_passive_per_strut_scores_the_passive_reference():
    env = HPSHalfTruckEnv(plant="field", duration=2.0)
    costs = episode_costs(env, PerStrut("passive", env), BUMP)
    assert costs["cost"] == pytest.approx(1.5, rel=1e-9)
    assert costs["cost_tire_load_front"] == pytest.approx(0.5, rel=1e-9)


def test_fixed_openings_and_the_best_of_a_grid():
    from hps_gym.half_truck import rollout
    from hps_gym.half_truck.controllers import FixedOpenings

    env = HPSHalfTruckEnv(plant="paper", duration=2.0)
    assert episode_costs(env, FixedOpenings(0.0, 0.0), BUMP)["cost"] == pytest.approx(1.5)
    a, _ = FixedOpenings(0.5, -1.0).predict(np.zeros((3, env.observation_space.shape[0])))
    np.testing.assert_array_equal(a, np.tile(np.float32([0.5, -1.0]), (3, 1)))
    with pytest.raises(ValueError, match="rear"):
        FixedOpenings(0.0, 1.5)
    best = rollout.best_fixed(env, (BUMP,))
    costs = {fr: episode_costs(env, FixedOpenings(*fr), BUMP)["cost"] for fr in
             [(f, r) for f in rollout.OPENINGS for r in rollout.OPENINGS]}
    assert costs[best] == min(costs.values()) < 1.5
