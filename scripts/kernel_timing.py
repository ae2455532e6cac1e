"""Kernel and env step timing of the checkout on PYTHONPATH, as one line of JSON.

Compare two checkouts of hps-gym on the same machine by running this script for each
in turn, several rounds, alternating (docs/benchmarks-kernels.md):

    for r in 1 2 3; do for tree in OLD NEW; do
        PYTHONPATH=$tree NUMBA_NUM_THREADS=1 python scripts/kernel_timing.py; done; done

The measurement is ``hps_gym/bench/kernel_timing.py`` of this checkout, run as a file
so that it times whichever hps_gym is on PYTHONPATH, also one without ``hps_gym.bench``.
"""

import runpy
from pathlib import Path

if __name__ == "__main__":
    runpy.run_path(str(Path(__file__).resolve().parents[1] / "hps_gym" / "bench"
                       / "kernel_timing.py"), run_name="__main__")
