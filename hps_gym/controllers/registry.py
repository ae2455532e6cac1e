"""Every classical controller by key: one key, one class, one dict.

:data:`CONTROLLERS` maps each key (a column of the report, a name on the command line,
the section of its gains in the gains file) to its class; :func:`make_controller` builds
one for an env. Model-based control (:class:`hps_gym.optimal.MPC`) is not in it: it lives
a layer above, with the optimiser that imports these laws for its starts.
"""

from __future__ import annotations

from typing import Any

from hps_gym.controllers.acceleration import ADD, MixedSHADD
from hps_gym.controllers.base import Controller
from hps_gym.controllers.fixed import BestPassive, Passive
from hps_gym.controllers.hooks import Groundhook, GroundhookOnOff, Skyhook, SkyhookOnOff
from hps_gym.controllers.hybrid import Hybrid

__all__ = ["CLASSICAL", "CONTROLLERS", "CONTROLLER_KEYS", "classical_controllers",
           "make_controller"]

CONTROLLERS: dict[str, type[Controller]] = {
    cls.key: cls for cls in (Passive, BestPassive, SkyhookOnOff, Skyhook, Groundhook,
                             GroundhookOnOff, Hybrid, ADD, MixedSHADD)}
"""Key -> controller class."""
CONTROLLER_KEYS: tuple[str, ...] = tuple(CONTROLLERS)
"""Every key :func:`make_controller` accepts."""
CLASSICAL: tuple[str, ...] = (
    "passive", "best_passive", "skyhook_on_off", "skyhook_continuous", "groundhook", "hybrid",
    "add", "mixed_sh_add",
)
"""Keys of the classical controllers evaluated by default, in report order."""


def make_controller(key: str, env: Any = None, **kwargs: Any) -> Controller:
    """A classical controller by key (see :data:`CONTROLLERS`) for an env.

    Raises:
        KeyError: An unknown key (the message lists the valid ones).
    """
    if key not in CONTROLLERS:
        raise KeyError(f"unknown controller {key!r}; valid: {list(CONTROLLERS)}")
    return CONTROLLERS[key](env, **kwargs)


def classical_controllers(env: Any = None, keys: tuple[str, ...] = CLASSICAL,
                          gains_file: Any = None) -> dict[str, Controller]:
    """The classical controllers (default gains) for an env, keyed as :data:`CLASSICAL`."""
    return {k: make_controller(k, env, gains_file=gains_file) for k in keys}
