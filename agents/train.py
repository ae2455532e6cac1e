"""``hps-gym train``: train an SB3 agent on HPSQuarterCar-v0 or HPSHalfTruck-v0 from a config.

Usage::

    hps-gym train --config configs/ppo.yml --seed 1 --out runs/ppo-s1
    hps-gym train --config configs/sac.yml --set hyperparameters.learning_rate=1.0e-4 \\
        --set env_kwargs.reward.tire_load=0.5 --total-timesteps 200000
    hps-gym train --resume runs/ppo-s1            # continue from the last checkpoint

The run folder holds::

    config.yml        resolved config (loadable with --config)
    command.txt       the command line;  seed.txt  the seed
    versions.yml      Python, package versions, git commit, machine
    model.zip         final SB3 model;   vecnormalize.pkl  its normaliser
    best/             best model and normaliser by validation return
    checkpoint/       last checkpoint (model, normaliser, replay buffer, state.json)
    export/           compact numpy policy of the best model (agents.load_pretrained(path))
    curves.csv/.png   validation return and comfort ratio vs steps and wall time
    summary.yml       wall time, steps/s, final and best validation figures
                      (with curves.csv, config.yml, command.txt, seed.txt and versions.yml
                      the run's records: --records DIR copies them to a committed folder)
    sb3/              SB3's own log (progress.csv; TensorBoard events when installed)

Every file is written atomically (temporary file, fsync, rename); Ctrl-C or
SIGTERM saves a checkpoint and exits with status 130, and ``--resume`` goes on
from it.
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import math
import os
import pickle
import platform
import shlex
import signal
import sys
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import yaml

from hps_gym.cli import plain

from .config import ENV_ID, ConfigError, TrainConfig, load_config, variant_kwargs

__all__ = ["main", "parse_args", "train"]


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    """The command-line arguments."""
    p = argparse.ArgumentParser(prog="hps-gym train", description=plain(__doc__.split("\n")[0]),
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    from .config import config_names

    p.add_argument("--config", help="a shipped config by name (" + ", ".join(config_names())
                   + ": configs/) or a zoo-style YAML file")
    p.add_argument("--seed", type=int, default=None, help="seed (default: the config's)")
    p.add_argument("--total-timesteps", type=int, default=None,
                   help="training budget in env steps (default: the config's n_timesteps)")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override one config key (dotted path; value parsed as YAML)")
    p.add_argument("--out", type=Path, default=None,
                   help="run folder (default: runs/<algo>-s<seed>-<time>)")
    p.add_argument("--resume", type=Path, default=None, metavar="RUN_DIR",
                   help="continue a run from its last checkpoint")
    p.add_argument("--export", type=Path, default=None, metavar="DIR",
                   help="also copy the exported best policy to DIR (e.g. agents/pretrained/ppo)")
    p.add_argument("--records", type=Path, default=None, metavar="DIR",
                   help="also copy the run's small records (config, command, validation "
                        "history, summary; agents.records.RECORD_FILES) to DIR, a folder to "
                        "commit (e.g. docs/agents/v3/runs/NAME)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--report", type=Path, nargs="+", default=None, metavar="RUN_DIR",
                   help="no training: write learning curves and tables of these runs to "
                        "--report-out (docs/agents)")
    p.add_argument("--report-out", type=Path, default=Path("docs/agents"),
                   help="folder of --report (default: docs/agents)")
    p.add_argument("--eval-summary", type=Path, default=None, metavar="CSV",
                   help="with --report: the summary.csv of `hps-gym evaluate` over these runs, "
                        "for the across-seed table")
    return p.parse_args(argv)


# --- run folder -----------------------------------------------------------------------


def _versions(jax: bool = False) -> dict[str, Any]:
    """Python, platform and package versions (with SBX's, for an SBX algorithm), commit."""
    from importlib.metadata import PackageNotFoundError, version

    out: dict[str, Any] = {"python": platform.python_version(), "platform": platform.platform(),
                           "cpu_count": os.cpu_count()}
    for pkg in ("hps-gym", "stable-baselines3", "torch", "gymnasium", "numpy", "scipy",
                "numba", "PyYAML") + (("sbx-rl", "jax", "flax") if jax else ()):
        try:
            out[pkg] = version(pkg)
        except PackageNotFoundError:
            out[pkg] = None
    from .records import git_commit

    out["git_commit"] = git_commit(Path(__file__).parent)
    return out


def _write_text(path: Path, text: str) -> None:
    from hps_gym.files import atomic_write

    with atomic_write(path, "w") as fh:
        fh.write(text)


def _write_yaml(path: Path, data: Any) -> None:
    _write_text(path, yaml.safe_dump(data, sort_keys=False))


def write_run_files(run_dir: Path, cfg: TrainConfig, argv: list[str]) -> None:
    """Resolved config, command line, seed and versions."""
    run_dir.mkdir(parents=True, exist_ok=True)
    _write_yaml(run_dir / "config.yml", cfg.to_file_dict())
    _write_text(run_dir / "command.txt", "hps-gym train " + shlex.join(argv) + "\n")
    _write_text(run_dir / "seed.txt", f"{cfg.seed}\n")
    _write_yaml(run_dir / "versions.yml", _versions(cfg.jax))


def default_run_dir(cfg: TrainConfig) -> Path:
    """``runs/<algo>-s<seed>-<YYYYmmdd-HHMMSS>``."""
    return Path("runs") / f"{cfg.algo}-s{cfg.seed}-{time.strftime('%Y%m%d-%H%M%S')}"


# --- checkpoints ----------------------------------------------------------------------


class Checkpointer:
    """Writes consistent sets of model + normaliser (+ replay buffer) files.

    Each set is written under step-stamped names, then ``state.json`` (atomic) names
    it, then older sets are removed; so the folder always holds one complete set.
    """

    def __init__(self, run_dir: Path, cfg: TrainConfig) -> None:
        self.run_dir = run_dir
        self.cfg = cfg
        self.model: Any = None
        self.callback: Any = None

    def __call__(self, kind: str) -> None:
        """Save the current model as ``kind`` (``"checkpoint"`` or ``"best"``)."""
        from .callbacks import (
            save_model_atomic,
            save_pickle_atomic,
            save_replay_buffer_atomic,
        )

        folder = self.run_dir / kind
        folder.mkdir(parents=True, exist_ok=True)
        n = int(self.model.num_timesteps)
        files = {"model": f"model_{n}.zip"}
        save_model_atomic(self.model, folder / files["model"])
        venv = self.model.get_vec_normalize_env()
        if venv is not None:
            files["vecnormalize"] = f"vecnormalize_{n}.pkl"
            save_pickle_atomic(venv, folder / files["vecnormalize"])
        if kind == "checkpoint" and not self.cfg.on_policy:
            files["replay_buffer"] = f"replay_buffer_{n}.pkl"
            save_replay_buffer_atomic(self.model, folder / files["replay_buffer"])
        cb = self.callback
        state = {"num_timesteps": n, "files": files,
                 "wall_time_s": cb.wall_time if cb is not None else 0.0,
                 "best_objective": cb.best_reward if cb is not None else None}
        _write_text(folder / "state.json", json.dumps(state, indent=1))
        keep = set(files.values()) | {"state.json"}
        for f in folder.iterdir():
            if f.name not in keep and not f.name.startswith("."):
                f.unlink(missing_ok=True)


def read_state(folder: Path) -> dict[str, Any]:
    """The ``state.json`` of a checkpoint or best folder."""
    with open(folder / "state.json", encoding="utf-8") as fh:
        return json.load(fh)


def truncate_curves(path: Path, num_timesteps: int) -> None:
    """Drop curve rows logged after a checkpoint (they are redone when resuming)."""
    import csv

    from hps_gym.files import atomic_write

    from .callbacks import CURVE_FIELDS, read_curves

    rows = [r for r in read_curves(path) if int(float(r["timesteps"])) <= num_timesteps]
    with atomic_write(path, "w") as fh:
        writer = csv.DictWriter(fh, fieldnames=list(CURVE_FIELDS))
        writer.writeheader()
        writer.writerows(rows)


def load_saved(folder: Path, cfg: TrainConfig, venv: Any = None) -> tuple[Any, Any]:
    """(model, vecnormalize) of a checkpoint/best folder; the normaliser wraps ``venv``."""
    from .build import algo_class

    state = read_state(folder)
    files = state["files"]
    vecnorm = None
    if "vecnormalize" in files:
        with open(folder / files["vecnormalize"], "rb") as fh:
            vecnorm = pickle.load(fh)
        if venv is not None:
            vecnorm.set_venv(venv)
    env = None if venv is None else (vecnorm if vecnorm is not None else venv)
    model = algo_class(cfg).load(folder / files["model"], env=env, device="cpu")
    if "replay_buffer" in files and env is not None:
        model.load_replay_buffer(folder / files["replay_buffer"])
    return model, vecnorm


# --- training -------------------------------------------------------------------------


def _progress(cfg: TrainConfig, no_progress: bool) -> bool:
    if no_progress or cfg.progress_bar is False:
        return False
    have = all(importlib.util.find_spec(m) for m in ("tqdm", "rich"))
    if cfg.progress_bar is True:
        return bool(have)
    return bool(have) and cfg.n_timesteps >= 100_000 and sys.stderr.isatty()


def _logger(run_dir: Path, cfg: TrainConfig) -> Any:
    from stable_baselines3.common.logger import configure

    formats = ["csv"]
    if importlib.util.find_spec("tensorboard") is not None:
        formats.append("tensorboard")
    if cfg.verbose:
        formats.append("stdout")
    return configure(str(run_dir / "sb3"), formats)


def _sigterm_to_interrupt() -> None:
    def handler(signum: int, frame: Any) -> None:
        raise KeyboardInterrupt

    try:
        signal.signal(signal.SIGTERM, handler)
    except ValueError:  # not the main thread
        pass


def train(cfg: TrainConfig, run_dir: Path, resume: bool = False, progress: bool = False,
          argv: list[str] | None = None,
          callbacks: Sequence[Callable[[dict[str, Any]], None]] = (),
          echo: bool = False) -> dict[str, Any]:
    """Train (or resume) one run; returns its summary.

    Args:
        cfg: The validated training config.
        run_dir: The run folder.
        resume: Continue from ``run_dir/checkpoint``.
        progress: Show SB3's progress bar.
        argv: The command line, recorded in the summary.
        callbacks: Functions called with each validation row (``curves.csv`` columns),
            e.g. the tuning objective's pruning hook; an exception they raise stops
            the training and propagates.
        echo: A progress line on stderr at every validation (when there is no progress
            bar): steps, steps/s, gradient updates and their rate, the validation
            objective.

    Raises:
        KeyboardInterrupt: after saving a checkpoint, when interrupted.
    """
    import torch

    from .build import build_model, make_vec_env, wrap_normalize
    from .callbacks import TrainingCallback, validation_scenarios

    torch.set_num_threads(cfg.torch_threads)
    if cfg.jax:
        jax_threads(cfg.torch_threads)
    ckpt = Checkpointer(run_dir, cfg)
    wall0, best0, done0 = 0.0, -math.inf, 0
    if resume:
        state = read_state(run_dir / "checkpoint")
        done0, wall0 = int(state["num_timesteps"]), float(state["wall_time_s"])
        truncate_curves(run_dir / "curves.csv", done0)
        best = state.get("best_objective")
        best0 = -math.inf if best is None else float(best)
        venv = make_vec_env(cfg, seed=cfg.seed + done0)
        model, _ = load_saved(run_dir / "checkpoint", cfg, venv)
    else:
        (run_dir / "curves.csv").unlink(missing_ok=True)
        venv = wrap_normalize(make_vec_env(cfg, seed=cfg.seed), cfg)
        model = build_model(cfg, venv, seed=cfg.seed)
    model.set_logger(_logger(run_dir, cfg))
    ckpt.model = model
    scenarios = validation_scenarios(variant_kwargs(cfg), cfg.eval["scenarios"], cfg.env_kwargs,
                                     env_id=cfg.env_id)
    callback = TrainingCallback(run_dir, scenarios, cfg.eval["freq"], cfg.checkpoint_freq, ckpt,
                                wall_offset=wall0, deterministic=cfg.eval["deterministic"],
                                best_reward=best0, on_validation=callbacks,
                                echo=echo and not progress, env_id=cfg.env_id)
    if cfg.residual:
        from .residual_policy import residual_law

        callback.residual = residual_law(cfg.residual, shipped_env_kwargs(cfg), cfg.env_id)
    ckpt.callback = callback
    remaining = max(0, cfg.n_timesteps - done0)
    _sigterm_to_interrupt()
    try:
        model.learn(total_timesteps=remaining, callback=callback, progress_bar=progress,
                    reset_num_timesteps=not resume)
    except KeyboardInterrupt:
        ckpt("checkpoint")
        print(f"\ninterrupted at {model.num_timesteps} steps; checkpoint saved. Resume with:\n"
              f"  hps-gym train --resume {run_dir}", file=sys.stderr)
        raise
    ckpt("checkpoint")
    return finish(run_dir, cfg, model, callback, argv or [])


def jax_threads(n: int) -> None:
    """Run XLA's CPU backend on ``n`` threads (``torch_threads``) where it starts here.

    XLA reads ``XLA_FLAGS`` when jax starts, so this holds only if jax is not imported yet
    and the variable is not set already (a flag given by the user wins).
    """
    if "jax" not in sys.modules and "XLA_FLAGS" not in os.environ:
        os.environ["XLA_FLAGS"] = (f"--xla_cpu_multi_thread_eigen={str(n > 1).lower()} "
                                   f"intra_op_parallelism_threads={n}")


def finish(run_dir: Path, cfg: TrainConfig, model: Any, callback: Any,
           argv: list[str]) -> dict[str, Any]:
    """Final model, export of the best one, curves and summary."""
    from .callbacks import plot_curves, read_curves, save_model_atomic, save_pickle_atomic
    from .pretrained import export_policy

    save_model_atomic(model, run_dir / "model.zip")
    venv = model.get_vec_normalize_env()
    if venv is not None:
        save_pickle_atomic(venv, run_dir / "vecnormalize.pkl")
    rows = read_curves(run_dir / "curves.csv")
    label = f"{cfg.algo} seed {cfg.seed}"
    plot_curves({label: rows}, run_dir / "curves.png", title=label)
    best_dir = run_dir / "best" if (run_dir / "best" / "state.json").exists() else None
    best_model, best_norm = load_saved(best_dir, cfg) if best_dir else (model, venv)
    best_row = max(rows, key=_objective) if rows else {}
    summary = {
        "algo": cfg.algo, "seed": cfg.seed, "num_timesteps": int(model.num_timesteps),
        "wall_time_s": round(callback.wall_time, 1),
        "steps_per_s": round(model.num_timesteps / max(callback.wall_time, 1e-9), 1),
        "process_cpu_time_s": round(time.process_time(), 1),
        **_update_figures(model, callback.wall_time),
        "final": {k: float(v) for k, v in rows[-1].items() if k.startswith("val_")} if rows
        else {},
        "best": {k: float(v) for k, v in best_row.items()
                 if k.startswith("val_") or k == "timesteps"},
    }
    _write_yaml(run_dir / "summary.yml", summary)
    command = (run_dir / "command.txt").read_text().strip() if (run_dir / "command.txt").exists() \
        else ""
    meta = {"name": f"{cfg.algo}", "algo": cfg.algo, "seed": cfg.seed, "command": command,
            "training": summary, "config": cfg.to_dict()}
    if cfg.env_id != ENV_ID:  # a quarter-car agent's file names no env (the default)
        meta["env_id"] = cfg.env_id
    if cfg.residual:  # the export computes the law itself (agents.pretrained)
        meta["residual"] = {k: cfg.residual[k] for k in ("law", "scale", "gains")}
    export_policy(best_model, best_norm, run_dir / "export", shipped_env_kwargs(cfg), meta,
                  frame_stack=cfg.frame_stack)
    return summary


def _update_figures(model: Any, wall_time: float) -> dict[str, Any]:
    """Gradient updates of the run, per second of wall time and per env step."""
    from .updates import gradient_updates

    n = gradient_updates(model, int(model.num_timesteps))
    return {"gradient_updates": n, "updates_per_s": round(n / max(wall_time, 1e-9), 1),
            "update_to_data": round(n / max(1, int(model.num_timesteps)), 4)}


def _objective(row: dict[str, Any]) -> float:
    """A curve row's validation objective (the best model's criterion)."""
    value = row.get("val_objective")
    return float(value) if value not in (None, "") else -math.inf


def shipped_env_kwargs(cfg: TrainConfig) -> dict[str, Any]:
    """Env keywords an exported agent runs with: the common ``env_kwargs`` minus the road
    (and minus the variant keys, e.g. axle and load, that it was trained across), always
    naming the plant it was trained on."""
    kw = dict(cfg.env_kwargs)
    kw.pop("road", None)
    if cfg.randomize:  # trained across drawn plants: it names none of them
        return kw
    if len(cfg.env_variants) == 1:
        kw.update(cfg.env_variants[0])
    plants = {v.get("plant", kw.get("plant", "paper")) for v in cfg.env_variants or [{}]}
    if len(plants) == 1:
        kw["plant"] = plants.pop()
    return kw


# --- entry point ----------------------------------------------------------------------


def resolve(args: argparse.Namespace) -> tuple[TrainConfig, Path]:
    """The config and the run folder of the arguments (a resumed run: its own config)."""
    if args.resume is not None:
        run_dir = args.resume
        if not (run_dir / "checkpoint" / "state.json").exists():
            raise ConfigError(f"--resume {run_dir}: no checkpoint/state.json there")
        cfg = load_config(run_dir / "config.yml", args.overrides,
                          n_timesteps=args.total_timesteps)
        return cfg, run_dir
    if args.config is None:
        raise ConfigError("give --config NAME|FILE (or --resume RUN_DIR)")
    cfg = load_config(args.config, args.overrides, seed=args.seed,
                      n_timesteps=args.total_timesteps)
    return cfg, args.out or default_run_dir(cfg)


def main(argv: list[str] | None = None) -> int:
    """Run ``hps-gym train``; returns the exit status (130 when interrupted)."""
    argv = list(sys.argv[1:] if argv is None else argv)
    args = parse_args(argv)
    if args.report is not None:
        from .callbacks import write_report

        print(write_report(args.report, args.report_out, args.eval_summary))
        return 0
    try:
        cfg, run_dir = resolve(args)
    except (ConfigError, OSError) as err:
        print(f"hps-gym train: {err}", file=sys.stderr)
        return 2
    if args.resume is None:
        write_run_files(run_dir, cfg, argv)
    else:
        _write_yaml(run_dir / "config.yml", cfg.to_file_dict())
    try:
        summary = train(cfg, run_dir, resume=args.resume is not None,
                        progress=_progress(cfg, args.no_progress), argv=argv, echo=True)
    except KeyboardInterrupt:
        return 130
    if args.export is not None:
        _copy_export(run_dir / "export", args.export)
    if args.records is not None:
        from .records import copy_records

        copy_records(run_dir, args.records)
    print(f"run folder: {run_dir}  ({summary['num_timesteps']} steps, "
          f"{summary['wall_time_s']:.0f} s; best validation Wk ratio "
          f"{summary['best'].get('val_wk_ratio', float('nan')):.3f})")
    return 0


def _copy_export(src: Path, dst: Path) -> None:
    from hps_gym.files import atomic_write

    dst.mkdir(parents=True, exist_ok=True)
    for f in src.iterdir():
        with atomic_write(dst / f.name) as fh:
            fh.write(f.read_bytes())


if __name__ == "__main__":
    sys.exit(main())
