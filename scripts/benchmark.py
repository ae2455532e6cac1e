"""Measure the speed of HPSQuarterCar-v0 and write docs/benchmarks.md (as ``hps-gym bench``).

Examples::

    python scripts/benchmark.py            # everything, writes docs/benchmarks.md
    python scripts/benchmark.py --quick    # fewer repetitions, no file written
    python scripts/benchmark.py --plants   # field vs paper plant, docs/benchmarks-plants.md
    python scripts/benchmark.py --training         # SB3 training throughput only
    python scripts/benchmark.py --training-quick --doc /tmp/b.md   # tiny budgets

Options: ``python scripts/benchmark.py --help``. The env figures live in ``hps_gym.bench``,
the training throughput in ``hps_gym_agents.throughput``; the documents are written under
this checkout's ``docs/``.
"""

from __future__ import annotations

import sys
from pathlib import Path

from hps_gym.bench.cli import main

if __name__ == "__main__":
    sys.exit(main(sys.argv[1:], prog="python scripts/benchmark.py",
                  root=Path(__file__).resolve().parents[1]))
