"""A compiled single-observation step of an exported policy, for deployment.

:class:`CompiledPolicy` runs an :class:`~agents.pretrained.ExportedPolicy` on one
observation at a time in one numba call: the frame stack's shift, the normaliser, the
dense layers and the output map, with no numpy temporaries. It computes the same function
as ``ExportedPolicy.predict``; the dense layers sum in float32 in their own order, so the
actions agree to float32 rounding (``tests/test_compiled_policy.py``: within 1e-5), not
bit for bit. ``ExportedPolicy`` stays the reference that the benchmark's rows use.

    from agents import load_pretrained
    from agents.compiled_policy import CompiledPolicy
    policy = CompiledPolicy(load_pretrained("distill-preview"))
    action, _ = policy.predict(obs)          # one observation (n_obs,) -> (1,)
"""

from __future__ import annotations

from typing import Any

import numba
import numpy as np

__all__ = ["CompiledPolicy"]

_ACT_CODES = {"identity": 0, "relu": 1, "tanh": 2}


@numba.njit(cache=True, fastmath=True)
def _step(obs, hist, mean, std, clip, weights, biases, acts, tanh_out, low, high, out):
    d, n = obs.shape[0], hist.shape[0]
    for i in range(n - d):
        hist[i] = hist[i + d]
    for i in range(d):
        hist[n - d + i] = obs[i]
    x = np.empty(n, np.float32)
    for i in range(n):
        z = (np.float64(hist[i]) - mean[i]) / std[i]
        x[i] = np.float32(min(max(z, -clip), clip))
    for k in range(len(weights)):
        w, b = weights[k], biases[k]
        y = np.empty(w.shape[0], np.float32)
        for o in range(w.shape[0]):
            s = np.float32(0.0)
            for i in range(w.shape[1]):
                s += w[o, i] * x[i]
            s += b[o]
            if acts[k] == 1:
                s = max(s, np.float32(0.0))
            elif acts[k] == 2:
                s = np.tanh(s)
            y[o] = s
        x = y
    for j in range(out.shape[0]):
        v = x[j]
        if tanh_out:
            v = low[j] + (np.float32(0.5) * (np.tanh(v) + np.float32(1.0))) * (high[j] - low[j])
        out[j] = min(max(v, low[j]), high[j])


class CompiledPolicy:
    """One-observation ``predict`` of an exported policy in a single compiled call.

    Args:
        policy: The exported policy (its layers, normaliser, frame stack and output).

    Raises:
        ValueError: an activation the kernel does not have (it has identity, relu, tanh).
    """

    def __init__(self, policy: Any) -> None:
        bad = [a for a in policy.activations if a not in _ACT_CODES]
        if bad:
            raise ValueError(f"activation(s) {bad} not compiled; available {list(_ACT_CODES)}")
        self.policy = policy
        self._w = tuple(np.ascontiguousarray(w, np.float32) for w, _ in policy.layers)
        self._b = tuple(np.ascontiguousarray(b, np.float32) for _, b in policy.layers)
        self._acts = np.array([_ACT_CODES[a] for a in policy.activations], np.int64)
        n = self._w[0].shape[1]
        if policy.obs_mean is None:
            self._mean, self._std, self._clip = np.zeros(n), np.ones(n), np.inf
        else:
            self._mean = np.asarray(policy.obs_mean, np.float64)
            self._std = np.sqrt(np.asarray(policy.obs_var, np.float64) + policy.epsilon)
            self._clip = float(policy.clip_obs)
        self._tanh = policy.output == "tanh"
        self._low = np.asarray(policy.low, np.float32)
        self._high = np.asarray(policy.high, np.float32)
        self._hist = np.zeros(n, np.float32)
        self._out = np.empty(self._low.shape[0], np.float32)
        self.env_kwargs = policy.env_kwargs

    def reset(self) -> None:
        """Start a new episode: the history restarts from zeros."""
        self._hist[:] = 0.0

    def predict(self, observation: np.ndarray, state: Any = None, episode_start: Any = None,
                deterministic: bool = True) -> tuple[np.ndarray, None]:
        """SB3's predict for one observation (n_obs,): (action (n_act,) float32, None).

        ``episode_start`` True restarts the history first. A batch is an error (use the
        exported policy's own ``predict`` for batches).
        """
        obs = np.asarray(observation, np.float32)
        if obs.ndim != 1:
            raise ValueError(f"CompiledPolicy.predict takes one observation (n_obs,); got "
                             f"shape {obs.shape}")
        if episode_start is not None and bool(np.asarray(episode_start).reshape(-1)[0]):
            self.reset()
        _step(obs, self._hist, self._mean, self._std, self._clip, self._w, self._b,
              self._acts, self._tanh, self._low, self._high, self._out)
        return self._out.copy(), None
