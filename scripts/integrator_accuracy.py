"""Accuracy and cost of the fixed-step RK4 kernel against solve_ivp (writes docs/integrator.md).

Usage:
    python scripts/integrator_accuracy.py [--out docs/integrator.md]

All logic lives in ``hps_gym.bench.integrator``.
"""

from __future__ import annotations

import sys

from hps_gym.bench.integrator import main

if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
