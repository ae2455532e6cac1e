"""The study's time-history figure of one scenario."""

from __future__ import annotations

import os
import sys
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

from hps_gym.optimal.study.cases import Case
from hps_gym.optimal.study.solve import AGENT_PREFIX, BEST_START, run_mpc

__all__ = ["figure_caption", "figure_histories", "replay_histories", "write_figure"]


def figure_histories(hist: dict[str, Any], best_law: str) -> dict[str, Any]:
    """The figure's traces in order: passive, the best law, MPC with preview, the agents,
    the ceiling (those present)."""
    order = ["passive", best_law, "mpc_preview",
             *(k for k in hist if k.startswith(AGENT_PREFIX)), "ceiling"]
    return {k: hist[k] for k in order if k in hist and hist[k] is not None}


def write_figure(path: Path, hist: dict[str, Any], dt: float, title: str,
                 best_law: str = "") -> None:
    """Time histories of one scenario, one line per controller (``hist``: name -> the
    per-step signals of its rollout)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    panels = (("body_acc_weighted", "Wk-weighted body acc. [m/s$^2$]", 1.0),
              ("tire_force", "dynamic tire load [kN]", 1e-3),
              ("deflection", "strut deflection [mm]", 1e3),
              ("orifice_area", "orifice area [mm$^2$]", 1e6))
    fig, axes = plt.subplots(len(panels), 1, figsize=(8, 9), sharex=True)
    for ax, (key, label, scale) in zip(axes, panels):
        for name, sig in hist.items():
            t = (np.arange(sig[key].size) + 1) * dt
            text = name.replace("_", " ") + (" (best law)" if name == best_law else "")
            ax.plot(t, sig[key] * scale, lw=1.6 if name == "ceiling" else 1.0, label=text)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[0].legend(ncol=3, fontsize=8)
    axes[0].set_title(title)
    axes[-1].set_xlabel("time [s]")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".png")
    os.close(fd)
    fig.savefig(tmp, dpi=110)
    plt.close(fig)
    os.replace(tmp, path)


def figure_caption(case: Case, hist: dict[str, Any], best_law: str) -> str:
    names = ", ".join(f"`{k}`" + (" (best classical law on this episode)" if k == best_law
                                  else "")
                      for k in hist)
    return f"Time histories of `{case.name}` ({case.duration:g} s): {names}."


def _checked(ro: Any, row: dict[str, Any], what: str) -> Any:
    """``ro.signals``, after warning when its return is not the row's."""
    j = float(row["episode_return"])
    if abs(ro.episode_return - j) > 1e-9 * max(1.0, abs(j)):
        print(f"warning: the figure's {what} returns {ro.episode_return!r}, its row "
              f"{j!r}", file=sys.stderr, flush=True)
    return ro.signals


def replay_histories(case: Case, by: dict[str, dict[str, Any]], schedule: np.ndarray,
                     horizon: int | None) -> tuple[dict[str, Any], str, float]:
    """The figure's traces of one scenario from its rows, nothing solved offline: the
    passive strut, the best law, MPC with preview (re-run; None: left out) and the ceiling
    (its schedule replayed). Returns (histories, the best law's key, dt)."""
    from hps_gym.optimal.ceiling import controller_start
    from hps_gym.optimal.scenario import make_scenario, rollout

    sc = make_scenario(case.env_kwargs, case.road)
    hist = {"passive": _checked(rollout(sc, np.zeros(sc.n_steps)), by["passive"], "passive")}
    law = next(k for k, r in by.items() if r["note"] == BEST_START)
    hist[law] = _checked(controller_start(sc, law), by[law], law)
    if horizon is not None and "mpc_preview" in by:
        try:
            ro, _ = run_mpc(sc, True, horizon)
        except ImportError as err:
            print(f"note: the figure leaves MPC out ({err})", file=sys.stderr, flush=True)
        else:
            hist["mpc_preview"] = _checked(ro, by["mpc_preview"], "mpc_preview")
    hist["ceiling"] = _checked(rollout(sc, schedule), by["ceiling"], "ceiling schedule")
    return hist, law, sc.config.dt

