"""Car-steps per second of the native vector env, next to the bare physics call."""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Iterable

import numpy as np

__all__ = ["VECTOR_SIZES", "bench_vector", "bench_vector_size"]

VECTOR_SIZES = (1, 4, 16, 64, 256, 1024, 4096, 16384)
"""Numbers of cars the vector env is timed with by default."""


def bench_vector_size(n: int, steps: int, repeats: int = 2) -> dict[str, float]:
    """Car-steps/s of ``HPSQuarterCarVectorEnv(num_envs=n)`` and of its physics kernel.

    The env runs ``repeats`` episodes of ``steps`` steps after three warm-up steps
    (every car autoresets at the end of each) and keeps the best; the physics
    comparison advances the same cars over ``steps`` control steps from rest with
    the passive valve command, through the kernel the env uses (serial or parallel).

    Args:
        n: Number of cars.
        steps: Steps per timed episode.
        repeats: Timed episodes (the best is kept).

    Returns:
        ``n``, ``threads`` (kernel chunks, 1 when serial), ``env_cps`` and
        ``kernel_cps`` (car-steps per second), ``cpu_ns`` (process CPU nanoseconds
        per car-step of the env) and ``step_ms`` (wall milliseconds per env step).
    """
    from hps_gym import physics
    from hps_gym.envs import core
    from hps_gym.envs.vector import HPSQuarterCarVectorEnv

    env = HPSQuarterCarVectorEnv(num_envs=n)
    rng = np.random.default_rng(0)
    acts = [rng.uniform(-1, 1, (n, 1)).astype(np.float32) for _ in range(8)]
    env.reset(seed=0)
    for k in range(3):
        env.step(acts[k])
    best = (math.inf, 0.0)
    for _ in range(repeats):
        env.reset(seed=0)
        t0, c0 = time.perf_counter(), time.process_time()
        for k in range(steps):
            env.step(acts[k % 8])
        best = min(best, (time.perf_counter() - t0, time.process_time() - c0))
    dt, dc = best
    c = env._core
    state, t = np.zeros_like(c.state), np.zeros_like(c.t)
    area = np.full_like(c.area, c.a_center)
    args = (c.pv, state, t, c.cfg[core.Cfg.H], int(c.cfg[core.Cfg.NSUB]), area, area.copy(),
            c.cfg[core.Cfg.ALPHA], c.cfg[core.Cfg.MAXDA], c.kinds, c.rps, c.prof)
    kernel = physics.advance_parallel if c.parallel else physics.advance
    extra = (c.n_chunks,) if c.parallel else ()
    kernel(*args, *extra)
    state[:], t[:] = 0.0, 0.0
    step_dt = float(c.cfg[core.Cfg.DT])
    t0 = time.perf_counter()
    for k in range(steps):
        kernel(*args, *extra)
        t[:] = (k + 1) * step_dt
    dk = time.perf_counter() - t0
    return {"n": n, "threads": c.n_chunks if c.parallel else 1,
            "env_cps": n * steps / dt, "kernel_cps": n * steps / dk,
            "cpu_ns": dc / (n * steps) * 1e9, "step_ms": dt / steps * 1e3}


def bench_vector(sizes: Iterable[int], steps: int, repeats: int = 2,
                 on_row: Callable[[dict[str, float]], None] | None = None
                 ) -> list[dict[str, float]]:
    """:func:`bench_vector_size` for each number of cars, in order.

    Args:
        sizes: Numbers of cars.
        steps: Steps per timed episode.
        repeats: Timed episodes per size.
        on_row: Called with each row as soon as it is measured (progress output).

    Returns:
        One row per size.
    """
    rows = []
    for n in sizes:
        rows.append(bench_vector_size(n, steps, repeats))
        if on_row is not None:
            on_row(rows[-1])
    return rows
