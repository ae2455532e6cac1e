"""Step time of the two-valve fast MPC (``hps_gym.optimal.half_truck.HalfTruckMPC``; needs the
optimal extra): one 5 s ISO C episode at 10 m/s per plant and road preview, every
``predict`` after the first timed (p50, p99, max) with the failed QP steps:

    NUMBA_NUM_THREADS=1 OMP_NUM_THREADS=1 python scripts/half_truck_mpc_latency.py
"""

import os

import gymnasium as gym
import numpy as np

import hps_gym  # noqa: F401
from hps_gym.optimal.half_truck import PREVIEWS, HalfTruckMPC

ROAD = {"type": "iso8608", "class": "C", "speed": 10.0, "seed": 3}

if __name__ == "__main__":
    print(f"load average at the start: {os.getloadavg()[0]:.2f}")
    for plant in ("paper", "field"):
        for preview in PREVIEWS:
            env = gym.make("HPSHalfTruck-v0", plant=plant, duration=5.0)
            obs, _ = env.reset(seed=0, options={"road": ROAD})
            mpc = HalfTruckMPC(env, preview=preview)
            done = False
            while not done:
                obs, _, terminated, truncated, _ = env.step(mpc.predict(obs)[0])
                done = terminated or truncated
            ms = np.array(mpc.step_times[1:]) * 1e3
            print(f"{plant} {preview}: p50 {np.median(ms):.1f} ms, p99 "
                  f"{np.percentile(ms, 99):.1f} ms, max {ms.max():.1f} ms over {ms.size} steps, "
                  f"{mpc.failures} failed QP steps")
