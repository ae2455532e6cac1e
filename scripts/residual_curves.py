"""Validation objective of residual runs against wall time and against gradient updates.

Reads each run's committed ``curves.csv`` (docs/agents/v3/records/NAME) and draws the
validation objective [% vs passive] against training wall time [min] and against
gradient updates, with the law's own score (the run's step-0 validation: the untrained
residual is the law) as a dashed line.

Usage::

    python scripts/residual_curves.py docs/agents/v3/records/fast-paper-s* \\
        --out docs/agents/v3/fast_paper_curves.png
"""

from __future__ import annotations

import argparse
import csv
import sys
from pathlib import Path


def main(argv: list[str] | None = None) -> int:
    """Command line."""
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("runs", nargs="+", type=Path)
    p.add_argument("--out", type=Path, required=True)
    args = p.parse_args(argv)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True, sharey=True)
    law = None
    for run in args.runs:
        with open(run / "curves.csv", newline="", encoding="utf-8") as fh:
            rows = list(csv.DictReader(fh))
        y = [float(r["val_objective"]) for r in rows]
        law = y[0] if law is None else law
        axes[0].plot([float(r["wall_time_s"]) / 60 for r in rows], y, marker=".", label=run.name)
        axes[1].plot([float(r["gradient_updates"]) for r in rows], y, marker=".", label=run.name)
    for ax in axes:
        if law is not None:
            ax.axhline(law, color="k", ls="--", lw=0.8, label="the law (step 0)")
        ax.grid(alpha=0.3)
    axes[0].set_xlabel("training wall time [min]")
    axes[1].set_xlabel("gradient updates")
    axes[0].set_ylabel("validation objective [% vs passive]")
    axes[1].legend(fontsize=7)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.out, dpi=100)
    return 0


if __name__ == "__main__":
    sys.exit(main())
