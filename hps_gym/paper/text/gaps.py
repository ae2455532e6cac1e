"""Section 7 of the report: where the numbers cannot be matched, and why.

Each paragraph is chosen by the findings (:mod:`hps_gym.paper.findings`) of the
default runs and of the one-at-a-time sensitivity study.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from hps_gym.paper import findings
from hps_gym.paper.cases import AXLES, FROM_REST_WINDOW, SINE_AMPLITUDE
from hps_gym.paper.findings import choose
from hps_gym.paper.metrics import Peaks
from hps_gym.paper.reproduction import Reproduction
from hps_gym.paper.runs import Evaluation
from hps_gym.paper.sensitivity import row_by_id
from hps_gym.paper.tables import (
    diagnostics,
    diagnostics_table,
    paper_diagnostics,
    sensitivity_table,
)
from hps_gym.paper.targets import TARGETS, implied_damping_floor
from hps_gym.paper.text.phrases import paper_pair


def _sens(rep: Reproduction, variant_id: str) -> Evaluation:
    """The sensitivity evaluation of the variant with id ``variant_id``."""
    return row_by_id(rep.sensitivity or (), variant_id)


def _v(ev: Evaluation | None, key: str, form: str = "{:.0f}") -> str:
    if ev is None or not math.isfinite(ev.values.get(key, math.nan)):
        return "n/a"
    return form.format(ev.values[key])


def gaps_section(rep: Reproduction) -> str:
    """Section 7: the diagnostics table, one paragraph per group of rows, the sensitivity study."""
    d = rep.default
    cols = [("default, steady", diagnostics(d, rep.cars))]
    if rep.from_rest is not None:
        cols.append((f"default, first {FROM_REST_WINDOW:g} s", diagnostics(rep.from_rest,
                                                                           rep.cars)))
    if rep.calibrated is not None:
        cols.append(("calibrated, steady", diagnostics(rep.calibrated, rep.calibrated_cars)))
    lines = ["## 7. Where the numbers cannot be matched, and why", "",
             diagnostics_table(cols), ""]
    if 4.0 not in rep.frequencies or 1.0 not in rep.frequencies or rep.sensitivity is None:
        lines.append("(Quick run: the discussion needs the full set of runs.)")
        return "\n".join(lines)
    ctx = _GapContext(rep, cols[0][1])
    lines += [_gap_elastic_ratio(ctx), "", _gap_front_rear(ctx), "", _gap_elastic_increase(ctx),
              "", _gap_damping(ctx), "", _gap_vertical(ctx), "", _gap_little_effect(ctx), "",
              "### Sensitivity study (one parameter at a time, both struts)", "",
              _SENSITIVITY_NOTE, "", sensitivity_table(rep.sensitivity)]
    return "\n".join(lines)


_SENSITIVITY_NOTE = (
    "Steady state unless the label says otherwise; 'RMS log residual' over the 21 "
    "numbers; increases in %. Rows whose strut packs onto the bump stop from 2 Hz on "
    "(V0 = 52 L, Table II's 14 bar) are sensitive to rounding: the impacts make the "
    "steady response irregular, so a change of the order of 1e-13 in the sine road's "
    "evaluation can move their front 4 Hz figures by several per cent. Read those rows to "
    "one significant figure.")


@dataclass
class _GapContext:
    """What the paragraphs of section 7 read: the runs and their diagnostics."""

    rep: Reproduction
    diag: dict[str, tuple[float, float]]

    @property
    def d(self) -> Evaluation:
        return self.rep.default

    @property
    def pk(self) -> dict[tuple[str, float], Peaks]:
        return self.rep.default.peaks

    def sens(self, variant_id: str) -> Evaluation:
        return _sens(self.rep, variant_id)

    def body_mode(self, axle: str) -> float:
        c = self.rep.cars[axle]
        return math.sqrt(c.strut.gas_stiffness / c.sprung_mass) / (2 * math.pi)


def _pair(ev: Evaluation | None, key: str, form: str = "{:.0f}") -> str:
    return f"{_v(ev, key.format('front'), form)} / {_v(ev, key.format('rear'), form)}"


def _gap_elastic_ratio(c: _GapContext) -> str:
    pk, fr, v65 = c.pk, c.rep.from_rest, c.sens("v0_6.5l")
    mean = (f"mean deflection {1e3 * pk['front', 4.0].mean_deflection:+.0f} / "
            f"{1e3 * pk['rear', 4.0].mean_deflection:+.0f} mm at 4 Hz")
    state = choose(findings.packs(pk), f"packs ({mean})", f"does not pack ({mean})")
    ratio = choose(
        findings.ratio_undefined(c.d),
        " and never extends past its static length, so F_k never drops below its static "
        "value and there is no rebound peak: the ratio is undefined. The paper's "
        f"{paper_pair('elastic_ratio/{}/4', '{:.2f}')} describes a strut that still extends "
        "a little past static.",
        f"; the ratio is {_pair(c.d, 'elastic_ratio/{}/4', '{:.2f}')} (paper "
        f"{paper_pair('elastic_ratio/{}/4', '{:.2f}')}).")
    return (
        f"**Elastic compression / rebound (rows 1-2).** In steady state the default strut "
        f"{state}{ratio} Read over the first {FROM_REST_WINDOW:g} s from rest, the same runs "
        f"give {_pair(fr, 'elastic_ratio/{}/4', '{:.2f}')} (the first rebound, before the "
        "packing has built up), and a stiffer spring resists packing (V0 = 6.5 L: "
        f"{_pair(v65, 'elastic_ratio/{}/4', '{:.2f}')}). The ratio is set by the packing depth "
        "against the stroke amplitude: check valve A2 (the asymmetry that pumps the strut "
        "down), orifice A1 and gas volume V0. The paper's Simulink run starts from rest; "
        "if its peaks were read over the whole run they include this start-up.")


def _gap_front_rear(c: _GapContext) -> str:
    cars, d = c.rep.cars, c.d
    n1, v26, a2_0 = c.sens("n_1.0"), c.sens("v0_26l"), c.sens("a2_0")
    pull, ann = c.sens("tire_can_pull"), c.sens("rear_annulus_21.6cm")
    return (
        "**Front lower than rear (row 3).** The simulated front / rear ratio of vertical "
        f"peaks is {1 - d.values['front_vs_rear/both/4'] / 100:.2f} against the paper's "
        f"{1 - findings.paper_value('front_vs_rear/both/4') / 100:.2f}. The preset rear strut "
        "carries "
        f"{cars['rear'].sprung_mass / cars['front'].sprung_mass:.2f}x the front "
        "sprung mass and, with the annulus |A_a2 - A_b2| chosen for ERRATA 8, "
        f"{cars['rear'].strut.damping_constant / cars['front'].strut.damping_constant:.2f}"
        "x the front's orifice damping constant; the rear geometry is not published "
        "(Table II prints d_a2 < d_b2), so this row cannot be pinned down. It moves with "
        "the polytropic index "
        f"(n = 1.0: {_v(n1, 'front_vs_rear/both/4')} %), the gas volume (V0 = 26 L: "
        f"{_v(v26, 'front_vs_rear/both/4')} %), the check valve (A2 = 0: "
        f"{_v(a2_0, 'front_vs_rear/both/4')} %) and the tire model (tire that can pull: "
        f"{_v(pull, 'front_vs_rear/both/4')} %). The other reading of the rear strut (a "
        "21.6 cm cylinder, annulus 1.18e-2 m^2) brings the rear 4 Hz elastic and vertical "
        f"increases to {_v(ann, 'elastic_increase/rear/4')} / "
        f"{_v(ann, 'vertical_increase/rear/4')} % (paper "
        f"{findings.paper_value('elastic_increase/rear/4'):.0f} / "
        f"{findings.paper_value('vertical_increase/rear/4'):.0f} %) but puts the front "
        f"{_v(ann, 'front_vs_rear/both/4')} % below the rear.")


def _overshoot(evs: Sequence[Evaluation]) -> tuple[float, float]:
    """Range of simulated / paper percentage over the 4 Hz damping and vertical rows."""
    ratios = [ev.values[t.key] / t.paper for ev in evs for t in TARGETS
              if t.frequency == 4.0 and t.kind in ("damping_increase", "vertical_increase")]
    return min(ratios), max(ratios)


def _first_stop(ev: Evaluation, frequencies: Sequence[float]) -> float | None:
    return next((f for f in frequencies if findings.touches_stop(ev.peaks, f)), None)


def _gap_elastic_increase(c: _GapContext) -> str:
    d, v26, gp = c.d, c.sens("v0_26l"), c.sens("gas_paper")
    fb = {a: c.body_mode(a) for a in AXLES}
    low = all(d.values[f"elastic_increase/{a}/2"] < 0.5 * findings.paper_value(
        f"elastic_increase/{a}/2") for a in AXLES)
    mode = choose(all(0.5 < f < 1.0 for f in fb.values()), "sits just above the body mode",
                  "is not just above the body mode")
    stops = [s for s in (_first_stop(v26, c.rep.frequencies), _first_stop(gp, c.rep.frequencies))
             if s is not None]
    lo, hi = _overshoot([v26, gp])
    soft = choose(
        bool(stops) and lo > 1.0,
        f" but then the strut packs onto the bump stop from {min(stops):g}-{max(stops):g} Hz "
        f"on and the damping and vertical rows overshoot by a factor {lo:.1f}-{hi:.1f}.",
        " and the damping and vertical rows come out at "
        f"{lo:.1f}-{hi:.1f}x the paper's percentages.")
    return (
        f"**Elastic increases (rows 4-9).** The simulated compression peak "
        f"{choose(low, 'barely grows', 'grows')} from 1 to 2 Hz (front "
        f"{_v(d, 'elastic_increase/front/2', '{:+.0f}')} %, rear "
        f"{_v(d, 'elastic_increase/rear/2', '{:+.0f}')} % against "
        f"{paper_pair('elastic_increase/{}/2', '{:+.0f}')} %) because 1 Hz "
        f"{mode} ({fb['front']:.2f} Hz front, {fb['rear']:.2f} Hz rear "
        "with the balanced gas pressure): the 1 Hz stroke is amplified and its peak already "
        "large. The paper's steady growth from 1 Hz points to a body mode well below 1 Hz or "
        "a strut much more damped at 1 Hz. A softer spring moves the mode down (V0 = 26 L: "
        f"{_pair(v26, 'elastic_increase/{}/4')} % at "
        f"4 Hz; Table II read literally, 14 bar: {_pair(gp, 'elastic_increase/{}/4')} %)"
        + soft)


def _valve_effect(c: _GapContext, ids: Sequence[str]) -> float:
    """Largest change of a 4 Hz damping increase [pp] over the variants ``ids``."""
    return max(abs(c.sens(i).values[f"damping_increase/{a}/4"]
                   - c.d.values[f"damping_increase/{a}/4"]) for i in ids for a in AXLES)


def _gap_damping(c: _GapContext) -> str:
    implied = paper_diagnostics()["damping_exponent"]
    sim = c.diag["damping_exponent"]
    closest = findings.closest_increase_group(c.d) == "damping_increase"
    three = findings.above_paper(c.d, "damping_increase", 3.0)
    step = findings.largest_step(c.pk, "damping_reb", c.rep.frequencies)
    jump = step == (2.0, 3.0) and findings.first_liftoff(c.pk, c.rep.frequencies) == 3.0
    three_text = {True: "too large", False: "too small", None: "mixed"}[three]
    why = choose(jump, " (the simulated peak jumps between 2 and 3 Hz, as the tire starts to "
                       "lift off, and then levels out, where the paper's grows evenly)",
                 f" (the simulated peak grows most between {step[0]:g} and {step[1]:g} Hz)")
    a1_first = _valve_effect(c, ("a1_5mm", "a1_10mm", "a1_14mm")) >= \
        _valve_effect(c, ("a2_0", "a2_14mm"))
    return (
        "**Damping increases (rows 10-15).** "
        + choose(closest, "Closest rows: the", "The")
        + " quadratic orifice law alone "
        "would give 16x from 1 to 4 Hz at a constant stroke, but packing and tire lift-off "
        "hold back the rebound velocity (its peak grows only "
        f"{c.diag['rate_growth'][0]:.2f}x / {c.diag['rate_growth'][1]:.2f}x), and the "
        f"simulated growth exponent ({sim[0]:.2f} / {sim[1]:.2f}) "
        + choose(findings.close(sim, implied, 0.25), "is close to", "differs from")
        + f" the paper's ({implied[0]:.2f} / {implied[1]:.2f}). The 3 Hz rows are "
        f"{three_text}{why}. "
        + choose(a1_first, "Driven by A1 (rebound) first, then A2.",
                 "Driven by A2 first, then A1 (rebound)."))


def _gap_vertical(c: _GapContext) -> str:
    d, pk, cars, pull = c.d, c.pk, c.rep.cars, c.sens("tire_can_pull")
    lift = {a: 100 * pk[a, 4.0].liftoff_fraction for a in AXLES}
    acc = {f: (2 * math.pi * f) ** 2 * SINE_AMPLITUDE / 9.81 for f in (3.0, 4.0)}
    floor = tuple(implied_damping_floor(a) for a in AXLES)
    ratio = c.diag["damping_over_elastic_1hz"]
    below = all(r < f for r, f in zip(ratio, floor))
    largest = findings.farthest_increase_group(d) == "vertical_increase"
    tire = choose(
        findings.lifts_off(pk) and acc[4.0] > 1.0,
        f"accelerates downward at up to {acc[3.0]:.1f} g at 3 Hz and {acc[4.0]:.1f} g at 4 Hz, "
        "faster than the truck can fall, so a tire that cannot pull (ERRATA 4) leaves the "
        f"ground ({lift['front']:.0f} % / {lift['rear']:.0f} % of the 4 Hz cycle, section 4); "
        "while it flies the strut force settles near -m_b g (the flat bottoms at "
        f"-{cars['front'].sprung_mass * 9.81 / 1e3:.0f} / "
        f"-{cars['rear'].sprung_mass * 9.81 / 1e3:.0f} kN in the vertical loops), which "
        "caps the rebound vertical peak.",
        f"accelerates downward at up to {acc[4.0]:.1f} g at 4 Hz and the tire stays on the "
        "ground, so the tire does not cap the rebound vertical peak.")
    stop = choose(findings.touches_stop(pk),
                  " The bump-stop contact at 4 Hz adds to the vertical peak too (section 4).",
                  " No stop is touched at 4 Hz (section 4).")
    return (
        "**Vertical increases (rows 16-21)"
        + choose(largest, ", the largest gaps.** ", ".** ")
        + "Two causes. (i) What the "
        "paper's numbers imply: at the deepest compression v = 0 so max abs(F_h) >= max F_k, "
        "and the rebound peak of abs(F_h) is at most the sum of the elastic and damping "
        "rebound peaks; with the reported elastic, damping and vertical growth and the "
        f"{paper_pair('elastic_ratio/{}/4', '{:.2f}')} ratios, the damping rebound peak at "
        "1 Hz must be at least "
        f"{floor[0]:.2f}x (front) and {floor[1]:.2f}x (rear) the elastic compression peak "
        f"(`paper.implied_damping_floor`); the default preset has {ratio[0]:.2f} / "
        f"{ratio[1]:.2f}, "
        + choose(below, "so its 1 Hz vertical peak is elastic and the growth is smaller.",
                 "which meets that bound.")
        + " (ii) The tire: at q0 = 0.05 m the road " + tire
        + " The paper's linear tire (Eq. 13) can pull and has "
        "no such cap; with a pulling tire the 4 Hz vertical increase becomes "
        f"{_pair(pull, 'vertical_increase/{}/4')} % "
        f"(preset {_pair(d, 'vertical_increase/{}/4')} %, paper "
        f"{paper_pair('vertical_increase/{}/4')} %)." + stop)


def _gap_little_effect(c: _GapContext) -> str:
    d, ct0, ct5 = c.d, c.sens("tire_damping_0"), c.sens("tire_damping_x5")
    small = all(abs(e.residual_rms - d.residual_rms) < 0.05 for e in (ct0, ct5))
    return (
        choose(small, "**Parameters with little effect.** Tire damping",
               "**Tire damping matters.** Tire damping")
        + f" (0 or 5x: RMS residual {ct0.residual_rms:.2f} / {ct5.residual_rms:.2f} vs "
        f"{d.residual_rms:.2f}); C_d is "
        "not separable from A1 and A2 (the law depends on C_d A1 and C_d (A1 + A2) only); "
        "seal friction (tens of N s/m) is negligible.")
