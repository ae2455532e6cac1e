"""sb3-contrib's CrossQ in the trainer: its batch-renormalised actor exports to numpy."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("stable_baselines3")
pytest.importorskip("sb3_contrib")



def test_crossq_export_folds_the_batch_renorm_layers(tmp_path, sensor_obs) -> None:
    import torch

    from agents.build import build_model, make_vec_env, wrap_normalize
    from agents.config import load_config
    from agents.pretrained import export_policy, load
    from agents.train import shipped_env_kwargs

    cfg = load_config("v3/crossq_paper", ["n_envs=4"])
    venv = wrap_normalize(make_vec_env(cfg, seed=0), cfg)
    model = build_model(cfg, venv, seed=0)
    gen = torch.Generator().manual_seed(0)
    with torch.no_grad():  # running statistics and weights away from their initial values
        for name, buf in model.actor.named_buffers():
            if name.endswith("ra_mean"):
                buf.copy_(torch.randn(buf.shape, generator=gen))
            elif name.endswith("ra_var"):
                buf.copy_(0.2 + torch.rand(buf.shape, generator=gen))
        for p in model.actor.parameters():
            p.add_(0.2 * torch.randn(p.shape, generator=gen))
    agent = load(export_policy(model, venv, tmp_path / "c", shipped_env_kwargs(cfg),
                               {"name": "c"}))
    obs = sensor_obs(128, seed=4)
    a, _ = model.predict(venv.normalize_obs(obs), deterministic=True)
    assert np.abs(agent.predict(obs)[0] - a).max() < 1e-5
    assert np.ptp(a) > 0.05
