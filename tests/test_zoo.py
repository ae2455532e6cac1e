"""rl-baselines3-zoo trains HPSQuarterCar-v0 from the files in configs/zoo/.

The zoo (extra ``zoo``) reads its own hyperparameter format: the keys it knows
(n_timesteps, n_envs, normalize, env_kwargs, policy, policy_kwargs as a Python
expression, noise_type / noise_std, lin_<x> schedules) and passes every other
key to the algorithm. configs/zoo/<algo>.yml carry the settings of
configs/<algo>.yml in that format; the first test keeps the two in step.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
ENV_ID = "HPSQuarterCar-v0"
ALGOS = ("ppo", "sac", "td3")

pytest.importorskip("rl_zoo3", reason="extra 'zoo' not installed")


def _zoo(algo: str) -> dict:
    return yaml.safe_load((ROOT / "configs" / "zoo" / f"{algo}.yml").read_text())[ENV_ID]


def _ours(algo: str) -> dict:
    return yaml.safe_load((ROOT / "configs" / f"{algo}.yml").read_text())[ENV_ID]


def _policy_kwargs(text: str) -> dict:
    import torch.nn as nn

    return eval(text, {"dict": dict, "nn": nn})  # noqa: S307 - the zoo evaluates it the same way


@pytest.mark.parametrize("algo", ALGOS)
def test_the_zoo_file_carries_the_settings_of_our_config(algo) -> None:
    import torch.nn as nn

    from agents.config import load_config
    from hps_gym.analysis import benchmark_env_kwargs

    zoo, ours = _zoo(algo), _ours(algo)
    for key in ("n_timesteps", "n_envs", "normalize", "policy"):
        assert zoo[key] == ours[key], key
    # both train on the benchmark's training env: ours as env variants of the vector env,
    # the zoo's single envs drawing a variant per episode
    resolved = load_config(algo)
    assert ours["benchmark_env"] is True
    assert zoo["env_kwargs"] == {**resolved.env_kwargs, "variants": resolved.env_variants}
    assert zoo["env_kwargs"] == {"observation": "sensors", **benchmark_env_kwargs()}
    hyper = dict(ours["hyperparameters"])
    lr = hyper.pop("learning_rate")
    if isinstance(lr, dict):
        assert lr["schedule"] == "linear" and zoo["learning_rate"].startswith("lin_")
        assert float(zoo["learning_rate"][len("lin_"):]) == lr["initial"]
    else:
        assert zoo["learning_rate"] == lr
    noise = hyper.pop("action_noise", None)
    if noise is not None:
        assert (zoo["noise_type"], zoo["noise_std"]) == (noise["type"], noise["sigma"])
    for key, value in hyper.items():
        assert zoo[key] == value, key
    known = {"n_timesteps", "n_envs", "normalize", "env_kwargs", "policy", "policy_kwargs",
             "learning_rate", "noise_type", "noise_std"}
    assert set(zoo) - known == set(hyper)  # nothing the algorithm would not accept
    pk, ours_pk = _policy_kwargs(zoo["policy_kwargs"]), dict(ours["policy_kwargs"])
    activation = ours_pk.pop("activation_fn")
    assert pk.pop("activation_fn") is getattr(nn, {"tanh": "Tanh", "relu": "ReLU"}[activation])
    assert pk == ours_pk


def _train(algo: str, tmp_path: Path, steps: int) -> Path:
    cmd = [sys.executable, "-m", "rl_zoo3.train", "--algo", algo, "--env", ENV_ID,
           "--gym-packages", "hps_gym", "-conf", str(ROOT / "configs" / "zoo" / f"{algo}.yml"),
           "-n", str(steps), "-f", "logs", "--seed", "0", "--num-threads", "1",
           "--eval-freq", "-1"]
    run = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stdout[-2000:] + run.stderr[-3000:]
    return tmp_path / "logs" / algo / f"{ENV_ID}_1"


@pytest.mark.parametrize("algo, steps", [  # the off-policy two: 61 s on 2 cores, slow
    ("ppo", 2048), pytest.param("sac", 2400, marks=pytest.mark.slow),
    pytest.param("td3", 2400, marks=pytest.mark.slow)])
def test_the_zoo_trains_and_saves_a_model(algo, steps, tmp_path) -> None:
    import pickle

    import stable_baselines3 as sb3

    run = _train(algo, tmp_path, steps)
    model = getattr(sb3, algo.upper()).load(run / f"{ENV_ID}.zip", device="cpu")
    assert model.num_timesteps >= steps
    assert model.observation_space.shape == (6,) and model.action_space.shape == (1,)
    if algo != "ppo":  # gradient steps were taken after learning_starts
        assert model._n_updates > 0
    with open(run / ENV_ID / "vecnormalize.pkl", "rb") as fh:
        norm = pickle.load(fh)
    assert norm.obs_rms.count > steps  # VecNormalize saw every transition
    assert len(list(run.glob("*.monitor.csv"))) == _zoo(algo)["n_envs"]  # n_envs from the file
    if algo == "ppo":  # the zoo's log folder is a way into the benchmark
        _evaluate_the_zoo_folder(run.parent, tmp_path)


def _evaluate_the_zoo_folder(folder: Path, tmp_path: Path) -> None:
    import csv

    from agents.external import load_zoo
    from hps_gym.analysis import main_job

    agent = load_zoo(folder)  # the algorithm folder: its latest run
    assert agent.env_kwargs["observation"] == "sensors" and agent.obs_rms is not None
    assert "rl-baselines3-zoo" in agent.describe().knows
    out = tmp_path / "report"
    assert main_job.main(["--quick", "--plants", "field", "--families", "sine", "--no-plots",
                          "--quiet", "--jobs", "1", "--agent", str(folder), "--out",
                          str(out)]) == 0
    with open(out / "summary.csv", newline="") as fh:
        rows = {(r["controller"], r["family"]): r for r in csv.DictReader(fh)}
    assert rows[(f"agent:{folder.name}", "sine")]["objective"] != ""
