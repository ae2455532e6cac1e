"""Section 8 of the report: the calibration of A1, A2 and V0, its plausibility and the
recommendation it supports."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np

from hps_gym.paper import findings
from hps_gym.paper.calibration import FIT_PARAMS, CalibrationResult, best_calibration, preset_vector
from hps_gym.paper.cases import AXLES, FROM_REST_WINDOW
from hps_gym.paper.findings import choose
from hps_gym.paper.metrics import Peaks
from hps_gym.paper.reproduction import Reproduction
from hps_gym.paper.runs import Evaluation
from hps_gym.paper.tables import calibration_table, comparison_table, fitted_physics
from hps_gym.paper.text.phrases import paper_pair


def _cal_line(r: CalibrationResult) -> str:
    vals = ", ".join(f"{p.name} {v:.2f} {p.unit.split()[0]}" for p, v in zip(FIT_PARAMS, r.theta))
    return (f"- {r.label}: RMS log residual {r.residual_rms:.3f} (default preset "
            f"{r.start_rms:.3f}); {vals}; {r.n_evals} evaluations, {r.runtime_s:.0f} s, "
            f"seed {r.seed}")


def calibration_section(rep: Reproduction) -> str:
    """Section 8: the fits, their tables and the recommendation (or how to run them)."""
    lines = ["## 8. Calibration (`--calibrate`)", "",
             "Fitted: the orifice A1 and check valve A2 (as diameters) and the gas volume V0 "
             "of each strut, six parameters the paper does not give (V0 is Table II's "
             "'V_oil = 13 dm^3' only on one reading, ERRATA 9). C_d stays 0.7 (not separable "
             "from the areas); everything else stays at the preset. Objective: the sum of "
             "squared log-ratio residuals of section 2 over the 21 numbers. Optimiser: "
             "`scipy.optimize.differential_evolution` (seed 0, Sobol start, popsize 6, "
             "12 generations, no built-in polish), then a bounded `least_squares` polish "
             "(trust-region reflective, at most 80 evaluations). One evaluation = one batch of "
             "8 runs. Three fits: balanced gas in steady state (the reproduction proper), "
             "Table II's 14 bar in steady state, and balanced gas over the first "
             f"{FROM_REST_WINDOW:g} s from rest."]
    if not rep.calibrations:
        lines += ["", "No saved fit: run `python scripts/reproduce_paper.py --calibrate`."]
        return "\n".join(lines)
    lines += ["", calibration_table(rep.calibrations), ""]
    lines += [_cal_line(r) for r in rep.calibrations]
    best = best_calibration(rep.calibrations)
    if rep.calibrated_cars is not None:
        lines += ["", f"Strut physics of the best steady-state fit ({best.label}):",
                  fitted_physics(rep.calibrated_cars)]
    if rep.fit_evaluations:
        lines += ["", "Each fit in the window it was fitted in:", "",
                  comparison_table([(f"fit: {r.label}", e.values)
                                    for r, e in zip(rep.calibrations, rep.fit_evaluations)])]
    lines += ["", _recommendation(rep)]
    return "\n".join(lines)


def _recommendation(rep: Reproduction) -> str:
    by = {(r.gas, r.window): r for r in rep.calibrations}
    steady, paper_gas = by.get(("balanced", "steady")), by.get(("paper", "steady"))
    rest = by.get(("balanced", FROM_REST_WINDOW))
    if steady is None or paper_gas is None or rest is None or rep.from_rest is None:
        return "### Recommendation\n\n(Needs all three fits and the full run.)"
    rest_eval = rep.fit_evaluations[rep.calibrations.index(rest)]
    return "\n".join(["### Plausibility and recommendation", "",
                      _plausible_steady(steady), _plausible_rest(rest, rest_eval),
                      _plausible_paper_gas(paper_gas, steady), "",
                      _verdict(rep, steady, rest)])


ORIFICE_RANGE_MM = (1.0, 14.0)
"""Orifice diameters published for struts of this truck class [mm] (a few mm up to ~14 mm)."""


def _plausible_steady(fit: CalibrationResult) -> str:
    th, lit = fit.theta, preset_vector()
    inside = all(ORIFICE_RANGE_MM[0] <= th[j] <= ORIFICE_RANGE_MM[1] for j in (0, 1, 3, 4))
    brackets = min(th[2], th[5]) <= 13.0 <= max(th[2], th[5])
    return (
        f"- Balanced gas, steady state: d1 = {th[0]:.1f} / {th[3]:.1f} mm (preset {lit[0]:g}), "
        f"d2 = {th[1]:.1f} / {th[4]:.1f} mm (preset {lit[1]:g}), V0 = {th[2]:.1f} / "
        f"{th[5]:.1f} L "
        "(Table II 13 dm^3), front / rear. "
        + choose(inside, "All inside", "Not all inside")
        + " the published ranges for trucks of this class (orifices of a few mm up to ~14 mm; "
        + choose(brackets, "the fitted V0 brackets Table II's 13 dm^3).",
                 "the fitted V0 does not bracket Table II's 13 dm^3)."))


def _plausible_rest(fit: CalibrationResult, ev: Evaluation) -> str:
    tr = fit.theta
    ratios = [ev.values[f"elastic_ratio/{a}/4"] for a in AXLES]
    papers = [findings.paper_value(f"elastic_ratio/{a}/4") for a in AXLES]
    at_paper = all(math.isfinite(r) and abs(r / p - 1.0) <= 0.05 for r, p in zip(ratios, papers))
    return (
        f"- Balanced gas, from rest: d1 = {tr[0]:.1f} / {tr[3]:.1f} mm, d2 = {tr[1]:.1f} / "
        f"{tr[4]:.1f} mm, V0 = {tr[2]:.1f} / {tr[5]:.1f} L, residual {fit.residual_rms:.2f} "
        + choose(at_paper, "(the elastic ratios come out at the paper's values).",
                 f"(elastic ratios {_ratio_pair(ratios)} against the paper's "
                 f"{paper_pair('elastic_ratio/{}/4', '{:.2f}')}).")
        + " The fitted check valve and gas volumes move with the analysis window, which the "
        "paper does not state.")


def _ratio_pair(values: Sequence[float]) -> str:
    return " / ".join(f"{v:.2f}" if math.isfinite(v) else "n/a" for v in values)


def _plausible_paper_gas(fit: CalibrationResult, steady: CalibrationResult) -> str:
    tp = fit.theta
    lower = next(p.lower for p in FIT_PARAMS if p.field == "v_static")
    at_bound = min(tp[2], tp[5]) <= lower + 0.5
    return (
        f"- Table II's 14 bar: the fit drives V0 to {tp[2]:.1f} / {tp[5]:.1f} L"
        + choose(at_bound, f" (lower bound {lower:g} L: the gas left at the bump stop is under "
                           "1 L, a compression ratio near 6)", "")
        + f" and still leaves a residual of {fit.residual_rms:.2f}"
        + choose(fit.residual_rms > steady.residual_rms,
                 ": the literal static pressure is rejected, as ERRATA 9 argues on statics.",
                 f", no worse than the balanced gas ({steady.residual_rms:.2f}): the fit does "
                 "not reject the literal static pressure."))


def _check_valve_ratios(pk: Mapping[tuple[str, float], Peaks]) -> list[float]:
    return [pk[a, 4.0].damping_reb / max(pk[a, 4.0].damping_comp, 1e-9) for a in AXLES]


def _verdict(rep: Reproduction, steady: CalibrationResult, rest: CalibrationResult) -> str:
    th, tr = steady.theta, rest.theta
    lit = np.array(preset_vector())
    dev = {name: max(abs(t[j] / lit[j] - 1) for t in (th, tr) for j in idx)
           for name, idx in (("d1", (0, 3)), ("V0", (2, 5)))}
    d2 = [th[1], th[4], tr[1], tr[4]]
    n_def = sum(bool(c.shown) for c in rep.claims if c.shown is not None)
    n_cal = sum(bool(c.shown) for c in rep.calibrated_claims or () if c.shown is not None)
    n_all = sum(c.shown is not None for c in rep.claims)
    r_def = _check_valve_ratios(rep.default.peaks)
    r_cal = _check_valve_ratios(rep.calibrated.peaks) if rep.calibrated else []
    d, fr = rep.default.residual_rms, rep.from_rest.residual_rms
    protocol = (d - fr) >= 0.5 * (d - steady.residual_rms)
    weaker = bool(r_cal) and all(c < d for c, d in zip(r_cal, r_def))
    keep = protocol and n_cal <= n_def
    cal_text = " / ".join(f"{r:.1f}" for r in r_cal) or "n/a"
    return (
        choose(keep, "**Recommendation: keep the literature values as the default preset.**",
               "**Recommendation: consider the steady-state fit as the default preset.**")
        + f" (1) The fits bracket the preset's orifice (d1 within {100 * dev['d1']:.0f} %) and "
        f"gas volume (V0 within {100 * dev['V0']:.0f} % of Table II's 13 dm^3); "
        + choose(max(d2) < lit[1], "both prefer a smaller check valve",
                 "their check valves range")
        + f" (d2 {min(d2):.1f}-{max(d2):.1f} mm against {lit[1]:g} mm), but the fitted d2 "
        "and V0 "
        "move with the analysis window, which the paper does not state, so its numbers do "
        "not pin them down. (2) "
        + choose(protocol, "Most of the residual gain is protocol, not parameters",
                 "Most of the residual gain is parameters, not protocol")
        + f": the preset read from rest scores {fr:.2f}, the steady-state fit "
        f"{steady.residual_rms:.2f}. (3) The steady-state fit shows {n_cal} of {n_all} "
        f"qualitative claims against the preset's {n_def}; with its "
        + choose(th[1] < lit[1] and th[4] < lit[4], "smaller", "fitted")
        + " check valve the 4 Hz damping rebound / compression peak ratio is "
        f"{cal_text} (front / rear) against the preset's "
        + " / ".join(f"{r:.1f}" for r in r_def)
        + choose(weaker, ", weakening the paper's central check-valve claim.", ".")
        + " (4) The paper's numbers "
        "come from a model whose tire can pull and has no stops, with undefined peak "
        "measurements; fitting the physical model to them would tune A2 and V0 to compensate "
        "for those differences. The fitted sets stay available as "
        "`hps_gym.paper.calibrated_cars(\"docs/reproduction/calibration.json\")` for "
        "anyone who wants the paper-matched variant.")
