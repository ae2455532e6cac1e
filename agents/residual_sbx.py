"""Residual TD3 over a tuned law with SBX (JAX): the ``sbx_td3`` twin of ``ResidualTD3``.

The same three rules as :class:`agents.residual.ResidualTD3`, on SBX's TD3:

* the actor's last dense layer (and its target's) starts at zero, so the untrained agent
  *is* the law (a model loaded from a file keeps its saved actor);
* exploration before ``learning_starts`` is the policy (the law) plus the action noise,
  never uniform random corrections;
* the first ``critic_warmup`` gradient updates train the critics only: SBX's jitted
  update runs as usual and the actor's state (parameters, target and optimiser moments)
  is put back afterwards, so the actor has not moved when the warm-up ends. The warm-up
  is counted in whole ``train`` calls (``gradient_steps`` updates each).

``actor_lr_factor`` sets SBX's actor learning rate to that multiple of the critics'
(``qf_learning_rate``). ``actor_l2`` is ``ResidualTD3``'s regulariser: the actor's loss is
``-Q / mean|Q| + actor_l2 mean(pi^2)`` (TD3+BC's normalisation), with SBX's Q (the minimum
over the critics) where SB3's uses the first critic. SBX jits the actor's update as a
function of the class, so the weight is a class attribute: :func:`residual_sbx_td3` gives
the class of a weight.
"""

from __future__ import annotations

from functools import cache, partial
from typing import Any

import jax
import jax.numpy as jnp
import numpy as np
from sbx import TD3

__all__ = ["ResidualSbxTD3", "residual_sbx_td3", "zero_last_dense"]


def zero_last_dense(params: dict[str, Any]) -> dict[str, Any]:
    """Flax parameters with the last ``Dense_<i>`` layer's kernel and bias set to zero."""
    inner = params["params"]
    dense = [k for k in inner if k.startswith("Dense_")]
    last = max(dense, key=lambda k: int(k.split("_")[1]))
    return {**params, "params": {**inner, last: jax.tree_util.tree_map(jnp.zeros_like,
                                                                      inner[last])}}


class ResidualSbxTD3(TD3):
    """SBX TD3 for a residual over a law: zero-initialised actor, critic warm-up.

    Args:
        *args: SBX TD3's.
        critic_warmup: Gradient updates that train the critics only.
        actor_l2: Must equal the class's :attr:`ACTOR_L2` (:func:`residual_sbx_td3`);
            None (as SB3's ``load`` builds it): the class's.
        actor_lr_factor: The actor's learning rate as a multiple of the critics'.
        **kwargs: SBX TD3's.

    Raises:
        ValueError: ``actor_l2`` other than the class's, or ``actor_lr_factor`` other than
            1 with a scheduled learning rate.
    """

    ACTOR_L2: float = 0.0
    """Weight of the mean squared correction in the actor's loss (0: TD3's loss)."""

    def __init__(self, *args: Any, critic_warmup: int = 0, actor_l2: float | None = None,
                 actor_lr_factor: float = 1.0, **kwargs: Any) -> None:
        if actor_l2 is not None and float(actor_l2) != self.ACTOR_L2:
            raise ValueError(f"residual.actor_l2={actor_l2!r} is not this class's "
                             f"{self.ACTOR_L2}: build it with residual_sbx_td3({actor_l2!r})")
        self.critic_warmup = int(critic_warmup)
        self.actor_lr_factor = float(actor_lr_factor)
        if self.actor_lr_factor != 1.0:
            lr = kwargs.get("learning_rate", 3e-4)
            if not isinstance(lr, (int, float)):
                raise ValueError("residual.actor_lr_factor with sbx_td3 needs a constant "
                                 "learning_rate")
            kwargs["qf_learning_rate"] = float(lr)
            kwargs["learning_rate"] = float(lr) * self.actor_lr_factor
        super().__init__(*args, **kwargs)

    def _setup_model(self) -> None:
        loaded = getattr(self, "policy", None) is not None  # SB3's load: the saved policy
        super()._setup_model()
        if loaded:
            return
        state = self.policy.actor_state
        params = zero_last_dense(state.params)
        self.policy.actor_state = state.replace(params=params,
                                                target_params=zero_last_dense(state.target_params),
                                                opt_state=state.tx.init(params))

    def _sample_action(self, learning_starts: int, action_noise: Any = None,
                       n_envs: int = 1) -> tuple[np.ndarray, np.ndarray]:
        # never uniform random corrections: the policy (zero at first = the law) + noise
        return super()._sample_action(0, action_noise, n_envs)

    def train(self, gradient_steps: int, batch_size: int) -> None:
        """SBX TD3's update; during the warm-up the actor's state is restored after it."""
        warm = self._n_updates < self.critic_warmup
        frozen = self.policy.actor_state
        super().train(gradient_steps, batch_size)
        if warm:
            self.policy.actor_state = frozen

    @classmethod
    @partial(jax.jit, static_argnames=["cls"])
    def update_actor(cls, actor_state: Any, qf_state: Any, observations: jax.Array,
                     key: jax.Array) -> tuple[Any, Any, jax.Array, jax.Array]:
        """TD3's actor step; with :attr:`ACTOR_L2`, the normalised loss plus the penalty."""
        key, dropout_key = jax.random.split(key, 2)

        def actor_loss(params: Any) -> jax.Array:
            pi = actor_state.apply_fn(params, observations)
            q = jnp.min(qf_state.apply_fn(qf_state.params, observations, pi,
                                          rngs={"dropout": dropout_key}), axis=0)
            if cls.ACTOR_L2 == 0.0:
                return -q.mean()
            norm = jax.lax.stop_gradient(jnp.maximum(jnp.abs(q).mean(), 1e-6))
            return -q.mean() / norm + cls.ACTOR_L2 * jnp.mean(pi ** 2)

        value, grads = jax.value_and_grad(actor_loss)(actor_state.params)
        return actor_state.apply_gradients(grads=grads), qf_state, value, key


@cache
def residual_sbx_td3(actor_l2: float = 0.0) -> type[ResidualSbxTD3]:
    """The :class:`ResidualSbxTD3` class whose actor loss has the weight ``actor_l2``
    (one class per weight, so that SBX's jitted update sees it as a constant)."""
    if float(actor_l2) == 0.0:
        return ResidualSbxTD3
    name = f"ResidualSbxTD3L2_{float(actor_l2):g}".replace(".", "p").replace("-", "m")
    return type(name, (ResidualSbxTD3,), {"ACTOR_L2": float(actor_l2),
                                          "__module__": __name__})
