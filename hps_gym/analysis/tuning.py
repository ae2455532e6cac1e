"""Tune every classical controller for the benchmark objective on the training roads.

For each plant, writes its gains file (package data,
``hps_gym.controllers.gains_path(plant)``: ``hps_gym/data/classical_gains.yaml`` and
``classical_gains_<plant>.yaml``), read by controllers constructed with default
gains. Deterministic: fixed road seeds, deterministic optimisers; rerunning it gives
the same file.

The objective is the benchmark's (``docs/objective.md``): the env's default reward,
scored per episode as 100 (R - R_passive) / |R_passive| (the paper's passive strut
scores 0, higher is better) and averaged over
``hps_gym.analysis.suite.training_scenarios()`` (56 episodes of 10 s: per strut and
load, 8 roads of the env's default distribution and 6 ISO 8608 C-E roads at 6-14
m/s with training seeds). Nothing is tuned on the evaluation suite or the held-out
family.

* Laws: one set of dimensionless gains per plant for every axle and load (the laws
  scale them with the exact car they read, i.e. they are load-scheduled). A coarse
  grid over the box, then Powell (bounded) from the best grid point; one-gain laws
  use bounded Brent on log10(zeta), ends checked.
* Best fixed opening: one opening per plant and axle, the same full and empty (a
  fixed orifice cannot follow the payload): bounded Brent over the valve's range
  [-1, 1] on that axle's training roads, ends checked.
* Validation: each tuned law is then scored on ``hps_gym.analysis.suite.
  validation_scenarios()`` (48 episodes); ``best_law`` is the law with the highest
  validation objective (the "best law" of every comparison in the report and the
  agents' bar), never chosen on the evaluation or held-out roads.

Usage (``hps-gym tune-laws``, or ``python scripts/tune_classical.py``)::

    hps-gym tune-laws                          # every plant (about 8 min per plant, 1 core)
    hps-gym tune-laws --plant paper --only add,hybrid
"""

from __future__ import annotations

import argparse
import itertools
import math
import sys
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from scipy import optimize

from hps_gym import controllers
from hps_gym.analysis import rollout, statistics, suite
from hps_gym.cli import plain
from hps_gym.files import write_atomic

# law key -> (gains section, parameter names, bounds in search space, grid points per
# parameter; 0 = one-dimensional bounded Brent)
Law = tuple[str, tuple[str, ...], tuple[tuple[float, float], ...], int]
LAWS: dict[str, Law] = {
    "skyhook_on_off": ("skyhook_on_off", ("on_action", "off_action"),
                       ((-1.0, 1.0), (-1.0, 1.0)), 5),
    "skyhook_continuous": ("skyhook_continuous", ("log10_zeta",), ((-2.0, 1.0),), 0),
    "groundhook": ("groundhook", ("log10_zeta",), ((-2.0, 1.0),), 0),
    "hybrid": ("hybrid", ("log10_zeta", "alpha"), ((-2.0, 1.0), (0.0, 1.0)), 5),
    "add": ("add", ("on_action", "off_action"), ((-1.0, 1.0), (-1.0, 1.0)), 5),
    "mixed_sh_add": ("mixed_sh_add", ("log10_crossover_hz", "on_action", "off_action"),
                     ((math.log10(0.2), math.log10(5.0)), (-1.0, 1.0), (-1.0, 1.0)), 4),
}


def _gains(names: Sequence[str], x: Sequence[float]) -> dict[str, float]:
    return {(n[6:] if n.startswith("log10_") else n): float(10.0 ** v if n.startswith("log10_")
                                                             else v)
            for n, v in zip(names, x)}


def _policy(key: str, gains_file: Path | None, **gains: float) -> rollout.Policy:
    return rollout.Policy(key, key, lambda env: controllers.make_controller(
        key, env, gains_file=gains_file, **gains))


class Objective:
    """The training score of a controller: the mean normalised objective [%] (higher is
    better) over the training scenarios of one plant."""

    def __init__(self, scenarios: Sequence[Any], plant: str, log: Callable[[str], None]) -> None:
        self.scenarios = list(scenarios)
        self.plant = plant
        self.log = log
        self.ref = self._rows("passive", {})

    def _rows(self, key: str, gains: dict[str, float]) -> list[dict[str, Any]]:
        # a missing gains file is fine: every gain of the law is given explicitly
        return rollout.run([_policy(key, None, **gains)], self.scenarios, self.plant,
                           progress=False, replay=False)

    def score(self, key: str, gains: dict[str, float]) -> dict[str, float]:
        """The mean objective [%] and the mean return terms per episode of a law."""
        rows = self._rows(key, gains)
        for r in rows:
            r["controller"] = "candidate"
        obj = statistics.objective(self.ref + rows, "candidate")
        out = {"objective": obj.mean}
        for t in rollout.TERMS[:4]:
            out[f"return_{t}"] = float(np.mean([r[f"return_{t}"] for r in rows]))
        return out


def _minimise(f: Callable[[Sequence[float]], float], bounds: Sequence[tuple[float, float]],
              n_grid: int, xatol: float = 0.01, maxfev: int = 80) -> list[float]:
    if len(bounds) == 1:
        res = optimize.minimize_scalar(lambda v: f([v]), bounds=bounds[0], method="bounded",
                                       options={"xatol": xatol})
        best = [float(res.x)]
        for end in bounds[0]:  # Brent never evaluates the bounds themselves
            if f([end]) < f(best):
                best = [end]
        return best
    grid = [np.linspace(lo, hi, n_grid) for lo, hi in bounds]
    x0 = min(itertools.product(*grid), key=f)
    res = optimize.minimize(f, np.array(x0), method="Powell", bounds=bounds,
                            options={"xtol": 0.02, "ftol": 1e-4, "maxfev": maxfev})
    return list(res.x) if f(res.x) < f(x0) else list(x0)


def tune(key: str, obj: Objective, names: Sequence[str], bounds: Sequence[tuple[float, float]],
         n_grid: int, xatol: float = 0.01, maxfev: int = 80) -> dict[str, Any]:
    """Tune the gains ``names`` of controller ``key``: maximise the training objective.

    ``obj`` is anything with :class:`Objective`'s ``score(key, gains)``, ``log`` and
    ``plant`` (the half-truck's is :class:`hps_gym.analysis.half_truck.tuning.Objective`);
    one gain: bounded Brent to ``xatol``, ends checked; more: the best point of a grid of
    ``n_grid`` per gain, then Powell with at most ``maxfev`` evaluations.
    """
    cache: dict[tuple[float, ...], float] = {}

    def f(x: Sequence[float]) -> float:
        x = tuple(float(np.clip(v, lo, hi)) for v, (lo, hi) in zip(x, bounds))
        if x not in cache:
            cache[x] = -obj.score(key, _gains(names, x))["objective"]
            obj.log(f"  {obj.plant} {key} {_gains(names, x)} -> objective {-cache[x]:+.3f} %")
        return cache[x]

    gains = {k: round(v, 4) for k, v in _gains(names, _minimise(f, bounds, n_grid,
                                                                xatol, maxfev)).items()}
    score = obj.score(key, gains)
    return {"gains": gains, "objective": round(score["objective"], 4),
            "terms": {k: round(v, 4) for k, v in score.items() if k != "objective"},
            "evaluations": len(cache) + 1}


def tune_plant(plant: str, laws: Sequence[str], fixed: bool, log: Callable[[str], None]
               ) -> dict[str, Any]:
    """Every requested law and the best fixed opening per axle on one plant, each law then
    scored on the validation roads."""
    scenarios = suite.training_scenarios()
    obj = Objective(scenarios, plant, log)
    val = Objective(suite.validation_scenarios(), plant, log)
    result: dict[str, Any] = {"laws": {}, "fixed": {}}
    for key in laws:
        log(f"{plant}: tuning {key} ...")
        section, names, bounds, n_grid = LAWS[key]
        result["laws"][key] = r = {"section": section, **tune(key, obj, names, bounds, n_grid)}
        r["validation_objective"] = round(val.score(key, r["gains"])["objective"], 4)
        log(f"{plant}: {key}: {r['gains']} objective {r['objective']:+.3f} % (validation "
            f"{r['validation_objective']:+.3f} %)")
    if fixed:
        for axle in ("front", "rear"):
            sub = Objective([s for s in scenarios if s.axle == axle], plant, log)
            r = tune("best_passive", sub, ("action",), ((-1.0, 1.0),), 0, xatol=0.005)
            result["fixed"][axle] = r
            log(f"{plant}: best fixed opening {axle}: {r['gains']} "
                f"objective {r['objective']:+.3f} %")
    return result


def _yaml(result: dict[str, Any], previous: dict[str, Any] | None, plant: str) -> str:
    import yaml

    gains = dict((previous or {}).get("gains", {}))
    meta = dict((previous or {}).get("meta", {}))
    meta.setdefault("laws", {})
    for key, r in result["laws"].items():
        gains[r["section"]] = r["gains"]
        meta["laws"][key] = {k: r[k] for k in ("objective", "validation_objective", "terms",
                                               "evaluations")}
    if result["fixed"]:
        bp = {k: v for k, v in gains.get("best_passive", {}).items() if k != "action"}
        meta["best_fixed_opening"] = {}
        for axle, r in result["fixed"].items():
            a = r["gains"]["action"]
            bp[f"{axle}_action"] = a
            d = math.sqrt(4.0 * float(controllers.strut_model().area(a)) / math.pi)
            meta["best_fixed_opening"][axle] = {"diameter_mm": round(1e3 * d, 3),
                                                "objective": r["objective"],
                                                "evaluations": r["evaluations"]}
        gains["best_passive"] = bp
    ranked = sorted(meta["laws"].items(),
                    key=lambda kv: -kv[1].get("validation_objective", -math.inf))
    if ranked:
        meta["best_law"] = ranked[0][0]
    meta["plant"] = plant
    meta["procedure"] = (
        "scripts/tune_classical.py: every controller maximises the benchmark objective "
        "(the env's default reward, 100 (R - R_passive) / |R_passive| per episode, "
        f"docs/objective.md), averaged over hps_gym.analysis.suite.training_scenarios(seed="
        f"{suite.TRAINING_SEED}) (56 episodes; never the evaluation suite or the held-out "
        "family). Laws: one gain set for every axle and load, a grid then Powell (bounded "
        "Brent on log10 zeta for one-gain laws). best_passive: one opening per axle, "
        "bounded Brent on that axle's training roads. objective in %, terms: mean return "
        "terms per episode; validation_objective: the tuned law on "
        "hps_gym.analysis.suite.validation_scenarios() (48 episodes). best_law: the law "
        "with the highest validation objective.")
    meta["suite_version"] = suite.SUITE_VERSION
    doc = {"version": 1, "meta": meta, "gains": {k: gains[k] for k in sorted(gains)}}
    head = (f"# Tuned gains of the classical semi-active laws on the {plant} plant "
            "(hps_gym.controllers).\n"
            "# Generated by: python scripts/tune_classical.py  -- do not edit by hand.\n"
            "# zeta: damping ratio of the law's reference (body: 2 sqrt(k_gas m_b), "
            "wheel: 2 sqrt((k_t + k_gas) m_a));\n"
            "# *_action: normalised valve opening in [-1, 1] (-1 = 3.75 mm, 0 = 7.5 mm, "
            "+1 = 15 mm).\n")
    return head + yaml.safe_dump(doc, sort_keys=False, default_flow_style=False)


def main(argv: Sequence[str] | None = None, prog: str = "hps-gym tune-laws") -> int:
    """Run the tuning and write the gains file of each plant."""
    p = argparse.ArgumentParser(prog=prog, description=plain(__doc__.split("\n")[0]))
    p.add_argument("--plant", default="all",
                   help=f"plant to tune, or 'all' (valid: {', '.join(rollout.plants())})")
    p.add_argument("--only", default=",".join(LAWS),
                   help=f"comma-separated laws to tune (default: all: {','.join(LAWS)})")
    p.add_argument("--no-fixed", action="store_true", help="skip the best fixed openings")
    p.add_argument("--out", default=None, help="gains file to write (one plant only; default: "
                                               "hps_gym.controllers.gains_path(plant))")
    p.add_argument("--quiet", action="store_true")
    args = p.parse_args(argv)
    log = (lambda msg: None) if args.quiet else (lambda msg: print(msg, file=sys.stderr,
                                                                   flush=True))
    plants = list(rollout.plants()) if args.plant == "all" else [args.plant]
    bad = [x for x in plants if x not in rollout.plants()]
    if bad:
        p.error(f"unknown plant(s) {bad}; valid: {list(rollout.plants())}")
    if args.out and len(plants) != 1:
        p.error("--out needs a single --plant")
    laws = [k.strip() for k in args.only.split(",") if k.strip()]
    unknown = [k for k in laws if k not in LAWS]
    if unknown:
        p.error(f"unknown law(s) {unknown}; valid: {list(LAWS)}")
    for plant in plants:
        out = Path(args.out) if args.out else Path(str(controllers.gains_path(plant)))
        previous = None
        if out.exists() and (set(laws) != set(LAWS) or args.no_fixed):
            import yaml

            controllers.load_gains(out)  # validate before updating
            previous = yaml.safe_load(out.read_text())
        t0 = time.perf_counter()
        result = tune_plant(plant, laws, not args.no_fixed, log)
        write_atomic(out, _yaml(result, previous, plant))
        controllers.load_gains(out)
        log(f"wrote {out} ({time.perf_counter() - t0:.0f} s)")
    return 0


