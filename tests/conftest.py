"""Shared test fixtures."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest


@pytest.fixture
def sensor_obs() -> Callable[..., np.ndarray]:
    """``make(n, seed)``: random raw observations of the sensors + strut pressure env
    (7 entries, each at its typical size)."""
    scale = np.array([0.05, 0.3, 3.0, 20.0, 1.0, 0.3, 8.0])

    def make(n: int = 64, seed: int = 0) -> np.ndarray:
        rng = np.random.default_rng(seed)
        return (rng.standard_normal((n, 7)) * scale).astype(np.float32)

    return make
