"""The half-truck's gains, fixed openings and preview feed-forward, chosen on training roads.

The quarter car's procedure (:mod:`hps_gym.analysis.tuning`) on HPSHalfTruck-v0: every
choice maximises the training objective - the env's default reward, scored per episode
as 100 (R - R_passive) / |R_passive| and averaged over
:func:`hps_gym.analysis.half_truck.scenarios.training` (56 episodes of 10 s) - and
nothing is tuned on the evaluation or held-out roads.

* Laws: one gain set per plant for both struts and both payloads (the laws scale it
  with each strut's quarter car), by :func:`hps_gym.analysis.tuning.tune` (bounded Brent
  for one gain, a grid then Powell for more) with a smaller budget than the quarter
  car's (:data:`BUDGET`), so that the whole job stays within minutes.
* Best fixed openings: the (front, rear) pair, a 3 x 3 grid over [-1, 1]^2 then Powell.
* Best law: the law with the highest objective on
  :func:`hps_gym.analysis.half_truck.scenarios.validation` (24 episodes).
* Wheelbase preview: on the best law, the rear feed-forward's ``gain`` in [-1, 2]
  (bounded Brent) for each look-ahead of :data:`LOOKAHEADS`; the best pair on the
  training roads. A gain of 0 is the base law itself.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np

from hps_gym.analysis import statistics, suite
from hps_gym.analysis import tuning as qc_tuning
from hps_gym.analysis.half_truck import policies as pol
from hps_gym.analysis.half_truck import scenarios
from hps_gym.analysis.half_truck.rollout import WHEELBASE_PREVIEW, run
from hps_gym.analysis.rollout import Policy

__all__ = ["BUDGET", "LOOKAHEADS", "Objective", "search_law", "tune_plant"]

BUDGET: dict[int, tuple[int, int, float]] = {1: (0, 0, 0.05), 2: (3, 15, 0.0),
                                             3: (2, 15, 0.0)}
"""Search budget by number of gains: (grid points per gain, Powell evaluations at most,
Brent's xatol in the search space). The quarter car uses 4-5 grid points and 80."""
LOOKAHEADS = WHEELBASE_PREVIEW
"""Look-aheads [s] the preview law is tuned over (the evaluation env observes each)."""
PREVIEW_GAIN = (-1.0, 2.0)
"""Range of the preview feed-forward's gain [action units]: positive opens (softens) the
rear valve ahead of what moved the front strut fast, negative closes (stiffens) it."""


class Objective:
    """The training score of a half-truck controller: the mean normalised objective [%]
    (higher is better) over scenarios of one plant (what
    :func:`hps_gym.analysis.tuning.tune` maximises).

    Args:
        scenarios: The episodes (training or validation roads).
        plant: The plant.
        log: Progress sink.
        extra: Gains merged into every candidate's (e.g. the preview's look-ahead).
        base: The preview law's base (law key, gains).
    """

    def __init__(self, scenarios: Sequence[Any], plant: str, log: Callable[[str], None],
                 extra: Mapping[str, Any] | None = None,
                 base: tuple[str, Mapping[str, float]] | None = None) -> None:
        self.scenarios = list(scenarios)
        self.plant = plant
        self.log = log
        self.extra = dict(extra or {})
        self.base = base
        self.ref = [{**r, "controller": "passive"} for r in self._rows("passive", {})]

    def _rows(self, key: str, gains: Mapping[str, Any]) -> list[dict[str, Any]]:
        gains = {**self.extra, **gains}
        candidate = Policy("candidate", key,
                           lambda config: pol.predictor(key, config, gains, self.base))
        return run([candidate], self.scenarios, self.plant, progress=False, replay=False)

    def score(self, key: str, gains: Mapping[str, Any]) -> dict[str, float]:
        """The mean objective [%] and the mean return terms per episode of a controller."""
        rows = self._rows(key, gains)
        obj = statistics.objective(self.ref + rows, "candidate")
        out = {"objective": obj.mean}
        for t in ("comfort", "travel", "tire_load", "chatter"):
            out[f"return_{t}"] = float(np.mean([r[f"return_{t}"] for r in rows]))
        return out


def _search(key: str, obj: Objective, names: Sequence[str],
            bounds: Sequence[tuple[float, float]]) -> dict[str, Any]:
    n_grid, maxfev, xatol = BUDGET[len(names)]
    return qc_tuning.tune(key, obj, names, bounds, n_grid, xatol=xatol or 0.01, maxfev=maxfev)


def search_law(plant: str, key: str, objective: Objective | None = None) -> dict[str, Any]:
    """The search :func:`tune_plant` runs for law ``key`` on ``plant``'s training roads:
    ``{gains, objective, evaluations}`` (gains rounded as the records hold them).

    Args:
        plant: The plant.
        key: A law of :data:`hps_gym.analysis.half_truck.policies.LAWS`.
        objective: The plant's training objective (default: a new one).

    Raises:
        KeyError: an unknown law (the message lists the valid ones).
    """
    if key not in pol.LAWS:
        raise KeyError(f"unknown law {key!r}; valid: {list(pol.LAWS)}")
    obj = objective or Objective(scenarios.training(), plant, lambda msg: None)
    _, names, bounds, _ = qc_tuning.LAWS[key]
    return _search(key, obj, names, bounds)


def _record(result: Mapping[str, Any], val: Objective, key: str,
            base: tuple[str, Mapping[str, float]] | None = None) -> dict[str, Any]:
    gains = dict(result["gains"])
    val.base = base
    return {"gains": gains, "objective": result["objective"],
            "validation_objective": round(val.score(key, gains)["objective"], 4),
            "evaluations": result["evaluations"]}


def tune_plant(plant: str, log: Callable[[str], None] = lambda msg: None,
               laws: Sequence[str] = pol.LAWS) -> dict[str, Any]:
    """Every choice of the module on one plant (training roads; validation for the best
    law). Returns the plant's record: ``laws`` (key -> gains, training and validation
    objective [%], evaluations), ``best_law``, ``fixed`` and ``preview`` (the same fields;
    the preview's ``base``), and the road sets' sizes and fingerprints."""
    train = scenarios.training()
    val_scen = scenarios.validation()
    obj = Objective(train, plant, log)
    val = Objective(val_scen, plant, log)
    record: dict[str, Any] = {"plant": plant, "laws": {}}
    for key in laws:
        log(f"{plant}: tuning {key} ...")
        record["laws"][key] = r = _record(search_law(plant, key, obj), val, key)
        log(f"{plant}: {key}: {r['gains']} objective {r['objective']:+.2f} % (validation "
            f"{r['validation_objective']:+.2f} %)")
    best = max(record["laws"], key=lambda k: record["laws"][k]["validation_objective"])
    record["best_law"] = best
    log(f"{plant}: tuning the fixed openings ...")
    record["fixed"] = _record(_search("best_fixed", obj, ("front", "rear"),
                                      ((-1.0, 1.0), (-1.0, 1.0))), val, "best_fixed")
    base = (best, record["laws"][best]["gains"])
    tried = []
    for d in LOOKAHEADS:
        log(f"{plant}: tuning the wheelbase preview on {best}, look-ahead {d:g} s ...")
        po = Objective(train, plant, log, extra={"lookahead": d}, base=base)
        po.ref = obj.ref  # the same passive episodes
        res = _search(pol.PREVIEW, po, ("gain",), (PREVIEW_GAIN,))
        tried.append((res["objective"], d, res))
    _, d, res = max(tried, key=lambda t: t[0])
    res = {**res, "gains": {**res["gains"], "lookahead": d},
           "evaluations": sum(t[2]["evaluations"] for t in tried)}
    record["preview"] = {"base": best, **_record(res, val, pol.PREVIEW, base),
                         "by_lookahead": {f"{t[1]:g}": t[0] for t in tried}}
    log(f"{plant}: preview on {best}: {record['preview']['gains']} objective "
        f"{record['preview']['objective']:+.2f} %")
    record["training"] = {"episodes": len(train), "fingerprint": suite.suite_fingerprint(train)}
    record["validation"] = {"episodes": len(val_scen),
                            "fingerprint": suite.suite_fingerprint(val_scen)}
    return record
