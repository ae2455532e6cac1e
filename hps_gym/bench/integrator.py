"""Accuracy and cost of the fixed-step RK4 kernel against ``solve_ivp`` (docs/integrator.md).

:func:`accuracy` measures the errors, :func:`kernel_costs` the cost per car-step,
:func:`render` writes the document's text from them and :func:`main` runs all three
(``python scripts/integrator_accuracy.py``).
"""

from __future__ import annotations

import argparse
import platform
import time
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from hps_gym import params, physics, roads
from hps_gym.bench.markdown import table
from hps_gym.cli import plain
from hps_gym.files import write_atomic
from hps_gym.reference import rms_error, simulate_reference

__all__ = ["DT", "SUBSTEPS", "accuracy", "accuracy_table", "cases", "kernel_cost",
           "kernel_costs", "main", "reading", "render"]

SUBSTEPS = (5, 10, 20)
"""RK4 steps per control step compared (h = dt / substeps)."""
DT = 0.01
"""Control step and sample interval [s]."""
DURATION = 8.0
"""Simulated time per case [s]."""
TARGET = 0.1
"""Largest acceptable RMS relative error [%]."""
COST_SIZES = (1, 64, 4096)
"""Numbers of cars the kernel cost is measured for."""

Errors = dict[str, Any]
"""One accuracy row: ``plant``, ``case``, ``axle`` and ``errors``, the (body, axle) RMS
relative errors [%] per entry of :data:`SUBSTEPS`."""


def cases() -> list[tuple[str, roads.Road]]:
    """The paper's sine cases, a sine road by wavelength, half-sine bumps over a range of
    speeds, and ISO 8608 haul roads."""
    out = [(f"sine {f:g} Hz", roads.SineRoad(0.05, f)) for f in (1.0, 2.0, 3.0, 4.0)]
    out += [("sine 2.5 m at 10 m/s", roads.SineRoad.from_wavelength(0.05, 2.5, 10.0))]
    out += [(f"bump {v:g} m/s", roads.BumpRoad(speed=v, start=v)) for v in (2, 3, 5, 7, 10, 12)]
    out += [(f"ISO 8608 {c}, 10 m/s", roads.ISO8608Road(c, 10.0, seed=11)) for c in "CDE"]
    return out


def accuracy(case_list: Sequence[tuple[str, roads.Road]] | None = None,
             plants: Sequence[str] = params.PLANTS, axles: Sequence[str] = params.AXLES,
             duration: float = DURATION) -> list[Errors]:
    """RMS relative error of the body and axle accelerations against the reference.

    Args:
        case_list: (name, road) cases (default :func:`cases`).
        plants: Plants compared.
        axles: Axles compared.
        duration: Simulated seconds per case.

    Returns:
        One row per plant, case and axle, in that order (see :data:`Errors`).
    """
    rows = []
    for plant in plants:
        for name, road in (cases() if case_list is None else case_list):
            for axle in axles:
                car = params.preset(axle, plant=plant)
                ref = simulate_reference(car, road, duration, dt=DT, rtol=1e-9)
                errors = []
                for sub in SUBSTEPS:
                    sim = physics.simulate(car, road, duration, dt=DT, substeps=sub)
                    errors.append((rms_error(sim["body_acc"], ref["body_acc"]) * 100,
                                   rms_error(sim["axle_acc"], ref["axle_acc"]) * 100))
                rows.append({"plant": plant, "case": name, "axle": axle, "errors": errors})
    return rows


def _printed(x: float) -> float:
    """An error as the table prints it (4 decimals), so the sentences agree with the cells."""
    return float(f"{x:.4f}")


def accuracy_table(rows: Sequence[Errors]) -> list[str]:
    """The accuracy table; ``(!)`` marks a cell above :data:`TARGET`."""
    body = [[r["plant"], r["case"], r["axle"],
             *(f"{eb:.4f} % / {ea:.4f} %{'' if max(eb, ea) < TARGET else ' (!)'}"
               for eb, ea in r["errors"])] for r in rows]
    return table(["plant", "case", "axle",
                  *(f"body / axle, h = {DT / s * 1e3:g} ms" for s in SUBSTEPS)], body)


def reading(rows: Sequence[Errors]) -> list[str]:
    """The sentences under the table, at the default h = 1 ms (10 substeps)."""
    col = SUBSTEPS.index(10)
    worst: dict[str, tuple[float, str]] = {}
    over: list[str] = []
    for r in rows:
        err = max(_printed(e) for e in r["errors"][col])
        if err > worst.get(r["plant"], (-1.0, ""))[0]:
            worst[r["plant"]] = (err, f"{r['case']}, {r['axle']}")
        if err >= TARGET:
            over.append(f"{r['plant']} {r['case']} {r['axle']} ({err:.3f} %)")
    out = ["Reading, at the default h = 1 ms: the largest error is " + " and ".join(
        f"{e:.3f} % on the {p} plant ({where})" for p, (e, where) in worst.items()) + "."]
    if over:
        out.append("Above the 0.1 % target: " + "; ".join(over) + ". The bump edges and the "
                   "relief valve's cap are kinks in the right-hand side, which a fixed-step "
                   "method crosses with a lower order; `substeps=20` reduces it (column "
                   f"h = {DT / 20 * 1e3:g} ms).")
    else:
        out.append("Every case is within the 0.1 % target.")
    return [" ".join(out)]


def kernel_cost(n: int, substeps: int = 10, reps: int = 30) -> float:
    """Median wall time per car-step [ns] of ``physics.advance`` on n cars (serial).

    Args:
        n: Number of cars (front axle, sine road).
        substeps: RK4 steps per control step.
        reps: Timed calls (after one untimed call).

    Returns:
        Nanoseconds per car and control step.
    """
    car = params.preset("front")
    pv = np.repeat(car.to_vector()[None], n, 0)
    kinds, rps, prof = roads.pack_roads([roads.SineRoad(0.05, 2.0)] * n, 100.0)
    s = np.zeros((n, 4))
    t = np.zeros(n)
    area = np.full(n, car.strut.orifice_area)
    cmd = area.copy()
    h = DT / substeps
    physics.advance(pv, s, t, h, substeps, area, cmd, 1.0, np.inf, kinds, rps, prof)
    times = []
    for _ in range(reps):
        t0 = time.perf_counter()
        physics.advance(pv, s, t, h, substeps, area, cmd, 1.0, np.inf, kinds, rps, prof)
        times.append(time.perf_counter() - t0)
        t += DT
    return float(np.median(times)) / n * 1e9


def kernel_costs(sizes: Sequence[int] = COST_SIZES, reps: int = 30) -> dict[int, float]:
    """:func:`kernel_cost` for each number of cars."""
    return {n: kernel_cost(n, reps=reps) for n in sizes}


def render(rows: Sequence[Errors], cost: Mapping[int, float], command: str,
           machine: str, date: str) -> str:
    """The text of docs/integrator.md.

    Args:
        rows: :func:`accuracy` rows.
        cost: :func:`kernel_costs`.
        command: The command that generated the document.
        machine: The processor the figures were measured on.
        date: ISO date of the measurement.

    Returns:
        The document's text.
    """
    text = [
        "# Integrator: classical RK4, fixed step, substeps per control step",
        "",
        f"Generated by `{command}` on {machine} ({date}).",
        "",
        "**Choice.** Classical 4th-order Runge-Kutta with a fixed step h = dt / substeps, the "
        "orifice area held over each step, the road evaluated at t, t + h/2 and t + h. The "
        "default is dt = 10 ms (100 Hz control) with 10 substeps, h = 1 ms, for both plants. "
        "Why RK4 and this step: the fastest dynamics are the wheel-hop modes (paper plant "
        "16.1 Hz front, 14.9 Hz rear, omega h = 0.1; the field plant's softer tire puts them "
        "at 5-6 Hz), far inside RK4's stability region; the damper with the valve nearly "
        "closed is the stiff part, and its tangent stiffness is bounded by the relief valve, "
        "so h = 1 ms stays below `physics.max_stable_step` (1.5-2.4 ms at the smallest "
        "opening). An implicit or adaptive method would cost more per step and make the "
        "batched kernel branchy; RK4 at 1 ms meets the accuracy target with margin on the "
        "paper's cases. Convergence is 4th order where the right-hand side is smooth "
        "(error ratio 15-19 per halving, `tests/test_physics.py`).",
        "",
        "**Reference.** scipy `solve_ivp` (DOP853, rtol 1e-9, atol 1e-12), restarted at the "
        "bump edges where dq/dt jumps, or where a bump edge enters and leaves the field "
        "tire's footprint (`hps_gym/reference.py`). Error = RMS(sim - ref) / "
        "RMS(ref) of the sampled body and axle accelerations over 8 s, sampled every 10 ms. "
        "(!) marks a value above the 0.1 % target.",
        "",
        *accuracy_table(rows),
        "",
        *reading(rows),
        "",
        "**Cost** of `physics.advance` per car-step (one 10 ms control step = 10 RK4 steps "
        "= 40 force evaluations), serial, median of 30 calls: "
        + ", ".join(f"N = {n}: {c:.0f} ns" for n, c in cost.items())
        + ". The environment's per-step cost, single and vector, is in docs/benchmarks.md.",
        "",
    ]
    return "\n".join(text)


def main(argv: Sequence[str] | None = None,
         prog: str = "python scripts/integrator_accuracy.py") -> int:
    """Measure, print the document and write it to ``--out``.

    Args:
        argv: Command-line arguments (default ``sys.argv[1:]``).
        prog: The command as the document records it.

    Returns:
        0.
    """
    ap = argparse.ArgumentParser(prog=prog, description=plain(__doc__.split("\n\n")[0]))
    ap.add_argument("--out", default="docs/integrator.md")
    args = ap.parse_args(argv)
    rows = accuracy()
    cost = kernel_costs()
    text = render(rows, cost, prog, platform.processor() or platform.machine(),
                  time.strftime("%Y-%m-%d"))
    write_atomic(args.out, text)
    print(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
