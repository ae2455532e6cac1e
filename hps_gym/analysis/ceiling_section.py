"""The report's section against the semi-active ceiling, from the committed offline results."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

from hps_gym.analysis import ceiling as cl
from hps_gym.analysis.phrases import TEMPLATES, md_table, num
from hps_gym.analysis.summary import FAMILY_ORDER

__all__ = ["CEILING_TITLE", "MPC_KNOWS", "ceiling_section"]


CEILING_TITLE = "Against the ceiling (offline optimum, committed results)"


MPC_KNOWS = (
    "What the MPC rows know: the plant's exact state at every step (positions, velocities, "
    "the valve's actual area, the Wk filter state and the last command; full-state MPC), "
    "the env's own equations (a smoothed copy), and the road the tire will feel over its "
    "horizon (preview) or the road under the tire now, held flat (no preview). Both also "
    "read the episode's reward scales 1/a_ref and 1/F_ref, which the env computes at "
    "reset from a passive run over the whole episode's road, and scale their NLP's states "
    "by the magnitudes of a full passive rollout of the episode: information about the "
    "episode's future that a controller on a truck does not have (the no-preview MPC "
    "included). The fast MPC rows solve the same problem with a few Gauss-Newton QPs per "
    "step (no NLP scaling; the same reward scales).")
"""What the committed MPC rows are given (``hps_gym.optimal.mpc``), stated in the report."""


def _ceiling_controllers(pols: Sequence[Any]) -> list[tuple[str, str]]:
    """(key, label) of the section's rows: passive, the per-episode best constant opening
    (the headroom's reference), the best fixed opening, the best law, MPC, the agents."""
    labels = {p.key: p.label for p in pols}
    best = next((p.key for p in pols if p.best), None)
    out = [("passive", labels.get("passive", "Passive")),
           ("best_constant", cl.OFFLINE["best_constant"])]
    if "best_passive" in labels:
        out.append(("best_passive", f"{labels['best_passive']} (tuned on the training roads)"))
    if best is not None:
        out.append((best, f"{labels[best]} (the best law on the validation roads)"))
    out += [(k, cl.OFFLINE[k]) for k in ("mpc_preview", "mpc_flat", "sqp_preview", "sqp_flat")]
    return out + [(p.key, p.label) for p in pols if p.kind == "agent"]


def _cell(y: cl.Yardsticks) -> str:
    hc = "n/a" if y.small_headroom else num(y.headroom_closed)
    return f"{num(y.fraction_of_ceiling)} / {hc}"


def _headroom_item(label: str, y: cl.Yardsticks) -> str:
    if not math.isfinite(y.fraction_of_ceiling):
        return f"{label}: not in the committed results"
    if y.small_headroom:
        return TEMPLATES["headroom_small"].substitute(
            label=label, fraction=num(y.fraction_of_ceiling), reason=cl.SMALL_HEADROOM)
    key = "headroom_negative" if y.headroom_closed < 0 else "headroom"
    return TEMPLATES[key].substitute(label=label, headroom=num(y.headroom_closed),
                                     fraction=num(y.fraction_of_ceiling))


def ceiling_section(ceiling: cl.Ceiling | None, policies: Mapping[str, Sequence[Any]]
                    ) -> list[str]:
    """The section on the committed offline optimum: per plant a table of the yardsticks
    of every ceiling set, one sentence per set, and a table per road and case."""
    out = [f"## {CEILING_TITLE}", ""]
    if ceiling is None:
        return out + ["No committed ceiling results are installed with this package "
                      f"(`hps_gym/data/optimal/{cl.CSV_NAME}`).", ""]
    dur = ", ".join(f"{d:g}" for d in ceiling.durations)
    meta = ceiling.meta
    out += [
        f"Not from the rollouts above: these numbers are committed results of "
        f"`{meta.get('command', 'scripts/optimal_ceiling.py')}` at code version "
        f"`{meta.get('code_version', 'unknown')}`, on {len(ceiling.scenarios)} short "
        f"scenarios ({dur} s episodes from rest, the whole episode counted; "
        "docs/optimal/ceiling.md). A *ceiling set* is the scenarios of one plant and family: "
        "a few roads of that family, each on the struts and payloads it was solved for. "
        "These are short episodes, not the family's evaluation roads above. The ceiling is "
        "the best valve schedule that a local optimiser (direct multiple shooting with IPOPT "
        "from several starts, replayed on the exact env) found for each episode: a feasible "
        "schedule, not a proven global bound. `fraction_of_ceiling` = (J - J_passive) / "
        "(J_ceiling - J_passive); `headroom_closed` = (J - J_best_constant) / (J_ceiling - "
        "J_best_constant), where the best constant opening is the best fixed action of each "
        "episode (a 1-D scan on that episode, an offline oracle) and negative means worse "
        "than it; `headroom` = 100 (J_ceiling - J_best_constant) / |J_passive|, in % of the "
        "passive strut's cost: where it is below "
        f"{cl.MIN_HEADROOM_PCT:g} %, headroom closed is n/a ({cl.SMALL_HEADROOM}). J is the "
        "episode return of the env's default reward, averaged over the set's scenarios. The "
        "best fixed opening of the tables above (one orifice per plant and axle, tuned on "
        "the training roads) is scored on the same episodes, so its headroom closed is at "
        "most zero; the classical rows are matched by controller key and ran with the gains "
        "of that code version. Cells: fraction of ceiling / headroom closed.", "",
        MPC_KNOWS, ""]
    sets = ceiling.sets()
    for plant, pols in policies.items():
        fams = [f for f in FAMILY_ORDER if (plant, f) in sets]
        if not fams:
            continue
        ctrls = _ceiling_controllers(pols)
        head = [cl.set_name(f) for f in fams]
        body = [[label, *(_cell(ceiling.yardsticks(key, plant, f)) for f in fams)]
                for key, label in ctrls]
        pct = [num(ceiling.yardsticks("ceiling", plant, f).headroom_pct_passive, 1)
               for f in fams]
        body.append(["headroom [% of passive's cost]", *pct])
        out += [f"### {plant} plant", "", *md_table(["controller", *head], body)]
        for f in fams:
            items = [_headroom_item(label, ceiling.yardsticks(key, plant, f))
                     for key, label in ctrls if key not in ("passive", "best_constant")]
            roads = ceiling.roads(plant, f)
            out.append(TEMPLATES["ceiling_family"].substitute(
                plant=plant, family=f, n=len(sets[(plant, f)]),
                roads=f"{len(roads)} road{'s' if len(roads) != 1 else ''} "
                      f"({', '.join(roads)})", items="; ".join(items)))
        out.append("")
        names = [n for f in fams for n in sets[(plant, f)]]
        sc = ceiling.scenarios
        rows = [[sc[n].road, sc[n].case, num(ceiling.scenario_yardsticks(
                    "ceiling", n).headroom_pct_passive, 1),
                 *(_cell(ceiling.scenario_yardsticks(key, n)) for key, _ in ctrls[2:])]
                for n in names]
        out += [f"Per road and case ({plant} plant; headroom in % of the passive strut's "
                "cost):", "",
                *md_table(["road", "case", "headroom [%]", *(label for _, label in ctrls[2:])],
                        rows)]
        absent = [p.label for p in pols
                  if all(not math.isfinite(ceiling.yardsticks(p.key, plant, f)
                                           .fraction_of_ceiling) for f in fams)]
        if absent:
            out += [TEMPLATES["ceiling_absent"].substitute(labels=", ".join(absent)), ""]
    return out

