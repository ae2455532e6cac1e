"""Skyhook and groundhook: hang the body from the sky, or the axle from the ground.

Four laws, one class each: two-state (hard where the semi-active damper can give the
ideal force, soft elsewhere) and continuous (the clipped ideal force, through the
orifice law) skyhook (Karnopp, Crosby & Harwood 1974, ASME J. Eng. Ind. 96(2)) and
groundhook (Valasek, Novak, Sika & Vaculin 1997, "Extended ground-hook").
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from hps_gym.controllers.base import Controller
from hps_gym.controllers.strut import Sensors

__all__ = ["Groundhook", "GroundhookOnOff", "OnOffLaw", "Skyhook", "SkyhookOnOff",
           "groundhook_force", "groundhook_on", "skyhook_force", "skyhook_on"]


def skyhook_on(v_body: Any, v_rel: Any) -> np.ndarray:
    """Two-state skyhook condition (Karnopp et al. 1974): hard when v_b v_rel > 0."""
    return np.asarray(v_body) * np.asarray(v_rel) > 0.0


def groundhook_on(v_axle: Any, v_rel: Any) -> np.ndarray:
    """Two-state groundhook condition (Valasek et al. 1997): hard when -v_a v_rel > 0."""
    return -np.asarray(v_axle) * np.asarray(v_rel) > 0.0


def skyhook_force(v_body: Any, v_rel: Any, c_sky: float) -> np.ndarray:
    """Clipped continuous skyhook force magnitude [N]: c_sky |v_b| where v_b v_rel > 0, else 0."""
    vb = np.asarray(v_body, dtype=np.float64)
    return np.where(skyhook_on(vb, v_rel), c_sky * np.abs(vb), 0.0)


def groundhook_force(v_axle: Any, v_rel: Any, c_gnd: float) -> np.ndarray:
    """Clipped continuous groundhook force magnitude [N]: c_gnd |v_a| where -v_a v_rel > 0."""
    va = np.asarray(v_axle, dtype=np.float64)
    return np.where(groundhook_on(va, v_rel), c_gnd * np.abs(va), 0.0)


class OnOffLaw(Controller):
    """A two-state law: the hard opening (``on_action``) where :meth:`on` holds, else the
    soft one (``off_action``); both from the gains file's section :attr:`key` unless given."""

    def __init__(self, env: Any = None, on_action: float | None = None,
                 off_action: float | None = None, gains_file: str | Path | None = None) -> None:
        super().__init__(env, gains_file)
        self.on_action = self._gain(self.key, "on_action", on_action)
        self.off_action = self._gain(self.key, "off_action", off_action)

    @property
    def gains(self) -> dict[str, float]:
        return {"on_action": self.on_action, "off_action": self.off_action}

    def on(self, s: Sensors) -> np.ndarray:
        """Where the hard opening applies (N,) bool."""
        raise NotImplementedError

    def actions(self, s: Sensors) -> np.ndarray:
        return np.where(self.on(s), self.on_action, self.off_action)


class SkyhookOnOff(OnOffLaw):
    """Two-state skyhook: hard when v_b v_rel > 0, else soft.

    Args:
        env: The env (see :class:`~hps_gym.controllers.base.Controller`).
        on_action, off_action: Openings of the two states; None reads the gains file.
    """

    key = "skyhook_on_off"
    label = "Skyhook on-off"

    def on(self, s: Sensors) -> np.ndarray:
        return skyhook_on(s.v_body, s.v_rel)


class GroundhookOnOff(OnOffLaw):
    """Two-state groundhook: hard when -v_a v_rel > 0, else soft.

    Args:
        env: The env (see :class:`~hps_gym.controllers.base.Controller`).
        on_action, off_action: Openings of the two states; None reads the gains file.
    """

    key = "groundhook_on_off"
    label = "Groundhook on-off"

    def on(self, s: Sensors) -> np.ndarray:
        return groundhook_on(s.v_axle, s.v_rel)


class Skyhook(Controller):
    """Clipped (linear-approximation) continuous skyhook.

    The ideal damper would hang the body from the sky, F = -c_sky v_b; a semi-active
    damper can give that force only when v_b v_rel > 0. The law asks for
    |F| = c_sky |v_b| there, else 0 (the softest opening), c_sky = zeta 2 sqrt(k_gas m_b),
    mapped through the orifice law.

    Args:
        env: The env (see :class:`~hps_gym.controllers.base.Controller`).
        zeta: Skyhook damping ratio; None reads the gains file.
    """

    key = "skyhook_continuous"
    label = "Skyhook"

    def __init__(self, env: Any = None, zeta: float | None = None,
                 gains_file: str | Path | None = None) -> None:
        super().__init__(env, gains_file)
        self.zeta = self._gain(self.key, "zeta", zeta)
        self.c_sky = self.zeta * self.model.c_body
        """Skyhook coefficient c_sky [N s/m]."""

    @property
    def gains(self) -> dict[str, float]:
        return {"zeta": self.zeta}

    def actions(self, s: Sensors) -> np.ndarray:
        force = skyhook_force(s.v_body, s.v_rel, self.c_sky)
        return self.model.action(self.model.area_for_force(force, s.v_rel))


class Groundhook(Controller):
    """Clipped continuous groundhook, the road-holding counterpart of skyhook.

    The damper should hang the axle from the ground, F_axle = -c_gnd v_a, possible when
    -v_a v_rel > 0: |F| = c_gnd |v_a| there, else 0, c_gnd = zeta 2 sqrt((k_t + k_gas) m_a).

    Args:
        env: The env (see :class:`~hps_gym.controllers.base.Controller`).
        zeta: Groundhook damping ratio; None reads the gains file.
    """

    key = "groundhook"
    label = "Groundhook"

    def __init__(self, env: Any = None, zeta: float | None = None,
                 gains_file: str | Path | None = None) -> None:
        super().__init__(env, gains_file)
        self.zeta = self._gain(self.key, "zeta", zeta)
        self.c_gnd = self.zeta * self.model.c_wheel
        """Groundhook coefficient c_gnd [N s/m]."""

    @property
    def gains(self) -> dict[str, float]:
        return {"zeta": self.zeta}

    def actions(self, s: Sensors) -> np.ndarray:
        force = groundhook_force(s.v_axle, s.v_rel, self.c_gnd)
        return self.model.action(self.model.area_for_force(force, s.v_rel))
