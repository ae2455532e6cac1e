"""Fixed-opening sweep of both plants (writes docs/field-plant.md and its figures).

Usage:
    python scripts/field_sweep.py [--out docs/field-plant.md] [--quick]

The sweep is ``hps_gym.analysis.plant_sweep``, the document
``hps_gym.analysis.plant_sweep_report``.
"""

from __future__ import annotations

import sys

from hps_gym.analysis.plant_sweep_report import main

if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
