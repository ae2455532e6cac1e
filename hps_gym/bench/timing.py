"""The timed step loop shared by the single-env measurements."""

from __future__ import annotations

import time
from collections.abc import Sequence
from typing import Any

__all__ = ["time_steps"]


def time_steps(env: Any, actions: Sequence[Any], n: int) -> tuple[float, float]:
    """Wall and CPU seconds per step of ``env`` over ``n`` steps.

    The env is reset with seed 0 first and again whenever an episode ends, so the
    figure includes the reset cost a training loop pays.

    Args:
        env: A Gymnasium env (``step`` and ``reset``).
        actions: Pre-generated actions, used in turn.
        n: Number of steps timed.

    Returns:
        ``(wall, cpu)`` seconds per step (CPU: this process, all threads).
    """
    env.reset(seed=0)
    step, reset = env.step, env.reset
    k = len(actions)
    t0, c0 = time.perf_counter(), time.process_time()
    for i in range(n):
        _, _, terminated, truncated, _ = step(actions[i % k])
        if terminated or truncated:
            reset()
    return (time.perf_counter() - t0) / n, (time.process_time() - c0) / n
