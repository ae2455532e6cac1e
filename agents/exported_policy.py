"""The numpy policy of an exported agent: its normaliser, its MLP, its frame stack.

:class:`ExportedPolicy` has SB3's ``predict`` signature and takes the env's *raw*
observations (see :mod:`agents.pretrained` for the files it is loaded from).
:class:`FrameStack` keeps the observation history as SB3's VecFrameStack builds it.
"""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["ExportedPolicy", "FrameStack"]

_ACTS = {
    "tanh": np.tanh,
    "relu": lambda x: np.maximum(x, np.float32(0.0)),
    "elu": lambda x: np.where(x > 0, x, np.expm1(x)).astype(np.float32),
    "leaky_relu": lambda x: np.where(x > 0, x, np.float32(0.01) * x),
    "identity": lambda x: x,
}


class FrameStack:
    """The last ``n`` observations of each batch row side by side, oldest first, as SB3's
    VecFrameStack builds them: zeros before an episode's first observation.

    Call it once per step with the new observations; rows whose ``episode_start`` is
    True (and every row on the first call, or when the batch size changes) start from
    zeros. :meth:`reset` forgets the history.
    """

    def __init__(self, n: int) -> None:
        if int(n) != n or n < 1:
            raise ValueError(f"frame_stack={n!r} must be a positive integer")
        self.n = int(n)
        self._buf: np.ndarray | None = None

    def reset(self) -> None:
        """Forget the history (the next call starts every row from zeros)."""
        self._buf = None

    def __call__(self, observation: np.ndarray, episode_start: Any = None) -> np.ndarray:
        """The stacked observations: (n * d,) for one observation (d,), else (m, n * d)."""
        obs = np.asarray(observation, dtype=np.float32)
        single = obs.ndim == 1
        x = obs.reshape(1, -1) if single else obs
        d = x.shape[1]
        buf = self._buf
        if buf is None or buf.shape != (x.shape[0], d * self.n):
            buf = self._buf = np.zeros((x.shape[0], d * self.n), dtype=np.float32)
        else:
            buf[:, :-d] = buf[:, d:]  # shift the history one observation to the left
            if episode_start is not None:
                buf[np.asarray(episode_start, dtype=bool).reshape(-1)] = 0.0
        buf[:, -d:] = x
        return buf[0].copy() if single else buf.copy()


class ExportedPolicy:
    """A deterministic MLP policy with its observation normaliser, in numpy.

    Args:
        layers: (weight (out, in), bias (out,)) per linear layer, float32.
        activations: Activation name after each layer (``"identity"`` for none).
        output: ``"clip"`` (clip to [low, high]) or ``"tanh"`` (squash, then scale).
        obs_mean: Normaliser mean (None: no normalisation).
        obs_var: Normaliser variance.
        clip_obs: Normalised observation clip.
        epsilon: Normaliser epsilon.
        low: Action lower bound.
        high: Action upper bound.
        env_kwargs: The env keywords the agent was trained for.
        meta: The rest of ``agent.yml`` (config, seed, training time, command).
        frame_stack: Observations the network sees side by side (1: the current one).
            With more, the policy keeps the history itself: call :meth:`reset` (or pass
            ``episode_start``) when a new episode starts.
    """

    def __init__(self, layers: list[tuple[np.ndarray, np.ndarray]], activations: list[str],
                 output: str, obs_mean: np.ndarray | None, obs_var: np.ndarray | None,
                 clip_obs: float, epsilon: float, low: np.ndarray, high: np.ndarray,
                 env_kwargs: dict[str, Any], meta: dict[str, Any] | None = None,
                 frame_stack: int = 1) -> None:
        if len(layers) != len(activations):
            raise ValueError("one activation per layer")
        bad = [a for a in activations if a not in _ACTS]
        if bad or output not in ("clip", "tanh"):
            raise ValueError(f"unknown activation(s) {bad} or output {output!r}")
        self.layers = [(np.asarray(w, np.float32), np.asarray(b, np.float32)) for w, b in layers]
        self.activations = list(activations)
        self.output = output
        self.obs_mean = None if obs_mean is None else np.asarray(obs_mean, np.float64)
        self.obs_var = None if obs_var is None else np.asarray(obs_var, np.float64)
        self.clip_obs = float(clip_obs)
        self.epsilon = float(epsilon)
        self.low = np.asarray(low, np.float32)
        self.high = np.asarray(high, np.float32)
        self.env_kwargs = dict(env_kwargs)
        self.meta = dict(meta or {})
        self.name = str(self.meta.get("name", "agent"))
        self.frame_stack = int(frame_stack)
        self._stack = FrameStack(self.frame_stack) if self.frame_stack > 1 else None
        self._obs_std = None if self.obs_var is None else np.sqrt(self.obs_var + self.epsilon)

    def reset(self) -> None:
        """Forget the observation history (a no-op without frame stacking)."""
        if self._stack is not None:
            self._stack.reset()

    def new_history(self) -> None:
        """Give this policy an observation history of its own, empty (a shallow copy shares
        its original's)."""
        self._stack = FrameStack(self.frame_stack) if self.frame_stack > 1 else None

    def describe(self) -> Any:
        """What the agent observes and what it was trained on, from its ``agent.yml``
        (:func:`agents.describe.describe`)."""
        from .describe import describe

        return describe(self.env_kwargs, self.meta, self.frame_stack)

    def __repr__(self) -> str:
        sizes = [w.shape[0] for w, _ in self.layers]
        return f"ExportedPolicy(name={self.name!r}, layers={sizes}, output={self.output!r})"

    @property
    def obs_dim(self) -> int:
        """Length of the env's observation vector the policy expects."""
        return self.layers[0][0].shape[1] // self.frame_stack

    def normalize(self, obs: np.ndarray) -> np.ndarray:
        """Raw observations -> the normalised float32 input of the network."""
        obs = np.asarray(obs)
        if self.obs_mean is not None:
            obs = np.clip((obs - self.obs_mean) / self._obs_std, -self.clip_obs, self.clip_obs)
        return obs.astype(np.float32)

    def forward(self, x: np.ndarray) -> np.ndarray:
        """The actor network on a batch of normalised observations (float32)."""
        for (w, b), act in zip(self.layers, self.activations):
            x = _ACTS[act](x @ w.T + b)
        return x

    def predict(self, observation: np.ndarray, state: Any = None, episode_start: Any = None,
                deterministic: bool = True) -> tuple[np.ndarray, None]:
        """SB3's predict: raw observation(s) -> action(s), and no recurrent state.

        Args:
            observation: One observation (obs_dim,) or a batch (n, obs_dim).
            state: Ignored (not recurrent).
            episode_start: With frame stacking: per row, whether this observation starts
                an episode (its history restarts from zeros); otherwise ignored.
            deterministic: Ignored: the exported policy is always deterministic.

        Returns:
            (actions, None), actions float32 of shape (1,) or (n, 1).
        """
        obs = np.asarray(observation)
        single = obs.ndim == 1
        if self._stack is not None:
            obs = self._stack(obs, episode_start)
        x = self.normalize(obs.reshape(1, -1) if single else obs)
        y = self.forward(x)
        if self.output == "tanh":
            y = np.tanh(y)
            y = self.low + (0.5 * (y + 1.0)) * (self.high - self.low)
        y = np.clip(y, self.low, self.high).astype(np.float32)
        return (y[0] if single else y), None
