"""The reward's comfort term is the 1 kHz Wk-weighted RMS of the episode.

For each plant and every road family of the benchmark, an episode is played with
random valve commands in the vector env; the Wk-weighted RMS that its comfort terms
imply (-sum(comfort) = w n_steps (a_w,RMS / a_ref)^2) is compared with the Wk RMS of
the same episode replayed through ``physics.simulate`` at the RK4 step and weighted
offline (``hps_gym.analysis.metrics.wk_rms`` at 1 kHz over the whole record).
The acceptance is 1 %; the two use the same samples, so they agree to rounding.
"""

from __future__ import annotations

import numpy as np
import pytest

from hps_gym.analysis import rollout, suite
from hps_gym.analysis.metrics import wk_rms
from hps_gym.envs.vector import HPSQuarterCarVectorEnv
from hps_gym.rewards import RewardConfig

FAMILY_ROADS = {f: next(s for s in [*suite.evaluation_suite(seeds=1),
                                    *suite.heldout_scenarios(seeds=1)] if s.family == f)
                for f in suite.ALL_FAMILIES}


@pytest.mark.parametrize("plant", rollout.plants())
@pytest.mark.parametrize("family", suite.ALL_FAMILIES)
def test_comfort_term_is_the_1khz_wk_rms_of_the_episode(plant, family):
    scen = FAMILY_ROADS[family]
    venv = HPSQuarterCarVectorEnv(num_envs=2, plant=plant, axle=scen.axle, load=scen.load,
                                  duration=4.0)
    _, info = venv.reset(seed=[0, 1], options={"road": scen.road})
    roads = list(venv.roads)
    n = venv.config.n_steps
    actions = np.random.default_rng(7).uniform(-1.0, 1.0, (2, n))
    comfort = np.zeros(2)
    for k in range(n):
        _, _, terminated, truncated, step_info = venv.step(actions[:, k: k + 1])
        src = step_info["final_info"] if (terminated | truncated).any() else step_info
        comfort += src["reward_comfort"]
    w = RewardConfig().comfort
    rms_reward = np.sqrt(-comfort / (w * n)) * info["reference_acceleration"]
    sim = rollout.replay(venv, roads, actions)
    fs = venv.config.substeps / venv.config.dt
    assert fs == 1000.0
    for i in range(2):
        rms_1khz = wk_rms(sim["body_acc"][i][:-1], fs, 0.0)  # the samples t = 0 ... T - h
        assert rms_reward[i] == pytest.approx(rms_1khz, rel=1e-9), (plant, family, i)
        assert abs(rms_reward[i] / rms_1khz - 1.0) < 0.01  # the stated acceptance
