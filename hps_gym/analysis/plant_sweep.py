"""Fixed-opening sweep of both plants: ride and road-holding metrics per orifice diameter.

For every plant, axle, load and road family, the passive strut is simulated with a
fixed orifice diameter from 3 to 25 mm (beyond the env's 3.75-15 mm valve range on
both sides), and the ride and road-holding metrics are computed: ISO 2631-1 Wk RMS
of the body acceleration, RMS dynamic tire load over the static load, peak travel,
time on the stops, lift-off time, and how often the field plant's cavitation limit
binds. :mod:`hps_gym.analysis.plant_sweep_report` writes them as docs/field-plant.md.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence

import numpy as np

from hps_gym import comfort, params, physics, roads

__all__ = ["DIAMETERS_MM", "DT", "DURATION", "SEEDS", "SKIP", "SUBSTEPS", "Family", "Results",
           "best", "families", "metrics", "sensitivity", "sweep", "sweep_all"]

DIAMETERS_MM = (3.0, 4.0, 5.0, 6.0, 7.5, 9.0, 10.0, 12.5, 15.0, 20.0, 25.0)
"""Fixed orifice diameters of the sweep [mm] (valve range 3.75-15 mm)."""
DT = 1e-3
"""Output sample interval [s]: the signals are read at the integration rate."""
SUBSTEPS = 2
"""RK4 steps per sample (h = 0.5 ms: stable down to 3 mm, physics.max_stable_step)."""
DURATION = 20.0
"""Simulated time per run [s]."""
SKIP = 3.0
"""Start-up transient left out of every metric [s]."""
SEEDS = (11, 12, 13)
"""ISO 8608 realisations per class."""

Results = dict[tuple[str, str, str, str], list[dict[str, float]]]
"""(plant, axle, load, family name) -> one row of mean metrics per diameter."""


@dataclasses.dataclass(frozen=True)
class Family:
    """A road family of the sweep: a name and its roads."""

    name: str
    roads: tuple[roads.Road, ...]


def families(quick: bool = False) -> list[Family]:
    """The swept road families: the paper's rig sines and bump, ISO 8608 C, D and E.

    Args:
        quick: One ISO seed and the first three families only (a check).

    Returns:
        The families, in report order.
    """
    seeds = SEEDS[:1] if quick else SEEDS
    fams = [
        Family("sine", tuple(roads.SineRoad(0.05, f) for f in (1.0, 2.0, 3.0, 4.0))),
        Family("bump", tuple(roads.BumpRoad(speed=v, start=v * SKIP + v, count=3,
                                            spacing=4.0 * v) for v in (3.0, 5.0, 8.0))),
    ]
    for c in "CDE":
        fams.append(Family(f"iso {c}", tuple(roads.ISO8608Road(c, 10.0, seed=s)
                                             for s in seeds)))
    return fams[:3] if quick else fams


def metrics(res: dict[str, np.ndarray], car: params.QuarterCarParams, k: int) -> dict[str, float]:
    """The sweep's metrics of car k of a batched :func:`physics.simulate` result.

    Args:
        res: The batched result (signals sampled every :data:`DT`).
        car: The car's parameters.
        k: Index of the car in the batch.

    Returns:
        ``wk`` (Wk RMS, m/s^2), ``dlc`` (RMS dynamic tire load / static), ``peak``
        (travel, m), ``stops`` and ``liftoff`` (s), ``cav`` (share of time cavitating),
        each over the record after :data:`SKIP`.
    """
    fs = 1.0 / DT
    sl = slice(int(round(SKIP / DT)), None)
    acc = res["body_acc"][k]
    x = res["deflection"][k, sl]
    ft = res["tire_force"][k, sl]
    s = car.strut
    return {
        "wk": _wk_after_skip(acc, fs),
        "dlc": comfort.dynamic_load_ratio(ft, car.static_tire_load),
        "peak": comfort.travel_stats(x)["peak"],
        "stops": comfort.time_on_stops(x, fs, -s.bump_travel, s.rebound_travel),
        "liftoff": comfort.lift_off_time(ft + car.static_tire_load, fs),
        "cav": float(np.mean(res["cavitating"][k, sl])),
    }


def _wk_after_skip(acc: np.ndarray, fs: float) -> float:
    """Wk RMS [m/s^2] of the record after the start-up (filtered from t = 0)."""
    aw = comfort.apply_weighting(acc, fs, "Wk")
    tail = aw[int(round(SKIP * fs)):]
    return float(np.sqrt(np.mean(tail * tail)))


def sweep(plant: str, axle: str, load: str, family: Family,
          diameters: Sequence[float] = DIAMETERS_MM) -> list[dict[str, float]]:
    """Mean metrics over the family's roads for each fixed diameter [mm].

    Args:
        plant: Plant name.
        axle: Axle name.
        load: Payload name.
        family: The roads averaged over.
        diameters: Fixed orifice diameters [mm].

    Returns:
        One row per diameter: the mean :func:`metrics` and ``d_mm``.
    """
    car = params.preset(axle, load, plant=plant)
    cars, rs, areas = [], [], []
    for d in diameters:
        for road in family.roads:
            cars.append(car)
            rs.append(road)
            areas.append(params.circle_area(d * 1e-3))
    res = physics.simulate(cars, rs, DURATION, dt=DT, substeps=SUBSTEPS,
                           orifice_area=np.asarray(areas))
    rows = []
    n = len(family.roads)
    for j, d in enumerate(diameters):
        ms = [metrics(res, car, j * n + r) for r in range(n)]
        row = {key: float(np.mean([m[key] for m in ms])) for key in ms[0]}
        row["d_mm"] = d
        rows.append(row)
    return rows


def best(rows: Sequence[dict[str, float]], key: str = "wk") -> dict[str, float]:
    """The row with the smallest ``key``."""
    return min(rows, key=lambda r: r[key])


def sweep_all(quick: bool = False) -> Results:
    """Every (plant, axle, load, family) sweep.

    Args:
        quick: The :func:`families` of a check.

    Returns:
        The sweeps, plants, axles, loads and families in their declared order.
    """
    out = {}
    for plant in params.PLANTS:
        for axle in params.AXLES:
            for load in params.LOADS:
                for fam in families(quick):
                    out[(plant, axle, load, fam.name)] = sweep(plant, axle, load, fam)
    return out


def sensitivity() -> list[tuple[str, float, float]]:
    """Field plant, front full, ISO D, 7.5 mm: Wk RMS and DLC with one parameter changed.

    Returns:
        ``(variant, Wk RMS, RMS dynamic tire load / static)``, the plant as built first.
    """
    fam = [f for f in families() if f.name == "iso D"][0]
    base = params.preset("front", "full", plant="field")
    cases = [
        ("field plant as built", base),
        ("gas isothermal, n = 1.0 (slow heat exchange limit)", base.replace(polytropic_index=1.0)),
        ("gas n = 1.25", base.replace(polytropic_index=1.25)),
        ("tire stiffness -30 %", base.replace(tire_stiffness=0.7 * base.tire_stiffness)),
        ("tire stiffness +30 %", base.replace(tire_stiffness=1.3 * base.tire_stiffness)),
        ("tire damping 5 % of critical", base.replace(
            tire_damping=base.tire_damping * 0.05 / params.TIRE_DAMPING_RATIO)),
        ("point contact (no enveloping)", base.replace(contact_length=0.0)),
        ("no cavitation limit", base.replace(min_chamber_pressure=-math.inf)),
    ]
    rows = []
    for label, car in cases:
        res = physics.simulate([car] * len(fam.roads), list(fam.roads), DURATION, dt=DT,
                               substeps=SUBSTEPS)
        ms = [metrics(res, car, k) for k in range(len(fam.roads))]
        rows.append((label, float(np.mean([m["wk"] for m in ms])),
                     float(np.mean([m["dlc"] for m in ms]))))
    return rows
