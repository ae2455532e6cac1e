"""Optuna studies (agents.tune): search files, workers, storages, faults, multi-seed runs.

The worker tests run twice: on the SQLite default (always) and on a real PostgreSQL
server (when ``HPS_GYM_TEST_POSTGRES_URL`` is set, as ``.ci/run`` does after
``.ci/postgres.sh``; skipped otherwise).
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time
import uuid
import warnings
from datetime import datetime
from pathlib import Path

import pytest

optuna = pytest.importorskip("optuna")
pytest.importorskip("stable_baselines3")

from optuna.trial import TrialState  # noqa: E402

from agents import tune  # noqa: E402
from agents.config import ConfigError, load_config  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
PG_ENV = "HPS_GYM_TEST_POSTGRES_URL"

BASE = """\
HPSQuarterCar-v0:
  algo: ppo
  n_timesteps: 4096
  n_envs: 8
  vec_env: batched
  normalize: {norm_obs: true, norm_reward: true}
  env_kwargs: {observation: sensors, duration: 2.0}
  policy_kwargs: {net_arch: [16, 16]}
  hyperparameters: {n_steps: 64, batch_size: 128, n_epochs: 1}
  eval: {freq: 2048, scenarios: validation_small}
  checkpoint_freq: 100000
  progress_bar: false
"""

SEARCH = """\
base: base.yml
budget: {n_timesteps: 1024, eval.freq: 512}
sampler: {type: random}
pruner: {type: median, n_startup_trials: 2}
space:
  algo:
    hyperparameters.learning_rate: {type: float, low: 1.0e-4, high: 1.0e-3, log: true}
    hyperparameters.n_epochs: {type: int, low: 1, high: 2}
    policy_kwargs.net_arch: {type: categorical, choices: [[16], [8, 8]]}
"""


def _env() -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT), env.get("PYTHONPATH", "")])
    env.pop(tune.STORAGE_ENV, None)
    return env


@pytest.fixture(params=["sqlite", "postgresql"])
def storage_url(request, tmp_path) -> str:
    """A storage URL for one test: a fresh SQLite file, or the CI PostgreSQL server."""
    if request.param == "sqlite":
        return f"sqlite:///{tmp_path / 'optuna.db'}"
    url = os.environ.get(PG_ENV)
    if not url:
        pytest.skip(f"{PG_ENV} is not set: no PostgreSQL server to test against "
                    "(eval \"$(.ci/postgres.sh)\" starts one)")
    return url


def _study_name(prefix: str) -> str:
    return f"{prefix}-{uuid.uuid4().hex[:10]}"


@pytest.fixture
def search_file(tmp_path) -> Path:
    (tmp_path / "base.yml").write_text(BASE)
    path = tmp_path / "search.yml"
    path.write_text(SEARCH)
    return path


# --------------------------------------------------------------------------- search files


def test_shipped_search_files_load_with_every_group():
    for path in sorted((ROOT / "configs" / "search").glob("*.yml")):
        spec = tune.load_search(path)
        tune.check_groups(spec, list(spec.space))
        assert spec.groups and set(spec.groups) <= set(spec.space)
        study = optuna.create_study()
        trial = study.ask()
        space = spec.space
        params = {k: tune.suggest(trial, k, d) for g in space.values() for k, d in g.items()}
        cfg = tune.config_with_params(tune.base_entry(spec), space, trial.params)
        assert cfg.n_timesteps == spec.budget.get("n_timesteps", cfg.n_timesteps)
        assert params  # every distribution could be drawn


def test_search_file_errors_name_the_key(tmp_path, search_file):
    bad = {
        "nonsense: 1\n": "unknown key",
        "space:\n  algo:\n    hyperparameters.gamma: {type: float, low: 0.9}\n": "high",
        "space:\n  algo:\n    hyperparameters.gamma: {type: uniform, low: 0, high: 1}\n":
            "distribution",
        "space:\n  algo:\n    hyperparameters.gamma: {type: float, low: 0.9, high: 1, q: 2}\n":
            "q",
        "objective: {metric: eval_suite}\n": "objective.metric",
        "sampler: {type: grid}\n": "sampler.type",
    }
    for text, needle in bad.items():
        head = SEARCH if text.startswith(("objective", "sampler", "nonsense")) else \
            SEARCH.split("space:")[0]
        path = tmp_path / "bad.yml"
        path.write_text(head + text)
        with pytest.raises(ConfigError, match=needle):
            tune.load_search(path)


def test_categorical_choices_round_trip_and_config_is_validated(search_file):
    spec = tune.load_search(search_file)
    study = optuna.create_study(sampler=optuna.samplers.RandomSampler(seed=3))
    for _ in range(4):
        trial = study.ask()
        values = {k: tune.suggest(trial, k, d) for k, d in spec.space["algo"].items()}
        assert values["policy_kwargs.net_arch"] in ([16], [8, 8])
        assert isinstance(trial.params["policy_kwargs.net_arch"], str)  # stored as YAML text
        cfg = tune.config_with_params(tune.base_entry(spec), spec.space, trial.params, seed=5)
        assert cfg.policy_kwargs["net_arch"] == values["policy_kwargs.net_arch"]
        assert cfg.hyperparameters["n_epochs"] == values["hyperparameters.n_epochs"]
        assert cfg.n_timesteps == 1024 and cfg.seed == 5
        study.tell(trial, 0.0)
    with pytest.raises(ConfigError):
        tune.config_with_params(tune.base_entry(spec), spec.space,
                                {"hyperparameters.learning_rate": -1.0})


def test_score_and_storage_resolution(monkeypatch):
    row = {"val_wk_ratio": 0.8, "val_tire_ratio": 1.2, "val_stop_time_s": 0.0, "val_reward": -5}
    assert tune.score(row, {"metric": "val_wk_ratio"}) == pytest.approx(0.8)
    pen = {"metric": "val_wk_ratio", "penalties": {"val_tire_ratio": {"max": 1.0, "weight": 2}}}
    assert tune.score(row, pen) == pytest.approx(1.2)
    assert tune.score(row, {"metric": "val_reward"}) == pytest.approx(5.0)
    # the default: the benchmark objective on the validation split, maximised
    assert tune.score({**row, "val_objective": 42.0}, {}) == pytest.approx(-42.0)
    for algo in ("ppo", "sac", "td3"):
        spec = tune.load_search(algo)
        assert spec.objective.get("metric", "val_objective") == "val_objective", algo
    monkeypatch.delenv(tune.STORAGE_ENV, raising=False)
    assert tune.resolve_storage() == tune.DEFAULT_STORAGE
    monkeypatch.setenv(tune.STORAGE_ENV, "postgresql://u:p@h/db")
    assert tune.resolve_storage() == "postgresql://u:p@h/db"
    assert tune.resolve_storage("sqlite:///x.db") == "sqlite:///x.db"
    assert "p@" not in tune.redact("postgresql://u:p@h/db")


# --------------------------------------------------------------------------- two workers


def _tune_cmd(*args: str) -> list[str]:
    return [sys.executable, "-m", "agents.tune", *args]


def test_two_workers_train_into_one_study(tmp_path, search_file, storage_url, capsys):
    """Two worker processes, real training: every trial lands in the one study."""
    name = _study_name("two")
    cmd = _tune_cmd("--search", str(search_file), "--study", name, "--storage", storage_url,
                    "--n-trials", "2", "--runs-dir", str(tmp_path / "runs"),
                    "--heartbeat", "2", "--grace", "10")
    procs = [subprocess.Popen(cmd, cwd=tmp_path, env=_env(), stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, text=True) for _ in range(2)]
    outs = [p.communicate(timeout=240) for p in procs]
    for p, (_out, err) in zip(procs, outs):
        assert p.returncode == 0, err[-3000:]
    study = optuna.load_study(study_name=name, storage=tune.make_storage(storage_url, None))
    trials = study.get_trials()
    assert len(trials) == 4
    assert {t.state for t in trials} <= {TrialState.COMPLETE, TrialState.PRUNED}
    workers = {t.user_attrs["worker"] for t in trials}
    assert workers == {f"{os.uname().nodename}:{p.pid}" for p in procs}
    done = [t for t in trials if t.state == TrialState.COMPLETE]
    assert len(done) >= 2
    for t in done:
        assert 0.0 < t.value < 2.0
        assert Path(t.user_attrs["run_dir"], "curves.csv").exists()
        assert t.intermediate_values  # the pruner was fed during training
    # leaderboard and export (a file hps-gym train takes as is)
    out = tmp_path / "best.yml"
    assert tune.main(["export", "--study", name, "--storage", storage_url, "--out", str(out),
                      "--total-timesteps", "512"]) == 0
    cfg = load_config(out)
    best = study.best_trial
    assert cfg.hyperparameters["n_epochs"] == best.params["hyperparameters.n_epochs"]
    assert cfg.n_timesteps == 512 and cfg.eval["freq"] == 2048  # the base's, not the budget's
    capsys.readouterr()
    assert tune.main(["leaderboard", "--study", name, "--storage", storage_url]) == 0
    assert f"best: trial {best.number}" in capsys.readouterr().out
    # scripts/train.py (agents.train.main) resolves the exported file as is
    from agents.train import parse_args, resolve

    resolved, _ = resolve(parse_args(["--config", str(out), "--out", str(tmp_path / "re")]))
    assert resolved.to_dict() == cfg.to_dict()


# --------------------------------------------------------------------------- a killed worker

WORKER = '''
import os, pathlib, sys, time
from agents.tune import make_storage, open_study, run_worker

url, name, role, n_trials, running, killed = sys.argv[1:7]
storage = make_storage(url, heartbeat=1, grace=2, max_retry=1)
study = open_study(name, storage, {"kind": "test"})


def objective(trial):
    trial.set_user_attr("worker", f"{role}:{os.getpid()}")
    x = trial.suggest_float("x", -1.0, 1.0)
    if role == "victim":
        pathlib.Path(running).write_text(str(trial.number))
        time.sleep(600)
    time.sleep(0.2)
    # The other worker goes on until well after the victim's heartbeat went stale.
    mark = pathlib.Path(killed)
    if role == "other" and mark.exists() and time.time() - mark.stat().st_mtime > 5:
        trial.study.stop()
    return x * x


run_worker(study, objective, n_trials=int(n_trials))
'''


def test_killed_worker_loses_only_its_trial(tmp_path, storage_url):
    """SIGKILL one of two workers mid-trial: its trial becomes FAIL and is retried, the
    other worker goes on, and a restarted worker carries on with the study."""
    name = _study_name("kill")
    script = tmp_path / "worker.py"
    script.write_text(textwrap.dedent(WORKER))
    running, killed = tmp_path / "victim-running", tmp_path / "victim-killed"

    def start(role: str, n: int) -> subprocess.Popen:
        return subprocess.Popen([sys.executable, str(script), storage_url, name, role, str(n),
                                 str(running), str(killed)], cwd=tmp_path, env=_env(),
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)

    victim = start("victim", 5)
    other = start("other", 1000)
    deadline = time.monotonic() + 90
    while not running.exists():
        assert time.monotonic() < deadline, "the victim never started a trial"
        assert victim.poll() is None, victim.communicate()[1][-2000:]
        time.sleep(0.05)
    time.sleep(0.3)
    victim.send_signal(signal.SIGKILL)
    victim.wait(timeout=30)
    killed_at = datetime.now()
    killed.write_text("killed")
    victim_trial = int(running.read_text())
    restarted = start("restarted", 3)
    for p in (other, restarted):
        _out, err = p.communicate(timeout=150)
        assert p.returncode == 0, err[-3000:]

    study = optuna.load_study(study_name=name, storage=tune.make_storage(storage_url, None))
    trials = {t.number: t for t in study.get_trials()}
    assert trials[victim_trial].state == TrialState.FAIL
    assert not [t for t in trials.values() if t.state == TrialState.RUNNING]
    retried = [t for t in trials.values() if t.system_attrs.get("failed_trial") == victim_trial]
    assert len(retried) == 1 and retried[0].state == TrialState.COMPLETE
    assert retried[0].params == trials[victim_trial].params
    by_role: dict[str, list] = {}
    for t in trials.values():
        by_role.setdefault(t.user_attrs["worker"].split(":")[0], []).append(t)
    assert [t.number for t in by_role["victim"]] == [victim_trial]
    others = by_role["other"]
    assert all(t.state == TrialState.COMPLETE for t in others)
    assert any(t.datetime_start > killed_at for t in others)  # the study went on
    assert len(by_role["restarted"]) == 3
    assert all(t.state == TrialState.COMPLETE for t in by_role["restarted"])


# --------------------------------------------------------------------------- multi-seed


@pytest.mark.slow  # 72 s on 2 cores: two training runs and their evaluation report
def test_multiseed_runs_each_seed_once_and_reports(tmp_path, search_file):
    """Two seeds as two queued trials (SQLite), then the evaluation report of both runs."""
    pytest.importorskip("hps_gym.analysis.main_job")
    url = f"sqlite:///{tmp_path / 'seeds.db'}"
    name = _study_name("seeds")
    res = subprocess.run(
        _tune_cmd("seeds", "--config", str(tmp_path / "base.yml"), "--seeds", "2",
                  "--first-seed", "3", "--total-timesteps", "512", "--study", name,
                  "--storage", url, "--runs-dir", str(tmp_path / "runs"),
                  "--report", str(tmp_path / "report"), "--quick", "--controllers", "none",
                  "--no-plots"),
        cwd=tmp_path, env=_env(), capture_output=True, text=True, timeout=240)
    assert res.returncode == 0, res.stderr[-3000:]
    study = optuna.load_study(study_name=name, storage=tune.make_storage(url, None))
    trials = study.get_trials()
    assert sorted(t.user_attrs["seed"] for t in trials) == [3, 4]
    assert all(t.state == TrialState.COMPLETE for t in trials)
    for t in trials:
        run = Path(t.user_attrs["run_dir"])
        assert (run / "seed.txt").read_text().strip() == str(t.user_attrs["seed"])
        assert (run / "export").is_dir()
    md = (tmp_path / "report" / "evaluation.md").read_text()
    assert f"{name}-s3" in md and f"{name}-s4" in md
    # A worker joining the finished study has nothing left to do.
    again = subprocess.run(_tune_cmd("seeds", "--study", name, "--storage", url),
                           cwd=tmp_path, env=_env(), capture_output=True, text=True, timeout=60)
    assert again.returncode == 0, again.stderr[-2000:]
    assert len(optuna.load_study(study_name=name, storage=url).get_trials()) == 2


# study.ask() stands in for a worker's Study.optimize, which Optuna warns about with heartbeats.
@pytest.mark.filterwarnings("ignore:Heartbeat of storage is supposed:UserWarning")
def test_fail_stale_trials_queues_a_dead_workers_seed_again(tmp_path):
    """A RUNNING seed trial whose heartbeat went stale is failed and queued again (the
    storage's retry callback), through Optuna's public API and without a warning."""
    from agents.tune.seeds import fail_stale_trials

    url = f"sqlite:///{tmp_path / 'stale.db'}"
    storage = tune.make_storage(url, heartbeat=1, grace=1, max_retry=1)
    name = _study_name("stale")
    study = optuna.create_study(study_name=name, storage=storage)
    study.enqueue_trial({}, user_attrs={"seed": 7})
    trial = study.ask()  # a worker takes the seed, beats once, then dies
    trial_id = storage.get_trial_id_from_study_id_trial_number(
        storage.get_study_id_from_name(name), trial.number)
    storage.record_heartbeat(trial_id)
    fail_stale_trials(study)
    assert study.get_trials()[0].state == TrialState.RUNNING  # still within its grace period
    time.sleep(2.5)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        fail_stale_trials(study)
    assert not caught, [str(w.message) for w in caught]
    first, retry = study.get_trials()
    assert first.state == TrialState.FAIL
    assert retry.state == TrialState.WAITING and retry.user_attrs == {"seed": 7}
    without = optuna.create_study(study_name=_study_name("no-heartbeat"),
                                  storage=tune.make_storage(url, heartbeat=None))
    without.ask()
    fail_stale_trials(without)  # no heartbeats: nothing is stale
    assert without.get_trials()[0].state == TrialState.RUNNING


def test_interrupted_trial_is_queued_again_once(tmp_path, monkeypatch):
    """Ctrl-C in a trial fails it and queues one copy; a second interrupt queues no other."""
    from agents.tune.worker import _retry_interrupted

    monkeypatch.setattr("agents.tune.worker.worker_id", lambda: "me")
    storage = tune.make_storage(f"sqlite:///{tmp_path / 'int.db'}", heartbeat=None)
    study = optuna.create_study(study_name=_study_name("interrupt"), storage=storage)

    def objective(trial):
        trial.set_user_attr("worker", "me")
        trial.suggest_float("x", -1.0, 1.0)
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        tune.run_worker(study, objective, n_trials=1, max_retry=3)
    failed, queued = study.get_trials()
    assert failed.state == TrialState.FAIL and queued.state == TrialState.WAITING
    assert queued.params == failed.params
    _retry_interrupted(study, max_retry=3)
    assert len(study.get_trials()) == 2
