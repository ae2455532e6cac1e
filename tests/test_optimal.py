"""The semi-active ceiling (hps_gym.optimal): the model, the optimiser and the replay."""

from __future__ import annotations

import importlib.util
import subprocess
import sys

import numpy as np
import pytest

from hps_gym.optimal.scenario import make_scenario, replay_return, rollout
from hps_gym.rewards import RewardConfig

PASSIVE_PER_STEP = -(RewardConfig().comfort + RewardConfig().tire_load)
"""Return per step of the passive strut on its own road: its comfort and tire terms are
normalised by its own RMS, so each contributes minus its weight per step on average."""

BUMP = {"type": "half_sine", "height": 0.065, "length": 0.64, "speed": 5.0, "start_time": 0.2}
ROADS = {
    "bump": BUMP,
    "iso": {"type": "iso8608", "class": "D", "speed": 10.0, "seed": 3},
    "sine": {"type": "sine", "frequency": 2.0, "amplitude": 0.03},
}


def test_core_package_imports_without_casadi():
    code = ("import sys; import hps_gym, hps_gym.envs.core, hps_gym.controllers, "
            "hps_gym.optimal, hps_gym.optimal.scenario; "
            "print('casadi' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "False"


def test_missing_casadi_names_the_extra(monkeypatch):
    from hps_gym.optimal import _casadi

    monkeypatch.setitem(sys.modules, "casadi", None)
    with pytest.raises(ImportError, match=r'pip install -e "\.\[optimal\]"'):
        _casadi.casadi()


@pytest.mark.parametrize(("key", "value"), [("terminate_on", ("lift_off",)),
                                            ("action_type", "discrete")])
def test_unmodelled_env_is_rejected_by_name(key, value):
    with pytest.raises(ValueError, match=key):
        make_scenario({"duration": 0.1, key: value}, BUMP)


needs_casadi = pytest.mark.skipif(
    importlib.util.find_spec("casadi") is None,
    reason='CasADi is not installed (the optional extra: pip install -e ".[optimal]")')


@needs_casadi
@pytest.mark.parametrize("plant", ["paper", "field"])
@pytest.mark.parametrize("road", sorted(ROADS))
def test_smoothed_model_follows_the_exact_env(plant, road):
    sc = make_scenario({"plant": plant, "axle": "rear", "duration": 0.5}, ROADS[road])
    from hps_gym.optimal.model import StepModel

    model = StepModel(sc)
    for a in (-0.8, 0.0, 0.6):
        ref = rollout(sc, np.full(sc.n_steps, a))
        states, ret = model.simulate(ref.actions)
        gap = np.abs(states - ref.states).max(axis=0)
        assert gap[:2].max() < 5e-5  # positions [m]
        assert gap[2:4].max() < 5e-3  # velocities [m/s]
        assert gap[4] < 2e-3  # area / A_c (smoothed rate limit)
        assert abs(ret - ref.episode_return) < 2e-3 * abs(ref.episode_return)


@pytest.fixture(scope="module")
def ceiling():
    from hps_gym.optimal import optimal_schedule

    kwargs = {"axle": "rear", "duration": 0.6}
    return kwargs, optimal_schedule(kwargs, BUMP, seed=0, laws=("skyhook_continuous",))


@needs_casadi
def test_replaying_the_schedule_gives_its_return(ceiling):
    kwargs, res = ceiling
    assert res.actions.shape == (60, 1) and res.actions.dtype == np.float32
    assert np.all(np.abs(res.actions) <= 1.0)
    assert abs(replay_return(kwargs, BUMP, res.actions, seed=0) - res.episode_return) <= 1e-9


@needs_casadi
def test_ceiling_is_at_least_every_start(ceiling):
    _, res = ceiling
    names = [s.name for s in res.starts]
    assert names == ["passive", "best_constant", "skyhook_continuous"]
    for s in res.starts:
        assert res.episode_return >= s.start_return
    assert res.start_return("passive") == pytest.approx(PASSIVE_PER_STEP * 60, rel=1e-9)


@needs_casadi
def test_optimiser_improves_on_the_best_constant_opening(ceiling):
    _, res = ceiling
    assert res.source.startswith("optimised from")
    gain = res.episode_return - res.start_return("passive")
    assert res.episode_return > res.start_return("best_constant") + 0.05 * gain
    assert all(s.status in ("Solve_Succeeded", "Solved_To_Acceptable_Level") for s in res.starts)


@needs_casadi
def test_smoothed_objective_matches_the_replay(ceiling):
    _, res = ceiling
    gain = res.episode_return - res.start_return("passive")
    assert abs(res.model_objective - res.episode_return) < 0.01 * gain


def _mpc_episode(preview: bool, horizon: int = 8):
    import gymnasium as gym

    from hps_gym.optimal import MPC

    env = gym.make("HPSQuarterCar-v0", axle="rear", duration=0.4)
    mpc = MPC(env, horizon=horizon, preview=preview, solver="ipopt")
    obs, _ = env.reset(seed=0, options={"road": BUMP})
    total, actions = 0.0, []
    for _ in range(40):
        a, _ = mpc.predict(obs)
        actions.append(a)
        obs, r, *_ = env.step(a)
        total += r
    env.close()
    return mpc, total, np.array(actions)


@needs_casadi
@pytest.mark.parametrize("preview", [True, False])
def test_mpc_drives_the_env_better_than_passive(preview):
    mpc, total, actions = _mpc_episode(preview)
    assert actions.shape == (40, 1) and actions.dtype == np.float32
    assert np.all(np.abs(actions) <= 1.0)
    assert len(mpc.solve_times) == 40 and np.isfinite(mpc.real_time_factor)
    assert total > PASSIVE_PER_STEP * 40  # what passive scores on its own road


@needs_casadi
def test_mpc_rejects_bad_arguments():
    import gymnasium as gym

    from hps_gym.optimal import MPC

    env = gym.make("HPSQuarterCar-v0", duration=0.1)
    with pytest.raises(ValueError, match="horizon"):
        MPC(env, horizon=0)
    with pytest.raises(ValueError, match="one observation"):
        MPC(env).predict(np.zeros((2, 6)))
    from hps_gym.envs.vector import HPSQuarterCarVectorEnv

    with pytest.raises(ValueError, match="single env"):
        MPC(HPSQuarterCarVectorEnv(num_envs=2, duration=0.1))
