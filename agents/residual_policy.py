"""An exported residual agent: a network's correction added to the tuned law it corrects.

:class:`ResidualExportedPolicy` is what :func:`agents.pretrained.load_exported` returns for
an ``agent.yml`` with a ``residual`` section (``agents.pretrained`` re-exports it). A law
that reads the car's parameters (:func:`hps_gym.controllers.residual.bound_to_car`) is
bound to each car the agent drives with :meth:`ResidualExportedPolicy.for_env`, as is a
half-truck agent's per-strut law (:func:`residual_law`).
"""

from __future__ import annotations

import copy
import dataclasses
from collections.abc import Mapping
from typing import Any

import numpy as np

from .exported_policy import ExportedPolicy

__all__ = ["ResidualExportedPolicy", "residual_law"]


def residual_law(spec: Mapping[str, Any], env: Any, env_id: str | None = None) -> Any:
    """The residual spec's law (no correction yet) for an env or its keywords: the quarter
    car's law (:meth:`hps_gym.controllers.residual.ResidualLaw.from_spec`), or for
    ``HPSHalfTruck-v0`` the law on each strut
    (:func:`hps_gym.half_truck.controllers.residual_over`)."""
    from hps_gym import HALF_TRUCK_ENV_ID

    env = dict(env) if isinstance(env, Mapping) else env
    if env_id == HALF_TRUCK_ENV_ID:
        from hps_gym.half_truck.controllers import residual_over

        return residual_over(spec, env)
    from hps_gym.controllers.residual import ResidualLaw

    return ResidualLaw.from_spec(spec, env)


class ResidualExportedPolicy(ExportedPolicy):
    """An exported residual agent: its network's correction added to the law it corrects.

    ``predict`` returns ``clip(law(obs) + scale * net(obs), -1, 1)``
    (:mod:`hps_gym.controllers.residual`); the law (key, every gain, the scale) is stored
    in ``agent.yml`` under ``residual``, so the agent is self-contained.

    Args:
        *args: :class:`ExportedPolicy`'s.
        residual: ``{law, scale, gains}``.
        **kwargs: :class:`ExportedPolicy`'s.
    """

    def __init__(self, *args: Any, residual: dict[str, Any], **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self.residual_spec = dict(residual)
        self.law = residual_law(self.residual_spec, self.env_kwargs, self.meta.get("env_id"))

    @property
    def plants(self) -> tuple[str, ...]:
        """The plant it is made for: its law's gains are that plant's (a specialist)."""
        return (str(self.env_kwargs.get("plant", "paper")),)

    def for_env(self, env: Any) -> ResidualExportedPolicy:
        """This agent driving the car of ``env``: a law bound to the car (skyhook,
        groundhook, hybrid: :func:`hps_gym.controllers.residual.bound_to_car`; a
        half-truck's per-strut law) is rebuilt for that car's parameters, with its gains
        and scale; the network is shared, the observation history is the copy's own. An
        on-off base: the agent itself. Env keywords (a mapping) are read over the agent's
        own (its plant and observation)."""
        if not self.law.bound:
            return self
        if isinstance(env, Mapping):
            env = {**self.env_kwargs, **env}
        bound = copy.copy(self)
        bound.new_history()
        bound.law = self.law.for_env(env)
        return bound

    def describe(self) -> Any:
        """:meth:`ExportedPolicy.describe`, its ``observes`` naming the law it corrects
        and, for a law bound to the car, what that law knows."""
        d = super().describe()
        return dataclasses.replace(d, observes=f"{d.observes}; {self.law.phrase}")

    def correction(self, observation: np.ndarray, episode_start: Any = None) -> np.ndarray:
        """The network's correction in [-1, 1] (before ``scale``), (n_valves,) or
        (n, n_valves); with frame stacking the network sees the history, the law the
        current observation."""
        return super().predict(observation, episode_start=episode_start)[0]

    def predict(self, observation: np.ndarray, state: Any = None, episode_start: Any = None,
                deterministic: bool = True) -> tuple[np.ndarray, None]:
        """The law plus the scaled correction (SB3's signature, as :class:`ExportedPolicy`)."""
        from hps_gym.controllers.residual import base_actions, residual_action

        obs = np.asarray(observation)
        single = obs.ndim == 1
        batch = obs.reshape(1, -1) if single else obs
        y = residual_action(base_actions(self.law.base, batch),
                            self.correction(batch, episode_start), self.law.scale)
        return (y[0] if single else y), None
