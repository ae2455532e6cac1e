"""Agent rows added to committed results without solving anything."""

from __future__ import annotations

import json
import re
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from hps_gym.optimal.road_prediction import AR_ROAD
from hps_gym.optimal.study.cases import FIGURE_SCENARIO, case_of
from hps_gym.optimal.study.figure import (
    figure_caption,
    figure_histories,
    replay_histories,
    write_figure,
)
from hps_gym.optimal.study.files import (
    CSV_NAME,
    META_NAME,
    SCHEDULES_NAME,
    provenance,
    read_rows,
    read_schedules,
    typed,
    write_csv,
    write_meta,
)
from hps_gym.optimal.study.solve import AGENT_PREFIX, agent_row, fast_mpc_row, run_agent
from hps_gym.optimal.study.tables import write_markdown

__all__ = ["FAST_MPC", "add_agents", "add_fast_mpc", "load_agents"]


def load_agents(spec: str) -> dict[str, Any]:
    """Agents by name or path, through the registered agent loaders
    (:func:`hps_gym.analysis.main_job.agent_policy`): {NAME: policy}.

    Raises:
        SystemExit: An agent no loader has.
    """
    from hps_gym.analysis.main_job import agent_policy

    out = {}
    for n in (n.strip() for n in spec.split(",") if n.strip()):
        pol = agent_policy(n)
        if pol is None:
            raise SystemExit(f"--agents: no agent loader has {n!r}")
        out[Path(n).name or n] = pol.make(None)
    return out


def trained_plants(policy: Any, default: Sequence[str]) -> tuple[str, ...]:
    """The plants an agent was trained on (its ``describe().plants``), else ``default``."""
    describe = getattr(policy, "describe", None)
    plants = tuple(getattr(describe(), "plants", ()) or ()) if callable(describe) else ()
    return plants or tuple(default)


def _merge_additions(old: Sequence[dict[str, Any]], new: dict[str, Any]
                     ) -> list[dict[str, Any]]:
    """Earlier additions less the controllers ``new`` replaces, then ``new``."""
    out = []
    for a in old:
        rest = [c for c in a.get("controllers", []) if c not in new["controllers"]]
        if rest:
            out.append(dict(a, controllers=rest))
    return out + [new]


def _mpc_horizon(rows: Sequence[dict[str, Any]], default: int) -> int:
    for r in rows:
        m = re.search(r"horizon (\d+) steps", str(r["note"]))
        if str(r["controller"]).startswith("mpc") and m:
            return int(m[1])
    return default


def add_agents(data: Path, out: Path, agents: dict[str, Any], command: str, version: str,
               horizon: int, mpc: bool = True, own_plant: bool = False) -> None:
    """Add (or replace) the rows ``agent:NAME`` in the results folder ``data`` and rewrite
    ``out/ceiling.md`` and its figure, without solving anything. ``own_plant``: an agent
    gets rows on the scenarios of the plants it was trained on only (its
    ``describe().plants``: a plant's specialist is scored on its plant).

    Raises:
        SystemExit: Missing files, a scenario without its passive, best fixed or ceiling
            row, or an agent whose env scores the passive strut differently.
    """
    def rows_of(case: Any, j_p: float, j_b: float, j_c: float) -> list[tuple[dict, Any]]:
        out = []
        for agent, pol in agents.items():
            if own_plant and case.plant not in trained_plants(pol, (case.plant,)):
                continue
            ro = run_agent(case, pol, passive_return=j_p)
            out.append((agent_row(case, agent, pol, ro, j_p, j_b, j_c), ro))
        return out

    _add_rows(data, out, rows_of, [AGENT_PREFIX + a for a in agents], command, version,
              horizon, mpc)


FAST_MPC: dict[str, dict[str, Any]] = {
    "sqp_preview": {"preview": True}, "sqp_flat": {"preview": False},
    "sqp_ar2": {"preview": False, **AR_ROAD}}
"""The fast MPC's rows (:func:`add_fast_mpc`): ``MPC`` keywords by row key (``sqp_ar2``:
without preview, the road predicted by :data:`hps_gym.optimal.road_prediction.AR_ROAD`)."""


def add_fast_mpc(data: Path, out: Path, command: str, version: str, horizon: int,
                 keys: Sequence[str] = tuple(FAST_MPC)) -> None:
    """Add (or replace) the fast MPC's rows ``keys`` of :data:`FAST_MPC` (Gauss-Newton SQP,
    the committed horizon) in the results folder ``data`` and rewrite ``out/ceiling.md``;
    the ceiling is not solved again, nor the figure redrawn.

    Raises:
        SystemExit: As :func:`add_agents`, or a key not in :data:`FAST_MPC`.
    """
    from hps_gym.optimal.scenario import make_scenario

    bad = [k for k in keys if k not in FAST_MPC]
    if bad or not keys:
        raise SystemExit(f"--add-fast-mpc: unknown row(s) {bad}; valid: {list(FAST_MPC)}")

    def rows_of(case: Any, j_p: float, j_b: float, j_c: float) -> list[tuple[dict, Any]]:
        sc = make_scenario(case.env_kwargs, case.road)
        return [fast_mpc_row(case, sc, FAST_MPC[k]["preview"], h, j_p, j_b, j_c,
                             road={n: v for n, v in FAST_MPC[k].items() if n != "preview"})
                for k in keys]

    h = _mpc_horizon([typed(r) for r in read_rows(data / CSV_NAME)], horizon)
    _add_rows(data, out, rows_of, list(keys), command, version, horizon, True,
              figure=False)


def _add_rows(data: Path, out: Path, rows_of: Callable[..., list[tuple[dict, Any]]],
              replaced: Sequence[str], command: str, version: str, horizon: int, mpc: bool,
              figure: bool = True) -> None:
    """Replace the controllers ``replaced`` of every scenario of ``data`` by the rows
    ``rows_of(case, J_passive, J_best_constant, J_ceiling)`` gives ((row, rollout) pairs),
    record the addition and rewrite the markdown, and the figure with the added
    controllers' traces (``figure=False``: the figure and its caption stay as they are)."""
    raw = read_rows(data / CSV_NAME)
    meta_path = data / META_NAME
    meta = json.loads(meta_path.read_text()) if meta_path.is_file() else {}
    if "command" not in meta or "code_version" not in meta:
        raise SystemExit(f"{meta_path}: no command / code_version of the solve (use "
                         "--provenance CEILING_MD first)")
    schedules = read_schedules(data / SCHEDULES_NAME)
    by_scenario: dict[str, list[dict[str, str]]] = {}
    for r in raw:
        by_scenario.setdefault(r["scenario"], []).append(r)
    figure_name = FIGURE_SCENARIO if FIGURE_SCENARIO in by_scenario else next(iter(by_scenario))
    new: dict[str, list[dict[str, Any]]] = {}
    added_hist: dict[str, Any] = {}
    for i, (name, rs) in enumerate(by_scenario.items()):
        by = {r["controller"]: typed(r) for r in rs}
        missing = [c for c in ("passive", "best_constant", "ceiling") if c not in by]
        if missing:
            raise SystemExit(f"{data / CSV_NAME}: scenario {name!r} has no {missing} row(s)")
        case = case_of(rs[0])
        j_p, j_b, j_c = (by[c]["episode_return"] for c in ("passive", "best_constant",
                                                            "ceiling"))
        pairs = rows_of(case, j_p, j_b, j_c)
        new[name] = [row for row, _ in pairs]
        if name == figure_name:
            added_hist.update({row["controller"]: ro.signals for row, ro in pairs})
        print(f"[{i + 1}/{len(by_scenario)}] {name}: " + ", ".join(
            f"{r['controller']} {r['episode_return']:.3f}" for r in new[name]), flush=True)
    merged: list[dict[str, Any]] = []
    for name, rs in by_scenario.items():
        keep = [r for r in rs if r["controller"] not in replaced]
        k = next((j for j, r in enumerate(keep) if r["controller"] == "ceiling"), len(keep))
        merged += keep[:k] + new[name] + keep[k:]
    write_csv(data / CSV_NAME, merged)
    additions = _merge_additions(meta.get("additions", []), {
        "controllers": list(replaced), "command": command, "code_version": version})
    n = meta.get("scenarios", len(by_scenario))
    write_meta(meta_path, meta["command"], meta["code_version"], n, additions)
    rows = [typed(r) for r in merged]
    horizon = _mpc_horizon(rows, horizon)
    figure_file = "ceiling_time_histories.png"
    md = out / "ceiling.md"
    if figure:
        by = {r["controller"]: r for r in rows if r["scenario"] == figure_name}
        case = case_of(by["ceiling"])
        hist, law, dt = replay_histories(case, by, schedules[figure_name],
                                         horizon if mpc else None)
        hist = figure_histories({**hist, **added_hist}, law)
        write_figure(out / figure_file, hist, dt, f"{case.name}, {case.duration:g} s", law)
        caption = figure_caption(case, hist, law)
    else:
        old = md.read_text().splitlines() if md.is_file() else []
        caption = next((x for x in old if x.startswith("Time histories of")), "")
    wall = None
    if md.is_file():
        p = provenance(md.read_text())
        if (p["command"], p["version"]) == (meta["command"], meta["code_version"]):
            wall = p["wall_min"]
    prov = {"command": meta["command"], "version": meta["code_version"], "n_scenarios": n,
            "wall_min": wall}
    write_markdown(md, rows, prov, horizon, figure_file, data, additions, caption)
