"""First import plus first step, each in a fresh interpreter."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

__all__ = ["FIRST_STEP_CODE", "bench_first_step"]

FIRST_STEP_CODE = (
    "import time; t0, c0 = time.perf_counter(), time.process_time()\n"
    "import gymnasium as gym, numpy as np, hps_gym\n"
    "env = gym.make('HPSQuarterCar-v0'); env.reset(seed=0)\n"
    "env.step(np.zeros(1, np.float32))\n"
    "print(time.perf_counter() - t0, time.process_time() - c0)\n"
)
"""What each fresh interpreter runs and times: import, ``gym.make``, ``reset``, ``step``."""


def bench_first_step(repeats: int) -> tuple[list[float], list[float]]:
    """Wall and CPU seconds of import + make + reset + step in fresh interpreters.

    Each run is ``python -c`` :data:`FIRST_STEP_CODE` with this interpreter, started
    in the folder that holds the imported ``hps_gym`` package, so it times the
    same checkout (on a warm numba cache once a first run has filled it).

    Args:
        repeats: Number of fresh interpreters.

    Returns:
        ``(wall, cpu)``: the seconds of each run.
    """
    import hps_gym

    where = Path(hps_gym.__file__).resolve().parents[1]
    wall, cpu = [], []
    for _ in range(repeats):
        res = subprocess.run([sys.executable, "-c", FIRST_STEP_CODE], capture_output=True,
                             text=True, check=True, cwd=where)
        w, c = res.stdout.strip().splitlines()[-1].split()
        wall.append(float(w))
        cpu.append(float(c))
    return wall, cpu
