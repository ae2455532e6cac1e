"""The README's plain-SB3 quickstart (scripts/sb3_quickstart.py) runs as written."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("stable_baselines3")
ROOT = Path(__file__).resolve().parents[1]


def _script():
    spec = importlib.util.spec_from_file_location("sb3_quickstart",
                                                  ROOT / "scripts" / "sb3_quickstart.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_readme_snippet_is_the_script() -> None:
    readme = (ROOT / "README.md").read_text()
    source = (ROOT / "scripts" / "sb3_quickstart.py").read_text()
    for text in ('make_vec_env("HPSQuarterCar-v0", n_envs=',
                 "env_kwargs=benchmark_env_kwargs()", "clip_obs=10.0",
                 "n_steps=256, batch_size=1024, n_epochs=5, gamma=0.98",
                 'learning_rate=3e-4, policy_kwargs={"log_std_init": -1.0}',
                 "torch.set_num_threads(1)", "200_000",
                 "hps-gym evaluate --quick --agent"):
        assert text in readme and text in source, text
    assert "n_envs=16, seed=0" in readme and '"--n-envs", type=int, default=16' in source


def test_a_short_run_trains_saves_and_loads_as_the_benchmark_reads_it(tmp_path) -> None:
    from agents.external import load_agent
    from hps_gym.analysis import benchmark_env_kwargs

    module = _script()
    model, venv, rate = module.train(timesteps=512, n_envs=2, seed=0)
    assert model.num_timesteps >= 512 and rate > 0
    assert venv.obs_rms.count > 512 and np.all(venv.obs_rms.var > 0)
    assert venv.get_attr("spec")[0].kwargs["variants"] == benchmark_env_kwargs()["variants"]
    path = module.save(model, venv, tmp_path / "run")
    assert sorted(p.name for p in path.parent.iterdir()) == ["model.zip", "vecnormalize.pkl"]
    agent = load_agent(str(path))  # finds vecnormalize.pkl beside the zip
    obs = venv.get_original_obs()
    venv.training = False
    want = model.predict(venv.normalize_obs(obs), deterministic=True)[0]
    np.testing.assert_allclose(agent.predict(obs, deterministic=True)[0], want, rtol=1e-6)
