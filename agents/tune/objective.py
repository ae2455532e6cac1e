"""The tuning objective: train one trial's config through ``agents.train.train``, score it."""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

from ..config import ConfigError, TrainConfig
from .search import MAXIMISED, METRICS, SearchSpec, base_entry, config_with_params, suggest
from .storage import worker_id

VALVE_PASSIVE_KEYS = ("valve_min_diameter", "valve_max_diameter")
"""Env keys that move the passive orifice (action 0 = their geometric mean)."""


def score(row: Mapping[str, Any], objective: Mapping[str, Any]) -> float:
    """Objective value of one validation row: the metric plus the penalties (minimised).
    The default metric is ``val_objective``, the benchmark objective on the validation
    split (maximised, so its negative is minimised)."""
    metric = objective.get("metric", "val_objective")
    value = float(row[metric])
    if metric in MAXIMISED:  # higher is better: minimise the negative
        value = -value
    for name, pen in (objective.get("penalties") or {}).items():
        excess = float(row[name]) - float(pen.get("max", 0.0))
        value += float(pen.get("weight", 1.0)) * max(0.0, excess)
    return value


def _passive_moves(cfg: TrainConfig) -> bool:
    """Whether the config's valve settings move the passive orifice (action 0)."""
    from hps_gym.envs.config import EnvConfig

    from ..config import variant_kwargs

    defaults = EnvConfig()
    return any(float(kw.get(k, getattr(defaults, k))) != float(getattr(defaults, k))
               for kw in variant_kwargs(cfg) for k in VALVE_PASSIVE_KEYS)


def rereferenced_row(cfg: TrainConfig, run_dir: Path) -> dict[str, float]:
    """Final validation of a run against the paper's passive strut (default valve).

    The training callback's ratios compare with action 0 of the run's own valve; when
    the valve range is tuned, action 0 is another orifice. This re-runs the final model
    on the same validation scenarios and divides by the passive strut with the default
    valve settings, so that trials with different valves share one reference.
    """
    import numpy as np

    from ..callbacks import passive_act, rollout_metrics, validation_scenarios
    from ..config import variant_kwargs
    from ..train import load_saved

    scenarios = validation_scenarios(variant_kwargs(cfg), cfg.eval["scenarios"])
    model, vecnorm = load_saved(run_dir / "checkpoint", cfg)

    def act(obs: np.ndarray) -> np.ndarray:
        if vecnorm is not None:
            obs = vecnorm.normalize_obs(obs)
        return model.predict(obs, deterministic=cfg.eval["deterministic"])[0]

    m = rollout_metrics(scenarios, act)
    ref = [{k: v for k, v in s.items() if k not in VALVE_PASSIVE_KEYS} for s in scenarios]
    p = rollout_metrics(ref, passive_act)
    from ..callbacks import objective_score

    return {"val_reward": float(np.mean(m["reward"])),
            "val_objective": float(np.mean(objective_score(m["reward"], p["reward"]))),
            "val_wk_ratio": float(np.mean(m["wk_rms"] / p["wk_rms"])),
            "val_tire_ratio": float(np.mean(m["tire_rms"] / p["tire_rms"])),
            "val_stop_time_s": float(np.mean(m["stop_time"]))}


def objective_from_config(cfg: TrainConfig, trial: Any, run_dir: str | Path,
                          objective: Mapping[str, Any] | None = None,
                          prune: bool = True) -> float:
    """Train ``cfg`` through :func:`agents.train.train` and return its comfort score.

    Every validation during training (training-side scenarios) is reported to
    ``trial`` at step = environment steps so far, rounded to a multiple of
    ``eval.freq``; when the study's pruner says so the
    trial is pruned (:class:`optuna.TrialPruned` propagates out of training).

    Args:
        cfg: The training config of the trial (validated).
        trial: An :class:`optuna.Trial` (or None: train and score only).
        run_dir: The trial's run folder (an ordinary ``hps-gym train`` run folder).
        objective: ``{metric, penalties}`` (default: ``val_wk_ratio``, no penalty).
        prune: Ask the pruner after each report.

    Returns:
        :func:`score` of the final validation (lower is better). The final row and
        the run's summary are also stored as trial user attributes.
    """
    import optuna

    from ..train import train, write_run_files

    objective = dict(objective or {"metric": "val_wk_ratio"})
    run_dir = Path(run_dir)
    rows: list[dict[str, Any]] = []
    reported: set[int] = set()

    def hook(row: dict[str, Any]) -> None:
        rows.append(row)
        if trial is None:
            return
        value = score(row, objective)
        # Report on the nominal grid k * eval.freq, so trials whose rollouts end at other
        # step counts are compared at the same steps by the pruner.
        freq = int(cfg.eval.get("freq") or 0)
        steps = int(row["timesteps"])
        step = int(round(steps / freq)) * freq if freq else steps
        if step == 0 or step in reported:  # untrained, or the final eval on the last point
            return
        reported.add(step)
        if not math.isfinite(value):
            raise optuna.TrialPruned(f"non-finite {objective['metric']} at {steps} steps")
        trial.report(value, step)
        if prune and trial.should_prune():
            raise optuna.TrialPruned(f"pruned at {steps} steps ({objective['metric']} "
                                     f"{row[objective['metric']]:.4f})")

    write_run_files(run_dir, cfg, ["--config", str(run_dir / "config.yml")])
    summary = train(cfg, run_dir, progress=False, callbacks=[hook])
    if not rows:  # the hook must see every validation, or the pruner is silently unfed
        raise RuntimeError("agents.train.train ran no validation through the tuning hook "
                           "(see agents.callbacks.TrainingCallback on_validation)")
    final = dict(summary.get("final") or rows[-1])
    if _passive_moves(cfg):
        final.update(rereferenced_row(cfg, run_dir))
    value = score(final, objective)
    if trial is not None:
        for key in METRICS:
            if key in final:
                trial.set_user_attr(key, float(final[key]))
        trial.set_user_attr("wall_time_s", float(summary.get("wall_time_s", float("nan"))))
    return value


def make_objective(spec: SearchSpec, groups: list[str], runs_dir: str | Path,
                   seed: int | None = None, study_name: str = "study"
                   ) -> Callable[[Any], float]:
    """The Optuna objective of a search file: sample, build the config, train, score."""
    runs_dir = Path(runs_dir)
    base = base_entry(spec)
    space = {g: spec.space[g] for g in groups}

    def objective(trial: Any) -> float:
        import optuna

        trial.set_user_attr("worker", worker_id())
        params = {k: suggest(trial, k, d) for dists in space.values() for k, d in dists.items()}
        try:
            cfg = config_with_params(base, space, {k: trial.params[k] for k in params}, seed)
        except ConfigError as err:
            raise optuna.TrialPruned(f"invalid config: {err}") from None
        run_dir = runs_dir / study_name / f"trial-{trial.number:04d}"
        trial.set_user_attr("run_dir", str(run_dir.resolve()))
        trial.set_user_attr("config", json.loads(json.dumps(cfg.to_dict())))
        return objective_from_config(cfg, trial, run_dir, spec.objective)

    return objective
