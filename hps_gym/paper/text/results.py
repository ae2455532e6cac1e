"""Sections 3-5 of the report: the reported numbers, the qualitative claims, the figures."""

from __future__ import annotations

from hps_gym.paper.cases import FROM_REST_WINDOW
from hps_gym.paper.reproduction import Reproduction
from hps_gym.paper.tables import claims_table, comparison_table
from hps_gym.paper.text.phrases import img


def table_section(rep: Reproduction) -> str:
    """Section 3: the paper's reported numbers against each model column."""
    cols = [("default, steady", rep.default.values)]
    if rep.from_rest is not None:
        cols.append((f"default, first {FROM_REST_WINDOW:g} s from rest", rep.from_rest.values))
    if rep.calibrated is not None:
        cols.append(("calibrated, steady", rep.calibrated.values))
    return "\n".join(["## 3. The paper's reported numbers", "",
                      "Sine road, q0 = 0.05 m, full load. The first model column is the "
                      "reproduction proper (the number the report's test regenerates); the "
                      "second reads the same runs over the first "
                      f"{FROM_REST_WINDOW:g} s (start-up included); the third uses the "
                      "calibrated parameters (section 8).", "",
                      comparison_table(cols)])


def claims_section(rep: Reproduction) -> str:
    """Section 4: the qualitative claims, shown or not by the default and calibrated sets."""
    cols = [("default preset", rep.claims)]
    if rep.calibrated_claims:
        cols.append(("calibrated", rep.calibrated_claims))
    return "\n".join(["## 4. Qualitative claims", "",
                      "Steady-state window. Peaks in kN, deflections in mm. 'observed' rows are "
                      "facts the ERRATA asks for, not claims of the paper.", "",
                      claims_table(cols)])


def figures_section(rep: Reproduction) -> str:
    """Section 5: the list of figure files and the force, loop and increase figures."""
    from hps_gym.paper.figures import BUMP_FIGURES, LOOP_FIGURES

    f4 = max(rep.frequencies)
    lines = ["## 5. Figures (default preset)", "",
             "Each paper figure has its own PNG (simulated side only); the loops show one "
             "steady-state cycle per frequency.", "",
             "| paper figure | file |", "|---|---|"]
    for num, (_, _, pos) in BUMP_FIGURES.items():
        lines.append(f"| Fig. {num}: a_{pos} vs time, bump | [fig{num:02d}_acc_{pos}.png]"
                     f"(fig{num:02d}_acc_{pos}.png) |")
        lines.append(f"| Fig. {num + 1}: PSD of a_{pos} | [fig{num + 1:02d}_psd_{pos}.png]"
                     f"(fig{num + 1:02d}_psd_{pos}.png) |")
    for num, force in ((15, "vertical"), (16, "elastic"), (17, "damping")):
        name = f"fig{num}_{force}_force_{f4:g}hz.png"
        lines.append(f"| Fig. {num}: {force} force vs time, {f4:g} Hz | [{name}]({name}) |")
    for num, (force, xaxis, axle) in LOOP_FIGURES.items():
        name = f"fig{num}_{force}_{xaxis}_{axle}.png"
        lines.append(f"| Fig. {num}: {force} force vs {xaxis}, {axle} | [{name}]({name}) |")
    lines += ["", "Force histories at 4 Hz (Figs. 15-17):", "",
              img(f"fig15_vertical_force_{f4:g}hz.png", "Fig. 15"),
              img(f"fig16_elastic_force_{f4:g}hz.png", "Fig. 16"),
              img(f"fig17_damping_force_{f4:g}hz.png", "Fig. 17"), "",
              "Figs. 18-29 on one page, default preset:", "",
              img("loops_default.png", "loops, default preset")]
    if rep.calibrated_windows is not None:
        lines += ["", "Figs. 18-29, calibrated parameters (section 8):", "",
                  img("loops_calibrated.png", "loops, calibrated")]
    lines += ["", "Percentage increases over 1 Hz, paper vs simulated (F = front, R = rear, "
              "number = f in Hz):", "",
              img("increases.png", "increases")]
    return "\n".join(lines)
