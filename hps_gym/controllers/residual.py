"""Residual control over a classical law: ``a = clip(base(obs) + scale * r(obs), -1, 1)``.

A residual policy corrects a tuned law instead of replacing it (Silver et al. 2018,
Johannink et al. 2019): the law ``base`` gives its opening, a learned correction
``r`` in [-1, 1] is scaled by ``scale`` and added, and the sum is clipped into the
valve's range. With ``r = 0`` the policy *is* the law, action for action.

This module is numpy only (no torch, nothing of ``agents/``): the training code wraps
its envs with :func:`residual_action`, and the exported numpy agents
(``agents.pretrained``) combine their network with the law through
:class:`ResidualLaw`.

Any classical law can be the base. The on-off laws (:data:`OBSERVATION_ONLY_LAWS`)
command from the observation alone, the same for every axle, payload and tire of a
plant, so one residual agent over such a law serves every car as it is. The continuous
laws (skyhook, groundhook, hybrid) scale their force by the car's exact mass and gas
stiffness and invert the car's own orifice law, as they do when they run alone: a
residual over one of them is *bound* to the car it drives (:meth:`ResidualLaw.for_env`
builds its law for that car, with the same gains and scale), and it knows what that law
knows (:func:`bound_to_car`).

>>> import numpy as np
>>> law = ResidualLaw.from_spec({"law": "mixed_sh_add", "scale": 0.5,
...     "gains": {"crossover_hz": 1.4622, "on_action": -0.2294, "off_action": 0.7443}},
...     {"plant": "paper"})
>>> obs = np.zeros((2, 6), np.float32)
>>> bool(np.array_equal(law.predict(obs)[0], law.base.predict(obs)[0]))
True
"""

from __future__ import annotations

from collections.abc import Callable, Hashable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from hps_gym.controllers.base import Controller
from hps_gym.controllers.registry import make_controller

__all__ = ["OBSERVATION_ONLY_LAWS", "QUARTER_CAR", "LawFamily", "ResidualLaw", "base_actions",
           "bound_to_car", "check_base", "quarter_car_key", "residual_action",
           "resolved_gains"]

OBSERVATION_ONLY_LAWS: tuple[str, ...] = (
    "passive", "skyhook_on_off", "groundhook_on_off", "add", "mixed_sh_add")
"""Laws whose action is a function of the observation alone (the same for every axle,
payload and tire of a plant): they can be the base of a residual agent that serves
several cars. The continuous laws scale by each car's mass and stiffness."""


def bound_to_car(law: str) -> bool:
    """True if ``law`` reads the car's parameters (mass, gas stiffness, orifice law): a
    residual over it is built for each car it drives (:meth:`ResidualLaw.for_env`)."""
    return law not in OBSERVATION_ONLY_LAWS


def quarter_car_key(env: Any) -> Hashable:
    """What a quarter-car law reads of ``env`` (an env, its config or keywords): its
    :meth:`~hps_gym.config.EnvConfig.car` (equal keys, equal laws)."""
    from hps_gym.controllers.strut import find_config

    return find_config(env).car()


@dataclass(frozen=True)
class LawFamily:
    """How a residual's base law is built for a car, and what it reads of the car.

    Attributes:
        make: ``make(law, env, **gains)`` -> the base law for the car of ``env``.
        car: ``car(env)`` -> what the base reads of ``env`` (hashable; equal for cars
            whose laws are equal).
        reads: What a law bound to the car reads of it, in words.
        per_car: Whether every law of the family is bound to the car (else only those of
            :func:`bound_to_car`).
    """

    make: Callable[..., Any]
    car: Callable[[Any], Hashable]
    reads: str
    per_car: bool = False


QUARTER_CAR = LawFamily(make_controller, quarter_car_key, "the exact plant, axle and payload")
"""The quarter car's laws (:func:`~hps_gym.controllers.registry.make_controller`)."""


def check_base(law: str) -> None:
    """Raise ``ValueError`` unless ``law`` is a classical law a residual can correct.

    Args:
        law: A controller key (:data:`hps_gym.controllers.CONTROLLERS`).
    """
    from hps_gym.controllers import CONTROLLERS

    laws = [k for k in CONTROLLERS if k != "best_passive"]
    if law not in laws:
        raise ValueError(f"residual base law {law!r} is not one of {laws}")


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
    """The law's normalised actions as float64 for raw observations (N, n_obs): (N,) for a
    law of one valve, (N, n_valves) for a law of several (the half-truck's per-strut laws).

    The same value the law's ``predict`` returns (float32), as float64.
    """
    a, _ = base.predict(np.asarray(obs).reshape(len(obs), -1))
    a = np.asarray(a, dtype=np.float32).reshape(len(obs), -1).astype(np.float64)
    return a[:, 0] if a.shape[1] == 1 else a


def residual_action(base: np.ndarray, residual: np.ndarray, scale: float) -> np.ndarray:
    """``clip(base + scale * residual, -1, 1)`` as float32 (N, n_valves).

    Args:
        base: The law's actions (N,) or (N, n_valves).
        residual: The correction in [-1, 1]: one per valve ((N,), (N, n_valves) or flat),
            or one per car ((N,) or (N, 1)) for every valve.
        scale: The correction's full scale (action units).
    """
    b = np.asarray(base, dtype=np.float64)
    b = b.reshape(len(b), -1)
    r = np.broadcast_to(np.asarray(residual, dtype=np.float64).reshape(len(b), -1), b.shape)
    return np.clip(b + float(scale) * r, -1.0, 1.0).astype(np.float32)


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
        self.spec: dict[str, Any] | None = None
        """``{law, scale, gains}`` when built by :meth:`from_spec` (what :meth:`for_env`
        rebuilds from)."""
        self.family: LawFamily = QUARTER_CAR
        """How the base is built for a car and what it reads of it (:meth:`for_env`)."""

    @classmethod
    def from_spec(cls, spec: Mapping[str, Any], env: Any,
                  residual: Callable[[np.ndarray], np.ndarray] | None = None,
                  family: LawFamily = QUARTER_CAR) -> ResidualLaw:
        """Build from a plain spec ``{law, scale, gains}`` for an env (keywords).

        Args:
            spec: The law's key, the correction's scale and the law's gains.
            env: The env (or its keywords) the law drives.
            residual: The correction (None: the law itself).
            family: What builds the base law (:data:`QUARTER_CAR`; the half-truck's
                per-strut laws: ``hps_gym.half_truck.controllers.PER_STRUT``).

        Raises:
            ValueError: an unknown base law (:func:`check_base`).
        """
        check_base(str(spec["law"]))
        base = family.make(str(spec["law"]), env, **dict(spec.get("gains") or {}))
        law = cls(base, residual, float(spec["scale"]))
        law.spec = {"law": str(spec["law"]), "scale": float(spec["scale"]),
                    "gains": dict(spec.get("gains") or {})}
        law.family = family
        return law

    @property
    def bound(self) -> bool:
        """Whether :meth:`for_env` rebuilds the law for each car: a law that reads the car
        (:func:`bound_to_car`, or every law of a :attr:`LawFamily.per_car` family)."""
        return self.spec is not None and (self.family.per_car
                                          or bound_to_car(self.spec["law"]))

    def car(self, env: Any) -> Hashable:
        """What this law reads of ``env``'s car (:attr:`LawFamily.car`)."""
        return self.family.car(env)

    @property
    def phrase(self) -> str:
        """"a residual over <law>", and what the law reads of the car when it is bound."""
        text = f"a residual over {self.base.label}"
        return text + (f" (which reads {self.family.reads})" if self.bound else "")

    def for_env(self, env: Any) -> ResidualLaw:
        """The same law, gains, scale and correction, built for the car of ``env`` (an env,
        vector env, EnvConfig or env keywords) when it is :attr:`bound`; else this law."""
        if not self.bound:
            return self
        assert self.spec is not None
        return ResidualLaw.from_spec(self.spec, env, self.residual, self.family)

    def corrections(self, obs: np.ndarray) -> np.ndarray:
        """The correction in [-1, 1], (N,) or flat (N * n_valves,) (zeros (N,) without a
        residual)."""
        if self.residual is None:
            return np.zeros(len(obs))
        return np.asarray(self.residual(obs), dtype=np.float64).reshape(-1)

    def predict(self, observation: Any, state: Any = None, episode_start: Any = None,
                deterministic: bool = True) -> tuple[np.ndarray, Any]:
        """SB3-style: one observation (n_obs,) -> (n_valves,), a batch (N, n_obs) ->
        (N, n_valves)."""
        obs = np.asarray(observation)
        single = obs.ndim == 1
        batch = obs.reshape(1, -1) if single else obs
        a = residual_action(base_actions(self.base, batch), self.corrections(batch), self.scale)
        return (a[0] if single else a), state
