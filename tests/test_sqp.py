"""The fast MPC (hps_gym.optimal.sqp): the same problem as the IPOPT MPC, a few QPs a step.

Both run on CasADi's virtual machine here (``compiled=False``: no C compiler needed, the
same iterates as the compiled code), on two short episodes of the paper plant.
"""

from __future__ import annotations

import importlib.util

import numpy as np
import pytest

needs_casadi = pytest.mark.skipif(importlib.util.find_spec("casadi") is None,
                                  reason="needs the optimal extra (CasADi)")

ROADS = {
    "sine": {"type": "sine", "frequency": 2.0, "amplitude": 0.05},
    "bump": {"type": "half_sine", "height": 0.065, "length": 0.64, "speed": 5.0,
             "start_time": 0.2},
}
DURATION = 0.6
HORIZON = 10


def _episode(road: dict, **mpc_kwargs):
    import gymnasium as gym

    from hps_gym.optimal import MPC

    env = gym.make("HPSQuarterCar-v0", axle="front", load="full", duration=DURATION)
    mpc = MPC(env, horizon=HORIZON, preview=True, compiled=False, **mpc_kwargs)
    obs, _ = env.reset(seed=0, options={"road": road})
    total, done = 0.0, False
    while not done:
        a, _ = mpc.predict(obs)
        obs, r, terminated, truncated, _ = env.step(a)
        total, done = total + r, terminated or truncated
    env.close()
    return mpc, total


@needs_casadi
@pytest.mark.parametrize("road", ["bump", pytest.param("sine", marks=pytest.mark.slow)])
def test_the_fast_mpc_returns_within_2_percent_of_ipopt(road):
    """The reference is IPOPT converged at every step: with ``MPC_IPOPT``'s 60 iterations
    one step of the sine stops at the limit on some hosts (measured on an AMD EPYC host:
    return -30.00 against -28.62 converged), so the reference gets 1000 and the test
    checks that every step converged. The sine is a slow test (about 4 min on 2 cores:
    IPOPT's converged reference); the bump runs by default."""
    ipopt, j_ipopt = _episode(ROADS[road], solver="ipopt",
                              ipopt_options={"ipopt.max_iter": 1000})
    assert set(ipopt.statuses) <= {"Solve_Succeeded", "Solved_To_Acceptable_Level"}
    sqp, j_sqp = _episode(ROADS[road], solver="sqp")
    assert sqp.key == "sqp_preview" and ipopt.key == "mpc_preview"
    assert abs(j_sqp - j_ipopt) <= 0.02 * abs(j_ipopt), (j_sqp, j_ipopt)
    steps = round(DURATION / 0.01)
    assert len(sqp.solve_times) == len(sqp.step_times) == steps
    assert set(sqp.statuses) == {"Finite"}


@needs_casadi
def test_the_fused_step_is_the_stepwise_step():
    """One graph, two ways to call it: the whole step in one call, or each iteration's QP
    data in one call and the QP solved from Python (which reads the solver's status)."""
    fused, j_fused = _episode(ROADS["bump"], solver="sqp")
    stepwise, j_stepwise = _episode(ROADS["bump"], solver="sqp", fused=False)
    assert fused.problem.fused and not stepwise.problem.fused
    assert set(stepwise.statuses) == {"QP_Succeeded"}
    np.testing.assert_allclose(fused._plan[1], stepwise._plan[1], rtol=0, atol=1e-9)
    np.testing.assert_allclose(fused._plan[0], stepwise._plan[0], rtol=1e-9, atol=1e-9)
    assert j_fused == pytest.approx(j_stepwise, rel=1e-12)


@needs_casadi
def test_a_failed_fused_step_returns_the_plan_it_was_given():
    """A plan so far off that the linearisation overflows: the step reports the failure
    and hands back its input plan (the MPC then plays it, shifted)."""
    mpc, _ = _episode(ROADS["bump"], solver="sqp")
    prob = mpc.problem
    sc = mpc.scenario
    windows = mpc._windows(0)
    road = np.concatenate(list(windows), axis=1)
    states, actions = mpc._plan
    x0 = states[0]
    inv = np.array([sc.inv_a_ref, sc.inv_f_ref])
    bad = np.full_like(actions, 0.3)
    huge = states * 1e8
    step = prob.step(x0, 0.0, road, inv, huge, bad)
    assert not step.qp_success
    np.testing.assert_array_equal(step.actions, bad)
    assert np.array_equal(step.states[1:], huge[1:]) and np.array_equal(step.states[0], x0)


@needs_casadi
def test_the_fast_mpc_rejects_bad_arguments():
    import gymnasium as gym

    from hps_gym.optimal import MPC
    from hps_gym.optimal.model import StepModel
    from hps_gym.optimal.scenario import scenario_of
    from hps_gym.optimal.sqp import GaussNewtonSQP

    env = gym.make("HPSQuarterCar-v0", duration=0.1, road=ROADS["sine"])
    with pytest.raises(ValueError, match="solver='fast'"):
        MPC(env, solver="fast")
    env.reset(seed=0)
    model = StepModel(scenario_of(env, extra_steps=3))
    with pytest.raises(ValueError, match="qpsol='nope'"):
        GaussNewtonSQP(model, 2, compiled=False, qpsol="nope")
    with pytest.raises(ValueError, match="iterations=0"):
        GaussNewtonSQP(model, 2, compiled=False, iterations=0)
    with pytest.raises(ValueError, match="qpsol='osqp' cannot run in the fused step"):
        GaussNewtonSQP(model, 2, compiled=False, qpsol="osqp")
    assert not GaussNewtonSQP(model, 2, compiled=False, qpsol="osqp", fused=False).fused


@needs_casadi
def test_one_iteration_is_a_step_from_the_shifted_plan_within_the_valve_range():
    sqp, _ = _episode(ROADS["bump"], solver="sqp", iterations=1)
    states, actions = sqp._plan
    assert actions.shape == (HORIZON,) and np.all(np.abs(actions) <= 1.0)
    assert states.shape == (HORIZON + 1, sqp.problem.nx) and np.all(np.isfinite(states))


@needs_casadi
def test_the_horizon_study_tables_both_solvers(monkeypatch):
    from hps_gym.optimal.study import solve
    from hps_gym.optimal.study.cases import Case

    monkeypatch.setitem(solve.COMPILED, "on", False)
    lines = solve.horizon_study(Case("paper", "bump-5ms", "front", "full", 0.1), [2, 3],
                                ["ipopt", "sqp"])
    rows = [line.split(" | ") for line in lines[3:]]
    assert [(r[0].lstrip("| "), int(r[1])) for r in rows] == [
        ("ipopt", 2), ("ipopt", 3), ("sqp", 2), ("sqp", 3)]
    assert all(float(r[3]) > 0 and float(r[4].rstrip(" |")) > 0 for r in rows)
