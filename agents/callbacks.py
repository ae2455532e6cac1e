"""Training callbacks: validation during training, checkpoints, curves; atomic files.

Validation runs the current policy (deterministic, normalised with the training
VecNormalize's current statistics) on :data:`VALIDATION_ROADS`: scenarios drawn
like the evaluation suite (sine roads, the paper's half-sine bump, ISO 8608
random roads of classes C-E) but at other frequencies, amplitudes, speeds and
profile seeds, so that nothing is selected on the evaluation suite. Each
scenario is also run with the passive strut (action 0) once, and the curves
report the agent's ratio to it: the Wk-weighted RMS body acceleration (the
comfort metric), the RMS dynamic tire load, and the time on the stops.

Every file the run writes goes through :func:`hps_gym.files.atomic_write`: a
temporary file in the same folder, flushed and fsynced, then ``os.replace``
(atomic on POSIX), so an interrupted run never leaves a truncated model or
normaliser.
"""

from __future__ import annotations

import math
import pickle
import sys
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from stable_baselines3.common.callbacks import BaseCallback

from hps_gym.files import atomic_write

from .curves import CURVE_FIELDS, append_curve, plot_curves, read_curves, write_report
from .updates import gradient_updates

__all__ = ["CURVE_FIELDS", "VALIDATION_ROADS", "TrainingCallback", "append_curve",
           "plot_curves", "read_curves", "rollout_metrics", "save_model_atomic",
           "validation_scenarios", "write_report"]

VALIDATION_ROADS: tuple[dict[str, Any], ...] = (
    {"type": "sine", "frequency": 0.75, "amplitude": 0.05},
    {"type": "sine", "frequency": 1.25, "amplitude": 0.045},
    {"type": "sine", "frequency": 1.5, "amplitude": 0.04},
    {"type": "sine", "frequency": 2.5, "amplitude": 0.03},
    {"type": "sine", "frequency": 3.5, "amplitude": 0.05},
    {"type": "half_sine", "height": 0.065, "length": 0.64, "speed": 4.5, "start_time": 1.0,
     "period": 3.0},
    {"type": "half_sine", "height": 0.065, "length": 0.64, "speed": 9.5, "start_time": 1.0,
     "period": 3.0},
    {"type": "iso8608", "class": "C", "speed": 11.0, "seed": 70001},
    {"type": "iso8608", "class": "D", "speed": 8.5, "seed": 70002},
    {"type": "iso8608", "class": "E", "speed": 5.5, "seed": 70003},
)
"""Validation roads of ``eval.scenarios: validation`` (not the evaluation suite's: other
frequencies, speeds and seeds); the two low-frequency sines sit near the body resonance,
where stop contacts happen."""

# --- atomic files (hps_gym.files.atomic_write) ---------------------------------------


def save_model_atomic(model: Any, path: str | Path) -> None:
    """``model.save`` through :func:`hps_gym.files.atomic_write`."""
    with atomic_write(path) as fh:
        model.save(fh)


def save_pickle_atomic(obj: Any, path: str | Path) -> None:
    """Pickle ``obj`` (e.g. a VecNormalize, whose pickle drops its inner env) atomically."""
    with atomic_write(path) as fh:
        pickle.dump(obj, fh)


def save_replay_buffer_atomic(model: Any, path: str | Path) -> None:
    """An off-policy model's replay buffer, atomically."""
    with atomic_write(path) as fh:
        model.save_replay_buffer(fh)


# --- validation rollouts --------------------------------------------------------------


OBSERVATION_KEYS = ("observation", "preview", "strut_pressure", "velocity_filter_tau",
                    "action_type", "discrete_levels")
"""Env keywords that set what a policy observes and commands: the only ones the
``"suite"`` validation takes from the training config."""


HALF_TRUCK_OBSERVATION_KEYS = ("preview", "wheelbase_preview", "strut_pressure",
                               "velocity_filter_tau")
"""The half-truck's env keywords that set what a policy observes (the ones its validation
takes from the training config)."""


def half_truck_scenarios(env_kwargs: dict[str, Any], plants: Sequence[str] = ("paper", "field"),
                         seeds: int = 2) -> list[dict[str, Any]]:
    """The half-truck's validation roads (:func:`hps_gym.analysis.half_truck.scenarios.
    validation`, the roads its best law is chosen on) as HPSHalfTruck-v0 keywords, one
    mapping per episode: each plant and payload, the default reward and truck, and the
    :data:`HALF_TRUCK_OBSERVATION_KEYS` of ``env_kwargs``."""
    from hps_gym.analysis.half_truck.scenarios import validation

    obs = {k: v for k, v in env_kwargs.items() if k in HALF_TRUCK_OBSERVATION_KEYS}
    return [{**obs, "plant": plant, "load": s.load, "duration": s.duration,
             "road": dict(s.road)} for plant in plants for s in validation(seeds)]


def validation_scenarios(variants: list[dict[str, Any]], which: str = "validation",
                         env_kwargs: dict[str, Any] | None = None,
                         env_id: str = "HPSQuarterCar-v0") -> list[dict[str, Any]]:
    """Env keywords of each validation episode.

    Args:
        variants: The env keyword sets trained on (``config.variant_kwargs``).
        which: ``"validation"`` (every road of :data:`VALIDATION_ROADS` on every variant),
            ``"validation_small"`` (three of them, for tests) or ``"suite"``: the
            benchmark's validation split (:func:`hps_gym.analysis.suite.validation_scenarios`:
            both plants, each strut and load, with the benchmark's default reward and
            plant parameters; only the :data:`OBSERVATION_KEYS` of ``env_kwargs`` are kept);
            ``"suite_paper"`` / ``"suite_field"``: that plant's half of it.
        env_kwargs: The config's common env keywords (for ``"suite"``).
        env_id: The env; ``HPSHalfTruck-v0``: ``"suite"`` (``"suite_<plant>"``) is the
            half-truck's validation split (:func:`half_truck_scenarios`).
    """
    if env_id == "HPSHalfTruck-v0":
        if not which.startswith("suite"):
            raise ValueError(f"eval.scenarios={which!r}: a half-truck config validates on "
                             "'suite', 'suite_paper' or 'suite_field'")
        plants = ("paper", "field") if which == "suite" else (which[len("suite_"):],)
        return half_truck_scenarios(env_kwargs or {}, plants)
    if which == "suite":
        return suite_scenarios(env_kwargs or {})
    if which.startswith("suite_"):  # one plant's part of the split (a specialist)
        return suite_scenarios(env_kwargs or {}, plants=(which[len("suite_"):],))
    roads = VALIDATION_ROADS if which == "validation" else VALIDATION_ROADS[::4]
    return [{**kw, "road": dict(road)} for kw in variants for road in roads]


def suite_scenarios(env_kwargs: dict[str, Any], plants: Sequence[str] = ("paper", "field"),
                    seeds: int = 2) -> list[dict[str, Any]]:
    """The benchmark's validation split as env keywords (one mapping per episode)."""
    from hps_gym.analysis.suite import validation_scenarios as suite_validation

    obs = {k: v for k, v in env_kwargs.items() if k in OBSERVATION_KEYS}
    return [{**obs, "plant": plant, "axle": s.axle, "load": s.load, "duration": s.duration,
             "road": dict(s.road)} for plant in plants for s in suite_validation(seeds)]


def objective_score(reward: np.ndarray, passive: np.ndarray) -> np.ndarray:
    """The benchmark's primary score per episode: 100 (R - R_passive) / |R_passive| [%]."""
    return 100.0 * (np.asarray(reward) - passive) / np.abs(passive)


def rollout_metrics(scenarios: list[dict[str, Any]], act: Callable[[np.ndarray], np.ndarray],
                    seed: int = 0, env_id: str = "HPSQuarterCar-v0") -> dict[str, np.ndarray]:
    """Run one episode per scenario, all envs in lockstep, and measure it.

    Args:
        scenarios: Env keywords per episode (each with a fixed ``road``).
        act: Batch of raw observations (n, obs_dim) -> actions (n, 1).
        seed: Reset seed of every env (the roads are fixed; this seeds sensor noise).
        env_id: The env (``HPSHalfTruck-v0``: ``act`` returns (n, 2); comfort is the
            seat's Wk, the tire load the RMS over both axles and the stop time either
            axle's).

    Returns:
        Per-scenario arrays: ``reward`` (episode return), ``wk_rms`` [m/s^2],
        ``tire_rms`` [N] (dynamic tire load), ``stop_time`` [s].
    """
    import gymnasium as gym

    import hps_gym  # noqa: F401

    read = _half_truck_info if env_id == "HPSHalfTruck-v0" else _quarter_car_info
    return _metrics([gym.make(env_id, **kw) for kw in scenarios], act, seed, read)


def _quarter_car_info(info: dict[str, Any]) -> tuple[float, float, bool]:
    """(mean square Wk acceleration, squared tire force, on a stop) of a quarter car's step."""
    return info["body_acc_weighted_ms"], info["tire_force"] ** 2, info["stop_force"] != 0.0


def _half_truck_info(info: dict[str, Any]) -> tuple[float, float, bool]:
    """The same of a half-truck's step: the seat's Wk, the axles' mean squared tire force,
    either strut on a stop."""
    return (info["seat_acc_weighted_ms"],
            0.5 * (info["tire_force_front"] ** 2 + info["tire_force_rear"] ** 2),
            info["stop_force_front"] != 0.0 or info["stop_force_rear"] != 0.0)


def _metrics(envs: list[Any], act: Callable[[np.ndarray], np.ndarray], seed: int,
             read: Callable[[dict[str, Any]], tuple[float, float, bool]]
             ) -> dict[str, np.ndarray]:
    """:func:`rollout_metrics` of built envs, ``read`` taking a step's metrics from its info."""
    n = len(envs)
    obs = np.stack([e.reset(seed=seed)[0] for e in envs])
    done = np.zeros(n, bool)
    ret, aw2, ft2, stop, steps = (np.zeros(n) for _ in range(5))
    dt = np.array([e.unwrapped.dt for e in envs])
    while not done.all():
        actions = np.asarray(act(obs), dtype=np.float32).reshape(n, -1)
        for i, env in enumerate(envs):
            if done[i]:
                continue
            o, r, term, trunc, info = env.step(actions[i])
            obs[i] = o
            ret[i] += r
            a, f, on_stop = read(info)
            aw2[i] += a
            ft2[i] += f
            stop[i] += dt[i] * on_stop
            steps[i] += 1
            done[i] = term or trunc
    for env in envs:
        env.close()
    return {"reward": ret, "wk_rms": np.sqrt(aw2 / steps), "tire_rms": np.sqrt(ft2 / steps),
            "stop_time": stop}


def passive_act(obs: np.ndarray) -> np.ndarray:
    """The paper's passive strut: action 0 for every observation."""
    return np.zeros((obs.shape[0], 1), dtype=np.float32)


# --- the callback ---------------------------------------------------------------------


ValidationHook = Callable[[dict[str, Any]], None]
"""A function called with each validation row of a training run."""


class TrainingCallback(BaseCallback):
    """Validation, best-model keeping, checkpoints and curves of one training run.

    Args:
        run_dir: The run folder (``best/``, ``checkpoint/``, ``curves.csv``).
        scenarios: Validation episodes (:func:`validation_scenarios`).
        eval_freq: Steps between validations (0: only at the end).
        checkpoint_freq: Steps between checkpoints.
        save_checkpoint: ``f(kind)`` that writes the model, normaliser (and replay buffer)
            atomically into ``run_dir/<kind>/``; ``kind`` is ``"checkpoint"`` or ``"best"``.
        wall_offset: Wall time [s] already spent (resumed runs).
        deterministic: Deterministic actions in validation.
        best_reward: The best validation objective so far (resumed runs).
        on_validation: Functions called with a copy of each validation row (the
            curves.csv row), after the best model is kept; an exception they raise
            (e.g. ``optuna.TrialPruned``) stops the training.
        echo: A progress line on stderr at every validation.
        env_id: The env of ``scenarios`` (:func:`rollout_metrics`).
    """

    def __init__(self, run_dir: Path, scenarios: list[dict[str, Any]], eval_freq: int,
                 checkpoint_freq: int, save_checkpoint: Callable[[str], None],
                 wall_offset: float = 0.0, deterministic: bool = True,
                 best_reward: float = -math.inf,
                 on_validation: Sequence[ValidationHook] = (), echo: bool = False,
                 env_id: str = "HPSQuarterCar-v0") -> None:
        super().__init__()
        self.env_id = env_id
        self.run_dir = Path(run_dir)
        self.scenarios = scenarios
        self.eval_freq = eval_freq
        self.checkpoint_freq = checkpoint_freq
        self.save_checkpoint = save_checkpoint
        self.wall_offset = wall_offset
        self.deterministic = deterministic
        self.best_reward = best_reward
        self.on_validation = tuple(on_validation)
        self.echo = echo
        self.passive: dict[str, np.ndarray] | None = None
        self.residual: Any = None
        """A residual run's law (:class:`hps_gym.controllers.residual.ResidualLaw`): the
        validation acts with ``clip(law(obs) + scale * policy(obs))``, the law of each
        scenario's car (:class:`agents.residual.ScenarioLaws`)."""
        self._laws: Any = None
        self._stack: Any = None
        self._t0 = 0.0
        self._last_eval = 0
        self._last_ckpt = 0
        self._step0 = 0

    @property
    def wall_time(self) -> float:
        """Training wall time so far [s] (including earlier sessions of a resumed run)."""
        return self.wall_offset + time.perf_counter() - self._t0

    def _on_training_start(self) -> None:
        self._t0 = time.perf_counter()
        self._step0 = self.num_timesteps
        self._last_eval = self._last_ckpt = self.num_timesteps
        if self.env_id == "HPSQuarterCar-v0":
            self.passive = rollout_metrics(self.scenarios, passive_act)
        else:
            width = int(np.prod(self.model.action_space.shape))
            self.passive = rollout_metrics(
                self.scenarios, lambda obs: np.zeros((obs.shape[0], width), np.float32),
                env_id=self.env_id)
        if self.num_timesteps == 0:
            self.evaluate()

    def _on_step(self) -> bool:
        if self.eval_freq and self.num_timesteps - self._last_eval >= self.eval_freq:
            self._last_eval = self.num_timesteps
            self.evaluate()
        if self.num_timesteps - self._last_ckpt >= self.checkpoint_freq:
            self._last_ckpt = self.num_timesteps
            self.save_checkpoint("checkpoint")
        return True

    def _on_training_end(self) -> None:
        if self.num_timesteps != self._last_eval or self.num_timesteps == 0:
            self._last_eval = self.num_timesteps
            self.evaluate()

    def act(self, obs: np.ndarray) -> np.ndarray:
        """The current policy on raw observations (stacked as in training, normalised
        with the current stats; a residual run: added to its law)."""
        raw = obs
        if self._stack is not None:
            obs = self._stack(obs)
        venv = self.model.get_vec_normalize_env()
        if venv is not None:
            obs = venv.normalize_obs(obs)
        action, _ = self.model.predict(obs, deterministic=self.deterministic)
        if self.residual is not None:
            if self._laws is None:
                from .residual import ScenarioLaws

                self._laws = ScenarioLaws(self.residual, self.scenarios)
            return self._laws.actions(raw, action)
        return action

    def evaluate(self) -> dict[str, float]:
        """Validate, log a curve row, and keep the best model (by the mean validation
        objective: :func:`objective_score` against the passive strut, per episode)."""
        assert self.passive is not None
        self._stack = _frame_stack(self.model)
        m = rollout_metrics(self.scenarios, self.act, env_id=self.env_id)
        p = self.passive
        row = {
            "timesteps": int(self.num_timesteps),
            "wall_time_s": round(self.wall_time, 3),
            "train_episode_reward": _ep_mean(self.model),
            "val_reward": float(np.mean(m["reward"])),
            "val_wk_ratio": float(np.mean(m["wk_rms"] / p["wk_rms"])),
            "val_tire_ratio": float(np.mean(m["tire_rms"] / p["tire_rms"])),
            "val_stop_time_s": float(np.mean(m["stop_time"])),
            "steps_per_s": round((self.num_timesteps - self._step0)
                                 / max(1e-9, time.perf_counter() - self._t0), 1),
            "val_objective": float(np.mean(objective_score(m["reward"], p["reward"]))),
        }
        updates = gradient_updates(self.model, self.num_timesteps)
        session = updates - gradient_updates(self.model, self._step0)
        row["gradient_updates"] = updates
        row["updates_per_s"] = round(session / max(1e-9, time.perf_counter() - self._t0), 1)
        row["update_to_data"] = round(updates / max(1, self.num_timesteps), 4)
        if self.echo:
            print(f"hps-gym train: {row['timesteps']:,} steps, {row['wall_time_s']:.0f} s "
                  f"({row['steps_per_s']:,.0f} steps/s, {updates:,} gradient updates, "
                  f"{row['updates_per_s']:,.0f}/s, {row['update_to_data']:.3f} per step); "
                  f"validation objective {row['val_objective']:+.2f} %",
                  file=sys.stderr, flush=True)
        append_curve(self.run_dir / "curves.csv", row)
        for key in ("val_reward", "val_wk_ratio", "val_tire_ratio", "val_stop_time_s",
                    "val_objective"):
            self.logger.record(f"validation/{key[4:]}", row[key])
        if row["val_objective"] > self.best_reward:
            self.best_reward = row["val_objective"]
            self.save_checkpoint("best")
        for hook in self.on_validation:
            hook(dict(row))
        return row


def _frame_stack(model: Any) -> Any:
    """A fresh observation stacker matching the model's VecFrameStack, or None."""
    from stable_baselines3.common.vec_env import VecFrameStack

    from .pretrained import FrameStack

    env = model.get_env()
    while env is not None:
        if isinstance(env, VecFrameStack):
            return FrameStack(env.stacked_obs.n_stack)
        env = getattr(env, "venv", None)
    return None


def _ep_mean(model: Any) -> float:
    buf = getattr(model, "ep_info_buffer", None)
    if not buf:
        return float("nan")
    return float(np.mean([e["r"] for e in buf]))
