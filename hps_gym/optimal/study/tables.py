"""``ceiling.md``: the provenance, the tables per ceiling set and per road and case, the solve
times and the figure, all from the rows of ``ceiling.csv``."""

from __future__ import annotations

import math
import os
import re
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from hps_gym.optimal.study.cases import FAMILIES, FIGURE_SCENARIO, PLANTS
from hps_gym.optimal.study.files import CSV_NAME, DATA_OUT, REPO, _atomic_write
from hps_gym.optimal.study.solve import AGENT_PREFIX, validation_best_law, yardstick_columns

__all__ = ["TABLE_COLUMNS", "agent_controllers", "family_means", "summary_table",
           "write_markdown"]


TABLE_COLUMNS = (("best_constant", "best fixed"), ("best_law", "best law"),
                 ("mpc_preview", "MPC preview"), ("mpc_flat", "MPC no preview"),
                 ("sqp_preview", "fast MPC preview"), ("sqp_flat", "fast MPC no preview"),
                 ("sqp_ar2", "fast MPC no preview, AR(2) road"))
"""Controllers of the summary tables (then the agents), with their column labels."""


def agent_controllers(rows: Sequence[dict[str, Any]]) -> list[str]:
    """The ``agent:NAME`` controllers of ``rows``, in order of appearance."""
    return list(dict.fromkeys(str(r["controller"]) for r in rows
                              if str(r["controller"]).startswith(AGENT_PREFIX)))


def family_means(rows: Sequence[dict[str, Any]], controllers: Sequence[str]
                 ) -> list[tuple[str, str, int, dict[str, float]]]:
    """Per (plant, family): the number of scenarios and each controller's mean return (NaN
    unless it is in every scenario of the family; ``best_law`` is each scenario's best
    classical law)."""
    keys = sorted({(r["plant"], r["family"]) for r in rows},
                  key=lambda k: (PLANTS.index(k[0]), FAMILIES.index(k[1])))
    out = []
    for plant, fam in keys:
        sub = [r for r in rows if r["plant"] == plant and r["family"] == fam]
        names = {r["scenario"] for r in sub}

        def mean(ctrl: str, sub=sub, names=names, plant=plant) -> float:
            if ctrl == "best_law":
                law = validation_best_law(plant)
                vals = [r["episode_return"] for r in sub if r["controller"] == law]
            else:
                vals = [r["episode_return"] for r in sub if r["controller"] == ctrl]
            return float(np.mean(vals)) if len(vals) == len(names) else math.nan

        out.append((plant, fam, len(names), {c: mean(c) for c in controllers}))
    return out


def _cell(v: float) -> str:
    return f"{v:.2f}" if math.isfinite(v) else "n/a"


def summary_table(rows: list[dict[str, Any]]) -> list[str]:
    """Per ceiling set (plant and family): the mean returns, then the yardsticks of the best
    fixed opening, the best law (on validation), MPC and the agents from those means; then
    the same per road and case, with the headroom in % of the passive strut's cost.
    ``headroom_closed`` is n/a where that headroom is below
    ``hps_gym.analysis.ceiling.MIN_HEADROOM_PCT`` %."""
    from hps_gym.analysis.ceiling import MIN_HEADROOM_PCT

    present = {str(r["controller"]) for r in rows}
    cols = [(c, label) for c, label in TABLE_COLUMNS
            if c in ("best_constant", "best_law") or c in present]
    cols += [(a, a.replace(AGENT_PREFIX, "agent ", 1)) for a in agent_controllers(rows)]
    keys = [c for c, _ in cols]
    labels = " | ".join(label for _, label in cols)
    means = family_means(rows, ["passive", *keys, "ceiling"])
    lines = ["Mean episode returns per ceiling set (a plant's scenarios of one family):", "",
             f"| plant | set | scenarios | roads | passive | {labels} | ceiling |",
             "|" + "---|" * (len(cols) + 6)]
    for plant, fam, n, j in means:
        roads = sorted({r["road"] for r in rows if r["plant"] == plant and r["family"] == fam})
        lines.append(f"| {plant} | ceiling:{fam} | {n} | {', '.join(roads)} | " + " | ".join(
            _cell(j[c]) for c in ("passive", *keys, "ceiling")) + " |")
    lines += ["", "Yardsticks per ceiling set (fraction of ceiling / headroom closed; the "
              "headroom in % of the passive strut's cost; headroom closed n/a below "
              f"{MIN_HEADROOM_PCT:g} %):", "",
              f"| plant | set | headroom [%] | {labels} |", "|" + "---|" * (len(cols) + 3)]
    for plant, fam, _, j in means:
        y = {c: yardstick_columns(j[c], j["passive"], j["best_constant"], j["ceiling"])
             for c in keys}
        pct = y[keys[0]]["headroom_pct_passive"]
        lines.append(f"| {plant} | ceiling:{fam} | {pct:.1f} | " + " | ".join(
            f"{_cell(y[c]['fraction_of_ceiling'])} / {_cell(y[c]['headroom_closed'])}"
            for c in keys) + " |")
    lines += ["", "Per road and case (same cells; `best law` is the plant's best law on the "
              "validation roads):", "",
              f"| scenario | road | case | headroom [%] | {labels} |",
              "|" + "---|" * (len(cols) + 4)]
    for name in dict.fromkeys(r["scenario"] for r in rows):
        sub = {r["controller"]: r for r in rows if r["scenario"] == name}
        c0 = sub["ceiling"]
        law = validation_best_law(c0["plant"])
        cells = []
        for c in keys:
            r = sub.get(law if c == "best_law" else c)
            cells.append("-" if r is None else
                         f"{_cell(r['fraction_of_ceiling'])} / {_cell(r['headroom_closed'])}")
        lines.append(f"| {name} | {c0['road']} | {c0['axle']} {c0['load']} | "
                     f"{c0['headroom_pct_passive']:.1f} | " + " | ".join(cells) + " |")
    return lines


def _generated_line(prov: dict[str, Any]) -> str:
    wall = prov.get("wall_min")
    extent = f"{prov['n_scenarios']} scenarios" + (
        f", {wall:.1f} min wall on this machine" if wall is not None else "")
    return f"Generated by `{prov['command']}` at code version `{prov['version']}` ({extent})."


def _added_line(add: dict[str, Any]) -> str:
    names = ", ".join(f"`{c}`" for c in add["controllers"])
    return (f"Rows {names} added by `{add['command']}` at code version "
            f"`{add['code_version']}` (rolled on the same scenarios and scored against the "
            "rows of the run above; nothing re-solved).")


def write_markdown(path: Path, rows: list[dict[str, Any]], prov: dict[str, Any],
                   horizon: int, figure: str | None, data: Path = DATA_OUT,
                   additions: Sequence[dict[str, Any]] = (),
                   caption: str = f"Time histories of `{FIGURE_SCENARIO}`.") -> None:
    """``ceiling.md``: the provenance, the summary tables, the solve times and the figure.

    Args:
        path: The file.
        rows: The rows of ``ceiling.csv`` (numbers as floats).
        prov: The solve's ``command``, ``version``, ``n_scenarios`` and ``wall_min``
            (minutes, or None when not known).
        horizon: MPC horizon [control steps].
        figure: File name of the time-history figure beside ``path`` (None: none).
        data: Folder of the CSVs (linked from the text).
        additions: Rows added later (``controllers``, ``command``, ``code_version``).
        caption: The figure's caption.
    """
    ceil = [r for r in rows if r["controller"] == "ceiling"]
    mpc = [r for r in rows if str(r["controller"]).startswith("mpc")]
    lines = ["# The semi-active ceiling and MPC on a scenario subset", "",
             _generated_line(prov)]
    for a in additions:
        lines += ["", _added_line(a)]
    lines += [
        "",
        "Episode returns of the exact env (`HPSQuarterCar-v0`, default reward: the passive "
        "strut scores -(w_comfort + w_tire_load) per step), short episodes from rest, the "
        "whole episode counted. The ceiling is the best valve schedule found by "
        "`hps_gym.optimal.optimal_schedule` (direct multiple shooting with IPOPT on a "
        "smoothed copy of the env's equations, replayed on the exact env): a feasible, "
        "achievable schedule, not a proven global bound. The fractions are "
        "(J - J_passive) / (J_ceiling - J_passive) (`fraction_of_ceiling`) and "
        "(J - J_best_fixed) / (J_ceiling - J_best_fixed) (`headroom_closed`), computed "
        "from the mean returns over the scenarios of each row; the headroom is "
        "100 (J_ceiling - J_best_fixed) / |J_passive|, in % of the passive strut's cost. "
        "The best fixed opening is the best constant action on that episode (a 1-D scan; "
        "optimistic for it); the best law is the plant's best law on the validation roads "
        "(the same for every scenario). MPC is full-state (it reads the plant's exact state) "
        f"with a horizon of {horizon} control steps ({horizon * 0.01:.2f} s at dt = 0.01 s); "
        "with preview it knows the road over the horizon, without it the road is held at "
        "its current height (the fast MPC's `AR(2) road` row: predicted by an AR(2) fit of "
        "the last 1 s driven, `hps_gym.optimal.road_prediction.AR_ROAD`; from rest, on "
        "these short episodes it has less road behind it than in a long one); all read the "
        "episode's reward scales 1/a_ref and 1/F_ref (from a passive run over the whole "
        "episode) and scale their NLP by a full passive rollout, information a truck does "
        "not have.",
    ]
    if agent_controllers(rows):
        lines += ["", "An agent (`agent:NAME`, a shipped policy of `agents/pretrained`) "
                  "observes what its own env keywords give it (the sensors unless they say "
                  "otherwise) on the scenario's plant, axle, load and road, and is scored "
                  "with the default reward like every other row, not the reward it was "
                  "trained for."]
    lines += [""] + summary_table(rows)
    lines += ["", "## Solve times", "",
              "| scenario | ceiling solve [s] | ceiling source | MPC preview [s/step] "
              "| RTF | MPC no preview [s/step] | RTF |", "|" + "---|" * 7]
    for r in ceil:
        m = {x["controller"]: x for x in mpc if x["scenario"] == r["scenario"]}

        def cell(key: str, m=m) -> str:
            if key not in m:
                return "- | -"
            return f"{m[key]['solve_time_s']:.3f} | {m[key]['real_time_factor']:.1f}"

        lines.append(f"| {r['scenario']} | {r['solve_time_s']:.0f} | "
                     f"{r['note'].split(';')[0]} | {cell('mpc_preview')} | {cell('mpc_flat')} |")
    lines += ["", "RTF: mean MPC solve time per control step over the 10 ms control interval "
              "(1 = real time; IPOPT on one core of a shared 2-core machine). The ceiling's "
              "solve time covers every start (passive, best fixed, best law) and the "
              "replays."]
    lines += _fast_mpc_table(rows)
    lines += ["",
              "Per-scenario rows, every classical law and the solver statistics of every "
              f"start: {_data_link(path, data / CSV_NAME)}."]
    if figure:
        lines += ["", f"![time histories]({figure})", "", caption]
    _atomic_write(path, "\n".join(lines) + "\n")


LATENCY = re.compile(r"step p50 (?P<p50>[\d.]+) ms, p99 (?P<p99>[\d.]+) ms, max (?P<max>[\d.]+) ms")
"""The latency a fast-MPC row's note records."""


def _fast_mpc_table(rows: Sequence[dict[str, Any]]) -> list[str]:
    """The fast MPC's latency per scenario (from its rows' notes), when it has rows."""
    fast = [r for r in rows if str(r["controller"]).startswith("sqp")]
    if not fast:
        return []
    lines = ["", "## Fast MPC: latency of a control step", "",
             "The whole `predict` call of the Gauss-Newton SQP MPC (`hps_gym.optimal.sqp`: "
             f"{fast[0]['iterations']:.0f} iterations per step, each linearising the horizon, "
             "condensing and solving a box QP with qrqp, all in one compiled function), after "
             "the first step of the episode (which builds the solver), on one core of a shared "
             "2-core machine; RTF is the mean over the same steps over the 10 ms interval:", "",
             "| scenario | controller | return | IPOPT MPC return | p50 [ms] | p99 [ms] | "
             "max [ms] | RTF |", "|" + "---|" * 8]
    ipopt = {(r["scenario"], r["controller"]): r for r in rows
             if str(r["controller"]).startswith("mpc")}
    for r in fast:
        m = LATENCY.search(str(r["note"]))
        ref = ipopt.get((r["scenario"], str(r["controller"]).replace("sqp", "mpc", 1)))
        j_ref = f"{ref['episode_return']:.2f}" if ref is not None else "-"
        lat = (f"{m['p50']} | {m['p99']} | {m['max']}" if m else "- | - | -")
        lines.append(f"| {r['scenario']} | {r['controller']} | {r['episode_return']:.2f} | "
                     f"{j_ref} | {lat} | {r['real_time_factor']:.2f} |")
    found = [m for m in (LATENCY.search(str(r["note"])) for r in fast) if m]
    if found:
        p50 = sorted(float(m["p50"]) for m in found)
        p99 = [float(m["p99"]) for m in found]
        lines += ["", f"Over the {len(found)} episodes: the median p50 is "
                  f"{float(np.median(p50)):.2f} ms; the p99 is at most 10 ms (real time) on "
                  f"{sum(v <= 10.0 for v in p99)} of them, and at most {max(p99):.2f} ms; the "
                  f"largest single step took {max(float(m['max']) for m in found):.2f} ms."]
    return lines


def _data_link(md_path: Path, target: Path) -> str:
    """A Markdown link from ``md_path``'s folder to ``target`` (named from the repository
    root when it lies inside it)."""
    target = target.resolve()
    rel = os.path.relpath(target, md_path.resolve().parent)
    name = target.relative_to(REPO) if target.is_relative_to(REPO) else target
    return f"[`{name}`]({rel})"

