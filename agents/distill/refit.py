"""Refit a DAgger run's student on all its labels: network size, epochs, and specialists.

A DAgger run (:mod:`agents.distill.run`) refits one network round after round, warm, for
the recipe's ``fit.epochs`` each. This study fits fresh students on the run's whole
aggregated dataset (every round's labels) over a grid of network widths and epochs
(:data:`GRID`), for three scopes: the generalist (both plants' labels, scored on both)
and a specialist per plant (that plant's labels only, scored on that plant, as the
plant's tuned law is tuned on it alone). Every fit is scored on the benchmark's
validation split as the run scores its rounds. The selection rule, fixed before the
study ran: per scope, the highest mean validation objective over the scope's plants, the
run's own pick (``best`` of its ``summary.yml``) a candidate beside the refits.

    python -m agents.distill.refit --run /work/runs/distill-sensors-ar \\
        --records docs/agents/distill/mpc-sensors-ar      # writes <records>/refit.csv

Each fit is exported to ``<run>/refit/<scope>-<fit>/`` and each scope's pick is copied
to ``<run>/refit/best-<scope>/``; a rerun reuses the fits already in the record.
"""

from __future__ import annotations

import argparse
import csv
import io
import os
import shutil
import sys
from collections.abc import Mapping, Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np
import yaml

__all__ = ["CSV", "GRID", "SCOPES", "episode_plants", "main", "pairs_file", "pick", "read",
           "refit"]

CSV = "refit.csv"
"""The study's record in a run's records folder."""
GRID: tuple[tuple[str, tuple[int, ...], int], ...] = (
    ("128x2-e30", (128, 128), 30),
    ("128x2-e100", (128, 128), 100),
    ("256x2-e100", (256, 256), 100),
    ("256x3-e100", (256, 256, 256), 100),
)
"""(name, hidden widths, epochs) of the fits; the first is the recipe's own fit."""
SCOPES = ("both", "paper", "field")
"""The generalist (``both``) and the per-plant specialists."""
COLUMNS = ("scope", "fit", "net_arch", "epochs", "labels", "train_mse", "heldout_mse",
           "updates", "fit_wall_s", "updates_per_s", "val_objective", "val_objective_paper",
           "val_objective_field", "load_1min")


def episode_plants(cfg: Any, run: Path) -> tuple[np.ndarray, np.ndarray, np.ndarray,
                                                 np.ndarray]:
    """The run's aggregated labels: stacked inputs, teacher actions, episode index and
    the plant of every sample (from :func:`agents.distill.run.round_tasks`' order, in
    which the labels are saved)."""
    from .run import round_tasks

    xs, ys, eps, plants = [], [], [], []
    n_ep = 0
    for r in range(cfg.rounds):
        with np.load(run / "labels" / f"round_{r}.npz") as data:
            obs, label, length = data["obs"], data["label"], data["length"]
        tasks = round_tasks(cfg, r, None)
        if len(tasks) != len(length):
            raise ValueError(f"{run}/labels/round_{r}.npz has {len(length)} episodes, the "
                             f"recipe's round {r} has {len(tasks)}")
        xs.append(obs)
        ys.append(label)
        eps.append(np.repeat(np.arange(n_ep, n_ep + len(length)), length))
        plants.append(np.repeat([t.plant for t in tasks], length))
        n_ep += len(length)
    return (np.concatenate(xs), np.concatenate(ys), np.concatenate(eps),
            np.concatenate(plants))


def _scope_plants(cfg: Any, scope: str) -> tuple[str, ...]:
    return tuple(cfg.plants) if scope == "both" else (scope,)


def _fit_one(cfg: Any, data: tuple[np.ndarray, ...], scope: str, name: str,
             net_arch: tuple[int, ...], epochs: int, folder: Path,
             passive: dict[str, Any]) -> dict[str, Any]:
    """Fit, export and validate one student; ``passive`` caches the passive strut's
    validation metrics per scope."""
    from .fit import fit_student
    from .run import _export, trained_on, validate

    x, y, e, plant = data
    keep = np.isin(plant, _scope_plants(cfg, scope))
    scoped = replace(cfg, plants=_scope_plants(cfg, scope), net_arch=net_arch,
                     fit=replace(cfg.fit, epochs=epochs))
    student, rec = fit_student(x[keep], y[keep], e[keep], net_arch, scoped.fit, cfg.seed)
    meta = {"name": "distilled", "algo": "dagger-refit", "seed": cfg.seed, "scope": scope,
            "fit": name, "teacher": dict(cfg.to_dict()["teacher"]),
            "labels": int(keep.sum()), "trained_on": trained_on(scoped)}
    _export(student, folder, scoped, meta)
    scores, passive[scope] = validate(folder, scoped, passive.get(scope))
    return {"scope": scope, "fit": name, "net_arch": "x".join(map(str, net_arch)),
            "epochs": epochs, "labels": int(keep.sum()),
            "train_mse": round(rec["train_mse"], 6), "heldout_mse": round(rec["heldout_mse"], 6),
            "updates": rec["updates"], "fit_wall_s": rec["fit_wall_s"],
            "updates_per_s": round(rec["updates"] / max(rec["fit_wall_s"], 1e-9), 1),
            **{k: round(scores.get(k, float("nan")), 4) for k in COLUMNS[10:13]},
            "load_1min": round(os.getloadavg()[0], 2)}


def _dagger_row(run: Path, scope: str) -> dict[str, Any]:
    """The run's own pick as a candidate of ``scope`` (its round's row in ``summary.yml``)."""
    best = yaml.safe_load((run / "summary.yml").read_text())["best"]
    score = (best["val_objective"] if scope == "both" else best[f"val_objective_{scope}"])
    return {"scope": scope, "fit": f"dagger-round-{best['round']}", "net_arch": "",
            "epochs": "", "labels": best["labels"], "train_mse": best["train_mse"],
            "heldout_mse": best["heldout_mse"], "updates": best["updates"],
            "fit_wall_s": best["fit_wall_s"], "updates_per_s": best["updates_per_s"],
            "val_objective": round(score, 4),
            "val_objective_paper": best["val_objective_paper"],
            "val_objective_field": best["val_objective_field"],
            "load_1min": best["load_1min"]}


def pick(rows: Sequence[Mapping[str, Any]], scope: str) -> Mapping[str, Any]:
    """The selection rule: the row of ``scope`` with the highest ``val_objective``."""
    return max((r for r in rows if r["scope"] == scope), key=lambda r: float(r["val_objective"]))


def pairs_file(scope: str) -> str:
    """The records' file of a scope's pick paired with the laws (:mod:`agents.distill.pairs`
    ``--agent <run>/refit/best-<scope> --name ...``)."""
    return f"refit_pairs_{scope}.csv"


def read(path: Path) -> list[dict[str, Any]]:
    """The rows of a ``refit.csv`` (none when it does not exist)."""
    return list(csv.DictReader(io.StringIO(path.read_text()))) if path.is_file() else []


def _order(row: Mapping[str, Any]) -> tuple[int, int]:
    """Rows by scope, the run's pick first, then the fits in :data:`GRID` order."""
    fits = [name for name, _, _ in GRID]
    scope = SCOPES.index(row["scope"]) if row["scope"] in SCOPES else len(SCOPES)
    fit = fits.index(row["fit"]) + 1 if row["fit"] in fits else 0
    return scope, fit


def _write(path: Path, rows: Sequence[Mapping[str, Any]]) -> None:
    from hps_gym.analysis.report import csv_text
    from hps_gym.files import write_atomic

    write_atomic(path, csv_text(sorted(rows, key=_order), COLUMNS))


def refit(run: Path, records: Path, scopes: Sequence[str] = SCOPES,
          grid: Sequence[tuple[str, tuple[int, ...], int]] = GRID) -> list[dict[str, Any]]:
    """Run the study (fits already in ``records/refit.csv`` are kept) and copy each
    scope's pick to ``<run>/refit/best-<scope>``; returns the record's rows."""
    from .config import recipe_from_mapping

    cfg = recipe_from_mapping(yaml.safe_load((run / "config.yml").read_text()))
    rows = read(records / CSV)
    done = {(r["scope"], r["fit"]) for r in rows}
    data = None
    passive: dict[str, Any] = {}
    for scope in scopes:
        if not any(r["scope"] == scope and r["fit"].startswith("dagger") for r in rows):
            rows.append(_dagger_row(run, scope))
        for name, net_arch, epochs in grid:
            if (scope, name) in done:
                continue
            data = data if data is not None else episode_plants(cfg, run)
            print(f"refit: {scope} {name}", file=sys.stderr, flush=True)
            rows.append(_fit_one(cfg, data, scope, name, net_arch, epochs,
                                 run / "refit" / f"{scope}-{name}", passive))
            _write(records / CSV, rows)
        best = pick(rows, scope)
        if not str(best["fit"]).startswith("dagger"):
            dest = run / "refit" / f"best-{scope}"
            if dest.exists():
                shutil.rmtree(dest)
            shutil.copytree(run / "refit" / f"{scope}-{best['fit']}", dest)
    _write(records / CSV, rows)
    return rows


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m agents.distill.refit``."""
    ap = argparse.ArgumentParser(prog="python -m agents.distill.refit",
                                 description=__doc__.split("\n")[0])
    ap.add_argument("--run", type=Path, required=True, help="a DAgger run folder")
    ap.add_argument("--records", type=Path, required=True, help="its records folder")
    ap.add_argument("--scopes", default=",".join(SCOPES),
                    help=f"comma-separated, of {', '.join(SCOPES)}")
    args = ap.parse_args(argv)
    scopes = [s.strip() for s in args.scopes.split(",") if s.strip()]
    bad = [s for s in scopes if s not in SCOPES]
    if bad:
        ap.error(f"unknown scope {bad[0]!r}; valid: {', '.join(SCOPES)}")
    rows = refit(args.run, args.records, scopes)
    for s in scopes:
        b = pick(rows, s)
        print(f"{s}: {b['fit']} val_objective {float(b['val_objective']):+.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
