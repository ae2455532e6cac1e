"""Shared test fixtures."""

from __future__ import annotations

import os
from collections.abc import Callable, Iterator

import numpy as np
import pytest


@pytest.fixture(autouse=True, scope="session")
def _sb3_logs_in_pytest_tmp(tmp_path_factory: pytest.TempPathFactory) -> Iterator[None]:
    """SB3 makes a log folder for every ``learn`` without a logger (``SB3_LOGDIR``, else
    a new ``SB3-<time>`` folder in the system's temporary folder): the tests' go in
    pytest's own temporary folder."""
    old = os.environ.get("SB3_LOGDIR")
    os.environ["SB3_LOGDIR"] = str(tmp_path_factory.mktemp("sb3"))
    yield
    if old is None:
        os.environ.pop("SB3_LOGDIR", None)
    else:
        os.environ["SB3_LOGDIR"] = old


@pytest.fixture
def sensor_obs() -> Callable[..., np.ndarray]:
    """``make(n, seed)``: random raw observations of the sensors + strut pressure env
    (7 entries, each at its typical size)."""
    scale = np.array([0.05, 0.3, 3.0, 20.0, 1.0, 0.3, 8.0])

    def make(n: int = 64, seed: int = 0) -> np.ndarray:
        rng = np.random.default_rng(seed)
        return (rng.standard_normal((n, 7)) * scale).astype(np.float32)

    return make
