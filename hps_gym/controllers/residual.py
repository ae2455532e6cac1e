"""Residual control over a classical law: ``a = clip(base(obs) + scale * r(obs), -1, 1)``.

A residual policy corrects a tuned law instead of replacing it (Silver et al. 2018,
Johannink et al. 2019): the law ``base`` gives its opening, a learned correction
``r`` in [-1, 1] is scaled by ``scale`` and added, and the sum is clipped into the
valve's range. With ``r = 0`` the policy *is* the law, action for action.

This module is numpy only (no torch, nothing of ``agents/``): the training code wraps
its envs with :func:`residual_action`, and the exported numpy agents
(``agents.pretrained``) combine their network with the law through
:class:`ResidualLaw`.

Only laws whose command depends on the observation alone can be the base of a shipped
residual agent: the on-off laws (:data:`OBSERVATION_ONLY_LAWS`). The continuous laws
(skyhook, groundhook, hybrid) scale their force by the car's exact mass and gas
stiffness, which an agent serving several axles and payloads does not get
(:func:`check_base`).

>>> import numpy as np
>>> law = ResidualLaw.from_spec({"law": "mixed_sh_add", "scale": 0.5,
...     "gains": {"crossover_hz": 1.4622, "on_action": -0.2294, "off_action": 0.7443}},
...     {"plant": "paper"})
>>> obs = np.zeros((2, 6), np.float32)
>>> bool(np.array_equal(law.predict(obs)[0], law.base.predict(obs)[0]))
True
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from hps_gym.controllers.base import Controller
from hps_gym.controllers.registry import make_controller

__all__ = ["OBSERVATION_ONLY_LAWS", "ResidualLaw", "base_actions", "check_base",
           "residual_action", "resolved_gains"]

OBSERVATION_ONLY_LAWS: tuple[str, ...] = (
    "passive", "skyhook_on_off", "groundhook_on_off", "add", "mixed_sh_add")
"""Laws whose action is a function of the observation alone (the same for every axle,
payload and tire of a plant): they can be the base of a residual agent that serves
several cars. The continuous laws scale by each car's mass and stiffness."""


def check_base(law: str) -> None:
    """Raise ``ValueError`` unless ``law`` can be the base of a residual policy.

    Args:
        law: A controller key (:data:`hps_gym.controllers.CONTROLLERS`).
    """
    if law not in OBSERVATION_ONLY_LAWS:
        raise ValueError(f"residual base law {law!r} is not one of "
                         f"{list(OBSERVATION_ONLY_LAWS)} (laws whose command depends on the "
                         "observation alone; the continuous laws need each car's exact "
                         "mass and gas stiffness)")


def resolved_gains(law: str, env: Any = None,
                   gains: Mapping[str, float] | None = None) -> dict[str, float]:
    """The law's gains as it would run on ``env``: the plant's tuned file, then ``gains``.

    Args:
        law: A controller key.
        env: Env keywords (or an env) naming the plant.
        gains: Gains to override the file's.

    Returns:
        Every gain of the law (its ``gains`` property), as plain floats.
    """
    ctrl = make_controller(law, env, **dict(gains or {}))
    return {k: float(v) for k, v in ctrl.gains.items()}


def base_actions(base: Controller, obs: np.ndarray) -> np.ndarray:
    """The law's normalised actions (N,) float64 for raw observations (N, n_obs).

    The same value the law's ``predict`` returns (float32), as float64.
    """
    a, _ = base.predict(np.asarray(obs).reshape(len(obs), -1))
    return np.asarray(a, dtype=np.float32).reshape(-1).astype(np.float64)


def residual_action(base: np.ndarray, residual: np.ndarray, scale: float) -> np.ndarray:
    """``clip(base + scale * residual, -1, 1)`` as float32 (N, 1).

    Args:
        base: The law's actions (N,) or (N, 1).
        residual: The correction in [-1, 1], (N,) or (N, 1).
        scale: The correction's full scale (action units).
    """
    b = np.asarray(base, dtype=np.float64).reshape(-1)
    r = np.asarray(residual, dtype=np.float64).reshape(-1)
    return np.clip(b + float(scale) * r, -1.0, 1.0).astype(np.float32).reshape(-1, 1)


class ResidualLaw:
    """A law plus a scaled correction, with SB3's ``predict``.

    Args:
        base: The classical law (any :class:`~hps_gym.controllers.base.Controller`).
        residual: Raw observations (N, n_obs) -> corrections (N,) or (N, 1) in [-1, 1];
            None: no correction (the law itself).
        scale: The correction's full scale.
    """

    def __init__(self, base: Controller, residual: Callable[[np.ndarray], np.ndarray] | None,
                 scale: float) -> None:
        if not scale >= 0.0:
            raise ValueError(f"scale={scale!r} must be >= 0")
        self.base = base
        self.residual = residual
        self.scale = float(scale)

    @classmethod
    def from_spec(cls, spec: Mapping[str, Any], env: Any,
                  residual: Callable[[np.ndarray], np.ndarray] | None = None) -> ResidualLaw:
        """Build from a plain spec ``{law, scale, gains}`` for an env (keywords).

        Raises:
            ValueError: a base law that is not observation-only (:func:`check_base`).
        """
        check_base(str(spec["law"]))
        base = make_controller(str(spec["law"]), env, **dict(spec.get("gains") or {}))
        return cls(base, residual, float(spec["scale"]))

    def corrections(self, obs: np.ndarray) -> np.ndarray:
        """The correction (N,) in [-1, 1] (zeros without a residual)."""
        if self.residual is None:
            return np.zeros(len(obs))
        return np.asarray(self.residual(obs), dtype=np.float64).reshape(-1)

    def predict(self, observation: Any, state: Any = None, episode_start: Any = None,
                deterministic: bool = True) -> tuple[np.ndarray, Any]:
        """SB3-style: one observation (n_obs,) -> (1,), a batch (N, n_obs) -> (N, 1)."""
        obs = np.asarray(observation)
        single = obs.ndim == 1
        batch = obs.reshape(1, -1) if single else obs
        a = residual_action(base_actions(self.base, batch), self.corrections(batch), self.scale)
        return (a[0] if single else a), state
