"""Yardsticks against the semi-active ceiling, from the committed offline results.

The ceiling (the best valve schedule the offline optimiser found) and the MPC
rows are computed by ``scripts/optimal_ceiling.py`` on a set of short scenarios
(a road, a strut and payload, a plant; 2 s from rest) and committed as package
data (:data:`DATA`: ``ceiling.csv``, one row per scenario and controller;
``ceiling_meta.json``, the command and the code version that produced it).
Nothing is solved here: this module reads those files (no CasADi) and turns them
into the yardsticks of :mod:`hps_gym.optimal.yardsticks`, per scenario and per
*ceiling set* of a plant and family (the family's roads of the committed set,
every strut and payload they were solved for):

* ``fraction_of_ceiling`` = (J - J_passive) / (J_ceiling - J_passive);
* ``headroom_closed`` = (J - J_best_fixed) / (J_ceiling - J_best_fixed), where
  J_best_fixed is the best constant opening of each episode (a 1-D scan on that
  episode, the ``best_constant`` rows);
* ``headroom_pct_passive`` = 100 (J_ceiling - J_best_fixed) / |J_passive|: how much
  room there is at all, in % of the passive strut's cost. Where it is below
  :data:`MIN_HEADROOM_PCT`, ``headroom_closed`` divides by a small number and is
  not reported (NaN, with :data:`SMALL_HEADROOM` as the reason).

For a ceiling set each J is the mean episode return over its scenarios; a
controller missing from one of them gets no value. The ceiling sets are labelled
``ceiling:<family>`` (:func:`set_name`): they are a few short episodes, not the
family's evaluation roads, and ``summary.csv`` keeps them in rows of their own.
"""

from __future__ import annotations

import csv
import io
import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from importlib import resources
from typing import Any

from hps_gym.optimal.yardsticks import fraction_of_ceiling, headroom_closed

__all__ = ["COLUMNS", "DATA", "MIN_HEADROOM_PCT", "OFFLINE", "Ceiling", "Yardsticks", "load",
           "parse", "set_name", "summary_rows"]

DATA = resources.files("hps_gym") / "data" / "optimal"
"""Package data folder of the committed results."""
CSV_NAME = "ceiling.csv"
META_NAME = "ceiling_meta.json"
COLUMNS = ("fraction_of_ceiling", "headroom_closed")
"""The yardstick columns of ``summary.csv`` (``headroom_pct_passive`` comes last)."""
HEADROOM_COLUMN = "headroom_pct_passive"
REQUIRED = ("scenario", "plant", "family", "duration", "controller", "episode_return")
MIN_HEADROOM_PCT = 10.0
"""Smallest headroom beyond the best constant opening, in % of the passive strut's cost,
for which ``headroom_closed`` is reported."""
SMALL_HEADROOM = (f"headroom below {MIN_HEADROOM_PCT:g} % of the passive strut's cost: "
                  "headroom_closed would divide by a small number")
"""Why a ``headroom_closed`` is n/a."""
OFFLINE: dict[str, str] = {
    "best_constant": "Best constant opening of each episode (offline 1-D scan)",
    "mpc_preview": "MPC with road preview (full state, offline)",
    "mpc_flat": "MPC without preview (full state, offline)",
    "sqp_preview": "Fast MPC with road preview (Gauss-Newton SQP, full state, offline)",
    "sqp_flat": "Fast MPC without preview (Gauss-Newton SQP, full state, offline)",
    "ceiling": "Ceiling (offline optimum)",
}
"""Controllers of the committed results that the main job does not run, with labels."""


def set_name(family: str) -> str:
    """The ``family`` label of a ceiling set's rows in ``summary.csv``."""
    return f"ceiling:{family}"


@dataclass(frozen=True)
class Yardsticks:
    """The yardsticks of one return (NaN where not available).

    Attributes:
        fraction_of_ceiling: (J - J_passive) / (J_ceiling - J_passive).
        headroom_closed: (J - J_best_fixed) / (J_ceiling - J_best_fixed); NaN where the
            headroom is below :data:`MIN_HEADROOM_PCT`.
        headroom_pct_passive: 100 (J_ceiling - J_best_fixed) / |J_passive|.
    """

    fraction_of_ceiling: float = math.nan
    headroom_closed: float = math.nan
    headroom_pct_passive: float = math.nan

    @property
    def small_headroom(self) -> bool:
        """The headroom is too small for ``headroom_closed`` (it is withheld)."""
        return math.isfinite(self.headroom_pct_passive) and \
            self.headroom_pct_passive < MIN_HEADROOM_PCT


def yardsticks(j: Mapping[str, float], controller: str) -> Yardsticks:
    """The :class:`Yardsticks` of ``controller`` from returns ``j`` (controller -> J) that
    hold ``passive``, ``best_constant`` and ``ceiling``."""
    need = (controller, "passive", "best_constant", "ceiling")
    if any(k not in j for k in need):
        return Yardsticks()
    pct = (100.0 * (j["ceiling"] - j["best_constant"]) / abs(j["passive"])
           if j["passive"] != 0.0 else math.nan)
    hc = headroom_closed(j[controller], j["best_constant"], j["ceiling"])
    return Yardsticks(fraction_of_ceiling(j[controller], j["passive"], j["ceiling"]),
                      hc if pct >= MIN_HEADROOM_PCT else math.nan, pct)


@dataclass(frozen=True)
class Scenario:
    """One scenario of the committed results."""

    name: str
    plant: str
    family: str
    road: str
    case: str
    duration: float


Key = tuple[str, str]


@dataclass(frozen=True)
class Ceiling:
    """The committed results.

    Attributes:
        per_scenario: Scenario name -> {controller: episode return}.
        scenarios: Scenario name -> :class:`Scenario` (in file order).
        meta: Provenance (``command``, ``code_version``) from ``ceiling_meta.json``.
    """

    per_scenario: dict[str, dict[str, float]]
    scenarios: dict[str, Scenario]
    meta: Mapping[str, Any] = field(default_factory=dict)

    @property
    def durations(self) -> tuple[float, ...]:
        """Episode lengths of the scenarios [s]."""
        return tuple(sorted({s.duration for s in self.scenarios.values()}))

    def sets(self) -> dict[Key, list[str]]:
        """(plant, family) -> the names of its scenarios: the ceiling sets."""
        out: dict[Key, list[str]] = {}
        for s in self.scenarios.values():
            out.setdefault((s.plant, s.family), []).append(s.name)
        return out

    def roads(self, plant: str, family: str) -> list[str]:
        """The distinct roads of a ceiling set."""
        return list(dict.fromkeys(self.scenarios[n].road for n in self.sets().get(
            (plant, family), [])))

    def set_returns(self, plant: str, family: str) -> dict[str, float]:
        """Mean return per controller over the set's scenarios (only controllers present
        in every one of them)."""
        names = self.sets().get((plant, family), [])
        per = [self.per_scenario[n] for n in names]
        if not per:
            return {}
        ctrls = dict.fromkeys(c for p in per for c in p)
        return {c: math.fsum(p[c] for p in per) / len(per) for c in ctrls
                if all(c in p for p in per)}

    def yardsticks(self, controller: str, plant: str, family: str) -> Yardsticks:
        """The yardsticks of a controller on the ceiling set of a plant and family."""
        return yardsticks(self.set_returns(plant, family), controller)

    def scenario_yardsticks(self, controller: str, scenario: str) -> Yardsticks:
        """The yardsticks of a controller on one scenario."""
        return yardsticks(self.per_scenario.get(scenario, {}), controller)


def _road_of(r: Mapping[str, str]) -> str:
    return r.get("road") or r["family"]


def parse(csv_text: str, meta: Mapping[str, Any] | None = None) -> Ceiling:
    """A :class:`Ceiling` from the text of ``ceiling.csv`` (a ``road`` column is optional:
    without it a scenario's road is its family).

    Raises:
        ValueError: A required column is missing or a return is not a number.
    """
    reader = csv.DictReader(io.StringIO(csv_text))
    missing = [c for c in REQUIRED if c not in (reader.fieldnames or [])]
    if missing:
        raise ValueError(f"{CSV_NAME}: missing column(s) {missing}; required: {list(REQUIRED)}")
    per: dict[str, dict[str, float]] = {}
    scen: dict[str, Scenario] = {}
    for line, r in enumerate(reader, start=2):
        try:
            ret = float(r["episode_return"])
        except ValueError:
            raise ValueError(f"{CSV_NAME} line {line}: episode_return "
                             f"{r['episode_return']!r} is not a number") from None
        name = r["scenario"]
        if name not in scen:
            case = " ".join(x for x in (r.get("axle", ""), r.get("load", "")) if x)
            scen[name] = Scenario(name, r["plant"], r["family"], _road_of(r), case,
                                  float(r["duration"]))
        per.setdefault(name, {})[r["controller"]] = ret
    return Ceiling(per, scen, dict(meta or {}))


def load() -> Ceiling | None:
    """The committed results from the package data, or None when they are not installed."""
    path = DATA / CSV_NAME
    if not path.is_file():
        return None
    meta_path = DATA / META_NAME
    meta = json.loads(meta_path.read_text()) if meta_path.is_file() else {}
    return parse(path.read_text(), meta)


def summary_rows(table: Sequence[Mapping[str, Any]], ceiling: Ceiling | None
                 ) -> list[dict[str, Any]]:
    """The rows of ``summary.csv`` for the ceiling sets: for each plant of ``table`` and
    each of its ceiling sets, one row per controller that the set covers (the table's
    controllers, labelled as there, then the :data:`OFFLINE` ones), with family
    :func:`set_name` and only the yardsticks, ``headroom_pct_passive`` and
    ``n_episodes`` (the set's scenarios) filled."""
    if ceiling is None:
        return []
    labels = {(r["plant"], r["controller"]): r["label"] for r in table}
    plants = list(dict.fromkeys(r["plant"] for r in table))
    out = []
    for (plant, fam), names in ceiling.sets().items():
        if plant not in plants:
            continue
        ctrls = [c for (p, c) in labels if p == plant] + list(OFFLINE)
        j = ceiling.set_returns(plant, fam)
        for c in ctrls:
            if c not in j:
                continue
            y = yardsticks(j, c)
            out.append({"controller": c, "label": labels.get((plant, c), OFFLINE.get(c, c)),
                        "plant": plant, "family": set_name(fam), "n_episodes": len(names),
                        "fraction_of_ceiling": y.fraction_of_ceiling,
                        "headroom_closed": y.headroom_closed,
                        HEADROOM_COLUMN: y.headroom_pct_passive})
    return out
