"""The base of every classical law: gains from the file, sensors by name, SB3's ``predict``."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from hps_gym.controllers.gains import GAIN_SCHEMA, load_gains
from hps_gym.controllers.strut import Sensors, find_config, observation_indices, strut_model

__all__ = ["Controller"]


class Controller:
    """Base class: a stateless law with SB3's ``predict`` over one or many observations.

    Args:
        env: The env it will drive (any wrapper, the vector env, its EnvConfig
            or a mapping of its keywords; None = the default env).
        gains_file: Gains YAML to read defaults from (None: the plant's package data file,
            :func:`hps_gym.controllers.gains.gains_path`).
    """

    key: str = "controller"
    """Short identifier (report columns, CLI names)."""
    label: str = "controller"
    """Human-readable name."""

    def __init__(self, env: Any = None, gains_file: str | Path | None = None) -> None:
        self.model = strut_model(env)
        self._idx = observation_indices(env)
        self._gains_file = gains_file
        config = find_config(env)
        self.plant = config.plant
        self.axle = config.axle

    def _gain(self, section: str, key: str, value: float | None) -> float:
        if value is not None:
            lo, hi = GAIN_SCHEMA[section][key]
            if not (math.isfinite(value) and lo <= value <= hi):
                raise ValueError(f"{key}={value!r} must lie in [{lo}, {hi}]")
            return float(value)
        return load_gains(self._gains_file, self.plant)[section][key]

    @property
    def gains(self) -> dict[str, float]:
        """The law's gains (for reports)."""
        return {}

    def sensors(self, obs: np.ndarray) -> Sensors:
        """Pick the laws' signals out of a batch of observations (N, n_obs)."""
        i = self._idx
        return Sensors(obs[:, i["deflection"]], obs[:, i["deflection_rate"]],
                       obs[:, i["body_acc"]], obs[:, i["body_vel_est"]])

    def actions(self, s: Sensors) -> np.ndarray:
        """Normalised actions (N,) for a batch of sensor readings."""
        raise NotImplementedError

    def predict(self, observation: Any, state: Any = None, episode_start: Any = None,
                deterministic: bool = True) -> tuple[np.ndarray, Any]:
        """SB3-style prediction for one observation (n_obs,) or a batch (N, n_obs).

        Returns:
            ``(action, state)``: action (1,) float32 for one observation, (N, 1)
            for a batch (discrete env: an index / (N,) indices); state is
            passed through (the laws keep none).
        """
        obs = np.asarray(observation, dtype=np.float64)
        single = obs.ndim == 1
        batch = obs.reshape(1, -1) if single else obs.reshape(-1, obs.shape[-1])
        a = self.model.to_env_action(self.actions(self.sensors(batch)))
        return (a[0] if single else a), state

    def __repr__(self) -> str:
        g = ", ".join(f"{k}={v:.4g}" for k, v in self.gains.items())
        return f"{type(self).__name__}({g})"


