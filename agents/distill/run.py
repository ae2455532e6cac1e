"""``hps-gym distill``: DAgger from the fast preview MPC into an exported student policy.

Each round labels the episodes of :func:`round_tasks` in parallel processes
(:func:`agents.distill.labels.label_episode`), adds them to the dataset, refits the
student (:func:`agents.distill.fit.fit_student`) and scores it on the benchmark's
validation split (the recipe's plants, the benchmark reward, the objective score against
the passive strut, as ``hps-gym train`` validates). The selection rule, fixed before any
evaluation: the round with the highest mean validation objective.

A recipe with ``residual`` fits the network to the teacher's action minus its law's
(:func:`fit_targets`), and every exported round is a residual agent over that law
(:class:`agents.pretrained.ResidualExportedPolicy`), which the next round's episodes play.

A run folder holds ``config.yml`` (the resolved recipe), ``command.txt``,
``versions.yml``, ``curves.csv`` (one row per round), ``summary.yml`` (the pick and the
validation scores of the laws), ``round_<r>/`` (each round's exported student),
``best/`` (the pick) and ``labels/round_<r>.npz`` (the labels; a rerun into the same
folder reuses them, so an interrupted run resumes at its first unlabelled round).
``--records DIR`` copies the small files into a committed folder; ``--ship NAME``
writes the pick into ``agents/pretrained/NAME``.

Usage::

    hps-gym distill --config distill/mpc_preview --out runs/distill-preview \\
        --records docs/agents/distill/mpc-preview --ship distill-preview
"""

from __future__ import annotations

import argparse
import csv
import io
import os
import shlex
import shutil
import sys
import time
from collections.abc import Sequence
from dataclasses import asdict
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from .config import DistillConfig, load_recipe
from .fit import Student, fit_student
from .labels import EpisodeTask, label_episode

__all__ = ["fit_targets", "main", "residual_spec", "round_tasks", "run"]

RECORDS = ("config.yml", "command.txt", "versions.yml", "curves.csv", "summary.yml")


def _note(msg: str) -> None:
    print(f"hps-gym distill: {msg}", file=sys.stderr, flush=True)


def round_tasks(cfg: DistillConfig, r: int, student: str | None) -> list[EpisodeTask]:
    """The episodes of round ``r``: the training road set drawn with ``road_seed + r`` on
    every plant (and ``n_sine`` stratified sines per strut and load), a share
    ``payload_fraction`` of them with a payload drawn uniform in [0, 1], the mixing
    probability ``beta[r]``."""
    from hps_gym.analysis.suite import stratified_sine_scenarios, training_scenarios

    rng = np.random.default_rng((cfg.seed, r))
    tasks = []
    for plant in cfg.plants:
        roads = training_scenarios(cfg.n_default, cfg.n_iso, seed=cfg.road_seed + r,
                                   duration=cfg.duration)
        if cfg.n_sine:
            roads += stratified_sine_scenarios(cfg.n_sine, seed=cfg.road_seed + r,
                                               duration=cfg.duration)
        for s in roads:
            load = s.load
            if rng.random() < cfg.payload_fraction:
                load = round(float(rng.uniform(0.0, 1.0)), 3)
            tasks.append(EpisodeTask(plant, s.axle, load, dict(s.road), s.seed, cfg.duration,
                                     dict(cfg.env_kwargs), cfg.frame_stack,
                                     asdict(cfg.teacher), float(cfg.beta[r]),
                                     int(rng.integers(2**31)), student))
    return tasks


def _label_round(tasks: list[EpisodeTask], workers: int) -> list[dict[str, Any]]:
    if workers == 1:
        return [label_episode(t) for t in tasks]
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor

    with ProcessPoolExecutor(workers, mp_context=mp.get_context("spawn")) as pool:
        return list(pool.map(label_episode, tasks))


def _save_labels(path: Path, episodes: list[dict[str, Any]], wall_s: float) -> None:
    """The round's labels, with its labelling wall time and the load average at its end
    (so a resumed run reports the labelling it reuses)."""
    from hps_gym.files import atomic_write

    arrays = {"obs": np.concatenate([e["obs"] for e in episodes]),
              "label": np.concatenate([e["label"] for e in episodes]),
              "teacher_played": np.concatenate([e["teacher_played"] for e in episodes]),
              "length": np.array([len(e["label"]) for e in episodes]),
              "return": np.array([e["return"] for e in episodes]),
              "mpc_p50_ms": np.array([e["mpc_p50_ms"] for e in episodes]),
              "mpc_p99_ms": np.array([e["mpc_p99_ms"] for e in episodes]),
              "wall_s": np.array([e["wall_s"] for e in episodes]),
              "label_wall_s": np.array(wall_s),
              "load_1min": np.array(os.getloadavg()[0])}
    with atomic_write(path) as fh:
        np.savez(fh, **arrays)


def trained_on(cfg: DistillConfig) -> dict[str, Any]:
    """What a recipe's student was trained on, as :func:`agents.describe.describe` reads
    it from an exported agent's ``trained_on``: text, randomised payloads, plants."""
    payload = (f", {cfg.payload_fraction:.0%} of the episodes with a payload uniform in "
               "[0, 1]") if cfg.payload_fraction else ""
    sines = f" and {cfg.n_sine} stratified sines" if cfg.n_sine else ""
    return {"text": f"the {' and '.join(cfg.plants)} plants (front, rear; full, empty"
                    f"{payload}), the training roads{sines}, by DAgger from the MPC",
            "payloads": cfg.payload_fraction > 0, "plants": list(cfg.plants)}


def residual_spec(cfg: DistillConfig) -> dict[str, Any] | None:
    """A residual recipe's law as an exported agent stores it: ``{law, scale, gains}``,
    the gains the plant's tuned ones; None without ``residual``."""
    if cfg.residual is None:
        return None
    from hps_gym.controllers.residual import resolved_gains

    law = cfg.residual.law
    return {"law": law, "scale": float(cfg.residual.scale),
            "gains": resolved_gains(law, {"plant": cfg.plants[0]})}


def fit_targets(obs: np.ndarray, label: np.ndarray, cfg: DistillConfig,
                spec: dict[str, Any] | None) -> np.ndarray:
    """What the network is fitted to: the teacher's actions, or for a residual student the
    teacher's action minus the law's on the current observation (the last of the stacked
    ``obs``), over ``scale``, clipped to [-1, 1]."""
    if spec is None:
        return label
    from hps_gym.controllers.residual import ResidualLaw, base_actions

    law = ResidualLaw.from_spec(spec, {**cfg.env_kwargs, "plant": cfg.plants[0]})
    base = base_actions(law.base, obs[:, -(obs.shape[1] // cfg.frame_stack):])
    return np.clip((label - base) / spec["scale"], -1.0, 1.0).astype(np.float32)


def _action_units(rec: dict[str, Any], spec: dict[str, Any] | None) -> dict[str, Any]:
    """The fit's errors in action units: a residual's target is the action over
    ``scale``, so its squared errors scale by ``scale**2`` (exact where no target is
    clipped, always with ``scale`` 2)."""
    if spec is None:
        return rec
    k = spec["scale"] ** 2
    return {**rec, "train_mse": rec["train_mse"] * k, "heldout_mse": rec["heldout_mse"] * k}


def _export(student: Student, folder: Path, cfg: DistillConfig, meta: dict[str, Any]) -> Path:
    from ..pretrained import write_exported

    return write_exported(folder, student.layers, student.activations, "tanh",
                          np.array([-1.0], np.float32), np.array([1.0], np.float32),
                          student.normaliser.as_tuple(), dict(cfg.env_kwargs), meta,
                          cfg.frame_stack)


def validate(folder: Path, cfg: DistillConfig, passive: dict[str, np.ndarray] | None = None
             ) -> tuple[dict[str, float], dict[str, np.ndarray]]:
    """Validation objective of an exported student: the mean over the recipe's plants'
    episodes and per plant (``val_objective_<plant>``); and the passive strut's metrics."""
    from ..callbacks import objective_score, passive_act, rollout_metrics, suite_scenarios
    from ..pretrained import load_exported

    scen = suite_scenarios(dict(cfg.env_kwargs), cfg.plants, cfg.validation_seeds)
    if passive is None:
        passive = rollout_metrics(scen, passive_act)
    policy = load_exported(folder)
    policy.reset()
    m = rollout_metrics(scen, lambda obs: policy.predict(obs)[0])
    score = objective_score(m["reward"], passive["reward"])
    plants = np.array([s["plant"] for s in scen])
    out = {"val_objective": float(np.mean(score))}
    for p in cfg.plants:
        out[f"val_objective_{p}"] = float(np.mean(score[plants == p]))
    return out, passive


def _write_curve(path: Path, rows: list[dict[str, Any]]) -> None:
    from hps_gym.files import write_atomic

    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=list(rows[0]), lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    write_atomic(path, buf.getvalue())


def _write_yaml(path: Path, data: Any) -> None:
    from hps_gym.files import write_atomic

    write_atomic(path, yaml.safe_dump(data, sort_keys=False))


def run(cfg: DistillConfig, out: Path, argv: Sequence[str] = (), rounds: int | None = None
        ) -> dict[str, Any]:
    """Run (or resume) the DAgger rounds of a recipe into ``out``; returns the summary.

    Args:
        cfg: The recipe.
        out: The run folder.
        argv: The command's arguments (``command.txt``).
        rounds: Stop after this many of the recipe's rounds (None: all of them); the
            summary's selection rule says that the run stopped early.

    Raises:
        ValueError: ``rounds`` outside [1, ``cfg.rounds``].
    """
    from ..train import _versions

    n_rounds = cfg.rounds if rounds is None else rounds
    if int(n_rounds) != n_rounds or not 1 <= n_rounds <= cfg.rounds:
        raise ValueError(f"rounds={rounds!r} must be an integer in [1, {cfg.rounds}] (the "
                         "recipe's rounds)")

    out.mkdir(parents=True, exist_ok=True)
    _write_yaml(out / "config.yml", cfg.to_dict())
    from hps_gym.files import write_atomic

    write_atomic(out / "command.txt", "hps-gym distill " + shlex.join(argv) + "\n")
    _write_yaml(out / "versions.yml", _versions())
    elapsed = 0.0  # labelling (as recorded with the labels), fits and validations [s]
    xs, ys, eps, rows = [], [], [], []
    student: Student | None = None
    folder: Path | None = None
    passive = None
    n_ep = 0
    spec = residual_spec(cfg)
    for r in range(int(n_rounds)):
        path = out / "labels" / f"round_{r}.npz"
        if not path.is_file():
            tasks = round_tasks(cfg, r, None if folder is None else str(folder))
            _note(f"round {r}: labelling {len(tasks)} episodes (beta {cfg.beta[r]:g}) in "
                  f"{cfg.workers} processes")
            path.parent.mkdir(parents=True, exist_ok=True)
            t0 = time.perf_counter()
            episodes = _label_round(tasks, cfg.workers)
            _save_labels(path, episodes, time.perf_counter() - t0)
        with np.load(path) as data:
            lab = {k: data[k] for k in data.files}
        label_wall = float(lab.get("label_wall_s", np.nan))
        t_fit = time.perf_counter()
        xs.append(lab["obs"])
        ys.append(fit_targets(lab["obs"], lab["label"], cfg, spec))
        eps.append(np.repeat(np.arange(n_ep, n_ep + len(lab["length"])), lab["length"]))
        n_ep += len(lab["length"])
        x, y, e = np.concatenate(xs), np.concatenate(ys), np.concatenate(eps)
        student, rec = fit_student(x, y, e, cfg.net_arch, cfg.fit, cfg.seed + r, student)
        rec = _action_units(rec, spec)
        meta = {"name": "distilled", "algo": "dagger", "seed": cfg.seed, "round": r,
                "command": "hps-gym distill " + shlex.join(argv),
                "teacher": asdict(cfg.teacher), "labels": int(len(y)),
                "trained_on": trained_on(cfg), **({"residual": spec} if spec else {})}
        folder = _export(student, out / f"round_{r}", cfg, meta)
        scores, passive = validate(folder, cfg, passive)
        elapsed += label_wall + time.perf_counter() - t_fit
        row = {"round": r, "beta": cfg.beta[r], "episodes": n_ep, "labels": int(len(y)),
               "teacher_share": round(float(lab["teacher_played"].mean()), 4),
               "label_wall_s": round(label_wall, 1),
               "mpc_step_p50_ms": round(float(np.median(lab["mpc_p50_ms"])), 2),
               "mpc_step_p99_ms": round(float(np.median(lab["mpc_p99_ms"])), 2),
               "labelling_cpu_s": round(float(lab["wall_s"].sum()), 1),
               "mixture_return": round(float(lab["return"].mean()), 3),
               **{k: round(v, 6) if isinstance(v, float) else v for k, v in rec.items()},
               "updates_per_s": round(rec["updates"] / max(rec["fit_wall_s"], 1e-9), 1),
               **{k: round(v, 4) for k, v in scores.items()},
               "load_1min": round(float(lab.get("load_1min", np.nan)), 2),
               "wall_time_s": round(elapsed, 1)}
        rows.append(row)
        _write_curve(out / "curves.csv", rows)
        _note(f"round {r}: {len(y):,} labels, fit mse {rec['train_mse']:.4f} / held-out "
              f"{rec['heldout_mse']:.4f}; validation objective {scores['val_objective']:+.2f} %")
    best = max(rows, key=lambda row: row["val_objective"])
    if (out / "best").exists():
        shutil.rmtree(out / "best")
    shutil.copytree(out / f"round_{best['round']}", out / "best")
    plants = "both plants" if len(cfg.plants) > 1 else f"the {cfg.plants[0]} plant"
    stopped = "" if n_rounds == cfg.rounds else \
        f"; the run stopped after {n_rounds} of the recipe's {cfg.rounds} rounds"
    summary = {"selection_rule": "the round with the highest mean validation objective "
               f"({plants}, the benchmark's validation split){stopped}",
               "best_round": int(best["round"]), "best": best,
               "labels": int(rows[-1]["labels"]),
               "wall_time_s": rows[-1]["wall_time_s"]}
    _write_yaml(out / "summary.yml", summary)
    return summary


def step_latency(folder: Path, labels: Path, n: int = 3000) -> dict[str, float]:
    """Wall time of the exported policy's ``predict`` on one observation [us]: p50, p99
    and max over ``n`` consecutive steps of the labelled episodes (the first call, which
    allocates the history, left out)."""
    from ..pretrained import load_exported

    policy = load_exported(folder)
    with np.load(labels) as data:
        stacked = data["obs"][: n + 1]
    raw = stacked[:, -policy.obs_dim:]
    times = np.empty(len(raw))
    for i, obs in enumerate(raw):
        t0 = time.perf_counter()
        policy.predict(obs)
        times[i] = time.perf_counter() - t0
    us = times[1:] * 1e6
    return {"p50": round(float(np.percentile(us, 50)), 2),
            "p99": round(float(np.percentile(us, 99)), 2), "max": round(float(us.max()), 2),
            "n": int(len(us))}


def ship(out: Path, name: str, summary: dict[str, Any]) -> Path:
    """Write the pick into ``agents/pretrained/<name>`` (agent.yml gets the summary), and
    add the exported policy's step time to the run's ``summary.yml``."""
    from ..pretrained import PRETRAINED_DIR

    src = out / "best"
    summary["step_us"] = step_latency(src, out / "labels" / "round_0.npz")
    _write_yaml(out / "summary.yml", summary)
    info = yaml.safe_load((src / "agent.yml").read_text())
    info["name"] = name
    info["training"] = {"selection": summary["selection_rule"],
                        "best_round": summary["best_round"], "labels": summary["labels"],
                        "wall_time_s": summary["wall_time_s"], "step_us": summary["step_us"],
                        "best": {k: v for k, v in summary["best"].items()
                                 if k.startswith("val_")}}
    dest = PRETRAINED_DIR / name
    from hps_gym.files import write_atomic

    write_atomic(dest / "policy.npz", (src / "policy.npz").read_bytes())
    _write_yaml(dest / "agent.yml", info)
    return dest


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``hps-gym distill``."""
    argv = list(sys.argv[1:] if argv is None else argv)
    ap = argparse.ArgumentParser(prog="hps-gym distill", description=__doc__.split("\n")[0])
    ap.add_argument("--config", default="distill/mpc_preview",
                    help="recipe: a path or a shipped name (default distill/mpc_preview)")
    ap.add_argument("--out", type=Path, required=True, help="run folder (resumes in it)")
    ap.add_argument("--records", type=Path, help="copy the small records into this folder")
    ap.add_argument("--ship", metavar="NAME", help="write the pick to agents/pretrained/NAME")
    ap.add_argument("--rounds", type=int, default=None,
                    help="stop after this many of the recipe's rounds (summary.yml says so)")
    args = ap.parse_args(argv)
    cfg = load_recipe(args.config)
    if args.rounds is not None and not 1 <= args.rounds <= cfg.rounds:
        ap.error(f"--rounds {args.rounds}: the recipe has {cfg.rounds} rounds; give 1 to "
                 f"{cfg.rounds}")
    summary = run(cfg, args.out, argv, args.rounds)
    if args.ship:
        _note(f"shipped {ship(args.out, args.ship, summary)}")
    if args.records:
        from ..records import copy_records

        copy_records(args.out, args.records, RECORDS)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
