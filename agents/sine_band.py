"""An agent against its reference law on sine roads across the frequency band.

The benchmark's validation sines are 1.6 and 3.4 Hz at 0.035 m; the evaluation's are 1, 2,
3 and 4 Hz at 0.05 m. This study drives the validation sines' phases
(:data:`hps_gym.analysis.suite.VALIDATION_DRAW_BASE`) at each frequency of :data:`FREQUENCIES`
and each amplitude of :data:`AMPLITUDES`, on every strut and payload of
:data:`hps_gym.analysis.suite.AXLE_LOADS` (the half-truck: full and empty, the sines driven at
:data:`hps_gym.analysis.half_truck.scenarios.SINE_SPEED`), and pairs the agent with its
reference per episode: the plant's validation-best law for a quarter-car agent, the agent's
own base (the law it corrects, ``base:<name>``) for a half-truck residual agent. It shows
which part of the band a validation split must cover to see an agent's failure; it is a
diagnosis on roads no pick used, not a selection.

    python -m agents.sine_band --model quarter_car --agent distill-preview-v2 \\
        --out docs/agents/sine_band/distill-preview-v2.json      # and its .md
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

__all__ = ["AMPLITUDES", "FREQUENCIES", "main", "measure", "render", "scenarios"]

FREQUENCIES = (0.75, 1.0, 1.25, 1.6, 2.0, 3.0, 3.4, 4.0)
"""Sine frequencies [Hz]: the validation's (1.6, 3.4), the evaluation's (1, 2, 3, 4) and the
body-resonance band between 0.75 and 1.25 Hz."""
AMPLITUDES = (0.035, 0.05)
"""Sine amplitudes [m]: the validation's and the evaluation's."""
SEEDS = 2
"""Phases per road (the validation split's two)."""


def scenarios(frequency: float, amplitude: float, seeds: int = SEEDS) -> list[Any]:
    """Quarter-car sine scenarios at one frequency and amplitude: every strut and payload,
    the validation split's phases."""
    from hps_gym.analysis import suite

    out = []
    for axle, load in suite.AXLE_LOADS:
        for k in range(seeds):
            road = {"type": "sine", "frequency": frequency, "amplitude": amplitude,
                    "phase": suite.seed_draws(k, suite.VALIDATION_DRAW_BASE)[0]}
            out.append(suite.Scenario("sine", f"sine {frequency:g} Hz {amplitude:g} m", axle,
                                      load, k, road, 10.0, suite.WARMUP))
    return out


def _differences(rows: Sequence[Mapping[str, Any]], agent: str, ref: str) -> list[float]:
    """Per episode, the agent's objective minus the reference's [% points]."""
    from hps_gym.analysis.statistics import objective_pair

    def key(r: Mapping[str, Any]) -> tuple:
        return r["road"], r.get("axle"), str(r["load"]), r["seed"]

    by = {c: {key(r): r for r in rows if r["controller"] == c} for c in (agent, ref, "passive")}
    return [objective_pair(by[agent][k], by["passive"][k])
            - objective_pair(by[ref][k], by["passive"][k]) for k in by[agent]]


def _quarter_car(agent: str, plant: str) -> tuple[Any, str, str]:
    """``run(scenarios) -> rows``, the agent's row key and the reference's (the plant's
    validation-best law): the policies built once, run on any sines."""
    from hps_gym.analysis import main_job, rollout

    law = main_job.best_law(plant)
    student = main_job.agent_policy(agent)
    pols = [*(p for p in main_job.classical_policies(plant, extras=False)
              if p.key in ("passive", law)), student]

    def run(scen: list[Any]) -> list[dict[str, Any]]:
        return rollout.run(pols, scen, plant, replay=False, progress=False)

    return run, student.key, law


def _half_truck(agent: str, plant: str, tuning: Mapping[str, Any]) -> tuple[Any, str, str]:
    """As :func:`_quarter_car` for a half-truck agent, its reference its own base."""
    from hps_gym.analysis.half_truck import policies
    from hps_gym.analysis.half_truck import scenarios as ht
    from hps_gym.analysis.half_truck.rollout import run as ht_run

    pols = policies.policies(tuning["tuning"][plant], (agent,))
    student = next(p for p in pols if p.key.startswith(policies.AGENT_PREFIX))
    ref = policies.own_base(student.key)
    if ref not in {p.key for p in pols}:
        raise SystemExit(f"agents.sine_band: {agent} has no base law on the {plant} plant")
    pols = [p for p in pols if p.key in ("passive", student.key, ref)]

    def run(scen: list[Any]) -> list[dict[str, Any]]:
        return ht_run(pols, ht.as_truck(scen), plant, progress=False)

    return run, student.key, ref


def measure(model: str, agent: str, plant: str, tuning: Mapping[str, Any] | None = None,
            frequencies: Sequence[float] = FREQUENCIES,
            amplitudes: Sequence[float] = AMPLITUDES) -> dict[str, Any]:
    """The study's record: per amplitude and frequency, the agent minus its reference,
    mean and 95 % Student-t interval over the n episodes (``tuning``: the half-truck
    evaluation's run.json, for a half-truck agent)."""
    from hps_gym.analysis.statistics import t_interval

    run, key, ref = (_half_truck(agent, plant, tuning or {}) if model == "half_truck"
                     else _quarter_car(agent, plant))
    rows = []
    for a in amplitudes:
        for f in frequencies:
            e = t_interval(_differences(run(scenarios(f, a)), key, ref))
            rows.append({"amplitude": a, "frequency": f, "difference": round(e.mean, 2),
                         "low": round(e.low, 2), "high": round(e.high, 2), "n": e.n})
    return {"model": model, "agent": agent, "plant": plant, "versus": ref, "rows": rows}


def render(record: Mapping[str, Any], command: str) -> str:
    """The record's Markdown table (frequencies down, amplitudes across)."""
    amps = sorted({r["amplitude"] for r in record["rows"]})
    freqs = sorted({r["frequency"] for r in record["rows"]})
    cell = {(r["amplitude"], r["frequency"]): r for r in record["rows"]}
    lines = [f"# `{record['agent']}` against `{record['versus']}` on sines across the band", "",
             f"Generated by `{command}` (`agents.sine_band`; {record['model']}, "
             f"{record['plant']} plant). The agent's objective minus its reference's, paired "
             "per episode (% points, higher is better; 95 % Student-t interval, n episodes: "
             "every strut or truck and payload, two phases). The validation sines are 1.6 and "
             "3.4 Hz at 0.035 m, the evaluation's 1, 2, 3 and 4 Hz at 0.05 m.", "",
             "| frequency [Hz] | " + " | ".join(f"{a:g} m" for a in amps) + " |",
             "|---|" + "---|" * len(amps)]
    for f in freqs:
        lines.append(f"| {f:g} | " + " | ".join(
            f"{cell[a, f]['difference']:+.1f} [{cell[a, f]['low']:+.1f}, "
            f"{cell[a, f]['high']:+.1f}] (n = {cell[a, f]['n']})" for a in amps) + " |")
    return "\n".join(lines) + "\n"


def main(argv: Sequence[str] | None = None) -> int:
    """Measure one agent and write its record (``--out``, JSON) and table (``.md``)."""
    from hps_gym.files import write_atomic

    argv = list(sys.argv[1:] if argv is None else argv)
    p = argparse.ArgumentParser(prog="python -m agents.sine_band", description=__doc__)
    p.add_argument("--model", choices=("quarter_car", "half_truck"), required=True)
    p.add_argument("--agent", required=True, help="a shipped agent or an exported folder")
    p.add_argument("--plant", default="paper", choices=("paper", "field"))
    p.add_argument("--tuning", type=Path, default=Path("docs/evaluation/half_truck/run.json"),
                   help="the half-truck evaluation's run.json (half_truck only)")
    p.add_argument("--out", type=Path, required=True, help="the record (.json)")
    args = p.parse_args(argv)
    tuning = json.loads(args.tuning.read_text()) if args.model == "half_truck" else None
    record = measure(args.model, args.agent, args.plant, tuning)
    command = " ".join(["python -m agents.sine_band", *argv])
    record["command"] = command
    args.out.parent.mkdir(parents=True, exist_ok=True)
    write_atomic(args.out, json.dumps(record, indent=1) + "\n")
    write_atomic(args.out.with_suffix(".md"), render(record, command))
    print(render(record, command))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
