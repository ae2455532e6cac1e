"""Tune every classical law and the best fixed openings for the benchmark objective on the
training roads (same as ``hps-gym tune-laws``; all logic: ``hps_gym.analysis.tuning``).

    python scripts/tune_classical.py                   # every plant, writes hps_gym/data/
"""

import sys

from hps_gym.analysis.tuning import main

if __name__ == "__main__":
    sys.exit(main(sys.argv[1:], prog="python scripts/tune_classical.py"))
