"""The half-truck's two-valve MPC rows: ``hps-gym evaluate --model half_truck --mpc``.

The fast MPC (:class:`hps_gym.optimal.half_truck.HalfTruckMPC`, 20 steps, full state) with
each road preview of :data:`hps_gym.optimal.half_truck.PREVIEWS`, the road beyond the
preview held flat or predicted by AR(2) (:data:`VARIANTS`), runs on the episodes of the
first ``seeds`` road seeds of the families asked for (:data:`FAMILIES`: the evaluation
families by default, the held-out family on request), beside passive, the plant's best law
and its wheelbase-preview law with the gains of the committed tuning record
(``run.json``), so every row is paired on the same episodes. At 10-20 ms per control step
it is the costly part of the half-truck evaluation; it writes its own files beside the
report (:data:`EPISODES`, :data:`RUN`) and the report reads them. Needs CasADi
(``pip install hps-gym[optimal]``).

A run of some families is a *stage* (:mod:`hps_gym.analysis.half_truck.mpc_stages`): the
MPC rows of earlier stages of other families stay, and the law rows of every stage are
rerun with the tuning of the newest.

Comparisons are paired per episode (road, payload and seed) with a 95 % Student-t
interval over the episodes, n the episodes: with one road seed there are no seed means
to take an interval over. ``all`` stratifies the evaluation families only, as the
report's tables do; the held-out family is its own column.
"""

from __future__ import annotations

import csv
import io
import math
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from hps_gym.analysis import suite
from hps_gym.analysis.half_truck import policies as pol
from hps_gym.analysis.half_truck import scenarios
from hps_gym.analysis.half_truck.rollout import TERMS, run
from hps_gym.analysis.half_truck.tables import rear_objective_pair
from hps_gym.analysis.rollout import Policy
from hps_gym.analysis.statistics import objective_pair, stratified, t_interval
from hps_gym.optimal.road_prediction import AR_ROAD

__all__ = ["COLUMNS", "EPISODES", "FAMILIES", "HORIZON", "PAIRS", "RUN", "VARIANTS",
           "comparison", "law_policies", "mpc_policies", "parse_families", "read_episodes",
           "run_plant", "stage_scenarios"]

EPISODES = "mpc_episodes.csv"
"""The MPC stage's episode rows (one per controller and episode)."""
RUN = "mpc_run.json"
"""The MPC stage's command, times and per-step latency."""
HORIZON = 20
"""Control steps of the MPC's horizon (the quarter car's fast MPC's)."""
FAMILIES = suite.ALL_FAMILIES
"""The families the MPC stage can run: the evaluation families and ``heldout``."""
DEFAULT_FAMILIES = suite.FAMILIES
"""The families of a stage run without ``--mpc-families``."""
VARIANTS: tuple[tuple[str, str, Mapping[str, float], str], ...] = (
    ("mpc_full", "full", {}, "MPC, full preview (full state)"),
    ("mpc_wheelbase_ar2", "wheelbase", AR_ROAD,
     "MPC, wheelbase preview, AR(2) road beyond it (full state)"),
    ("mpc_none_ar2", "none", AR_ROAD, "MPC, no preview, AR(2) road (full state)"),
    ("mpc_wheelbase", "wheelbase", {}, "MPC, wheelbase preview, road held flat beyond it "
     "(full state)"),
    ("mpc_none", "none", {}, "MPC, no preview, road held flat (full state)"),
)
"""(row key, preview, road model, label) of the MPC rows. The road model is the keywords
of :class:`hps_gym.optimal.half_truck.HalfTruckMPCBatch` that predict what the preview
does not give: empty holds it flat, :data:`hps_gym.optimal.road_prediction.AR_ROAD` is
the AR(2) prediction from the road driven that the quarter car's road-model study picked
(docs/agents/distill/road_model.json)."""
PAIRS: tuple[tuple[str, str, str], ...] = (
    ("mpc_wheelbase_ar2", "mpc_none_ar2", "the wheelbase preview"),
    ("mpc_wheelbase", "mpc_none", "the wheelbase preview, road held flat"),
    ("mpc_none_ar2", "mpc_none", "the AR(2) road prediction without preview"),
    ("mpc_full", "mpc_wheelbase_ar2", "a look-ahead sensor beyond the wheelbase preview"),
)
"""(a, b, what) of the section's paired comparisons of the MPC rows; the first is what
the wheelbase preview buys the MPC with the best road model without preview, the
headline's comparison."""
COLUMNS = ("controller", "plant", "family", "road", "load", "seed", "return",
           *(f"return_{t}" for t in TERMS), "aw_rms", "aw_rms_rear", "dlc_rear",
           "travel_peak_rear", "pitch_acc_rms")
"""Columns of :data:`EPISODES`."""


class _MPCPolicy:
    """``make(config)`` of an MPC row: a fresh batch controller, its latency kept."""

    def __init__(self, preview: str, road: Mapping[str, float], sink: list[Any]) -> None:
        self.preview, self.road, self.sink = preview, dict(road), sink

    def __call__(self, config: Any) -> Any:
        from hps_gym.optimal.half_truck import HalfTruckMPCBatch

        batch = HalfTruckMPCBatch(preview=self.preview, horizon=HORIZON, **self.road)
        self.sink.append(batch)
        return batch


def law_policies(record: Mapping[str, Any]) -> list[Policy]:
    """Passive, the plant's best law and its wheelbase-preview law (gains of ``record``,
    the plant's tuning record): the rows the MPC rows are paired with."""
    keys = ("passive", record["best_law"], pol.preview_key(record["best_law"]))
    return [p for p in pol.policies(record) if p.key in keys]


def mpc_policies(latency: dict[str, list[Any]]) -> list[Policy]:
    """The MPC rows (:data:`VARIANTS`); ``latency[key]`` collects each row's batch
    controllers (their step times). They read no tuning record."""
    out = []
    for key, preview, road, label in VARIANTS:
        latency[key] = []
        out.append(Policy(key, label, _MPCPolicy(preview, road, latency[key]),
                          knows="the exact state; the road as its preview says",
                          kind="mpc"))
    return out


def parse_families(text: str) -> tuple[str, ...]:
    """The families of a comma-separated list (``"evaluation"`` for the evaluation
    families), in :data:`FAMILIES` order.

    Raises:
        ValueError: an unknown family (named, with the valid ones) or an empty list.
    """
    names = [x.strip() for x in text.split(",") if x.strip()]
    wanted = {f for x in names for f in (DEFAULT_FAMILIES if x == "evaluation" else (x,))}
    bad = sorted(wanted - set(FAMILIES))
    if bad or not wanted:
        raise ValueError(f"unknown MPC families {bad or [text]}; valid: "
                         f"{', '.join(FAMILIES)} or evaluation")
    return tuple(f for f in FAMILIES if f in wanted)


def stage_scenarios(families: Sequence[str], seeds: int) -> list[Any]:
    """The half-truck episodes of ``families`` (:data:`FAMILIES`), first ``seeds`` road
    seeds."""
    scen = [s for s in scenarios.evaluation(seeds) if s.family in families]
    return scen + (scenarios.heldout(seeds) if "heldout" in families else [])


def run_plant(args: tuple[str, int, Sequence[str], bool]) -> dict[str, Any]:
    """The MPC rows of one plant (``(plant, seeds, families, quiet)``), their latency and
    the wall and CPU time [s]."""
    from threadpoolctl import threadpool_limits

    plant, seeds, families, quiet = args
    t0, c0 = time.perf_counter(), time.process_time()
    latency: dict[str, list[Any]] = {}
    with threadpool_limits(limits=1):
        rows = run(mpc_policies(latency), stage_scenarios(families, seeds), plant,
                   progress=not quiet)
    steps = {k: np.array([t for b in batches for m in b.mpcs for t in m.step_times[1:]])
             for k, batches in latency.items()}
    fails = {k: int(sum(m.failures for b in batches for m in b.mpcs))
             for k, batches in latency.items()}
    lat = {k: {"steps": int(v.size), "p50_ms": round(float(np.median(v)) * 1e3, 2),
               "p99_ms": round(float(np.percentile(v, 99)) * 1e3, 2),
               "max_ms": round(float(v.max()) * 1e3, 2), "failed_steps": fails[k]}
           for k, v in steps.items()}
    return {"plant": plant, "rows": rows, "latency": lat,
            "times": (time.perf_counter() - t0, time.process_time() - c0)}


def read_episodes(path: str | Path) -> list[dict[str, Any]]:
    """The rows of an :data:`EPISODES` file (numbers as floats, seeds as ints)."""
    text = Path(path).read_text()
    out = []
    for r in csv.DictReader(io.StringIO(text)):
        row: dict[str, Any] = dict(r)
        for k in COLUMNS[6:]:
            row[k] = float(r[k])
        row["seed"] = int(r["seed"])
        out.append(row)
    return out


def _paired(rows: Sequence[Mapping[str, Any]], a: str, b: str, metric: str) -> list[float]:
    """Per-episode paired values of a against b (rows of one plant and family)."""
    def key(r: Mapping[str, Any]) -> tuple:
        return r["road"], r["load"], r["seed"]

    by = {c: {key(r): r for r in rows if r["controller"] == c} for c in (a, b, "passive")}
    vals = []
    for k, ra in by[a].items():
        rb, rp = by[b].get(k), by["passive"].get(k)
        if rb is None or rp is None:
            continue
        if metric == "objective":
            vals.append(objective_pair(ra, rp) - objective_pair(rb, rp))
        elif metric == "rear_objective":
            vals.append(rear_objective_pair(ra, rp) - rear_objective_pair(rb, rp))
        else:
            vals.append(math.log(ra[metric] / rb[metric]))
    return vals


def comparison(rows: Sequence[Mapping[str, Any]], plant: str, family: str, a: str, b: str,
               metric: str = "objective") -> tuple[float, float, float, int]:
    """Controller a against b on one plant and family, paired per episode: (mean, 95 %
    low, high, n episodes). ``"all"`` stratifies the evaluation families among the rows
    (equal weights; not ``heldout``).

    ``metric``: ``"objective"`` or ``"rear_objective"`` (differences of the scores against
    passive [% points]) or a metric column (its paired % change, geometric mean).
    """
    pick = [r for r in rows if r["plant"] == plant]
    fams = sorted({r["family"] for r in pick} & set(suite.FAMILIES)) if family == "all" \
        else [family]
    groups = {f: _paired([r for r in pick if r["family"] == f], a, b, metric) for f in fams}
    e = stratified(groups) if len(groups) > 1 else t_interval(groups[fams[0]])
    if metric in ("objective", "rear_objective"):
        return e.mean, e.low, e.high, e.n
    return (100 * math.expm1(e.mean), 100 * math.expm1(e.low), 100 * math.expm1(e.high),
            e.n)


SECTION_METRICS: tuple[tuple[str, str, str], ...] = (
    ("objective", "points", "higher"),
    ("rear_objective", "points", "higher"),
    ("aw_rms_rear", "%", "lower"),
    ("dlc_rear", "%", "lower"),
    ("aw_rms", "%", "lower"),
    ("pitch_acc_rms", "%", "lower"),
)
"""(metric, unit, better) of the MPC section's paired comparisons."""
_NAMES = {"objective": "objective", "rear_objective": "rear axle's objective",
          "aw_rms_rear": "rear body-point Wk RMS", "dlc_rear": "rear dynamic tire load",
          "aw_rms": "seat Wk RMS", "pitch_acc_rms": "RMS pitch acceleration"}


def _fmt(e: tuple[float, float, float, int], unit: str, better: str) -> str:
    from hps_gym.analysis.phrases import verdict
    from hps_gym.analysis.statistics import Estimate

    mean, lo, hi, n = e
    est = Estimate(mean, lo, hi, n) if better == "higher" else Estimate(-mean, -hi, -lo, n)
    interval = f" [{lo:+.1f}, {hi:+.1f}]" if math.isfinite(lo) else ""
    suffix = " %" if unit == "%" else " points"
    return f"{mean:+.1f}{interval}{suffix} (n = {n}, {verdict(est)})"


def _stage_sentence(stage: Mapping[str, Any]) -> str:
    """Which command made a stage's rows, on which families, in how long."""
    if "load_average_start" in stage:
        load = f"load average {stage['load_average_start']} at its start"
    else:
        load = f"load average {stage['load_average_end']} when it finished"
    seeds = stage["seeds"]
    return (f"`{stage['command']}` ({', '.join(stage['families'])}; {seeds} road "
            f"seed{'s' if seeds > 1 else ''} per road; {stage['wall_time']:.0f} s wall time, "
            f"{load})")


def section(rows: Sequence[Mapping[str, Any]], meta: Mapping[str, Any]) -> list[str]:
    """The report's MPC section (Markdown lines) from :data:`EPISODES` rows and
    :data:`RUN`'s record."""
    fams = [f for f in FAMILIES if any(r["family"] == f for r in rows)]
    stages = meta["stages"]
    out = ["## Two-valve MPC and what the wheelbase preview buys it", "",
           "Generated by " + "; and by ".join(map(_stage_sentence, stages)) + f". Files "
           f"`{EPISODES}` and `{RUN}`. The fast MPC (`hps_gym.optimal.half_truck."
           f"HalfTruckMPC`: {meta['horizon']} steps, 3 Gauss-Newton QPs per step, the exact "
           "state of the truck) with the road both tires will feel (`full`), only what the "
           "front axle has already driven over (`wheelbase`: the rear tire's road a wheelbase "
           "ahead of it) or neither (`none`). What the preview does not give is held flat "
           "(`mpc_none`, `mpc_wheelbase`) or predicted from the road driven by the AR(2) "
           "model of `hps_gym.optimal.road_prediction.AR_ROAD` (`_ar2`: the front tire's road "
           "from its own history, the rear beyond the wheelbase from the front's). They run "
           "beside passive, the plant's best law and its wheelbase-preview law, on the "
           "episodes of the road seeds above. With one seed the intervals are 95 % Student-t "
           "over the episodes (roads x payloads), paired per episode, `all` stratified over "
           "the evaluation families (the held-out family is its own column); n is episodes, "
           "not the seeds of the tables above.", ""]
    for plant in [p for p in ("paper", "field") if any(r["plant"] == p for r in rows)]:
        out += _plant_section([r for r in rows if r["plant"] == plant], plant, fams,
                              meta["best_law"][plant], stages)
    return out


def _plant_section(prow: Sequence[Mapping[str, Any]], plant: str, fams: Sequence[str],
                   best: str, stages: Sequence[Mapping[str, Any]]) -> list[str]:
    """One plant's part of :func:`section`."""
    keys = [best, pol.preview_key(best), *(v[0] for v in VARIANTS)]
    present = {r["controller"] for r in prow}
    evals = [f for f in fams if f in suite.FAMILIES]
    cols = [*fams, "all"] if evals else list(fams)
    out = [f"### {plant} plant", "", "Objective [% of passive, higher is better]:", "",
           "| controller | " + " | ".join(cols) + " |", "|---|" + "---|" * len(cols)]
    for k in keys:
        if k in present:
            cells = [_cell(comparison(prow, plant, f, k, "passive")) for f in cols]
            out.append(f"| `{k}` | " + " | ".join(cells) + " |")
    for stage in stages:
        lat = stage["latency"][plant]
        out += ["", f"Step time of the MPC on {', '.join(stage['families'])} (the whole "
                "`predict` after each episode's first step): " + "; ".join(
                    f"`{k}` p50 {v['p50_ms']:.1f} ms, p99 {v['p99_ms']:.1f} ms, max "
                    f"{v['max_ms']:.1f} ms over {v['steps']} steps ({v['failed_steps']} "
                    "failed QP steps)" for k, v in lat.items()) + "."]
    out.append("")
    if evals:
        for a, b, what in (*PAIRS, ("mpc_full", best, "the full-preview MPC over the best law"),
                           ("mpc_none_ar2", best, "the MPC without preview over the best law")):
            out.append(f"- **{what}** (`{a}` against `{b}`), on all evaluation families: "
                       + _metrics(prow, plant, "all", a, b) + ".")
    a, b, _ = PAIRS[0]
    out += ["", f"Per family, the wheelbase preview's effect on the MPC (`{a}` against "
            f"`{b}`):", ""]
    out += [f"- {f}: {_metrics(prow, plant, f, a, b)}." for f in fams]
    return [*out, ""]


def _metrics(rows: Sequence[Mapping[str, Any]], plant: str, family: str, a: str, b: str
             ) -> str:
    """Every metric of :data:`SECTION_METRICS`, a against b."""
    return "; ".join(f"{_NAMES[m]} {_fmt(comparison(rows, plant, family, a, b, m), u, bt)}"
                     for m, u, bt in SECTION_METRICS)


def _cell(e: tuple[float, float, float, int]) -> str:
    mean, lo, hi, n = e
    if not math.isfinite(lo):
        return f"{mean:+.1f} (n = {n})"
    return f"{mean:+.1f} [{lo:+.1f}, {hi:+.1f}] (n = {n})"


def headline(rows: Sequence[Mapping[str, Any]], plant: str) -> str:
    """One line of what the wheelbase preview buys the MPC on ``plant`` (all families)."""
    a, b, _ = PAIRS[0]
    parts = [f"{_NAMES[m]} {_fmt(comparison(rows, plant, 'all', a, b, m), u, bt)}"
             for m, u, bt in SECTION_METRICS
             if m in ("objective", "rear_objective", "aw_rms_rear", "dlc_rear")]
    return (f"- **{plant} plant**, the two-valve MPC with wheelbase preview against the same "
            f"MPC without it, both predicting the rest of the road by AR(2) (`{a}` against "
            f"`{b}`; evaluation families, one road seed, paired per episode): "
            + "; ".join(parts) + ".")
