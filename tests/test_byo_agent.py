"""Bring your own agent: any SB3 model, exported folder or Python policy gets its rows.

A user trains with plain Stable-Baselines3 on the benchmark's training env, saves the model,
and runs ``hps-gym evaluate --quick --agent model.zip``: its rows are in summary.csv. The
same for a Python policy (``module:callable``, and the Python API); an agent that cannot
be loaded is an error (exit 2), never a skipped row.
"""

from __future__ import annotations

import csv
import textwrap
from pathlib import Path

import numpy as np
import pytest

from hps_gym.analysis import candidates, main_job

ENV_ID = "HPSQuarterCar-v0"


def _rows(folder: Path) -> dict[tuple[str, str, str], dict[str, str]]:
    with open(folder / "summary.csv", newline="") as fh:
        return {(r["controller"], r["plant"], r["family"]): r for r in csv.DictReader(fh)}


def _quick(tmp_path: Path, *agent_args: str) -> dict[tuple[str, str, str], dict[str, str]]:
    out = tmp_path / "report"
    assert main_job.main(["--quick", "--plants", "paper", "--no-plots", "--quiet", "--jobs",
                          "1", *agent_args, "--out", str(out)]) == 0
    return _rows(out)


@pytest.fixture(scope="module")
def sb3_model(tmp_path_factory):
    """PPO trained with plain SB3 on the benchmark's training env, saved as a user would."""
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import VecNormalize

    import hps_gym  # noqa: F401 - registers the env
    from hps_gym.analysis import benchmark_env_kwargs

    torch.set_num_threads(1)
    folder = tmp_path_factory.mktemp("sb3")
    venv = VecNormalize(make_vec_env(ENV_ID, n_envs=4, seed=0,
                                     env_kwargs={**benchmark_env_kwargs(), "duration": 2.0}),
                        gamma=0.98)
    model = PPO("MlpPolicy", venv, n_steps=256, batch_size=256, n_epochs=2, seed=0,
                policy_kwargs={"net_arch": [32, 32]})
    model.learn(total_timesteps=2048)
    model.save(folder / "ppo_plain.zip")
    venv.save(str(folder / "vecnormalize.pkl"))
    return folder


def test_a_plain_sb3_model_zip_gets_its_rows(sb3_model, tmp_path):
    rows = _quick(tmp_path, "--agent", str(sb3_model / "ppo_plain.zip"))
    for fam in ("sine", "bump", "iso", "heldout", "all"):
        row = rows[("agent:ppo_plain.zip", "paper", fam)]
        assert row["objective"] != "" and float(row["n_seeds"]) >= 2
    assert ("passive", "paper", "all") in rows
    text = (tmp_path / "report" / "evaluation.md").read_text()
    assert "Quick subset" in text and "agent ppo_plain.zip" in text
    assert not (tmp_path / "report" / "frontier.csv").exists()  # no sweep, no empty file


def test_the_zip_is_read_with_its_algorithm_and_normaliser(sb3_model):
    from agents.external import load_agent

    agent = load_agent(sb3_model / "ppo_plain.zip")  # vecnormalize.pkl found beside it
    assert type(agent.model).__name__ == "PPO" and agent.obs_rms is not None
    obs = np.zeros((3, 6), np.float32)
    act, _ = agent.predict(obs)
    assert act.shape == (3, 1) and np.all(np.abs(act) <= 1.0 + 1e-6)
    assert "unrecorded" in agent.describe().knows  # a bare zip does not say its training
    with pytest.raises(FileNotFoundError, match="observes 6 values.*give the env keywords"):
        load_agent(sb3_model / "ppo_plain.zip", env_kwargs={"observation": "full"})


def test_a_python_policy_by_module_and_callable(tmp_path, monkeypatch):
    (tmp_path / "my_policies.py").write_text(textwrap.dedent("""
        import numpy as np

        def half_open(obs):
            return np.full((len(obs), 1), 0.5)

        half_open.env_kwargs = {}  # the default sensors

        def unsaid(obs):
            return np.zeros((len(obs), 1))
    """))
    monkeypatch.syspath_prepend(str(tmp_path))
    rows = _quick(tmp_path, "--agent", "my_policies:half_open")
    assert rows[("agent:half_open", "paper", "all")]["objective"] != ""
    with pytest.raises(candidates.CandidateError, match="does not say what it observes"):
        candidates.load_candidate("my_policies:unsaid")
    pol = candidates.load_candidate("my_policies:unsaid", env_kwargs={})
    assert pol.key == "agent:unsaid" and pol.env_kwargs == {}


def test_the_python_api_returns_the_summary_rows():
    from hps_gym.analysis import evaluate

    rows = evaluate(lambda obs: np.ones((len(obs), 1)), name="open", env_kwargs={},
                    quick=True, plants=["paper"], families=["sine", "bump"])
    mine = {r["family"]: r for r in rows if r["controller"] == "agent:open"}
    assert set(mine) == {"sine", "bump", "all"}
    assert {r["controller"] for r in rows} >= {"passive", "best_passive", "agent:open"}
    passive = next(r for r in rows if r["controller"] == "passive" and r["family"] == "sine")
    assert passive["objective"] == 0.0


@pytest.mark.parametrize("spec", ["td4", "no/such/folder", "nomodule_xyz:act"])
def test_an_agent_that_cannot_be_loaded_is_an_error(spec, tmp_path, capsys):
    assert main_job.main(["--quick", "--agent", spec, "--out", str(tmp_path / "r"),
                          "--quiet"]) == 2
    err = capsys.readouterr().err
    assert spec in err
    assert "could not be loaded" in err or "cannot import" in err
    assert not (tmp_path / "r").exists()  # nothing half-written


def test_a_folder_that_is_no_agent_says_what_a_folder_must_contain(tmp_path):
    (tmp_path / "empty").mkdir()
    with pytest.raises(candidates.CandidateError, match="agent.yml.*config.yml"):
        candidates.load_candidate(str(tmp_path / "empty"))


def test_bad_seeds_is_an_argparse_error(capsys):
    with pytest.raises(SystemExit) as exc:
        main_job.main(["--seeds", "9"])
    assert exc.value.code == 2 and "--seeds" in capsys.readouterr().err


def test_an_sbx_model_zip_is_read_with_its_algorithm(tmp_path):
    pytest.importorskip("sbx")
    import gymnasium as gym
    from sbx import TD3

    import hps_gym  # noqa: F401 - registers the env
    from agents.external import load_agent

    model = TD3("MlpPolicy", gym.make(ENV_ID), policy_kwargs={"net_arch": [16, 16]}, seed=0)
    model.save(tmp_path / "sbx_td3.zip")
    agent = load_agent(tmp_path / "sbx_td3.zip")
    assert type(agent.model).__name__ == "TD3" and type(agent.model).__module__.startswith("sbx")
    obs = np.random.default_rng(0).standard_normal((4, 6)).astype(np.float32)
    want, _ = model.predict(obs, deterministic=True)
    got, _ = agent.predict(obs)
    assert np.allclose(got, want, atol=1e-6)
