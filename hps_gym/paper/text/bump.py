"""Section 6 of the report: the half-sine bump, Table I and the dependence on speed."""

from __future__ import annotations

from hps_gym.paper.bump import time_shift_errors
from hps_gym.paper.cases import (
    BUMP_DURATION,
    BUMP_HEIGHT,
    BUMP_LENGTH,
    BUMP_SPEED_KMH,
    DT,
    TABLE_I,
    WELCH_SEGMENT,
)
from hps_gym.paper.findings import choose
from hps_gym.paper.reproduction import Reproduction
from hps_gym.paper.text.phrases import img


def _liftoff_text(rep: Reproduction) -> str:
    """Where the tire starts to lift off in the speed sweep, as a sentence."""
    if not rep.sweep:
        return "the speed sweep (full run) shows where the tire lifts off."
    speeds = sorted(rep.sweep)
    lift = [v for v in speeds if any(b.liftoff for b in rep.sweep[v])]
    if not lift:
        return f"the tire stays on the ground up to {speeds[-1]:g} km/h (table below)."
    below = [v for v in speeds if v < lift[0]]
    return (f"in this model the tire lifts off between {below[-1]:g} and {lift[0]:g} km/h "
            "(table below)." if below else f"the tire lifts off already at {lift[0]:g} km/h.")


def bump_section(rep: Reproduction) -> str:
    """Section 6: the bump's peaks and PSD, what Table I's errors would need, the speed sweep."""
    lines = ["## 6. The half-sine bump (Figs. 7-14, simulated side)", "",
             f"Eq. 15 with q0 = {BUMP_HEIGHT} m and L_E = {BUMP_LENGTH} m. **The paper does not "
             f"give the speed; this report uses {BUMP_SPEED_KMH:g} km/h** "
             f"({BUMP_SPEED_KMH / 3.6:.2f} m/s, the bump lasts "
             f"{1e3 * BUMP_LENGTH / (BUMP_SPEED_KMH / 3.6):.0f} ms). Argument: a loaded "
             "100 t haul truck is driven over a 65 mm test obstacle slowly and at a steady, "
             "repeatable speed, a low running speed rather than haul speed; the paper's "
             "model-vs-measurement comparison is only meaningful if the tire stays on the "
             "ground, and " + _liftoff_text(rep) + " The two quarter cars cross the bump at "
             "the same time (they are independent; a wheelbase delay would only shift the "
             "rear traces).", "",
             "| position | peak abs(a) [m/s^2] | mean abs(a) [m/s^2] (Eq. 16 denominator) | "
             "PSD peak [(m/s^2)^2/Hz] | at [Hz] | tire lift-off |", "|---|---:|---:|---:|---:|---|"]
    for b in rep.bump_table:
        lines.append(f"| {b.position} | {b.peak:.2f} | {b.mean_abs:.3f} | {b.psd_peak:.3g} | "
                     f"{b.psd_peak_freq:.2f} | {'yes' if b.liftoff else 'no'} |")
    lines += ["", f"PSD: scipy.signal.welch, fs = {1 / DT:g} Hz, Hann segments of "
              f"{WELCH_SEGMENT} samples (resolution {1 / (WELCH_SEGMENT * DT):.2f} Hz), 50 % "
              f"overlap, over the whole {BUMP_DURATION:g} s record.", "",
              img("fig07_acc_b1.png", "Fig. 7") + " " + img("fig08_psd_b1.png", "Fig. 8"),
              img("fig09_acc_a1.png", "Fig. 9") + " " + img("fig10_psd_a1.png", "Fig. 10"),
              img("fig11_acc_b2.png", "Fig. 11") + " " + img("fig12_psd_b2.png", "Fig. 12"),
              img("fig13_acc_a2.png", "Fig. 13") + " " + img("fig14_psd_a2.png", "Fig. 14")]
    lines += ["", "### Table I: what the errors would need", "",
              "Table I compares simulation with measurement by Eq. 16 and by the PSD peak. "
              "**The measured records are not published, so Table I cannot be reproduced**; "
              "only the simulated side can. What the reported errors imply, with the "
              "simulated records above:", "",
              "| position | Table I e_a | = RMS(a_s - a_e) [m/s^2] | Table I PSD peak error | "
              "= PSD peak within [(m/s^2)^2/Hz] |", "|---|---:|---:|---:|---:|"]
    for b in rep.bump_table:
        e_t, e_p = TABLE_I[b.position]
        lines.append(f"| {b.position} | {e_t:.2f} % | {e_t / 100 * b.mean_abs:.3f} | {e_p:.2f} % "
                     f"| +- {e_p / 100 * b.psd_peak:.3g} |")
    shifts = time_shift_errors(rep.cars)
    axle_ratio = min(b.peak / b.mean_abs for b in rep.bump_table if b.position[0] == "a")
    axle_2ms = " / ".join(f"{shifts[2.0][p]:.0f} %" for p in ("a1", "a2"))
    lines += ["", "How tight that is: Eq. 16 between the simulated record and the same record "
              "delayed by a few milliseconds (no other difference):", "",
              "| delay | " + " | ".join(b.position for b in rep.bump_table) + " |",
              "|---|" + "---:|" * len(rep.bump_table)]
    for ms, errs in shifts.items():
        lines.append(f"| {ms:g} ms | " + " | ".join(f"{errs[b.position]:.0f} %"
                                                   for b in rep.bump_table) + " |")
    lines += ["", "Eq. 16 divides the RMS difference by the *mean* absolute simulated "
              "acceleration, which over a record that is quiet most of the time is small "
              f"(the axle's peak is {axle_ratio:.0f}x its mean here), so a delay of 2 ms "
              f"already gives axle errors of {axle_2ms}. "
              + choose(min(shifts[2.0][p] for p in ("a1", "a2")) > 2 * TABLE_I["a1"][0],
                       "Errors of ~10 % at the axle positions therefore need sub-millisecond "
                       "alignment and a nearly identical waveform, or a much shorter window N "
                       "around the bump, or low-pass filtered signals; the paper states none "
                       "of these.",
                       "Errors of ~10 % at the axle positions are reachable with millisecond "
                       "alignment.")
              + " The value also depends on N (the record length), which is not given."]
    if rep.mismatch:
        lines += ["", "Errors from an unknown speed alone (simulation at "
                  f"{BUMP_SPEED_KMH:g} km/h against simulations at other speeds, aligned at the "
                  "bump): Eq. 16 error / PSD peak error.", "",
                  "| other speed | " + " | ".join(b.position for b in rep.bump_table) + " |",
                  "|---|" + "---:|" * len(rep.bump_table)]
        for v, errs in rep.mismatch.items():
            lines.append(f"| {v:g} km/h | " + " | ".join(
                f"{errs[b.position][0]:.0f} % / {errs[b.position][1]:.0f} %"
                for b in rep.bump_table) + " |")
    if rep.sweep:
        lines += ["", "### Dependence on speed", "",
                  "| speed [km/h] | " + " | ".join(f"peak abs(a_{p}) [m/s^2]" for p in
                                                  ("b1", "a1", "b2", "a2"))
                  + " | PSD peak b1 / a1 [Hz] | tire lift-off |",
                  "|---:|---:|---:|---:|---:|---|---|"]
        for v, bs in rep.sweep.items():
            lines.append(f"| {v:g} | " + " | ".join(f"{b.peak:.1f}" for b in bs)
                         + f" | {bs[0].psd_peak_freq:.2f} / {bs[1].psd_peak_freq:.1f} | "
                         + ("yes" if any(b.liftoff for b in bs) else "no") + " |")
        lines += ["", img("bump_speed_sweep.png", "speed sweep"), "", _sweep_text(rep)]
    return "\n".join(lines)


def _sweep_text(rep: Reproduction) -> str:
    """What the speed sweep shows: which mode dominates each sensor, how peaks scale."""
    sweep = rep.sweep or {}
    body_f = [b.psd_peak_freq for bs in sweep.values() for b in bs if b.position[0] == "b"]
    axle_f = [b.psd_peak_freq for bs in sweep.values() for b in bs if b.position[0] == "a"]
    per_speed = [b.peak / v for v, bs in sweep.items() for b in bs if b.position == "a1"]
    body_mode = all(f < 2.0 for f in body_f)
    proportional = max(per_speed) <= 1.5 * min(per_speed)
    return (
        choose(body_mode, "The body response (b1, b2) is dominated by the body mode at every "
                          "speed; ",
               "The body response (b1, b2) is not dominated by the body mode at every speed; ")
        + f"the axle response (a1, a2) peaks at {min(axle_f):.0f}-{max(axle_f):.0f} Hz "
        "(the wheel-hop mode). Peak accelerations grow "
        + choose(proportional, "roughly in proportion to the speed", "unevenly with the speed")
        + " (the bump's slope input q0 pi v / L_E), so the unknown speed scales every time "
        "history of Figs. 7-14 and shifts energy between the modes.")
