"""agents.compiled_policy: the compiled one-observation step computes the exported policy."""

from __future__ import annotations

import numpy as np
import pytest


def _episode_obs(policy, n=120):
    import gymnasium as gym

    import hps_gym  # noqa: F401

    kw = {k: v for k, v in policy.env_kwargs.items() if k != "reward"}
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
