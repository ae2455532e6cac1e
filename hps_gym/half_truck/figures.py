"""The half-truck's response to one bump met by both axles: data, then its figure.

:func:`bump_response` simulates (no I/O); :func:`bump_figure` draws the bounce, the
pitch and the seat acceleration of both plants, loaded and empty, with the times the
front and the rear tire reach the bump; :func:`main` writes the committed png
(``scripts/half_truck_bump_figure.py``, ``docs/environment.md``).
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

import numpy as np

from hps_gym.half_truck import params as hparams
from hps_gym.half_truck import physics as hphys
from hps_gym.roads import BumpRoad

BUMP = BumpRoad(amplitude=0.065, length=0.64, speed=5.0, start=2.5)
"""The paper's half-sine bump (Eq. 15, 0.065 m x 0.64 m) at 5 m/s, reached at 0.5 s."""
CASES = (("paper", "full"), ("field", "full"), ("field", "empty"))
"""(plant, load) of the figure's lines."""


def bump_response(plant: str, load: str | float, road: BumpRoad = BUMP,
                  duration: float = 4.0, dt: float = 1e-3) -> dict[str, Any]:
    """Passive response of the half-truck to ``road``: the signals of
    :func:`hps_gym.half_truck.physics.simulate` plus the bump's arrival at each axle [s]."""
    truck = hparams.preset(load, plant=plant)
    res = hphys.simulate(truck, road, duration, dt=dt)
    res["front_arrival"] = road.start / road.speed
    res["rear_arrival"] = (road.start + truck.wheelbase) / road.speed
    return res


def bump_figure(road: BumpRoad = BUMP, cases=CASES):
    """A matplotlib Figure: bounce [mm], pitch [mrad] and seat acceleration [m/s^2]."""
    import matplotlib

    if matplotlib.get_backend().lower() != "agg":
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(3, 1, figsize=(8, 7.5), sharex=True)
    for plant, load in cases:
        res = bump_response(plant, load, road)
        label = f"{plant} plant, {load}"
        axes[0].plot(res["t"], 1e3 * res["bounce"], label=label)
        axes[1].plot(res["t"], 1e3 * res["pitch"], label=label)
        axes[2].plot(res["t"], res["seat_acc"], label=label)
    for ax in axes:
        for key in ("front_arrival", "rear_arrival"):
            ax.axvline(res[key], color="0.6", lw=0.8, ls="--")
        ax.grid(alpha=0.3)
    for key, text in (("front_arrival", "front tire on the bump"),
                      ("rear_arrival", "rear tire on the bump")):
        axes[0].annotate(text, (res[key], 1.0), xycoords=("data", "axes fraction"),
                         xytext=(3, -12), textcoords="offset points", fontsize=8)
    axes[0].set_ylabel("bounce of the CG [mm]")
    axes[1].set_ylabel("pitch, nose up [mrad]")
    axes[2].set_ylabel("seat vertical acc. [m/s$^2$]")
    axes[2].set_xlabel("time [s]")
    axes[0].legend(fontsize=8, loc="lower right")
    fig.suptitle(f"HPSHalfTruck: passive struts over a {100 * road.amplitude:.1f} cm x "
                 f"{road.length:.2f} m bump at {road.speed:g} m/s")
    fig.tight_layout()
    return fig


def main(argv: list[str] | None = None) -> int:
    """Write the figure (``--out``, default docs/half-truck/bump_response.png)."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("docs/half-truck/bump_response.png"))
    args = parser.parse_args(argv)
    fig = bump_figure()
    args.out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}")
    return 0


def peak_summary(res: dict[str, Any]) -> dict[str, float]:
    """Peak |bounce| [m], |pitch| [rad] and |seat acceleration| [m/s^2] of a response."""
    return {k: float(np.max(np.abs(res[k]))) for k in ("bounce", "pitch", "seat_acc")}
