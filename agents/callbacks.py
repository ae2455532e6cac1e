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

import csv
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

from .updates import gradient_updates

__all__ = ["CURVE_FIELDS", "VALIDATION_ROADS", "TrainingCallback",
           "plot_curves", "rollout_metrics", "save_model_atomic", "validation_scenarios"]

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

CURVE_FIELDS = ("timesteps", "wall_time_s", "train_episode_reward", "val_reward",
                "val_wk_ratio", "val_tire_ratio", "val_stop_time_s", "steps_per_s",
                "val_objective", "gradient_updates", "updates_per_s", "update_to_data")
"""Columns of the run's ``curves.csv``: every validation's figures, the env steps and
gradient updates so far (:func:`agents.updates.gradient_updates`), their rates over this
session and the update-to-data ratio (updates per env step)."""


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
        validation acts with ``clip(law(obs) + scale * policy(obs))``."""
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
            from hps_gym.controllers.residual import base_actions, residual_action

            return residual_action(base_actions(self.residual.base, raw), action,
                                   self.residual.scale)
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


def append_curve(path: Path, row: dict[str, Any]) -> None:
    """Append one row to a curves CSV (rewritten atomically with the header)."""
    rows = read_curves(path)
    rows.append({k: row.get(k, "") for k in CURVE_FIELDS})
    with atomic_write(path, "w") as fh:
        writer = csv.DictWriter(fh, fieldnames=list(CURVE_FIELDS))
        writer.writeheader()
        writer.writerows(rows)


def read_curves(path: Path) -> list[dict[str, Any]]:
    """Rows of a curves CSV (empty if missing)."""
    if not Path(path).exists():
        return []
    with open(path, newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


def plot_curves(runs: dict[str, list[dict[str, Any]]], path: str | Path,
                title: str = "") -> None:
    """Validation objective and Wk ratio vs steps and vs wall time, one line per run.

    Args:
        runs: Label -> curve rows (as read by :func:`read_curves`).
        path: PNG file to write (atomically).
        title: Figure title.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 2, figsize=(10, 7), constrained_layout=True)
    for label, rows in runs.items():
        if not rows:
            continue
        x_steps = np.array([float(r["timesteps"]) for r in rows])
        x_wall = np.array([float(r["wall_time_s"]) for r in rows]) / 60.0
        for col, key in enumerate(("val_objective", "val_wk_ratio")):
            y = np.array([float(r.get(key) or "nan") for r in rows])
            axes[col, 0].plot(x_steps, y, label=label)
            axes[col, 1].plot(x_wall, y, label=label)
    for ax in axes[1]:
        ax.axhline(1.0, color="k", lw=0.8, ls="--")
        ax.axhline(0.8, color="g", lw=0.8, ls=":")
    labels = ("validation objective [% vs passive]", "Wk RMS / passive")
    for row, ylabel in enumerate(labels):
        axes[row, 0].set_ylabel(ylabel)
        axes[row, 0].set_xlabel("environment steps")
        axes[row, 1].set_xlabel("wall time [min]")
    axes[0, 0].legend(fontsize=7)
    if title:
        fig.suptitle(title)
    with atomic_write(path) as fh:
        fig.savefig(fh, format="png", dpi=110)
    plt.close(fig)


# --- the training report ----------------------------------------------------------------


def _t_interval(values: list[float], level: float = 0.95) -> tuple[float, float, float]:
    """Mean and Student-t interval of independent values (e.g. one per training seed)."""
    from scipy import stats

    x = np.asarray(values, dtype=float)
    m = float(x.mean())
    if x.size < 2:
        return m, math.nan, math.nan
    h = float(stats.t.ppf(0.5 + level / 2, x.size - 1) * x.std(ddof=1) / math.sqrt(x.size))
    return m, m - h, m + h


def _run_summary(run: Path) -> dict[str, Any]:
    import yaml

    with open(run / "summary.yml", encoding="utf-8") as fh:
        return yaml.safe_load(fh)


def write_report(runs: list[Path], out_dir: Path, eval_summary: Path | None = None) -> str:
    """Learning curves (one PNG per algorithm) and a Markdown table of training runs.

    Args:
        runs: Training run folders.
        out_dir: Where ``curves_<algo>.png`` and ``training.md`` go.
        eval_summary: ``summary.csv`` of ``hps-gym evaluate --agent RUN ...`` over the same
            runs: adds the across-seed mean and t-interval of each algorithm's suite-wide
            change against passive.

    Returns:
        The Markdown text (also written to ``out_dir/training.md``).
    """
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    by_algo: dict[str, list[Path]] = {}
    for run in runs:
        by_algo.setdefault(str(_run_summary(run)["algo"]), []).append(Path(run))
    lines = ["| run | algo | seed | steps | wall time [min] | steps/s | best validation Wk "
             "ratio | at step |", "|---|---|---|---|---|---|---|---|"]
    for algo, algo_runs in by_algo.items():
        curves = {}
        for run in algo_runs:
            s = _run_summary(run)
            curves[run.name] = read_curves(run / "curves.csv")
            best = s.get("best", {})
            lines.append(f"| {run.name} | {algo} | {s['seed']} | {s['num_timesteps']} | "
                         f"{s['wall_time_s'] / 60:.1f} | {s['steps_per_s']:.0f} | "
                         f"{best.get('val_wk_ratio', math.nan):.3f} | "
                         f"{int(best.get('timesteps', 0))} |")
        plot_curves(curves, out_dir / f"curves_{algo}.png",
                    title=f"{algo.upper()}: validation return and Wk ratio to passive")
    text = "\n".join(lines) + "\n"
    if eval_summary is not None:
        text += "\n" + _seed_table(by_algo, Path(eval_summary))
    with atomic_write(out_dir / "training.md", "w") as fh:
        fh.write(text)
    return text


def _seed_table(by_algo: dict[str, list[Path]], summary_csv: Path) -> str:
    """Across-seed mean [95 % t-interval] of each algorithm's suite-wide changes."""
    with open(summary_csv, newline="", encoding="utf-8") as fh:
        rows = [r for r in csv.DictReader(fh)
                if r["group"] == "all" and r.get("reference", "passive") == "passive"]
    metrics = (("aw_rms", "Wk RMS [%]"), ("dlc", "dyn. tire load [%]"),
               ("stops", "time on stops [s]"))
    head = "| algorithm | seeds | " + " | ".join(label for _, label in metrics) + " |"
    lines = [head, "|---|---|" + "---|" * len(metrics)]
    for algo, algo_runs in by_algo.items():
        keys = {f"agent:{run.name}" for run in algo_runs}
        cells = []
        n = 0
        for metric, _ in metrics:
            vals = [float(r["change"]) for r in rows
                    if r["controller"] in keys and r["metric"] == metric]
            n = len(vals)
            if not vals:
                cells.append("n/a")
                continue
            m, lo, hi = _t_interval(vals)
            fmt = "{:+.1f}" if metric != "stops" else "{:+.3f}"
            cells.append(f"{fmt.format(m)} [{fmt.format(lo)}, {fmt.format(hi)}]")
        lines.append(f"| {algo.upper()} | {n} | " + " | ".join(cells) + " |")
    return ("Across training seeds (mean and 95 % t-interval over the seeds of each "
            "algorithm's whole-suite change vs passive):\n\n" + "\n".join(lines) + "\n")
