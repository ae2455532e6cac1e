"""Sections 1-2 of the report: what is simulated, and the definitions of the numbers."""

from __future__ import annotations

from hps_gym.paper.cases import (
    BUMP_DURATION,
    BUMP_HEIGHT,
    BUMP_LENGTH,
    BUMP_SPEED_KMH,
    BUMP_START,
    DT,
    N_CYCLES,
    SINE_AMPLITUDE,
    SINE_DURATION,
)
from hps_gym.paper.reproduction import Reproduction
from hps_gym.paper.tables import fitted_physics


def setup(rep: Reproduction) -> str:
    """Section 1: the model, the preset, the sine and bump inputs, the strut physics."""
    drift = ("" if rep.drift is None else
             f" Steady state check: doubling the run length changes no force peak by more than "
             f"{100 * rep.drift:.2g} %.")
    lines = ["## 1. What is simulated", "",
             "- Model: `hps_gym.physics` (Eqs. 1-13 with the ERRATA resolved: check valve open in "
             "compression, rear strut on its own areas with |A_a2 - A_b2|, physical tire sign "
             "with lift-off, bump and rebound stops, damper relief valve). Fixed-step RK4, dt = "
             f"{1e3 * DT:g} ms, one substep.",
             "- Default preset: `params.preset(axle, 'full', 'balanced')` for the front and rear "
             "struts (static gas pressure carries the sprung load; literature values for what "
             "Table II does not give: docs/parameters.md).",
             f"- Sine road (Eq. 14): q0 = {SINE_AMPLITUDE} m, f = "
             f"{', '.join(f'{f:g}' for f in rep.frequencies)} Hz, full load, from static "
             f"equilibrium at rest, {SINE_DURATION:g} s; the analysis window is the last "
             f"{N_CYCLES} excitation periods (steady state)." + drift,
             f"- Half-sine bump (Eq. 15): q0 = {BUMP_HEIGHT} m, L_E = {BUMP_LENGTH} m, at "
             f"{BUMP_SPEED_KMH:g} km/h (section 6), reached at t = {BUMP_START:g} s, record "
             f"{BUMP_DURATION:g} s."]
    lines.append("")
    lines.append("Strut physics of the default preset:")
    lines.append(fitted_physics(rep.cars))
    return "\n".join(lines)


def definitions() -> str:
    """Section 2: the definition of each reported number (the paper gives none)."""
    return "\n".join([
        "## 2. Definitions (the paper does not give them)", "",
        "Sign convention: x = z_b - z_a (compression x < 0), v = dx/dt; F_k, F_c, F_h > 0 "
        "push the body up (compression). All peaks are over the analysis window.", "",
        "| number | definition |", "|---|---|",
        "| elastic peak, compression | max F_k |",
        "| elastic peak, rebound | max(-F_k): gas force below its static value; <= 0 (ratio "
        "n/a) if the strut never extends past its static length |",
        "| damping peak, compression / rebound | max F_c / max(-F_c) |",
        "| vertical force peak | max abs(F_h), F_h = F_k + F_c + F_stop (F_stop = 0 unless a "
        "stop is touched) |",
        "| elastic compression / rebound | elastic compression peak / elastic rebound peak, "
        "4 Hz |",
        "| front x % lower than rear | 100 (1 - vertical peak front / vertical peak rear), 4 Hz |",
        "| increase at f vs 1 Hz | 100 (peak(f) / peak(1 Hz) - 1) of the elastic compression "
        "peak, the damping rebound peak, the vertical peak; second series of each paper "
        "sentence = rear strut (ERRATA 7) |",
        "| RMS log residual | sqrt(mean(r^2)), r = log(sim peak ratio / paper peak ratio) for "
        "every number: elastic ratio as is, front-vs-rear as front / rear = 1 - x/100, "
        "increases as peak(f) / peak(1 Hz) = 1 + x/100 (0.22 = a factor 1.25) |",
        "| difference | simulated - paper, in the paper's unit (pp = percentage points) |",
    ])
