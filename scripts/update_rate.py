"""Gradient updates per second of the v3 recipes: SB3's TD3, SBX's TD3 and CrossQ.

Usage::

    python scripts/update_rate.py --rounds 3 --steps 4000 --out docs/agents/v3/update_rate.json

(:mod:`agents.update_rate`; the JSON holds the machine, the load and CartPole-v1's
steps/s of the same run.)
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from agents.update_rate import bench_update_rate  # noqa: E402
from hps_gym.files import write_atomic  # noqa: E402


def main(argv: list[str] | None = None) -> int:
    """Command line: measure, print and write the JSON."""
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--rounds", type=int, default=3)
    p.add_argument("--steps", type=int, default=4000)
    p.add_argument("--out", type=Path, default=None)
    args = p.parse_args(argv)
    res = bench_update_rate(args.rounds, args.steps)
    text = json.dumps(res, indent=1)
    print(text)
    if args.out is not None:
        write_atomic(args.out, text + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
