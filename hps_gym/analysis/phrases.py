"""The report's words: sentence templates, verdicts chosen by intervals, number formats.

A controller is called "better" than another only when the 95 % interval of the paired
difference excludes zero (:func:`verdict`), more comfortable than the passive frontier
only when the frontier gain's interval lies below zero (:func:`frontier_verdict`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from string import Template

from hps_gym.analysis import statistics as st

__all__ = ["FAMILY_LABELS", "FRONTIER_GROUPS", "TEMPLATES", "WORDS", "fmt", "fmt_n",
           "frontier_verdict", "md_table", "num", "verdict"]

FAMILY_LABELS = {"sine": "sine (paper)", "bump": "half-sine bumps", "iso": "ISO 8608 C-E",
                 "heldout": "held-out", "all": "evaluation suite (sine + bump + iso)"}


TEMPLATES: dict[str, Template] = {
    "best": Template("- **$family**: highest objective: $best, $objective. Against the best "
                     "fixed opening it is $verdict ($diff points of objective, paired by "
                     "seed)."),
    "only_fixed": Template("- **$family**: highest objective: the best fixed opening, "
                           "$objective."),
    "frontier": Template("  - Frontier gain (against the openings the valve can make): "
                         "$groups."),
    "hypothetical": Template("  - An orifice past the valve's range (a hypothetical "
                             "opening the valve cannot make) would be more comfortable "
                             "than the valve's frontier at the tire load of: $labels."),
    "blind": Template("- Load-blind $law (strut model of the full truck) against the same law "
                      "scheduled on the exact payload: $items."),
    "agent": Template("- $label against the best law on the validation roads ($law): "
                      "$items."),
    "resolution": Template("- The best fixed opening's own frontier gains: $gains. A fixed "
                           "opening on the efficient part of the valve's curve scores about "
                           "zero (a small negative value is the interpolation error of the "
                           "sweep); one dominated by another opening (less tire load and less "
                           "Wk RMS) scores above zero."),
    "ceiling_family": Template("- **$plant plant, $family** ($n scenarios on $roads): $items."),
    "headroom": Template("$label closes $headroom of the headroom ($fraction of the ceiling's "
                         "gain over passive)"),
    "headroom_negative": Template("$label closes $headroom of the headroom, so it is worse than "
                                  "the best constant opening ($fraction of the ceiling's gain "
                                  "over passive)"),
    "headroom_small": Template("$label reaches $fraction of the ceiling's gain over passive "
                               "(headroom closed n/a: $reason)"),
    "ceiling_absent": Template("- Not in the committed results (no yardsticks): $labels."),
    "wk100": Template("- A 100 Hz estimate of the Wk-weighted RMS (the filter at the control "
                      "rate, as an earlier version of the reward used) differs from the 1 kHz "
                      "value by at most $max % over every episode of the $plant plant "
                      "($worst_family); the objective and every comfort metric here are at "
                      "1 kHz."),
    "dropped": Template("(n = $n of $full) the interval stands on $n of the $full seeds: on "
                        "the others the controller's tire load is below that of every opening "
                        "the valve can make, where the frontier is undefined."),
}
"""The report's sentence templates (filled by :func:`markdown`)."""


WORDS = {"better": "better", "worse": "worse", "tie": "not distinguishable"}
"""A difference is "not distinguishable" when its 95 % interval includes zero."""


def verdict(diff: st.Estimate) -> str:
    """"better" / "worse" only when the interval of a difference (higher is better)
    excludes zero; otherwise "not distinguishable ..."."""
    if diff.excludes(0.0):
        return WORDS["better"] if diff.low > 0 else WORDS["worse"]
    return WORDS["tie"]


def frontier_verdict(gain: st.Estimate) -> str:
    """The phrase for a frontier gain [%] and its interval (negative = more comfort)."""
    if not math.isfinite(gain.mean):
        return "no fixed opening reaches its tire load, so no frontier there"
    if not math.isfinite(gain.low):
        return "a frontier at its tire load on one seed only, so no interval"
    if gain.excludes(0.0):
        return ("more comfortable than any fixed opening with the same tire load"
                if gain.high < 0 else "less comfortable than the best fixed opening with "
                "the same tire load")
    return "on the passive frontier (the interval includes zero)"


FRONTIER_GROUPS = ("more comfortable than any fixed opening with the same tire load",
                   "on the passive frontier (the interval includes zero)",
                   "less comfortable than the best fixed opening with the same tire load",
                   "a frontier at its tire load on one seed only, so no interval",
                   "no fixed opening reaches its tire load, so no frontier there")


def fmt(e: Sequence[float], digits: int = 1, unit: str = "") -> str:
    """``mean [low, high]`` (or the mean alone without an interval, ``n/a`` for NaN)."""
    m, lo, hi = e[0], e[1], e[2]
    if not math.isfinite(m):
        return "n/a"
    s = f"{m:+.{digits}f}{unit}"
    return s if not math.isfinite(lo) else f"{s} [{lo:+.{digits}f}, {hi:+.{digits}f}]"


def num(v: float, digits: int = 2) -> str:
    return f"{v:.{digits}f}" if math.isfinite(v) else "n/a"


def fmt_n(e: Sequence[float], n: int, full: int) -> str:
    """:func:`fmt` with ``(n = k)`` appended when the interval stands on fewer seeds."""
    text = fmt(e)
    return text if text == "n/a" or n >= full else f"{text} (n = {n})"


def md_table(header: Sequence[str], body: Sequence[Sequence[str]]) -> list[str]:
    """A Markdown table (header, rule, rows) and a blank line, as lines."""
    return ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|",
            *["| " + " | ".join(r) + " |" for r in body], ""]

