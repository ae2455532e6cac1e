"""The benchmark's main job (same as ``hps-gym evaluate``).

Examples::

    python scripts/evaluate.py                                # every plant, laws + agents
    python scripts/evaluate.py --quick --out /tmp/eval        # CI subset, seconds
    python scripts/evaluate.py --out docs/evaluation          # the committed report
    python scripts/evaluate.py --controllers best_passive,add --agent runs/ppo-s0

Options: ``python scripts/evaluate.py --help`` (all logic lives in ``hps_gym.analysis.main_job``).
"""

from __future__ import annotations

import sys

from hps_gym.analysis.main_job import main

if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
