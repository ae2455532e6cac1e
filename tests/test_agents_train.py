"""Training through the script: smoke runs per algorithm, reproducibility, interrupt, resume."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
TINY = ["--set", "n_envs=2", "--set", "benchmark_env=false", "--set", "eval.freq=0",
        "--set", "eval.scenarios=validation_small", "--no-progress"]
ALGO_SETS = {
    "ppo": ["--set", "hyperparameters.n_steps=64", "--set", "hyperparameters.batch_size=64",
            "--set", "hyperparameters.n_epochs=1"],
    "sac": ["--set", "hyperparameters.learning_starts=100",
            "--set", "hyperparameters.batch_size=32"],
    "td3": ["--set", "hyperparameters.learning_starts=100",
            "--set", "hyperparameters.batch_size=32"],
}


def resolved_reward(run: Path) -> dict:
    """The reward a run trained for: its config's env_kwargs.reward over the defaults."""
    import dataclasses

    from hps_gym.rewards import RewardConfig

    cfg = yaml.safe_load((run / "config.yml").read_text())["HPSQuarterCar-v0"]
    return dataclasses.asdict(RewardConfig.coerce((cfg.get("env_kwargs") or {}).get("reward")))


def _run(args: list[str], timeout: float = 120) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(ROOT / "scripts" / "train.py"), *args],
                          capture_output=True, text=True, cwd=ROOT, timeout=timeout)


@pytest.mark.parametrize("algo", ["ppo", pytest.param("sac", marks=pytest.mark.slow), "td3"])
def test_tiny_training_through_the_script(tmp_path, algo):
    out = tmp_path / "run"
    res = _run(["--config", f"configs/{algo}.yml", "--seed", "3", "--total-timesteps", "300",
                "--out", str(out), "--export", str(tmp_path / "shipped"),
                "--records", str(tmp_path / "records"), *TINY, *ALGO_SETS[algo]])
    assert res.returncode == 0, res.stderr[-3000:]
    assert (tmp_path / "shipped" / "policy.npz").exists()
    from agents.records import RECORD_FILES

    records = sorted(p.name for p in (tmp_path / "records").iterdir())
    assert records == sorted(RECORD_FILES)  # the small files only: no model, no checkpoint
    for name in RECORD_FILES:
        assert (tmp_path / "records" / name).read_bytes() == (out / name).read_bytes()
    shipped = yaml.safe_load((tmp_path / "shipped" / "agent.yml").read_text())
    assert shipped["trained_reward"]["comfort_rate_hz"] == 1000.0  # the full reward recorded
    assert shipped["trained_reward"]["tire_load"] == resolved_reward(out)["tire_load"]
    from agents.pretrained import load

    assert load(tmp_path / "shipped").name == "shipped"
    for name in ("config.yml", "command.txt", "seed.txt", "versions.yml", "model.zip",
                 "vecnormalize.pkl", "curves.csv", "curves.png", "summary.yml",
                 "export/agent.yml", "export/policy.npz", "checkpoint/state.json",
                 "best/state.json"):
        assert (out / name).exists(), name
    assert (out / "seed.txt").read_text().strip() == "3"
    assert "--total-timesteps 300" in (out / "command.txt").read_text()
    resolved = yaml.safe_load((out / "config.yml").read_text())["HPSQuarterCar-v0"]
    assert resolved["seed"] == 3 and resolved["n_timesteps"] == 300 and resolved["n_envs"] == 2
    versions = yaml.safe_load((out / "versions.yml").read_text())
    assert versions["stable-baselines3"] and versions["torch"]
    summary = yaml.safe_load((out / "summary.yml").read_text())
    assert summary["num_timesteps"] >= 300


def test_unknown_key_fails_fast_through_the_script(tmp_path):
    res = _run(["--config", "configs/ppo.yml", "--set", "hyperparameters.lerning_rate=0.1",
                "--out", str(tmp_path / "r")], timeout=60)
    assert res.returncode == 2
    assert "lerning_rate" in res.stderr
    assert not (tmp_path / "r").exists()


def _tiny_cfg(seed: int = 0, eval_freq: int = 0):
    from agents.config import load_config

    return load_config(ROOT / "configs" / "ppo.yml",
                       ["n_envs=2", "benchmark_env=false", f"eval.freq={eval_freq}",
                        "eval.scenarios=validation_small", "hyperparameters.n_steps=64",
                        "hyperparameters.batch_size=64", "hyperparameters.n_epochs=2",
                        "n_timesteps=256", "checkpoint_freq=128"], seed=seed)


def _actions(run_dir: Path) -> np.ndarray:
    from agents.pretrained import load

    rng = np.random.default_rng(5)
    obs = (rng.standard_normal((32, 6)) * [0.05, 0.3, 2.0, 20.0, 0.5, 0.2]).astype(np.float32)
    return load(run_dir).predict(obs)[0]


def test_seeded_training_is_reproducible(tmp_path):
    from agents.train import train

    train(_tiny_cfg(seed=4), tmp_path / "a")
    train(_tiny_cfg(seed=4), tmp_path / "b")
    train(_tiny_cfg(seed=5), tmp_path / "c")
    np.testing.assert_array_equal(_actions(tmp_path / "a"), _actions(tmp_path / "b"))
    assert not np.array_equal(_actions(tmp_path / "a"), _actions(tmp_path / "c"))


def test_train_calls_its_callbacks_with_every_validation_row(tmp_path):
    from agents.callbacks import read_curves
    from agents.train import train

    rows = []
    train(_tiny_cfg(eval_freq=128), tmp_path / "run", callbacks=[rows.append])
    curves = read_curves(tmp_path / "run" / "curves.csv")
    assert len(rows) == len(curves) >= 2
    assert [r["timesteps"] for r in rows] == [int(float(c["timesteps"])) for c in curves]

    class Stop(Exception):
        pass

    def stop(row):
        raise Stop(row["timesteps"])

    with pytest.raises(Stop):
        train(_tiny_cfg(), tmp_path / "stopped", callbacks=[stop])


def test_interrupt_saves_a_checkpoint_and_resume_finishes(tmp_path, monkeypatch):
    from agents import callbacks
    from agents.train import main, read_state, train

    run = tmp_path / "run"
    cfg = _tiny_cfg()
    original = callbacks.TrainingCallback._on_step

    def interrupt(self):
        if self.num_timesteps >= 192:
            raise KeyboardInterrupt
        return original(self)

    monkeypatch.setattr(callbacks.TrainingCallback, "_on_step", interrupt)
    (run).mkdir()
    (run / "config.yml").write_text(yaml.safe_dump(cfg.to_file_dict()))
    with pytest.raises(KeyboardInterrupt):
        train(cfg, run)
    state = read_state(run / "checkpoint")
    assert 192 <= state["num_timesteps"] < 256
    assert (run / "checkpoint" / state["files"]["model"]).stat().st_size > 0
    assert not [p for p in (run / "checkpoint").iterdir() if p.name.endswith(".tmp")]
    monkeypatch.setattr(callbacks.TrainingCallback, "_on_step", original)
    assert main(["--resume", str(run), "--no-progress"]) == 0
    summary = yaml.safe_load((run / "summary.yml").read_text())
    assert summary["num_timesteps"] >= 256
    assert (run / "export" / "policy.npz").exists()
