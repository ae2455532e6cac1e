"""A run's learning curves: its ``curves.csv`` (one row per validation), their plots, and
the training report over several runs (``hps-gym train --report``)."""

from __future__ import annotations

import csv
import math
from pathlib import Path
from typing import Any

import numpy as np

from hps_gym.files import atomic_write

__all__ = ["CURVE_FIELDS", "append_curve", "plot_curves", "read_curves", "write_report"]

CURVE_FIELDS = ("timesteps", "wall_time_s", "train_episode_reward", "val_reward",
                "val_wk_ratio", "val_tire_ratio", "val_stop_time_s", "steps_per_s",
                "val_objective", "gradient_updates", "updates_per_s", "update_to_data")
"""Columns of the run's ``curves.csv``: every validation's figures, the env steps and
gradient updates so far (:func:`agents.updates.gradient_updates`), their rates over this
session and the update-to-data ratio (updates per env step)."""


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
