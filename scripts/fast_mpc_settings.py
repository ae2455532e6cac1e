"""The fast MPC's settings against IPOPT: return and step latency on six 1 s episodes.

Each setting of ``hps_gym.optimal.MPC(solver="sqp")`` (QP iterations per step,
Levenberg-Marquardt regularisation) on the same episodes as the IPOPT MPC (horizon 20,
preview); prints a Markdown table (docs/optimal-control.md, "Fast MPC"):

    NUMBA_NUM_THREADS=1 OMP_NUM_THREADS=1 python scripts/fast_mpc_settings.py   # minutes
"""

from __future__ import annotations

import sys

import numpy as np

CASES = (("paper front full, sine 2 Hz 5 cm", {"axle": "front", "load": "full"},
          {"type": "sine", "frequency": 2.0, "amplitude": 0.05}),
         ("paper front full, bump at 0.3 s", {"axle": "front", "load": "full"},
          {"type": "half_sine", "speed": 5.0, "start_time": 0.3}),
         ("paper front full, bump 0.3 m ahead", {"axle": "front", "load": "full"},
          {"type": "half_sine", "speed": 5.0, "start": 0.3}),
         ("field rear empty, sine 2 Hz 5 cm", {"axle": "rear", "load": "empty", "plant": "field"},
          {"type": "sine", "frequency": 2.0, "amplitude": 0.05}),
         ("paper rear empty, sine 3 Hz 3 cm", {"axle": "rear", "load": "empty"},
          {"type": "sine", "frequency": 3.0, "amplitude": 0.03}),
         ("paper rear empty, bump at 0.3 s, 3 m/s", {"axle": "rear", "load": "empty"},
          {"type": "half_sine", "speed": 3.0, "start_time": 0.3}))
SETTINGS = ((1, 0.01), (1, 0.1), (1, 1.0), (3, 0.1), (5, 0.1), (8, 0.1))
"""(iterations, regularisation) of the fast MPC."""


def episode(env_kwargs: dict, road: dict, **mpc_kwargs) -> tuple[float, np.ndarray]:
    """One 1 s episode: (return, whole-call times per step after the first [ms])."""
    import gymnasium as gym

    from hps_gym.optimal import MPC

    env = gym.make("HPSQuarterCar-v0", duration=1.0, **env_kwargs)
    mpc = MPC(env, horizon=20, preview=True, **mpc_kwargs)
    obs, _ = env.reset(seed=0, options={"road": road})
    total, done = 0.0, False
    while not done:
        a, _ = mpc.predict(obs)
        obs, r, terminated, truncated, _ = env.step(a)
        total, done = total + float(r), terminated or truncated
    return total, np.asarray(mpc.step_times[1:]) * 1e3


def main() -> int:
    print("| episode | IPOPT return | " + " | ".join(
        f"SQP {it} it, reg {reg:g}: return (p50 ms)" for it, reg in SETTINGS) + " |")
    print("|---|---|" + "---|" * len(SETTINGS))
    for name, kw, road in CASES:
        j_ref, _ = episode(kw, road, solver="ipopt", compiled=True)
        cells = []
        for it, reg in SETTINGS:
            j, t = episode(kw, road, solver="sqp", iterations=it, regularisation=reg)
            cells.append(f"{j:.2f} ({100 * (j - j_ref) / abs(j_ref):+.1f} %; "
                         f"{np.median(t):.1f})")
        print(f"| {name} | {j_ref:.2f} | " + " | ".join(cells) + " |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
