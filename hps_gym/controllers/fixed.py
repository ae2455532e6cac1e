"""Fixed openings: the paper's passive strut and the best fixed opening per axle."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from hps_gym.controllers.base import Controller
from hps_gym.controllers.strut import Sensors

__all__ = ["BestPassive", "Passive"]


class FixedOpening(Controller):
    """A controller that holds one normalised opening."""

    def __init__(self, env: Any = None, action: float = 0.0,
                 gains_file: str | Path | None = None) -> None:
        super().__init__(env, gains_file)
        self.action = float(action)

    @property
    def gains(self) -> dict[str, float]:
        return {"action": self.action}

    @property
    def diameter(self) -> float:
        """Orifice diameter of the fixed opening [m]."""
        return math.sqrt(4.0 * float(self.model.area(self.action)) / math.pi)

    def actions(self, s: Sensors) -> np.ndarray:
        return np.full(s.v_rel.shape, self.action)


class Passive(FixedOpening):
    """The paper's passive strut: the fixed 7.5 mm orifice (action 0), Long et al., Table II.

    Args:
        env: The env (see :class:`~hps_gym.controllers.base.Controller`).
    """

    key = "passive"
    label = "Passive (7.5 mm)"

    def __init__(self, env: Any = None, gains_file: str | Path | None = None) -> None:
        super().__init__(env, 0.0, gains_file)


class BestPassive(FixedOpening):
    """The best fixed opening of a plant and axle for the benchmark objective.

    A passive damper of optimal size (the classical benchmark a semi-active law
    must beat, e.g. Savaresi et al. 2010, "Semi-Active Suspension Control
    Design for Vehicles", ch. 3): the opening that maximises the env's default
    reward on the training roads, one per axle and the same full and empty (a
    fixed orifice cannot follow the payload). Found by
    ``scripts/tune_classical.py`` (bounded Brent over the valve's range); read
    from the gains file's ``best_passive.<axle>_action``.

    Args:
        env: The env (see :class:`~hps_gym.controllers.base.Controller`).
        action: Fixed normalised opening; None reads the gains file for the env's axle.
    """

    key = "best_passive"
    label = "Best fixed opening"

    def __init__(self, env: Any = None, action: float | None = None,
                 gains_file: str | Path | None = None) -> None:
        Controller.__init__(self, env, gains_file)
        self.action = self._gain("best_passive", f"{self.axle}_action", action)
