"""Training throughput: env steps per second while Stable-Baselines3 learns.

``hps-gym bench --training`` times ``model.learn`` of PPO, SAC and TD3 in four groups
of setups: (a) SB3 as its docs show on HPSQuarterCar-v0, (b) the same on a
classic-control peer, (c) the shipped configs as ``hps-gym train`` builds them
(default reward), (d) the shipped configs with throughput knobs set.
:func:`bench_training` measures them (table rows); ``hps_gym.bench.training_report``
renders the rows as the marked training section of docs/benchmarks.md;
:func:`run_training` does both, printing progress and rewriting only that section.
"""

from __future__ import annotations

import gc
import math
import os
import platform
import statistics
import time
from collections.abc import Callable, Mapping, Sequence
from importlib.metadata import version
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
import stable_baselines3 as sb3
import torch
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.env_util import make_vec_env as sb3_make_vec_env

from hps_gym.bench.machine import loadavg, machine_meta
from hps_gym.bench.markdown import splice_training
from hps_gym.bench.training_report import training_section
from hps_gym.files import write_atomic

from .build import build_model, make_vec_env, wrap_normalize
from .config import config_path, load_config, read_yaml

__all__ = ["EXPLORE", "FULL_BUDGET", "PEERS", "QUICK_BUDGET", "TrainBudget", "TrainSetup",
           "add_ratios", "bench_training", "budget_line", "run_training", "summarise",
           "training_setups"]

PEERS = {"ppo": "CartPole-v1", "sac": "Pendulum-v1", "td3": "Pendulum-v1"}
"""Classic-control peer of each algorithm (SAC and TD3 need a Box action space)."""

DOCS_N_ENVS = 8
"""``make_vec_env(env_id, n_envs=8)`` of the "SB3 as its docs show" rows."""

EXPLORE: dict[str, tuple[tuple[str, ...], ...]] = {
    "ppo": (("n_envs=16",), ("n_envs=256",), ("hyperparameters.batch_size=4096",),
            ("torch_threads=2",), ("policy_kwargs.net_arch={pi: [32, 32], vf: [32, 32]}",),
            ("n_envs=256", "hyperparameters.batch_size=8192")),
    "sac": (("n_envs=64",), ("n_envs=256",), ("hyperparameters.train_freq=4",),
            ("hyperparameters.batch_size=64",), ("torch_threads=2",),
            ("policy_kwargs.net_arch=[64, 64]",),
            ("n_envs=256", "policy_kwargs.net_arch=[64, 64]")),
}
EXPLORE["td3"] = EXPLORE["sac"]
"""``hps-gym train --set`` overrides of the shipped config explored in group (d)."""


class TrainBudget(NamedTuple):
    """Env steps per training measurement.

    Attributes:
        on_policy: PPO steps (SB3 rounds up to whole rollouts).
        off_policy: SAC/TD3 steps after the untimed ``learning_starts`` phase.
        min_vector_steps: SAC/TD3 measure at least this many steps of the vector env.
        ppo_n_steps: PPO's ``n_steps`` (quick mode only; None: as configured).
        learning_starts: SAC/TD3 ``learning_starts`` (quick mode only; None: as configured).
        collect_garbage: ``gc.collect()`` before each timed call.
        max_wall: SAC/TD3 timed calls stop at the first vector step after this many
            seconds (None: no cap); PPO always completes its rollouts.
    """

    on_policy: int
    off_policy: int
    min_vector_steps: int
    ppo_n_steps: int | None = None
    learning_starts: int | None = None
    collect_garbage: bool = True
    max_wall: float | None = None


FULL_BUDGET = TrainBudget(on_policy=16_384, off_policy=3_000, min_vector_steps=64,
                          max_wall=20.0)
"""The budget of ``--training``."""
QUICK_BUDGET = TrainBudget(on_policy=128, off_policy=32, min_vector_steps=2, ppo_n_steps=8,
                           learning_starts=32, collect_garbage=False)
"""The tiny budget of ``--training-quick`` and of the warm-up (a test, not a measurement)."""


class TrainSetup(NamedTuple):
    """One measured training setup.

    Attributes:
        algo: ``ppo``, ``sac`` or ``td3`` (always the same SB3 class).
        group: ``a`` SB3 as its docs show on HPSQuarterCar-v0, ``b`` the same on the
            peer env, ``c`` the shipped config as ``hps-gym train`` builds it (default
            reward), ``d`` the shipped config with ``overrides``.
        env_id: Gymnasium id of the env.
        overrides: ``hps-gym train --set`` strings (group d).
    """

    algo: str
    group: str
    env_id: str = "HPSQuarterCar-v0"
    overrides: tuple[str, ...] = ()

    @property
    def label(self) -> str:
        """Short name of the setup for the tables."""
        if self.group in ("a", "b"):
            return f"({self.group}) SB3 docs, {self.env_id}"
        if not self.overrides:
            return f"(c) configs/{self.algo}.yml"
        return "(d) " + ", ".join(f"`{o}`" for o in self.overrides)


def training_setups(algos: tuple[str, ...] = ("ppo", "sac", "td3")) -> list[TrainSetup]:
    """The setups of ``--training`` in run order: per algorithm a, b, c, then each d."""
    out = []
    for algo in algos:
        out += [TrainSetup(algo, "a"), TrainSetup(algo, "b", PEERS[algo]), TrainSetup(algo, "c")]
        out += [TrainSetup(algo, "d", overrides=o) for o in EXPLORE[algo]]
    return out


def budget_overrides(algo: str, budget: TrainBudget) -> dict[str, int]:
    """Hyperparameters a (quick) budget sets, as dotted config keys."""
    key, value = ("n_steps", budget.ppo_n_steps) if algo == "ppo" else \
        ("learning_starts", budget.learning_starts)
    return {} if value is None else {f"hyperparameters.{key}": value}


def build_docs_model(setup: TrainSetup, budget: TrainBudget) -> Any:
    """``Algo("MlpPolicy", make_vec_env(env_id, n_envs=8), seed=0)``, SB3's defaults.

    torch runs one thread (``torch.set_num_threads(1)``), like the shipped configs.
    """
    import hps_gym  # noqa: F401  (registers HPSQuarterCar-v0)

    torch.set_num_threads(1)
    env = sb3_make_vec_env(setup.env_id, n_envs=DOCS_N_ENVS)
    extra = {k.split(".")[1]: v for k, v in budget_overrides(setup.algo, budget).items()}
    return getattr(sb3, setup.algo.upper())("MlpPolicy", env, seed=0, **extra)


def build_config_model(setup: TrainSetup, budget: TrainBudget) -> Any:
    """The shipped config built as ``hps-gym train`` builds it, with the env's default reward.

    ``env_kwargs.reward`` is removed from ``configs/<algo>.yml``, the overrides are
    applied by ``load_config``, then torch threads, vector env, VecNormalize and
    model come from the functions ``hps-gym train`` calls.
    """
    data = read_yaml(config_path(setup.algo))
    data.get("env_kwargs", {}).pop("reward", None)
    extra = [f"{k}={v}" for k, v in budget_overrides(setup.algo, budget).items()]
    cfg = load_config(data=data, overrides=[*setup.overrides, *extra])
    torch.set_num_threads(cfg.torch_threads)
    venv = wrap_normalize(make_vec_env(cfg, seed=cfg.seed), cfg)
    return build_model(cfg, venv, seed=cfg.seed)


def grad_steps_per_1k(model: Any) -> float:
    """Gradient steps per 1000 env steps of a PPO, SAC or TD3 model's settings."""
    if hasattr(model, "n_epochs"):  # on-policy: n_epochs passes over each rollout
        rollout = model.n_steps * model.n_envs
        return 1000.0 * model.n_epochs * math.ceil(rollout / model.batch_size) / rollout
    per = model.train_freq.frequency * model.n_envs
    grads = per if model.gradient_steps < 0 else model.gradient_steps
    return 1000.0 * grads / per


def net_name(model: Any) -> str:
    """The policy's hidden layers, e.g. ``64-64`` or ``pi 64-64, vf 64-64``."""
    arch = model.policy.net_arch
    if isinstance(arch, dict):
        return ", ".join(f"{k} {'-'.join(map(str, v))}" for k, v in arch.items())
    return "-".join(map(str, arch))


class StopAfter(BaseCallback):
    """Stops ``learn`` at its first step after ``seconds`` (None: never)."""

    def __init__(self, seconds: float | None) -> None:
        super().__init__()
        self.seconds = math.inf if seconds is None else seconds

    def _on_training_start(self) -> None:
        self.deadline = time.perf_counter() + self.seconds

    def _on_step(self) -> bool:
        return time.perf_counter() < self.deadline


def measure_learn(model: Any, algo: str, budget: TrainBudget) -> dict[str, float]:
    """Env steps, wall and process CPU seconds of one timed ``model.learn``.

    SAC and TD3 first learn untimed through ``learning_starts`` and their first
    gradient step; the timed call then continues (``reset_num_timesteps=False``)
    and stops early at ``budget.max_wall`` (``capped``). PPO learns from its fresh
    model (the first rollout included).

    Args:
        model: A fresh SB3 model.
        algo: ``ppo``, ``sac`` or ``td3``.
        budget: The step budget.

    Returns:
        ``steps``, ``wall``, ``cpu`` (seconds), ``load`` (1-minute load average at
        the start) and ``capped`` (the time cap ended the call).
    """
    on_policy = algo == "ppo"
    callback = None if on_policy else StopAfter(budget.max_wall)
    if on_policy:
        goal = budget.on_policy
    else:
        model.learn(model.learning_starts + model.n_envs * model.train_freq.frequency)
        goal = max(budget.off_policy, budget.min_vector_steps * model.n_envs)
    if budget.collect_garbage:
        gc.collect()
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else math.nan
    n0 = model.num_timesteps
    t0, c0 = time.perf_counter(), time.process_time()
    model.learn(goal, reset_num_timesteps=on_policy, callback=callback)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    steps = model.num_timesteps - n0
    return {"steps": steps, "wall": wall, "cpu": cpu, "load": load, "capped": steps < goal}


def run_setup(setup: TrainSetup, budget: TrainBudget) -> dict[str, Any]:
    """Build, measure and close one setup; its settings and one measurement."""
    build = build_docs_model if setup.group in ("a", "b") else build_config_model
    model = build(setup, budget)
    out = {"cars": model.n_envs, "threads": torch.get_num_threads(), "net": net_name(model),
           "batch": model.batch_size, "grads_per_1k": grad_steps_per_1k(model)}
    out.update(measure_learn(model, setup.algo, budget))
    model.env.close()
    return out


def summarise(setup: TrainSetup, runs: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
    """One table row from the rounds of a setup (medians of steps/s over the rounds)."""
    sps = [r["steps"] / r["wall"] for r in runs]
    cpu_sps = [r["steps"] / r["cpu"] for r in runs]
    first = runs[0]
    return {"setup": setup, "label": setup.label, "algo": setup.algo, "group": setup.group,
            "env_id": setup.env_id, **{k: first[k] for k in ("cars", "threads", "net", "batch",
                                                          "grads_per_1k")},
            "steps": statistics.median(r["steps"] for r in runs),
            "wall": statistics.median(r["wall"] for r in runs),
            "cpu": statistics.median(r["cpu"] for r in runs),
            "load": statistics.median(r["load"] for r in runs),
            "sps": statistics.median(sps), "sps_min": min(sps), "sps_max": max(sps),
            "cpu_sps": statistics.median(cpu_sps), "cpu_sps_min": min(cpu_sps),
            "cpu_sps_max": max(cpu_sps), "rounds": len(runs),
            "capped": any(r.get("capped", False) for r in runs)}


def add_ratios(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Set each row's ``vs_a`` / ``cpu_vs_a``: its steps/s over its algorithm's row (a)."""
    ref = {r["algo"]: r for r in rows if r["group"] == "a"}
    for r in rows:
        a = ref[r["algo"]]
        r["vs_a"] = r["sps"] / a["sps"]
        r["cpu_vs_a"] = r["cpu_sps"] / a["cpu_sps"]
    return rows


def warm_up_training() -> None:
    """One short learn of each kind of setup, so no measurement pays first-call costs."""
    for setup in (TrainSetup("ppo", "a"), TrainSetup("ppo", "c"), TrainSetup("sac", "a"),
                  TrainSetup("sac", "c")):
        run_setup(setup, QUICK_BUDGET)


def bench_training(budget: TrainBudget, rounds: int = 1,
                   setups: Sequence[TrainSetup] | None = None,
                   on_run: Callable[[int, TrainSetup, Mapping[str, Any]], None] | None = None
                   ) -> list[dict[str, Any]]:
    """Measure every setup ``rounds`` times, round by round, setups in order.

    Args:
        budget: The step budget of each measurement.
        rounds: Rounds over all setups.
        setups: The setups (default :func:`training_setups`).
        on_run: Called with the round (from 1), the setup and its measurement as
            soon as one is done (progress output).

    Returns:
        One table row per setup (:func:`summarise`, with :func:`add_ratios`).
    """
    setups = training_setups() if setups is None else list(setups)
    warm_up_training()
    runs: dict[TrainSetup, list[dict[str, Any]]] = {s: [] for s in setups}
    for k in range(rounds):
        for s in setups:
            runs[s].append(run_setup(s, budget))
            if on_run is not None:
                on_run(k + 1, s, runs[s][-1])
    return add_ratios([summarise(s, runs[s]) for s in setups])


def training_versions() -> str:
    """Versions of the packages a training measurement depends on."""
    return (f"Python {platform.python_version()}, torch {version('torch')}, "
            f"stable-baselines3 {version('stable-baselines3')}, gymnasium "
            f"{version('gymnasium')}, numpy {np.__version__}, numba {version('numba')}")


def budget_line(budget: TrainBudget) -> str:
    """The step budgets of a run, in words."""
    cap = "no time cap" if budget.max_wall is None else f"time cap {budget.max_wall:g} s"
    quick = [f"{k.split('.')[1]}={v}" for algo in ("ppo", "sac")
             for k, v in budget_overrides(algo, budget).items()]
    return (f"Budget per measurement: PPO {budget.on_policy:,} env steps (whole rollouts); "
            f"SAC/TD3 the larger of {budget.off_policy:,} env steps and "
            f"{budget.min_vector_steps} steps of the vector env after learning_starts, {cap}"
            + (f"; quick mode, every model with {', '.join(quick)}" if quick else "") + ".")


def _print_run(k: int, s: TrainSetup, m: Mapping[str, Any]) -> None:
    """One progress line: a setup's measurement in round ``k``."""
    print(f"  round {k}: {s.algo} {s.label}: {m['steps']} steps in {m['wall']:.2f} s "
          f"= {m['steps'] / m['wall']:,.0f} steps/s (CPU {m['cpu']:.2f} s; load "
          f"{m['load']:.2f})", flush=True)


def run_training(budget: TrainBudget, rounds: int, doc: Path | None,
                 command: str) -> list[dict[str, Any]]:
    """Measure, print, and (``doc`` given) rewrite the training section of ``doc``.

    Args:
        budget: The step budget of each measurement.
        rounds: Rounds over all setups.
        doc: Document whose training section is replaced (None: print only); the
            rest of it is kept.
        command: The command line recorded in the section.

    Returns:
        The :func:`bench_training` rows.
    """
    meta = {**machine_meta(), "torch_default_threads": torch.get_num_threads(),
            "thread_env": ", ".join(f"{k}={os.environ.get(k, 'unset')}"
                                    for k in ("OMP_NUM_THREADS", "NUMBA_NUM_THREADS")),
            "rounds": rounds, "command": command, "budget": budget_line(budget)}
    print(f"load average: {meta['load_before']}", flush=True)
    t0 = time.perf_counter()
    rows = bench_training(budget, rounds, on_run=_print_run)
    meta.update(load_after=loadavg(), elapsed=time.perf_counter() - t0,
                versions=training_versions())
    print(f"load average: {meta['load_after']}")
    section = training_section(rows, meta)
    print(section)
    if doc is not None:
        old = doc.read_text() if doc.exists() else ""
        write_atomic(doc, splice_training(old, section))
        print(f"wrote the training section of {doc}")
    return rows
