"""Rerun the half-truck job's search of one law's gains (no evaluation), to check a record.

Usage:
    python scripts/half_truck_tune_law.py --plant paper --law skyhook_continuous [--law ...]

Prints, per law, the gains, training objective [%] and evaluations of
``hps_gym.analysis.half_truck.tuning.search_law`` (the search ``tune_plant`` runs on the
training roads), beside the record of ``--record`` (default: the committed report's
``run.json``) when it holds that law.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from hps_gym.analysis.half_truck import scenarios, tuning


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--plant", default="paper")
    p.add_argument("--law", action="append", required=True)
    p.add_argument("--record", type=Path, default=Path("docs/evaluation/half_truck/run.json"))
    args = p.parse_args(argv)
    laws = (json.loads(args.record.read_text())["tuning"].get(args.plant, {}).get("laws", {})
            if args.record.is_file() else {})
    obj = tuning.Objective(scenarios.training(), args.plant, lambda msg: None)
    for key in args.law:
        r = tuning.search_law(args.plant, key, obj)
        old = laws.get(key)
        print(f"{args.plant} {key}: {r['gains']} objective {r['objective']:+.4f} "
              f"({r['evaluations']} evaluations)"
              + (f"; record: {old['gains']} {old['objective']:+.4f}" if old else ""))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
