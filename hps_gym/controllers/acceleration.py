"""Acceleration-driven damping: ADD and mixed skyhook-ADD (Savaresi et al.)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from hps_gym.controllers.hooks import OnOffLaw, skyhook_on
from hps_gym.controllers.strut import Sensors

__all__ = ["ADD", "MixedSHADD", "add_on", "mixed_sh_add_low", "mixed_sh_add_on"]


def add_on(body_acc: Any, v_rel: Any) -> np.ndarray:
    """Acceleration-driven damper condition (Savaresi et al. 2005): hard when a_b v_rel > 0."""
    return np.asarray(body_acc) * np.asarray(v_rel) > 0.0


def mixed_sh_add_low(body_acc: Any, v_body: Any, alpha: float) -> np.ndarray:
    """Mixed SH-ADD's switch: a_b^2 - alpha^2 v_b^2 <= 0, body motion dominated by
    frequencies below the crossover alpha [rad/s]."""
    a = np.asarray(body_acc)
    vb = np.asarray(v_body)
    return a * a - alpha * alpha * vb * vb <= 0.0


def mixed_sh_add_on(body_acc: Any, v_body: Any, v_rel: Any, alpha: float) -> np.ndarray:
    """Mixed SH-ADD condition (Savaresi & Spelta 2007).

    Where :func:`mixed_sh_add_low` holds the skyhook rule applies, elsewhere the ADD rule.
    """
    return np.where(mixed_sh_add_low(body_acc, v_body, alpha), skyhook_on(v_body, v_rel),
                    add_on(body_acc, v_rel))


class ADD(OnOffLaw):
    """Acceleration-driven damper (Savaresi, Silani & Bittanti 2005, ASME JDSMC 127(2)).

    The comfort-optimal two-state law without road preview: the damper's
    acceleration contribution -c v_rel / m_b opposes the body acceleration
    exactly when a_b v_rel > 0, so the damper is hard then and soft otherwise.

    Args:
        env: The env (see :class:`~hps_gym.controllers.base.Controller`).
        on_action, off_action: Openings of the two states; None reads the gains file.
    """

    key = "add"
    label = "ADD"

    def on(self, s: Sensors) -> np.ndarray:
        return add_on(s.body_acc, s.v_rel)


class MixedSHADD(OnOffLaw):
    """Mixed skyhook-ADD (Savaresi & Spelta 2007, ASME JDSMC 129(4)).

    Skyhook is near-optimal around the body resonance, ADD above it; the law
    picks per sample with the one-bit frequency selector a_b^2 - alpha^2 v_b^2:
    <= 0 (low-frequency body motion) uses the skyhook rule, > 0 the ADD rule,
    alpha = 2 pi ``crossover_hz``.

    Args:
        env: The env (see :class:`~hps_gym.controllers.base.Controller`).
        crossover_hz: Crossover frequency [Hz]; None reads the gains file.
        on_action, off_action: Openings of the two states; None reads the gains file.
    """

    key = "mixed_sh_add"
    label = "Mixed SH-ADD"

    def __init__(self, env: Any = None, crossover_hz: float | None = None,
                 on_action: float | None = None, off_action: float | None = None,
                 gains_file: str | Path | None = None) -> None:
        super().__init__(env, on_action, off_action, gains_file)
        self.crossover_hz = self._gain(self.key, "crossover_hz", crossover_hz)
        self.alpha = 2.0 * math.pi * self.crossover_hz

    @property
    def gains(self) -> dict[str, float]:
        return {"crossover_hz": self.crossover_hz, "on_action": self.on_action,
                "off_action": self.off_action}

    def on(self, s: Sensors) -> np.ndarray:
        return mixed_sh_add_on(s.body_acc, s.v_body, s.v_rel, self.alpha)
