"""The semi-active ceiling and the MPC rows on a subset of scenarios (needs the optimal extra).

For every scenario (a road of one of the three evaluation families, an axle, a load,
a plant; short episodes from rest, the whole episode counted) this computes the
exact-env return of: the passive strut, the best fixed opening (a 1-D scan on that
episode), each classical law (tuned gains), full-state MPC with and without road
preview, and the ceiling (:func:`hps_gym.optimal.optimal_schedule`, started from
passive, the best fixed opening and the commands of the law that does best on that
episode; if a controller still beats it, it is re-optimised from that controller's
commands too). Three roads per family (:data:`ROADS`): the first of each family on
every axle and load, the other two on the front-full and rear-empty cases.

It writes the data into the package (:data:`DATA_OUT`, read by
``hps-gym evaluate`` through :mod:`hps_gym.analysis.ceiling`): ``ceiling.csv`` (one
row per scenario and controller, with ``fraction_of_ceiling`` and
``headroom_closed``), ``ceiling_schedules.csv`` (the ceiling's actions, replayable
on the exact env without CasADi) and ``ceiling_meta.json`` (the command and the
code version); and into ``--out`` the summary ``ceiling.md`` (tables, solve times,
the command and the code version) and ``ceiling_time_histories.png``.

``--agents NAME[,NAME...]`` adds shipped agents (``agents.load_pretrained``) as
controllers ``agent:NAME``: each observes what its own env keywords give it
(``observation``, ``preview``, ...) on the scenario's plant, axle, load and road,
and is scored with the scenario's reward (the benchmark's default), never the
reward it was trained for. ``--add-agents`` rolls them on every scenario of an
existing results folder without solving anything: it adds (or replaces) their rows
in ``ceiling.csv`` with the yardsticks against that folder's passive, best fixed and
ceiling rows, records its own command and code version in ``ceiling_meta.json``
(``additions``) beside the solve's, and rewrites ``ceiling.md`` and the figure
(the ceiling replayed from ``ceiling_schedules.csv``; only the figure's MPC trace
is re-run).

Usage::

    NUMBA_NUM_THREADS=1 OMP_NUM_THREADS=1 .venv/bin/python scripts/optimal_ceiling.py \\
        --out docs/optimal            # front full and rear empty of every road (36 scenarios)
    ... --all --out docs/optimal      # and the first road of each family on every case (48)
    ... --scenarios paper-sine-2hz-rear-full,field-iso-d12-front-empty --out /tmp/x \\
        --data-out /tmp/x
    ... --scenarios paper-bump-5ms-rear-empty --duration 1 --horizon-study 10,20,30
    ... --provenance docs/optimal/ceiling.md   # rewrite ceiling_meta.json from that header
    ... --add-agents --agents td3-long,td3     # agent rows into the committed results
"""

from __future__ import annotations

import argparse
import csv
import io
import json
import math
import os
import re
import subprocess
import sys
import tempfile
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
DATA_OUT = ROOT / "hps_gym" / "data" / "optimal"
"""Where the CSVs and their provenance go: package data of the library."""
CSV_NAME, SCHEDULES_NAME, META_NAME = "ceiling.csv", "ceiling_schedules.csv", "ceiling_meta.json"

def _bump(speed: float) -> dict[str, Any]:
    return {"type": "half_sine", "height": 0.065, "length": 0.64, "speed": speed,
            "start_time": 0.5}


def _sine(frequency: float) -> dict[str, Any]:
    return {"type": "sine", "frequency": frequency, "amplitude": 0.05}


def _iso(cls: str, speed: float, seed: int) -> dict[str, Any]:
    return {"type": "iso8608", "class": cls, "speed": speed, "seed": seed}


ROADS: dict[str, tuple[str, dict[str, Any]]] = {
    "sine-2hz": ("sine", _sine(2.0)),
    "bump-5ms": ("bump", _bump(5.0)),
    "iso-d12": ("iso", _iso("D", 12.0, 8608006)),
    "sine-1hz": ("sine", _sine(1.0)),
    "sine-4hz": ("sine", _sine(4.0)),
    "bump-2ms": ("bump", _bump(2.0)),
    "bump-10ms": ("bump", _bump(10.0)),
    "iso-c8": ("iso", _iso("C", 8.0, 8608010)),
    "iso-e8": ("iso", _iso("E", 8.0, 8608010)),
}
"""Road name -> (family, road): three roads of each evaluation family, of the suite's shapes
(the paper's 5 cm sine at 1, 2 and 4 Hz; the paper's 0.065 m half-sine bump at 2, 5 and
10 m/s, reached at 0.5 s; ISO 8608 classes C, D and E at the suite's speeds). The ISO
seeds are outside the evaluation suite's, chosen so that the profile starts within 3 mm
of the rest level (the episode is not dominated by a start-up step)."""
FIRST_ROADS = ("sine-2hz", "bump-5ms", "iso-d12")
"""The first road of each family: solved on every axle and load with ``--all``."""
PLANTS = ("paper", "field")
AXLE_LOADS_ALL = (("front", "full"), ("front", "empty"), ("rear", "full"), ("rear", "empty"))
AXLE_LOADS_SUBSET = (("front", "full"), ("rear", "empty"))
FAMILIES = ("sine", "bump", "iso")
FIGURE_SCENARIO = "field-bump-5ms-front-full"
AGENT_PREFIX = "agent:"
"""Controller name of a shipped agent: ``agent:NAME`` (as ``hps-gym evaluate`` names it)."""
FIXED_OPENINGS = ("passive", "best_passive")
"""Classical controllers that hold one opening (the best law is chosen among the others)."""
COLUMNS = ("scenario", "plant", "family", "road", "axle", "load", "duration", "controller",
           "episode_return", "fraction_of_ceiling", "headroom_closed", "headroom_pct_passive",
           "solve_time_s", "real_time_factor", "iterations", "note")
NUMERIC = ("duration", "episode_return", "fraction_of_ceiling", "headroom_closed",
           "headroom_pct_passive", "solve_time_s", "real_time_factor", "iterations")
"""Columns of ``ceiling.csv`` that hold numbers (empty when not applicable)."""


@dataclass(frozen=True)
class Case:
    """One scenario of the run."""

    plant: str
    road_name: str
    axle: str
    load: str
    duration: float

    @property
    def family(self) -> str:
        return ROADS[self.road_name][0]

    @property
    def name(self) -> str:
        return f"{self.plant}-{self.road_name}-{self.axle}-{self.load}"

    @property
    def env_kwargs(self) -> dict[str, Any]:
        return {"plant": self.plant, "axle": self.axle, "load": self.load,
                "duration": self.duration}

    @property
    def road(self) -> dict[str, Any]:
        return dict(ROADS[self.road_name][1])


def cases(full: bool, duration: float, only: Sequence[str] = ()) -> list[Case]:
    """The scenarios: per plant and road, the front-full and rear-empty cases, and with
    ``full`` (or for ``only``) every axle and load of the first road of each family;
    ``only`` picks scenarios by name among all of them."""
    def pairs(road: str) -> tuple[tuple[str, str], ...]:
        return AXLE_LOADS_ALL if (full or only) and road in FIRST_ROADS else AXLE_LOADS_SUBSET

    out = [Case(p, r, a, lo, duration) for p in PLANTS for r in ROADS for a, lo in pairs(r)]
    if only:
        unknown = sorted(set(only) - {c.name for c in out})
        if unknown:
            raise SystemExit(f"unknown scenario(s) {unknown}; valid: {[c.name for c in out]}")
        out = [c for c in out if c.name in only]
    return out


def yardstick_columns(ret: float, j_p: float, j_b: float, j_c: float) -> dict[str, float]:
    """``fraction_of_ceiling``, ``headroom_closed`` (NaN where the headroom is below
    ``hps_gym.analysis.ceiling.MIN_HEADROOM_PCT`` % of passive's cost) and
    ``headroom_pct_passive`` of a return on one scenario."""
    from hps_gym.analysis.ceiling import yardsticks

    y = yardsticks({"x": ret, "passive": j_p, "best_constant": j_b, "ceiling": j_c}, "x")
    return {"fraction_of_ceiling": y.fraction_of_ceiling, "headroom_closed": y.headroom_closed,
            "headroom_pct_passive": y.headroom_pct_passive}


BEST_START = "best classical law on this episode (a start of the ceiling)"
"""Note of the law whose commands start the ceiling's optimisation."""


def _row(case: Case, controller: str, ret: float, **extra: Any) -> dict[str, Any]:
    row = {k: "" for k in COLUMNS}
    row.update(scenario=case.name, plant=case.plant, family=case.family, road=case.road_name,
               axle=case.axle, load=case.load, duration=case.duration, controller=controller,
               episode_return=ret)
    row.update(extra)
    return row


def run_mpc(scenario: Any, preview: bool, horizon: int) -> tuple[Any, Any]:
    """Exact-env episode of full-state MPC: (rollout, the MPC with its solve times)."""
    from hps_gym.optimal.mpc import MPC
    from hps_gym.optimal.scenario import rollout

    env = scenario.make_env()
    mpc = MPC(env, horizon=horizon, preview=preview)
    ro = rollout(scenario, policy=lambda obs: mpc.predict(obs)[0], env=env)
    env.close()
    return ro, mpc


def agent_kwargs(case: Case, policy: Any) -> dict[str, Any]:
    """Env keywords of an agent's episode: what it observes (its own keywords, less the
    reward) on the scenario's plant, axle, load and duration, with the benchmark reward."""
    from hps_gym.analysis.rollout import env_kwargs

    return env_kwargs(case.plant, case.axle, case.load, case.duration,
                      extra=getattr(policy, "env_kwargs", None))


def run_agent(case: Case, policy: Any, passive_return: float | None = None) -> Any:
    """Exact-env episode of a policy (SB3 ``predict``) on the scenario's road.

    Args:
        case: The scenario.
        policy: The agent; its ``env_kwargs`` set what it observes.
        passive_return: The scenario's passive return; when given, the passive strut in
            the agent's env must score it (the agent is scored by the same reward).

    Raises:
        SystemExit: The agent's env scores the passive strut differently.
    """
    from hps_gym.optimal.scenario import make_scenario, rollout

    sc = make_scenario(agent_kwargs(case, policy), case.road)
    if passive_return is not None:
        j = rollout(sc, np.zeros(sc.n_steps)).episode_return
        if abs(j - passive_return) > 1e-9 * max(1.0, abs(passive_return)):
            raise SystemExit(f"{case.name}: the passive strut scores {j!r} in the env of "
                             f"{sc.env_kwargs}, not the scenario's {passive_return!r}")
    if callable(getattr(policy, "reset", None)):
        policy.reset()  # an agent that keeps an observation history starts from rest
    return rollout(sc, policy=lambda obs: policy.predict(obs)[0])


def agent_row(case: Case, name: str, policy: Any, ro: Any, j_p: float, j_b: float,
              j_c: float) -> dict[str, Any]:
    """The ``agent:NAME`` row of one scenario, with its yardsticks."""
    kw = {k: v for k, v in agent_kwargs(case, policy).items()
          if k not in ("plant", "axle", "load", "duration")}
    note = f"shipped agent; env keywords {kw}" if kw else "shipped agent; default sensors"
    if ro.episode_return > j_c:
        note += "; above the ceiling (re-solve with --agents to re-optimise from it)"
    return _row(case, AGENT_PREFIX + name, ro.episode_return,
                **yardstick_columns(ro.episode_return, j_p, j_b, j_c), note=note)


def run_case(case: Case, horizon: int, mpc: bool, agents: dict[str, Any] | None = None
             ) -> tuple[list[dict[str, Any]], dict]:
    """Every controller's return on one scenario; (rows, time histories by controller).

    ``agents`` (name -> policy) are rolled too (rows ``agent:NAME``); a controller or
    agent that beats the first ceiling becomes a start of a second solve."""
    from hps_gym.controllers import CLASSICAL
    from hps_gym.optimal import optimal_schedule
    from hps_gym.optimal.ceiling import controller_start
    from hps_gym.optimal.scenario import make_scenario

    sc = make_scenario(case.env_kwargs, case.road)
    laws = {key: controller_start(sc, key) for key in CLASSICAL if key != "passive"}
    best_law = max((k for k in laws if k not in FIXED_OPENINGS),
                   key=lambda k: laws[k].episode_return)
    closed: dict[str, tuple[Any, dict[str, Any]]] = {}
    if mpc:
        for preview in (True, False):
            ro, m = run_mpc(sc, preview, horizon)
            times = np.asarray(m.solve_times)
            closed[m.key] = (ro, {"solve_time_s": float(times.mean()),
                                  "real_time_factor": m.real_time_factor,
                                  "iterations": float(np.mean(m.iterations)),
                                  "note": f"horizon {horizon} steps; max solve "
                                          f"{times.max():.3f} s"})
    rolled = {AGENT_PREFIX + n: run_agent(case, pol) for n, pol in (agents or {}).items()}
    t0 = time.perf_counter()
    res = optimal_schedule(case.env_kwargs, case.road, laws=(best_law,))
    played = {**laws, **{k: ro for k, (ro, _) in closed.items()}, **rolled}
    beaten = {k: ro.actions for k, ro in played.items()
              if k != best_law and ro.episode_return > res.episode_return}
    if beaten:
        res = optimal_schedule(case.env_kwargs, case.road, laws=(best_law,),
                               extra_starts=beaten)
    wall = time.perf_counter() - t0
    j_p, j_c = res.start_return("passive"), res.episode_return
    j_b = res.start_return("best_constant")
    rows = []

    def add(name: str, ret: float, **extra: Any) -> None:
        rows.append(_row(case, name, ret, **yardstick_columns(ret, j_p, j_b, j_c), **extra))

    add("passive", j_p)
    add("best_constant", j_b, note=f"action {float(np.float32(res.best_constant_action))!r}")
    for key, ro in laws.items():
        note = BEST_START if key == best_law else ""
        if key == "best_passive":
            note = "fixed opening tuned on the training roads"
        add(key, ro.episode_return, note=note)
    for key, (ro, extra) in closed.items():
        add(key, ro.episode_return, **extra)
    for name, pol in (agents or {}).items():
        rows.append(agent_row(case, name, pol, rolled[AGENT_PREFIX + name], j_p, j_b, j_c))
    starts = "; ".join(f"{s.name}: {s.status} {s.iterations} it {s.wall_time:.1f} s -> "
                       f"{s.replayed_return:.4f} (model {s.model_objective:.4f})"
                       for s in res.starts)
    add("ceiling", j_c, solve_time_s=wall, iterations=res.iterations,
        note=f"{res.source}; {starts}")
    hist = {"passive": None, "best_constant": None, best_law: laws[best_law].signals,
            "ceiling": res.rollout.signals}
    from hps_gym.optimal.scenario import rollout

    hist["passive"] = rollout(sc, np.zeros(sc.n_steps)).signals
    hist["best_constant"] = rollout(sc, np.full(sc.n_steps, res.best_constant_action)).signals
    for key, ro in {**{k: ro for k, (ro, _) in closed.items()}, **rolled}.items():
        hist[key] = ro.signals
    return rows, {"histories": hist, "best_law": best_law, "dt": sc.config.dt,
                  "schedule": res.actions.ravel()}


# --------------------------------------------------------------------------- output


def _atomic_write(path: Path, text: str | bytes) -> None:
    from hps_gym.files import write_atomic

    write_atomic(path, text)


def _fmt(v: Any) -> str:
    if isinstance(v, float):
        return "" if math.isnan(v) else repr(v)
    return str(v)


def write_csv(path: Path, rows: list[dict[str, Any]]) -> None:
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=COLUMNS, lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow({k: _fmt(r[k]) for k in COLUMNS})
    _atomic_write(path, buf.getvalue())


def write_schedules(path: Path, schedules: dict[str, np.ndarray]) -> None:
    """The ceiling's actions, one row per scenario and step (float32 values)."""
    lines = ["scenario,step,action"]
    for name, actions in schedules.items():
        lines += [f"{name},{k},{float(a)!r}" for k, a in enumerate(np.float32(actions))]
    _atomic_write(path, "\n".join(lines) + "\n")


def git_version() -> str:
    try:
        head = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "HEAD"], check=True,
                              capture_output=True, text=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(ROOT), "status", "--porcelain", "--",
                                "hps_gym", "scripts"], check=True, capture_output=True,
                               text=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
    return head + (" (with uncommitted changes)" if dirty else "")


TABLE_COLUMNS = (("best_constant", "best fixed"), ("best_law", "best law"),
                 ("mpc_preview", "MPC preview"), ("mpc_flat", "MPC no preview"))
"""Controllers of the summary tables (then the agents), with their column labels."""


def agent_controllers(rows: Sequence[dict[str, Any]]) -> list[str]:
    """The ``agent:NAME`` controllers of ``rows``, in order of appearance."""
    return list(dict.fromkeys(str(r["controller"]) for r in rows
                              if str(r["controller"]).startswith(AGENT_PREFIX)))


def validation_best_law(plant: str) -> str:
    """The plant's best law on the validation roads (its gains file): the "best law"
    column, never chosen on these episodes."""
    from hps_gym.analysis.evaluate import best_law

    return best_law(plant)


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

    cols = list(TABLE_COLUMNS) + [(a, a.replace(AGENT_PREFIX, "agent ", 1))
                                  for a in agent_controllers(rows)]
    keys = [c for c, _ in cols]
    labels = " | ".join(label for _, label in cols)
    means = family_means(rows, ["passive", *keys, "ceiling"])
    lines = ["Mean episode returns per ceiling set (a plant's scenarios of one family):", "",
             f"| plant | set | scenarios | roads | passive | {labels} | ceiling |",
             "|" + "---|" * (len(cols) + 6)]
    for plant, fam, n, j in means:
        roads = sorted({r["road"] for r in rows if r["plant"] == plant and r["family"] == fam})
        lines.append(f"| {plant} | ceiling:{fam} | {n} | {', '.join(roads)} | " + " | ".join(
            f"{j[c]:.2f}" for c in ("passive", *keys, "ceiling")) + " |")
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
        "its current height; both read the episode's reward scales 1/a_ref and 1/F_ref "
        "(from a passive run over the whole episode) and scale their NLP by a full passive "
        "rollout, information a truck does not have.",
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
              "(1 = real time; IPOPT on one core of a shared 2-core machine, no code "
              "generation). The ceiling's solve time covers every start (passive, best fixed, "
              "best law) and the replays.", "",
              "Per-scenario rows, every classical law and the solver statistics of every "
              f"start: {_data_link(path, data / CSV_NAME)}."]
    if figure:
        lines += ["", f"![time histories]({figure})", "", caption]
    _atomic_write(path, "\n".join(lines) + "\n")


def _data_link(md_path: Path, target: Path) -> str:
    """A Markdown link from ``md_path``'s folder to ``target`` (named from the repository
    root when it lies inside it)."""
    target = target.resolve()
    rel = os.path.relpath(target, md_path.resolve().parent)
    name = target.relative_to(ROOT) if target.is_relative_to(ROOT) else target
    return f"[`{name}`]({rel})"


def write_meta(path: Path, command: str, version: str, n_scenarios: int | None = None,
               additions: Sequence[dict[str, Any]] = ()) -> None:
    """``ceiling_meta.json``: the command and the code version that produced the CSVs,
    and (``additions``) those of rows added later."""
    meta: dict[str, Any] = {"command": command, "code_version": version}
    if n_scenarios is not None:
        meta["scenarios"] = n_scenarios
    if additions:
        meta["additions"] = [dict(a) for a in additions]
    _atomic_write(path, json.dumps(meta, indent=2) + "\n")


GENERATED = re.compile(r"Generated by `(?P<command>[^`]+)` at code version `(?P<version>[^`]+)`"
                       r" \((?P<n>\d+) scenarios(?:, (?P<wall>[0-9.]+) min wall)?")
ADDED = re.compile(r"Rows (?P<controllers>`[^`]+`(?:, `[^`]+`)*) added by `(?P<command>[^`]+)`"
                   r" at code version `(?P<version>[^`]+)`")


def provenance(markdown: str) -> dict[str, Any]:
    """The command, code version, scenario count, wall time [min] (None if not given) and
    the added rows' provenance (``additions``) from a ``ceiling.md`` header.

    Raises:
        SystemExit: The text has no ``Generated by ... at code version ...`` line.
    """
    m = GENERATED.search(markdown)
    if m is None:
        raise SystemExit("no 'Generated by `...` at code version `...` (N scenarios' line "
                         "in the given ceiling.md")
    additions = [{"controllers": re.findall(r"`([^`]+)`", a["controllers"]),
                  "command": a["command"], "code_version": a["version"]}
                 for a in ADDED.finditer(markdown)]
    return {"command": m["command"], "version": m["version"], "n_scenarios": int(m["n"]),
            "wall_min": float(m["wall"]) if m["wall"] else None, "additions": additions}


def figure_histories(hist: dict[str, Any], best_law: str) -> dict[str, Any]:
    """The figure's traces in order: passive, the best law, MPC with preview, the agents,
    the ceiling (those present)."""
    order = ["passive", best_law, "mpc_preview",
             *(k for k in hist if k.startswith(AGENT_PREFIX)), "ceiling"]
    return {k: hist[k] for k in order if k in hist and hist[k] is not None}


def write_figure(path: Path, hist: dict[str, Any], dt: float, title: str,
                 best_law: str = "") -> None:
    """Time histories of one scenario, one line per controller (``hist``: name -> the
    per-step signals of its rollout)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    panels = (("body_acc_weighted", "Wk-weighted body acc. [m/s$^2$]", 1.0),
              ("tire_force", "dynamic tire load [kN]", 1e-3),
              ("deflection", "strut deflection [mm]", 1e3),
              ("orifice_area", "orifice area [mm$^2$]", 1e6))
    fig, axes = plt.subplots(len(panels), 1, figsize=(8, 9), sharex=True)
    for ax, (key, label, scale) in zip(axes, panels):
        for name, sig in hist.items():
            t = (np.arange(sig[key].size) + 1) * dt
            text = name.replace("_", " ") + (" (best law)" if name == best_law else "")
            ax.plot(t, sig[key] * scale, lw=1.6 if name == "ceiling" else 1.0, label=text)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[0].legend(ncol=3, fontsize=8)
    axes[0].set_title(title)
    axes[-1].set_xlabel("time [s]")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".png")
    os.close(fd)
    fig.savefig(tmp, dpi=110)
    plt.close(fig)
    os.replace(tmp, path)


def figure_caption(case: Case, hist: dict[str, Any], best_law: str) -> str:
    names = ", ".join(f"`{k}`" + (" (best classical law on this episode)" if k == best_law
                                  else "")
                      for k in hist)
    return f"Time histories of `{case.name}` ({case.duration:g} s): {names}."


# --------------------------------------------------------------------------- agents


def load_agents(spec: str) -> dict[str, Any]:
    """Shipped agents by name (``agents.load_pretrained``): {NAME: policy}.

    Raises:
        SystemExit: An agent that is not shipped (the message lists the shipped ones).
    """
    names = [n.strip() for n in spec.split(",") if n.strip()]
    if not names:
        return {}
    if str(ROOT) not in sys.path:
        sys.path.insert(0, str(ROOT))
    from agents import load_pretrained

    out = {}
    for n in names:
        try:
            out[Path(n).name or n] = load_pretrained(n)
        except FileNotFoundError as err:
            raise SystemExit(f"--agents: {err}") from None
    return out


def read_rows(path: Path) -> list[dict[str, str]]:
    """The rows of a ``ceiling.csv`` as written (strings).

    Raises:
        SystemExit: No such file, or a column of :data:`COLUMNS` is missing.
    """
    if not path.is_file():
        raise SystemExit(f"{path}: no such results file (run the solve first, or give "
                         "--data-out the folder of its CSVs)")
    reader = csv.DictReader(io.StringIO(path.read_text()))
    missing = [c for c in COLUMNS if c not in (reader.fieldnames or [])]
    if missing:
        raise SystemExit(f"{path}: missing column(s) {missing}; expected {list(COLUMNS)}")
    return [{k: r[k] for k in COLUMNS} for r in reader]


def typed(row: dict[str, Any]) -> dict[str, Any]:
    """A row with its :data:`NUMERIC` columns as floats (NaN where empty)."""
    return {k: (float(v) if v != "" else math.nan) if k in NUMERIC and isinstance(v, str)
            else v for k, v in row.items()}


def read_schedules(path: Path) -> dict[str, np.ndarray]:
    """``ceiling_schedules.csv``: scenario -> the ceiling's float32 actions in step order."""
    out: dict[str, list[tuple[int, float]]] = {}
    for r in csv.DictReader(io.StringIO(path.read_text())):
        out.setdefault(r["scenario"], []).append((int(r["step"]), float(r["action"])))
    return {k: np.array([a for _, a in sorted(v)], dtype=np.float32) for k, v in out.items()}


def case_of(row: dict[str, Any]) -> Case:
    """The :class:`Case` of a ``ceiling.csv`` row.

    Raises:
        SystemExit: A family or plant this script does not know.
    """
    if row.get("road") not in ROADS or row["plant"] not in PLANTS:
        raise SystemExit(f"scenario {row['scenario']!r}: road {row.get('road')!r} / plant "
                         f"{row['plant']!r}; valid: {list(ROADS)} / {list(PLANTS)}")
    return Case(row["plant"], row["road"], row["axle"], row["load"], float(row["duration"]))


def _checked(ro: Any, row: dict[str, Any], what: str) -> Any:
    """``ro.signals``, after warning when its return is not the row's."""
    j = float(row["episode_return"])
    if abs(ro.episode_return - j) > 1e-9 * max(1.0, abs(j)):
        print(f"warning: the figure's {what} returns {ro.episode_return!r}, its row "
              f"{j!r}", file=sys.stderr, flush=True)
    return ro.signals


def replay_histories(case: Case, by: dict[str, dict[str, Any]], schedule: np.ndarray,
                     horizon: int | None) -> tuple[dict[str, Any], str, float]:
    """The figure's traces of one scenario from its rows, nothing solved offline: the
    passive strut, the best law, MPC with preview (re-run; None: left out) and the ceiling
    (its schedule replayed). Returns (histories, the best law's key, dt)."""
    from hps_gym.optimal.ceiling import controller_start
    from hps_gym.optimal.scenario import make_scenario, rollout

    sc = make_scenario(case.env_kwargs, case.road)
    hist = {"passive": _checked(rollout(sc, np.zeros(sc.n_steps)), by["passive"], "passive")}
    law = next(k for k, r in by.items() if r["note"] == BEST_START)
    hist[law] = _checked(controller_start(sc, law), by[law], law)
    if horizon is not None and "mpc_preview" in by:
        try:
            ro, _ = run_mpc(sc, True, horizon)
        except ImportError as err:
            print(f"note: the figure leaves MPC out ({err})", file=sys.stderr, flush=True)
        else:
            hist["mpc_preview"] = _checked(ro, by["mpc_preview"], "mpc_preview")
    hist["ceiling"] = _checked(rollout(sc, schedule), by["ceiling"], "ceiling schedule")
    return hist, law, sc.config.dt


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
               horizon: int, mpc: bool = True) -> None:
    """Add (or replace) the rows ``agent:NAME`` in the results folder ``data`` and rewrite
    ``out/ceiling.md`` and its figure, without solving anything.

    Raises:
        SystemExit: Missing files, a scenario without its passive, best fixed or ceiling
            row, or an agent whose env scores the passive strut differently.
    """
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
    agent_hist: dict[str, Any] = {}
    for i, (name, rs) in enumerate(by_scenario.items()):
        by = {r["controller"]: typed(r) for r in rs}
        missing = [c for c in ("passive", "best_constant", "ceiling") if c not in by]
        if missing:
            raise SystemExit(f"{data / CSV_NAME}: scenario {name!r} has no {missing} row(s)")
        case = case_of(rs[0])
        j_p, j_b, j_c = (by[c]["episode_return"] for c in ("passive", "best_constant",
                                                            "ceiling"))
        for agent, pol in agents.items():
            ro = run_agent(case, pol, passive_return=j_p)
            new.setdefault(name, []).append(agent_row(case, agent, pol, ro, j_p, j_b, j_c))
            if name == figure_name:
                agent_hist[AGENT_PREFIX + agent] = ro.signals
        print(f"[{i + 1}/{len(by_scenario)}] {name}: " + ", ".join(
            f"{r['controller']} {r['episode_return']:.3f}" for r in new[name]), flush=True)
    replaced = {AGENT_PREFIX + a for a in agents}
    merged: list[dict[str, Any]] = []
    for name, rs in by_scenario.items():
        keep = [r for r in rs if r["controller"] not in replaced]
        k = next((j for j, r in enumerate(keep) if r["controller"] == "ceiling"), len(keep))
        merged += keep[:k] + new[name] + keep[k:]
    write_csv(data / CSV_NAME, merged)
    additions = _merge_additions(meta.get("additions", []), {
        "controllers": sorted(replaced, key=list(replaced).index), "command": command,
        "code_version": version})
    n = meta.get("scenarios", len(by_scenario))
    write_meta(meta_path, meta["command"], meta["code_version"], n, additions)
    rows = [typed(r) for r in merged]
    horizon = _mpc_horizon(rows, horizon)
    by = {r["controller"]: r for r in rows if r["scenario"] == figure_name}
    case = case_of(by["ceiling"])
    hist, law, dt = replay_histories(case, by, schedules[figure_name], horizon if mpc else None)
    hist = figure_histories({**hist, **agent_hist}, law)
    figure = "ceiling_time_histories.png"
    write_figure(out / figure, hist, dt, f"{case.name}, {case.duration:g} s", law)
    md = out / "ceiling.md"
    wall = None
    if md.is_file():
        p = provenance(md.read_text())
        if (p["command"], p["version"]) == (meta["command"], meta["code_version"]):
            wall = p["wall_min"]
    prov = {"command": meta["command"], "version": meta["code_version"], "n_scenarios": n,
            "wall_min": wall}
    write_markdown(md, rows, prov, horizon, figure, data, additions,
                   figure_caption(case, hist, law))


# --------------------------------------------------------------------------- main


_SOLVE: dict[str, Any] = {}
"""The solve a forked worker runs (set by :func:`solve_all` before the fork)."""


def _solve_one(case: Case) -> tuple[Case, list[dict[str, Any]], dict, float]:
    t1 = time.perf_counter()
    case_rows, data = run_case(case, _SOLVE["horizon"], _SOLVE["mpc"], _SOLVE["agents"])
    return case, case_rows, data, time.perf_counter() - t1


def solve_all(todo: Sequence[Case], horizon: int, mpc: bool, agents: dict[str, Any] | None,
              jobs: int = 1) -> Any:
    """:func:`run_case` of every scenario, in order: ``(case, rows, data, wall time [s])``
    as each one finishes, from ``jobs`` forked worker processes (1: in this process)."""
    import multiprocessing

    _SOLVE.update(horizon=horizon, mpc=mpc, agents=agents)
    if jobs <= 1 or "fork" not in multiprocessing.get_all_start_methods():
        yield from (_solve_one(c) for c in todo)
        return
    with multiprocessing.get_context("fork").Pool(jobs) as pool:
        yield from pool.imap(_solve_one, todo, chunksize=1)


def horizon_study(case: Case, horizons: Sequence[int]) -> list[str]:
    """MPC with preview on one scenario at each horizon: return and real-time factor."""
    from hps_gym.optimal.scenario import make_scenario

    sc = make_scenario(case.env_kwargs, case.road)
    lines = [f"MPC with preview on {case.name}, {case.duration:g} s:",
             "| horizon [steps] | return | mean solve [s/step] | RTF |", "|---|---|---|---|"]
    for h in horizons:
        ro, m = run_mpc(sc, True, h)
        lines.append(f"| {h} | {ro.episode_return:.3f} | {np.mean(m.solve_times):.3f} | "
                     f"{m.real_time_factor:.1f} |")
        print(lines[-1], flush=True)
    return lines




def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", type=Path, default=ROOT / "docs" / "optimal",
                    help="folder of ceiling.md and the figure (default: docs/optimal)")
    ap.add_argument("--data-out", type=Path, default=DATA_OUT,
                    help=f"folder of {CSV_NAME}, {SCHEDULES_NAME} and {META_NAME} (default: "
                         f"the package data, {DATA_OUT.relative_to(ROOT)})")
    ap.add_argument("--provenance", type=Path, default=None, metavar="CEILING_MD",
                    help=f"only rewrite {META_NAME} from the header of this ceiling.md "
                         "(after moving its CSVs into the package data)")
    ap.add_argument("--all", action="store_true", help="every axle x load (24 scenarios)")
    ap.add_argument("--duration", type=float, default=2.0, help="episode length [s]")
    ap.add_argument("--horizon", type=int, default=20, help="MPC horizon [control steps]")
    ap.add_argument("--no-mpc", action="store_true",
                    help="skip the MPC rows (with --add-agents: the figure's MPC trace)")
    ap.add_argument("--scenarios", default="",
                    help="comma-separated scenario names (of any axle x load)")
    ap.add_argument("--agents", default="", metavar="NAME[,NAME...]",
                    help="shipped agents (agents/pretrained) to roll as controllers "
                         f"{AGENT_PREFIX}NAME")
    ap.add_argument("--add-agents", action="store_true",
                    help="only add (or replace) the --agents rows in the results of "
                         "--data-out and rewrite --out's ceiling.md and figure (no solve)")
    ap.add_argument("--jobs", type=int, default=1,
                    help="worker processes solving scenarios in parallel (one per core at "
                         "most; each single-threaded; the results are written in scenario "
                         "order)")
    ap.add_argument("--horizon-study", default="",
                    help="comma-separated MPC horizons: compare them on the first scenario "
                         "and print a table (no files written)")
    args = ap.parse_args(argv)
    if args.provenance is not None:
        p = provenance(args.provenance.read_text())
        write_meta(args.data_out / META_NAME, p["command"], p["version"], p["n_scenarios"],
                   p["additions"])
        return 0
    command = "python scripts/optimal_ceiling.py " + " ".join(
        a if not a.startswith("/") else os.path.relpath(a, ROOT) for a in
        (argv if argv is not None else sys.argv[1:]))
    version = git_version()  # the code that runs, read before it runs
    agents = load_agents(args.agents)
    if args.add_agents:
        if not agents:
            raise SystemExit("--add-agents needs --agents NAME[,NAME...]")
        add_agents(args.data_out, args.out, agents, command.strip(), version, args.horizon,
                   mpc=not args.no_mpc)
        return 0
    todo = cases(args.all, args.duration, [s for s in args.scenarios.split(",") if s])
    if args.horizon_study:
        horizon_study(todo[0], [int(h) for h in args.horizon_study.split(",")])
        return 0
    rows: list[dict[str, Any]] = []
    schedules: dict[str, np.ndarray] = {}
    figure_data = None
    t0 = time.perf_counter()
    for i, (case, case_rows, data, wall) in enumerate(
            solve_all(todo, args.horizon, not args.no_mpc, agents, args.jobs)):
        rows += case_rows
        if case.name == FIGURE_SCENARIO or figure_data is None:
            figure_data = (case, data)
        c = next(r for r in case_rows if r["controller"] == "ceiling")
        print(f"[{i + 1}/{len(todo)}] {case.name}: ceiling {c['episode_return']:.3f} "
              f"({wall:.0f} s)", flush=True)
        schedules[case.name] = data["schedule"]
        write_csv(args.data_out / CSV_NAME, rows)
        write_schedules(args.data_out / SCHEDULES_NAME, schedules)
        write_meta(args.data_out / META_NAME, command.strip(), version, len(schedules))
    figure, caption = None, ""
    if figure_data is not None:
        case, data = figure_data
        figure = "ceiling_time_histories.png"
        hist = figure_histories(data["histories"], data["best_law"])
        write_figure(args.out / figure, hist, data["dt"], f"{case.name}, {case.duration:g} s",
                     data["best_law"])
        caption = figure_caption(case, hist, data["best_law"])
    prov = {"command": command.strip(), "version": version, "n_scenarios": len(schedules),
            "wall_min": (time.perf_counter() - t0) / 60}
    write_markdown(args.out / "ceiling.md", rows, prov, args.horizon, figure, args.data_out,
                   caption=caption)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
