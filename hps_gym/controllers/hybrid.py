"""Hybrid skyhook-groundhook (Ahmadian, Song & Reichert 2004, Shock Vib. 11)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from hps_gym.controllers.base import Controller
from hps_gym.controllers.hooks import groundhook_force, skyhook_force
from hps_gym.controllers.strut import Sensors

__all__ = ["Hybrid", "hybrid_force"]


def hybrid_force(v_body: Any, v_axle: Any, v_rel: Any, gain: float, alpha: float) -> np.ndarray:
    """Hybrid skyhook-groundhook force magnitude [N] (Ahmadian et al. 2004).

    F = G (alpha sigma_sky + (1 - alpha) sigma_gnd), sigma_sky = v_b if v_b v_rel > 0
    else 0, sigma_gnd = -v_a if -v_a v_rel > 0 else 0; both nonzero terms share
    the sign of v_rel, so |F| = G (alpha |sigma_sky| + (1 - alpha) |sigma_gnd|).
    """
    sky = skyhook_force(v_body, v_rel, 1.0)
    gnd = groundhook_force(v_axle, v_rel, 1.0)
    return gain * (alpha * sky + (1.0 - alpha) * gnd)


class Hybrid(Controller):
    """Hybrid skyhook-groundhook.

    |F| = G (alpha sigma_sky + (1 - alpha) sigma_gnd), see :func:`hybrid_force`;
    alpha = 1 is skyhook, alpha = 0 groundhook; G = zeta 2 sqrt(k_gas m_b).

    Args:
        env: The env (see :class:`~hps_gym.controllers.base.Controller`).
        zeta: Gain as a body damping ratio; None reads the gains file.
        alpha: Skyhook share in [0, 1]; None reads the gains file.
    """

    key = "hybrid"
    label = "Hybrid SH-GH"

    def __init__(self, env: Any = None, zeta: float | None = None, alpha: float | None = None,
                 gains_file: str | Path | None = None) -> None:
        super().__init__(env, gains_file)
        self.zeta = self._gain("hybrid", "zeta", zeta)
        self.alpha = self._gain("hybrid", "alpha", alpha)
        self.gain = self.zeta * self.model.c_body

    @property
    def gains(self) -> dict[str, float]:
        return {"zeta": self.zeta, "alpha": self.alpha}

    def actions(self, s: Sensors) -> np.ndarray:
        force = hybrid_force(s.v_body, s.v_axle, s.v_rel, self.gain, self.alpha)
        return self.model.action(self.model.area_for_force(force, s.v_rel))
