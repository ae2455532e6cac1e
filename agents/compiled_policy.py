"""A compiled single-observation step of an exported policy, for deployment.

:class:`CompiledPolicy` runs an :class:`~agents.pretrained.ExportedPolicy` on one
observation at a time in one numba call: the frame stack's shift, the normaliser, the
dense layers and the output map, with no numpy temporaries. It computes the same function
as ``ExportedPolicy.predict``; the dense layers sum in float32 in their own order, so the
actions agree to float32 rounding (``tests/test_compiled_policy.py``: within 1e-5), not
bit for bit. ``ExportedPolicy`` stays the reference that the benchmark's rows use.

A residual agent (:class:`~agents.pretrained.ResidualExportedPolicy`) over an on-off law
or the hybrid law compiles too: the same call adds the law's opening on the current
observation, in the law's own float64 arithmetic, to the scaled correction and clips the
sum into [-1, 1]. The hybrid reads its car (gain, orifice law, valve map): compile the
agent bound to the car it drives (``CompiledPolicy(agent.for_env(env))``).

    from agents import load_pretrained
    from agents.compiled_policy import CompiledPolicy
    policy = CompiledPolicy(load_pretrained("distill-preview"))
    action, _ = policy.predict(obs)          # one observation (n_obs,) -> (1,)
"""

from __future__ import annotations

from typing import Any

import numba
import numpy as np

from hps_gym._numba_cache import bind_caches
from hps_gym.controllers import acceleration, hooks

__all__ = ["COMPILED_LAWS", "LAW_CODES", "CompiledPolicy"]

_ACT_CODES = {"identity": 0, "relu": 1, "tanh": 2}
LAW_CODES = {"skyhook_on_off": 1, "groundhook_on_off": 2, "add": 3, "mixed_sh_add": 4}
"""The on-off laws a compiled residual agent can add."""
COMPILED_LAWS = (*LAW_CODES, "hybrid")
"""Every law a compiled residual agent can add."""

_skyhook_on, _groundhook_on, _add_on, _mixed_low = (
    numba.njit(f) for f in (hooks.skyhook_on, hooks.groundhook_on, acceleration.add_on,
                            acceleration.mixed_sh_add_low))
"""The laws' own hard conditions (:mod:`hps_gym.controllers.hooks`,
:mod:`hps_gym.controllers.acceleration`), compiled into the kernel."""


@numba.njit(cache=True)
def _law(obs, idx, code, alpha, on, off):
    v_rel, acc, v_body = np.float64(obs[idx[0]]), np.float64(obs[idx[1]]), np.float64(obs[idx[2]])
    if code == 1:
        hard = _skyhook_on(v_body, v_rel)
    elif code == 2:
        hard = _groundhook_on(v_body - v_rel, v_rel)
    elif code == 3:
        hard = _add_on(acc, v_rel)
    elif _mixed_low(acc, v_body, alpha):
        hard = _skyhook_on(v_body, v_rel)
    else:
        hard = _add_on(acc, v_rel)
    return on if hard else off


@numba.njit(cache=True)
def _residual_step(obs, hist, mean, std, clip, weights, biases, acts, tanh_out, low, high, out,
                   idx, code, alpha, on, off, scale):
    _step(obs, hist, mean, std, clip, weights, biases, acts, tanh_out, low, high, out)
    base = _law(obs, idx, code, alpha, on, off)
    out[0] = np.float32(min(max(base + scale * np.float64(out[0]), -1.0), 1.0))


@numba.njit(cache=True)
def _hybrid(obs, idx, p):
    """The hybrid law's action (:class:`hps_gym.controllers.hybrid.Hybrid`) as
    ``base_actions`` gives it; ``p`` = (gain, alpha, K_d, c_f, relief force, check area,
    A_min, A_max, A_center, log ratio)."""
    v_rel, v_body = np.float64(obs[idx[0]]), np.float64(obs[idx[2]])
    v_axle = v_body - v_rel
    sky = abs(v_body) if v_body * v_rel > 0.0 else 0.0
    gnd = abs(v_axle) if -v_axle * v_rel > 0.0 else 0.0
    force = p[0] * (p[1] * sky + (1.0 - p[1]) * gnd)
    f_orifice = min(force - p[3] * abs(v_rel), p[4])
    a1 = np.inf
    if f_orifice > 0.0:
        a1 = abs(v_rel) * np.sqrt(p[2] / f_orifice)
    if v_rel < 0.0:
        a1 -= p[5]
    a1 = min(max(a1, p[6]), p[7])
    a = min(max(np.log(a1 / p[8]) / p[9], -1.0), 1.0)
    return np.float64(np.float32(a))


@numba.njit(cache=True)
def _hybrid_residual_step(obs, hist, mean, std, clip, weights, biases, acts, tanh_out, low,
                          high, out, idx, p, scale):
    _step(obs, hist, mean, std, clip, weights, biases, acts, tanh_out, low, high, out)
    base = _hybrid(obs, idx, p)
    out[0] = np.float32(min(max(base + scale * np.float64(out[0]), -1.0), 1.0))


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
        self._law = _law_args(policy)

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
        args = (obs, self._hist, self._mean, self._std, self._clip, self._w, self._b,
                self._acts, self._tanh, self._low, self._high, self._out)
        if self._law is None:
            _step(*args)
        else:
            kernel, law_args = self._law
            kernel(*args, *law_args)
        return self._out.copy(), None


def _law_args(policy: Any) -> tuple[Any, tuple[Any, ...]] | None:
    """(kernel, its law arguments) of a residual agent (None for a plain policy).

    Raises:
        ValueError: a base law the kernel does not have (it has :data:`COMPILED_LAWS`).
    """
    spec = getattr(policy, "residual_spec", None)
    if spec is None:
        return None
    from hps_gym.controllers.strut import observation_indices

    law = spec["law"]
    if law not in COMPILED_LAWS:
        raise ValueError(f"residual law {law!r} not compiled; available {list(COMPILED_LAWS)}")
    base = policy.law.base
    i = observation_indices(policy.env_kwargs)
    idx = np.array([i["deflection_rate"], i["body_acc"], i["body_vel_est"]], np.int64)
    scale = float(policy.law.scale)
    if law == "hybrid":
        m = base.model
        p = np.array([base.gain, base.alpha, m.damping_constant, m.friction, m.relief_force,
                      m.check_area, m.a_min, m.a_max, m.a_center, m.half_log_ratio])
        return _hybrid_residual_step, (idx, p, scale)
    alpha = float(getattr(base, "alpha", 0.0))
    # the law's action as ``base_actions`` gives it: float32, then float64
    on, off = (float(np.float32(base.on_action)), float(np.float32(base.off_action)))
    return _residual_step, (idx, LAW_CODES[law], alpha, on, off, scale)


bind_caches(globals(), __name__, ("hps_gym.controllers.hooks", "hps_gym.controllers.acceleration"))
