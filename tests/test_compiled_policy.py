"""agents.compiled_policy: the compiled one-observation step computes the exported policy."""

from __future__ import annotations

import numpy as np
import pytest


def _episode_obs(policy, n=120, **car):
    import gymnasium as gym

    import hps_gym  # noqa: F401

    kw = {k: v for k, v in {**policy.env_kwargs, **car}.items() if k != "reward"}
    env = gym.make("HPSQuarterCar-v0", **kw, duration=n * 0.01,
                   road={"type": "iso8608", "class": "E", "speed": 10.0, "seed": 1})
    obs, _ = env.reset(seed=0)
    out, done = [obs], False
    policy.reset()
    while not done:
        a, _ = policy.predict(obs)
        obs, _, terminated, truncated, _ = env.step(a)
        out.append(obs)
        done = terminated or truncated
    return np.array(out)


@pytest.mark.parametrize("name", ["distill-preview", "sensors-v2"])
def test_compiled_step_is_the_exported_policy(name):
    from agents import load_pretrained
    from agents.compiled_policy import CompiledPolicy

    exported = load_pretrained(name)
    observations = _episode_obs(exported)
    compiled = CompiledPolicy(exported)
    exported.reset()
    got = np.array([compiled.predict(o)[0] for o in observations])
    want = np.array([exported.predict(o)[0] for o in observations])
    assert got.shape == want.shape == (len(observations), 1)
    np.testing.assert_allclose(got, want, atol=1e-5)
    assert np.ptp(want) > 0.1  # the actions move, so the comparison means something


def test_episode_start_restarts_the_history_and_batches_are_refused():
    from agents import load_pretrained
    from agents.compiled_policy import CompiledPolicy

    exported = load_pretrained("distill-preview")
    assert exported.frame_stack > 1
    observations = _episode_obs(exported, n=20)
    compiled = CompiledPolicy(exported)
    for o in observations:
        compiled.predict(o)
    fresh = CompiledPolicy(exported)
    a, _ = compiled.predict(observations[3], episode_start=True)
    b, _ = fresh.predict(observations[3])
    np.testing.assert_array_equal(a, b)
    with pytest.raises(ValueError, match="one observation"):
        compiled.predict(observations[:2])


def _residual_agent(tmp_path, law, stack=3, plant="paper"):
    from agents.pretrained import load_exported, write_exported
    from hps_gym.controllers.residual import resolved_gains

    rng = np.random.default_rng(2)
    n_obs = 7  # sensors and the strut pressure
    layers = [(rng.normal(size=(16, n_obs * stack)).astype(np.float32),
               rng.normal(size=16).astype(np.float32)),
              (0.3 * rng.normal(size=(1, 16)).astype(np.float32), np.zeros(1, np.float32))]
    env_kwargs = {"observation": "sensors", "strut_pressure": True, "plant": plant}
    spec = {"law": law, "scale": 0.5, "gains": resolved_gains(law, {"plant": plant})}
    write_exported(tmp_path / law, layers, ["relu", "identity"], "tanh",
                   np.array([-1.0], np.float32), np.array([1.0], np.float32),
                   (np.zeros(n_obs * stack), np.full(n_obs * stack, 4.0), 10.0, 1e-8),
                   env_kwargs, {"residual": spec}, stack)
    return load_exported(tmp_path / law)


def _compiled_matches(exported, observations):
    """The compiled step of ``exported`` over ``observations`` equals its ``predict`` (to
    float32 rounding); returns the exported actions."""
    from agents.compiled_policy import CompiledPolicy

    compiled = CompiledPolicy(exported)
    exported.reset()
    got = np.array([compiled.predict(o)[0] for o in observations])
    want = np.array([exported.predict(o)[0] for o in observations])
    np.testing.assert_allclose(got, want, atol=1e-5)
    return want


@pytest.mark.parametrize("law", ["skyhook_on_off", "groundhook_on_off", "add", "mixed_sh_add"])
def test_compiled_residual_agent_is_the_exported_one(tmp_path, law):
    from hps_gym.controllers.residual import base_actions

    exported = _residual_agent(tmp_path, law)
    observations = _episode_obs(exported)
    want = _compiled_matches(exported, observations)
    # both openings of the law occur, and the correction moves the action off them
    base = base_actions(exported.law.base, observations)
    assert len(np.unique(base)) == 2 and np.abs(want[:, 0] - base).max() > 0.05


def test_compiled_residual_over_the_hybrid_is_the_bound_exported_one(tmp_path):
    from hps_gym.controllers.residual import base_actions

    agent = _residual_agent(tmp_path, "hybrid", plant="field")
    car = {**agent.env_kwargs, "axle": "rear", "load": "empty"}
    bound = agent.for_env(car)
    observations = _episode_obs(bound, axle="rear", load="empty")  # the car it is bound to
    assert (bound.law.base.axle, agent.law.base.axle) == ("rear", "front")
    assert bound._stack is not agent._stack  # a history of its own (frame stack 3)
    _compiled_matches(bound, observations)
    base = base_actions(bound.law.base, observations)
    assert len(np.unique(base)) > 20  # a continuous law, not two openings
    with pytest.raises(AssertionError):  # the unbound agent is another car's law
        np.testing.assert_allclose(
            base, base_actions(agent.law.base, observations), atol=1e-3)


def test_a_residual_law_the_kernel_does_not_have_is_named(tmp_path):
    from agents.compiled_policy import CompiledPolicy

    agent = _residual_agent(tmp_path, "add")
    agent.residual_spec = {**agent.residual_spec, "law": "passive"}
    with pytest.raises(ValueError, match="passive"):
        CompiledPolicy(agent)


def test_step_cost_record_of_an_exported_folder(tmp_path):
    from agents.step_cost import measure

    folder = tmp_path / "mixed_sh_add"
    _residual_agent(tmp_path, "mixed_sh_add")
    rec = measure([str(folder)])
    row = rec["agents"]["mixed_sh_add"]
    assert row["steps"] == 199 and row["max_action_difference"] < 1e-5
    for k in ("exported_us", "compiled_us"):
        assert 0.0 < row[k]["p50"] <= row[k]["p99"]
    assert 0.0 < rec["cartpole_step_us"]["p50"] and rec["load_1min"] >= 0.0
