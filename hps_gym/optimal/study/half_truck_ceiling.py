"""The half-truck's ceiling study: how much of the headroom each controller closes.

On short episodes (:data:`EPISODES`, each at the empty and the full truck; they are
not the evaluation's roads, which at 13-23 s are beyond an episode-long NLP) it runs
passive, the best fixed (front, rear) pair of that episode
(:func:`hps_gym.optimal.half_truck_ceiling.best_fixed_pair`), the plant's best law per
strut and its wheelbase-preview law (the gains of the half-truck evaluation's tuning
record, ``docs/evaluation/half_truck/run.json``), the two-valve fast MPC with each road
preview, and the ceiling (:func:`hps_gym.optimal.half_truck_ceiling.ceiling`, IPOPT from
the full-preview MPC's commands). The headroom a controller closes is
``(R - R_fixed) / (R_ceiling - R_fixed)``: 0 at the best fixed pair, 1 at the ceiling.

    NUMBA_NUM_THREADS=1 OMP_NUM_THREADS=1 python scripts/half_truck_ceiling.py \\
        --gains docs/evaluation/half_truck/run.json --out docs/optimal/half_truck_ceiling.json

Rows added to a record later (the ceiling is not solved again): the MPC with an AR(2) road
model (:func:`add_road_models`), the half-truck agents (:func:`add_agents`, a row
``agent:<name>`` on the episodes of the plants each agent is made for), and the law rows
run again with a newer tuning record (:func:`add_laws`).
"""

from __future__ import annotations

import time
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from hps_gym.bench.machine import load_1min

__all__ = ["AR_ROWS", "CONTROLLERS", "EPISODES", "EVALUATION_FAMILIES", "FAMILIES",
           "HELDOUT_EPISODES", "HELDOUT_LOADS", "LOADS", "add_agents", "add_heldout",
           "add_laws", "add_road_models", "closed", "columns", "family_table", "render",
           "run_plant"]

EPISODES: tuple[tuple[str, dict[str, Any], float], ...] = (
    ("bump 8 m/s", {"type": "half_sine", "height": 0.1, "length": 1.0, "speed": 8.0,
                    "start_time": 0.1}, 1.2),
    ("sine 1.5 Hz at 10 m/s", {"type": "sine", "amplitude": 0.03, "frequency": 1.5,
                               "speed": 10.0}, 1.5),
    ("ISO C at 10 m/s", {"type": "iso8608", "class": "C", "speed": 10.0, "seed": 7}, 1.5),
)
"""(name, road, duration [s]) of the study's episodes."""
HELDOUT_EPISODES: tuple[tuple[str, dict[str, Any], float], ...] = (
    ("held-out bump 10 cm x 1.2 m at 14 m/s", {"type": "half_sine", "height": 0.1,
                                               "length": 1.2, "speed": 14.0,
                                               "start_time": 0.1}, 1.2),
    ("held-out ISO B at 16 m/s", {"type": "iso8608", "class": "B", "speed": 16.0,
                                  "seed": 7}, 1.5),
    ("held-out ISO F at 4 m/s", {"type": "iso8608", "class": "F", "speed": 4.0,
                                 "seed": 7}, 1.5),
)
"""(name, road, duration [s]) of the study's held-out episodes (:func:`add_heldout`): the
roads and speeds of the benchmark's held-out family, short and from rest."""
HELDOUT_LOADS: tuple[Any, ...] = (0.5,)
"""Payloads of the held-out episodes: the held-out family's mid payload."""
FAMILIES = {**{name: {"half_sine": "bump", "sine": "sine", "iso8608": "iso"}[road["type"]]
               for name, road, _ in EPISODES},
            **{name: "heldout" for name, _, _ in HELDOUT_EPISODES}}
"""The benchmark family (``sine``, ``bump``, ``iso``, ``heldout``) of each episode of
:data:`EPISODES` (by its road's type) and :data:`HELDOUT_EPISODES`."""
ROADS = {name: road for name, road, _ in (*EPISODES, *HELDOUT_EPISODES)}
"""The road of each episode of :data:`EPISODES` and :data:`HELDOUT_EPISODES`, by name."""
EVALUATION_FAMILIES = ("sine", "bump", "iso")
"""The families the ``all`` column averages (the benchmark's evaluation families)."""
LOADS = ("full", "empty")
CONTROLLERS = ("passive", "best_fixed", "law", "law_wheelbase", "mpc_none", "mpc_wheelbase",
               "mpc_full", "ceiling")
"""The columns of a row, in order (``law``: the plant's best law per strut)."""
WHEELBASE_PREVIEW = (0.03, 0.1, 0.2)
AR_ROWS = {"mpc_none_ar2": "none", "mpc_wheelbase_ar2": "wheelbase"}
"""The MPC rows that predict the road the preview does not give by AR(2)
(:data:`hps_gym.optimal.road_prediction.AR_ROAD`), added to a record by
:func:`add_road_models`: row key to preview."""


def _env_kwargs(plant: str, load: Any, duration: float) -> dict[str, Any]:
    return {"plant": plant, "load": load, "duration": duration,
            "wheelbase_preview": WHEELBASE_PREVIEW}


def run_plant(plant: str, record: Mapping[str, Any], episodes: Sequence[tuple] = EPISODES,
              loads: Sequence[str] = LOADS) -> list[dict[str, Any]]:
    """Every controller and the ceiling on the plant's episodes.

    Args:
        plant: ``"paper"`` or ``"field"``.
        record: The plant's tuning record of the half-truck evaluation (``best_law``,
            ``laws``, ``preview``).
        episodes: (name, road, duration) triples.
        loads: Payloads.

    Returns:
        One row per episode: identifiers, each of :data:`CONTROLLERS`' return, the best
        fixed pair, the ceiling's source, IPOPT's status, iterations and solve time, and
        the MPC's median step time.
    """
    from hps_gym.optimal import half_truck_ceiling as hc

    best = record["best_law"]
    rows = []
    for name, road, duration in episodes:
        for load in loads:
            kw = _env_kwargs(plant, load, duration)
            pair, r_fixed = hc.best_fixed_pair(kw, road, 0)
            n = round(duration / 0.01)
            out: dict[str, Any] = {"plant": plant, "episode": name, "load": load,
                                   "duration": duration, "best_fixed_pair": list(pair),
                                   "best_law": best}
            out["passive"] = hc.replay(kw, road, 0, np.zeros((n, 2)))[0]
            out["best_fixed"] = r_fixed
            starts = {"passive": np.zeros((n, 2)), "best_fixed": np.tile(pair, (n, 1))}
            for key, make in _law_makers(record).items():
                acts, out[key] = hc.closed_loop(kw, road, 0, make)
                starts[key] = acts
            for preview in ("none", "wheelbase", "full"):
                starts[f"mpc_{preview}"] = _mpc_row(out, f"mpc_{preview}", kw, road, preview)
            res = hc.ceiling(kw, road, 0, starts, solve_from=("mpc_full",))
            out["ceiling"] = res.episode_return
            out["ceiling_source"] = res.source
            s = res.starts[0]
            out["ipopt"] = {"status": s.status, "iterations": s.iterations,
                            "solve_time_s": round(s.wall_time, 1),
                            "model_objective": s.model_objective}
            rows.append(out)
    return rows


def _law_makers(record: Mapping[str, Any]) -> dict[str, Any]:
    """``make(env)`` of the rows ``law`` (the plant's best law per strut) and
    ``law_wheelbase`` (its wheelbase-preview law), gains of the tuning ``record``."""
    from hps_gym.analysis.half_truck.policies import PREVIEW, predictor

    best, pv = record["best_law"], record["preview"]
    gains = record["laws"][best]["gains"]
    return {"law": lambda e: predictor(best, e.unwrapped.config, gains),
            "law_wheelbase": lambda e: predictor(PREVIEW, e.unwrapped.config, pv["gains"],
                                                 base=(best, gains))}


def _mpc_row(out: dict[str, Any], key: str, kw: Mapping[str, Any], road: Mapping[str, Any],
             preview: str, road_model: Mapping[str, float] | None = None) -> np.ndarray:
    """Run one MPC row closed loop: its return and median step time into ``out[key]`` and
    ``out[key + "_step_ms"]``; returns its commands."""
    from hps_gym.optimal import half_truck_ceiling as hc
    from hps_gym.optimal.half_truck import HalfTruckMPC

    mpcs: list[Any] = []

    def make(e: Any) -> Any:
        mpcs.append(HalfTruckMPC(e, preview=preview, **(road_model or {})))
        return mpcs[-1]

    acts, out[key] = hc.closed_loop(dict(kw), dict(road), 0, make)
    out[f"{key}_step_ms"] = round(float(np.median(mpcs[0].step_times[1:])) * 1e3, 2)
    return acts


def _road_model_fill(out: dict[str, Any], road: Mapping[str, Any]) -> None:
    """Run the :data:`AR_ROWS` on one row's episode, into the row."""
    from hps_gym.optimal.road_prediction import AR_ROAD

    kw = _env_kwargs(out["plant"], out["load"], out["duration"])
    for key, preview in AR_ROWS.items():
        _mpc_row(out, key, kw, road, preview, AR_ROAD)


def add_road_models(record: Mapping[str, Any], command: str) -> dict[str, Any]:
    """``record`` with the :data:`AR_ROWS` run on each of its episodes (the ceiling, which
    IPOPT found from ``mpc_full``, is not solved again); ``command`` is kept in its
    ``added`` list with its wall time and load."""
    return _add(record, _road_model_fill, {"command": command, "rows": list(AR_ROWS)})


def _add(record: Mapping[str, Any], fill: Any, entry: dict[str, Any]) -> dict[str, Any]:
    """``record`` with ``fill(row, road)`` run on a copy of each row; ``entry`` joins its
    ``added`` list with the wall time and the load average at the start."""
    load = load_1min()
    t0 = time.perf_counter()
    rows = []
    for r in record["rows"]:
        out = dict(r)
        fill(out, ROADS[r["episode"]])
        rows.append(out)
    entry = {**entry, "wall_time_s": round(time.perf_counter() - t0, 1),
             "load_average_start": load}
    return {**record, "rows": rows, "added": [*record.get("added", []), entry]}


def add_laws(record: Mapping[str, Any], records: Mapping[str, Mapping[str, Any]],
             command: str) -> dict[str, Any]:
    """``record`` with its ``law`` and ``law_wheelbase`` rows run again with the tuning
    ``records`` (plant -> the half-truck evaluation's tuning record), on every episode of
    the plants ``records`` has; the ceiling is not solved again, and stays the best of
    what IPOPT found and every row (a law row above it would become it). ``command`` is
    kept in the ``added`` list with its wall time and load."""
    from hps_gym.optimal import half_truck_ceiling as hc

    def fill(out: dict[str, Any], road: Mapping[str, Any]) -> None:
        rec = records.get(out["plant"])
        if rec is None:
            return
        kw = _env_kwargs(out["plant"], out["load"], out["duration"])
        out["best_law"] = rec["best_law"]
        for key, make in _law_makers(rec).items():
            out[key] = hc.closed_loop(kw, road, 0, make)[1]
            if out[key] > out["ceiling"]:
                out["ceiling"], out["ceiling_source"] = out[key], key

    return _add(record, fill, {"command": command, "rows": ["law", "law_wheelbase"],
                               "kind": "laws", "plants": sorted(records)})


def _agents_fill(specs: Sequence[str], loaders: Sequence[Any] | None = None
                 ) -> tuple[list[str], Any]:
    """The row keys and ``fill(row, road)``: a row ``agent:<name>`` per agent of ``specs``
    on the row's episode, where the agent is made for the row's plant."""
    from hps_gym.analysis.half_truck import policies
    from hps_gym.optimal import half_truck_ceiling as hc

    pols = [policies.agent_policy(spec, loaders) for spec in specs]

    def fill(out: dict[str, Any], road: Mapping[str, Any]) -> None:
        for pol in pols:
            if pol.plants is not None and out["plant"] not in pol.plants:
                continue
            kw = {**_env_kwargs(out["plant"], out["load"], out["duration"]), **pol.env_kwargs}
            out[pol.key] = hc.closed_loop(kw, road, 0,
                                          lambda e, pol=pol: pol.make(e.unwrapped.config))[1]

    return [p.key for p in pols], fill


def add_agents(record: Mapping[str, Any], specs: Sequence[str], command: str,
               loaders: Sequence[Any] | None = None) -> dict[str, Any]:
    """``record`` with a row ``agent:<name>`` per half-truck agent on each episode of the
    plants it is made for (its ``plants``; every plant without one), the agent bound to the
    episode's truck and observing what it was trained to
    (:func:`hps_gym.analysis.half_truck.policies.agent_policy`); the ceiling is not solved
    again. ``command`` is kept in the ``added`` list with its wall time and load."""
    keys, fill = _agents_fill(specs, loaders)
    return _add(record, fill, {"command": command, "rows": keys, "kind": "agents"})


def _added_kinds(record: Mapping[str, Any]) -> list[tuple[str, list[str]]]:
    """What was added to ``record`` after its run (road models; agents, with their specs),
    to run on new episodes so that they have every row the others have."""
    out: list[tuple[str, list[str]]] = []
    agents: list[str] = []
    for a in record.get("added", []):
        if a.get("kind") is None:
            out.append(("road_models", []))
        elif a.get("kind") == "agents":
            agents += [k.split(":", 1)[1] for k in a["rows"]
                       if k.split(":", 1)[1] not in agents]
    return out + ([("agents", agents)] if agents else [])


def _heldout_plant(args: tuple[str, Mapping[str, Any], Sequence[tuple[str, list[str]]]]
                   ) -> list[dict[str, Any]]:
    """One plant's held-out rows: :func:`run_plant`, then the rows of ``kinds``
    (:func:`_added_kinds`) on each."""
    from threadpoolctl import threadpool_limits

    plant, rec, kinds = args
    fills = [_road_model_fill if kind == "road_models" else _agents_fill(specs)[1]
             for kind, specs in kinds]
    with threadpool_limits(limits=1):
        rows = run_plant(plant, rec, HELDOUT_EPISODES, HELDOUT_LOADS)
        for row in rows:
            for fill in fills:
                fill(row, ROADS[row["episode"]])
    return rows


def add_heldout(record: Mapping[str, Any], records: Mapping[str, Mapping[str, Any]],
                command: str, jobs: int = 1) -> dict[str, Any]:
    """``record`` with the rows of :data:`HELDOUT_EPISODES` at :data:`HELDOUT_LOADS` for
    each plant of ``records`` (its tuning record): every controller, the ceiling solved
    on each, and the rows added to ``record`` since its run (in ``jobs`` processes)."""
    from hps_gym.analysis.processes import map_plants

    kinds = _added_kinds(record)
    load = load_1min()
    t0 = time.perf_counter()
    work = [(p, records[p], kinds) for p in records]
    new = [r for res in map_plants(_heldout_plant, work, jobs) for r in res]
    entry = {"command": command, "kind": "episodes",
             "rows": [name for name, _, _ in HELDOUT_EPISODES],
             "loads": list(HELDOUT_LOADS), "wall_time_s": round(time.perf_counter() - t0, 1),
             "load_average_start": load}
    return {**record, "rows": [*record["rows"], *new],
            "added": [*record.get("added", []), entry]}


def columns(rows: Sequence[Mapping[str, Any]]) -> tuple[str, ...]:
    """:data:`CONTROLLERS` with the :data:`AR_ROWS` the rows have, each after its
    held-flat row, and the agents any row has after the laws."""
    out: list[str] = []
    agents = sorted({k for r in rows for k in r if k.startswith("agent:")})
    for key in CONTROLLERS:
        out.append(key)
        out += [k for k, p in AR_ROWS.items() if key == f"mpc_{p}" and all(k in r for r in rows)]
        if key == "law_wheelbase":
            out += agents
    return tuple(out)


def closed(row: Mapping[str, Any], key: str) -> float:
    """The share of the headroom beyond the best fixed pair that ``key`` closes."""
    span = row["ceiling"] - row["best_fixed"]
    return (row[key] - row["best_fixed"]) / span if span > 0 else float("nan")


def family_table(rows: Sequence[Mapping[str, Any]]) -> list[str]:
    """Markdown lines: per plant and family (:data:`FAMILIES`), the headroom each
    controller closes (mean over the family's episodes, min to max, n episodes), a column
    per family and one over the episodes of :data:`EVALUATION_FAMILIES` (``all``)."""
    present = {FAMILIES[r["episode"]] for r in rows}
    fams = [f for f in (*EVALUATION_FAMILIES, "heldout") if f in present]
    lines = ["| plant | controller | " + " | ".join(fams) + " | all |",
             "|---|---|" + "---|" * (len(fams) + 1)]
    cols = columns(rows)
    for plant in sorted({r["plant"] for r in rows}, key=["paper", "field"].index):
        prow = [r for r in rows if r["plant"] == plant]
        evals = [r for r in prow if FAMILIES[r["episode"]] in EVALUATION_FAMILIES]
        for key in (k for k in cols[2:-1] if all(k in r for r in prow)):
            cells = [_closed_cell([r for r in prow if FAMILIES[r["episode"]] == f], key)
                     for f in fams]
            lines.append(f"| {plant} | {key} | " + " | ".join(cells) + " | "
                         + _closed_cell(evals, key) + " |")
    return lines


def _closed_cell(rows: Sequence[Mapping[str, Any]], key: str) -> str:
    v = np.array([closed(r, key) for r in rows])
    v = v[np.isfinite(v)]
    if not v.size:
        return "n/a"
    return f"{v.mean():+.2f} ({v.min():+.2f} to {v.max():+.2f}, n = {v.size})"


def render(record: Mapping[str, Any]) -> str:
    """The study's Markdown (from its record alone)."""
    rows = record["rows"]
    cols = columns(rows)
    head = ["plant", "episode", "load", *cols]
    lines = [
        "# The half-truck's ceiling study",
        "",
        f"Generated by `{record['command']}` ({record['wall_time_s']:.0f} s wall time, "
        f"load average {record['load_average_start']} at the start). Returns of the env's "
        "default reward (higher is better) on short episodes from rest, the best fixed "
        "(front, rear) pair found per episode, the plant's best law per strut and its "
        "wheelbase-preview law (gains of the half-truck evaluation's tuning), the two-valve "
        "fast MPC (20 steps, full state) with no, wheelbase or full road preview, and the "
        "ceiling (IPOPT over the whole episode from the full-preview MPC's commands, "
        "replayed on the exact env). `hps_gym.optimal.study.half_truck_ceiling`.",
        "",
        *([f"Note on this run: {record['note']}", ""] if record.get("note") else []),
        *_added(record),
        "| " + " | ".join(head) + " |",
        "|" + "---|" * len(head),
    ]
    for r in rows:
        lines.append("| " + " | ".join([r["plant"], r["episode"], str(r["load"]),
                                        *(f"{r[k]:.2f}" if k in r else "n/a" for k in cols)])
                     + " |")
    lines += ["", "**Headroom closed** beyond the best fixed pair, (R - R_fixed) / "
              "(R_ceiling - R_fixed), per plant and family: the mean over the family's "
              "episodes (its roads at each payload), its range and n episodes; `all` is "
              "the evaluation families' episodes:", "",
              *family_table(rows)]
    mpcs = [k for k in cols if k.startswith("mpc_")]
    lines += ["", "IPOPT per episode (status, iterations, solve time) and the MPC's median "
              "step time:", "", "| plant | episode | load | status | iterations | solve [s] | "
              f"MPC step [ms] ({', '.join(k[4:] for k in mpcs)}) |",
              "|---|---|---|---|---|---|---|"]
    for r in rows:
        ip = r["ipopt"]
        ms = ", ".join(f"{r[f'{k}_step_ms']:.1f}" for k in mpcs)
        lines.append(f"| {r['plant']} | {r['episode']} | {r['load']} | {ip['status']} | "
                     f"{ip['iterations']} | {ip['solve_time_s']:.0f} | {ms} |")
    return "\n".join(lines) + "\n"


def _added(record: Mapping[str, Any]) -> list[str]:
    """The paragraph on the rows added to the record after its run."""
    out = []
    for a in record.get("added", []):
        if a.get("kind") == "episodes":
            out += [f"Rows of the held-out episodes ({', '.join(a['rows'])}; payload "
                    f"{', '.join(map(str, a['loads']))}) were added by `{a['command']}` "
                    f"({a['wall_time_s']:.0f} s wall time, load average "
                    f"{a['load_average_start']} at its start): every controller the record "
                    "had then, the ceiling solved on each.", ""]
            continue
        if a.get("kind") == "laws":
            out += [f"Rows `law`, `law_wheelbase` of the {' and '.join(a['plants'])} plant "
                    f"were run again by `{a['command']}` ({a['wall_time_s']:.0f} s wall time, "
                    f"load average {a['load_average_start']} at its start) with the tuning "
                    "records of the half-truck evaluation's run.json (its best law and "
                    "wheelbase-preview gains, `best_law` of each row); the ceiling was not "
                    "solved again.", ""]
            continue
        if a.get("kind") == "agents":
            out += [f"Rows {', '.join(f'`{k}`' for k in a['rows'])} (half-truck agents, each "
                    "on the episodes of the plants it is made for, n/a elsewhere, bound to "
                    "each episode's truck and observing what it was trained to) were added "
                    f"by `{a['command']}` ({a['wall_time_s']:.0f} s wall time, load average "
                    f"{a['load_average_start']} at its start); the ceiling was not solved "
                    "again.", ""]
            continue
        out += [f"Rows {', '.join(f'`{k}`' for k in a['rows'])} (the MPC predicting the road "
                "its preview does not give by AR(2) from the road driven, "
                "`hps_gym.optimal.road_prediction.AR_ROAD`; on these episodes from rest it "
                f"has at most {min(r['duration'] for r in record['rows']):.1f}-"
                f"{max(r['duration'] for r in record['rows']):.1f} s of road behind it) were "
                f"added by `{a['command']}` ({a['wall_time_s']:.0f} s wall time, load average "
                f"{a['load_average_start']} at its start); the ceiling was not solved again.",
                ""]
    return out


def measure(records: Mapping[str, Mapping[str, Any]], plants: Sequence[str], jobs: int,
            command: str) -> dict[str, Any]:
    """The study's record: :func:`run_plant` of each plant (one process each)."""
    from hps_gym.analysis.processes import map_plants

    load = load_1min()
    t0 = time.perf_counter()
    results = map_plants(_run, [(p, records[p]) for p in plants], jobs)
    return {"command": command, "wall_time_s": round(time.perf_counter() - t0, 1),
            "load_average_start": load, "rows": [r for res in results for r in res]}


def _run(args: tuple[str, Mapping[str, Any]]) -> list[dict[str, Any]]:
    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=1):
        return run_plant(*args)
