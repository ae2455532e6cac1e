"""Streaming (sample-by-sample) second-order-section filtering in numba.

The environment weights the body acceleration with the ISO 2631-1 Wk filter
one control step at a time, inside its compiled step. This module holds that
one filter implementation: cascaded second-order sections in direct form II
transposed, with exactly the arithmetic (and order of operations) of
``scipy.signal.sosfilt``, so a signal filtered here sample by sample equals
``sosfilt(sos, x)`` to the last bit (``tests/test_streaming.py`` checks it).

For one sample ``x`` and section ``s`` with coefficients
``[b0, b1, b2, 1, a1, a2]`` and state ``(z0, z1)``::

    y  = b0 x + z0
    z0 = b1 x - a1 y + z1
    z1 = b2 x - a2 y

and ``y`` feeds the next section. The state layout matches scipy's ``zi``
(``(n_sections, 2)`` per channel); the flat kernel :func:`sos_step_flat`
stores ``zi[s, k]`` at ``state[offset + 2 s + k]`` so that the environment can
keep the filter state inside its per-car work row.

Coefficients must be normalised (``a0 == 1``), as scipy requires;
:func:`check_sos` validates an array once, outside the hot path.
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["check_sos", "sos_block_flat", "sos_step_flat", "sos_step", "sosfilt", "StreamingSOS"]


def check_sos(sos: np.ndarray) -> np.ndarray:
    """Validate second-order sections and return them as a C-contiguous float64 array.

    Args:
        sos: Array-like of shape (n_sections, 6), rows ``[b0, b1, b2, a0, a1, a2]``.

    Returns:
        A new C-contiguous float64 (n_sections, 6) array.

    Raises:
        ValueError: Wrong shape, non-finite coefficients or ``a0 != 1``.
    """
    arr = np.array(sos, dtype=np.float64, order="C")
    if arr.ndim != 2 or arr.shape[1] != 6 or arr.shape[0] < 1:
        raise ValueError(f"sos must have shape (n_sections, 6); got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError("sos contains non-finite coefficients")
    if not np.all(arr[:, 3] == 1.0):
        raise ValueError("sos must be normalised: every a0 (column 3) must equal 1")
    return arr


@njit(cache=True, inline="always")
def sos_step_flat(coef, c0, n_sections, state, s0, x):
    """Filter one sample through ``n_sections`` sections stored in flat arrays.

    Args:
        coef: 1-D float64 array holding the sections' rows ``[b0, b1, b2, 1,
            a1, a2]`` contiguously from index ``c0``.
        c0: Offset of the first coefficient in ``coef``.
        n_sections: Number of sections.
        state: 1-D float64 array holding the state ``zi[s, k]`` at
            ``state[s0 + 2 s + k]``; updated in place.
        s0: Offset of the first state value in ``state``.
        x: Input sample.

    Returns:
        The output sample.
    """
    for s in range(n_sections):
        c = c0 + 6 * s
        z = s0 + 2 * s
        y = coef[c] * x + state[z]
        state[z] = coef[c + 1] * x - coef[c + 4] * y + state[z + 1]
        state[z + 1] = coef[c + 2] * x - coef[c + 5] * y
        x = y
    return x


@njit(cache=True, inline="always")
def sos_block_flat(coef, c0, n_sections, state, s0, buf, b0, n):
    """Filter the block ``buf[b0:b0 + n]`` in place, section after section.

    The arithmetic of every sample is that of :func:`sos_step_flat` (so a block
    filtered here equals the same samples filtered one at a time, to the last
    bit), but each section's coefficients and state stay in local variables over
    the whole block instead of being read and written for every sample.

    Args:
        coef, c0, n_sections, state, s0: As for :func:`sos_step_flat`.
        buf: 1-D float64 array holding the input samples at ``buf[b0:b0 + n]``; they
            are replaced by the output samples. It may be ``state`` itself (a
            region that does not overlap the filter state).
        b0: Offset of the first sample in ``buf``.
        n: Number of samples.
    """
    for s in range(n_sections):
        c = c0 + 6 * s
        z = s0 + 2 * s
        k0, k1, k2, k4, k5 = coef[c], coef[c + 1], coef[c + 2], coef[c + 4], coef[c + 5]
        z0, z1 = state[z], state[z + 1]
        for k in range(b0, b0 + n):
            x = buf[k]
            y = k0 * x + z0
            z0 = k1 * x - k4 * y + z1
            z1 = k2 * x - k5 * y
            buf[k] = y
        state[z], state[z + 1] = z0, z1


@njit(cache=True)
def sos_step(sos, zi, x):
    """Filter one sample; ``sos`` (n, 6) C-contiguous, state ``zi`` (n, 2) updated in place.

    Args:
        sos: Normalised second-order sections, shape (n_sections, 6).
        zi: Filter state, shape (n_sections, 2), C-contiguous (scipy's layout).
        x: Input sample.

    Returns:
        The output sample.
    """
    n = sos.shape[0]
    return sos_step_flat(sos.reshape(6 * n), 0, n, zi.reshape(2 * n), 0, x)


@njit(cache=True)
def _sosfilt(sos, x, zi, y):
    n = sos.shape[0]
    coef = sos.reshape(6 * n)
    state = zi.reshape(2 * n)
    for k in range(x.shape[0]):
        y[k] = sos_step_flat(coef, 0, n, state, 0, x[k])


def sosfilt(sos: np.ndarray, x: np.ndarray, zi: np.ndarray | None = None
            ) -> tuple[np.ndarray, np.ndarray]:
    """Filter a 1-D signal with the streaming kernel (same result as scipy's sosfilt).

    Args:
        sos: Normalised second-order sections, shape (n_sections, 6).
        x: 1-D input signal.
        zi: Initial state (n_sections, 2); zeros if None.

    Returns:
        ``(y, zf)``: the filtered signal (float64, like ``x``) and the final state.

    Raises:
        ValueError: Invalid ``sos``, ``x`` not 1-D, or ``zi`` of the wrong shape.
    """
    sos = check_sos(sos)
    x = np.ascontiguousarray(x, dtype=np.float64)
    if x.ndim != 1:
        raise ValueError(f"x must be 1-D; got shape {x.shape}")
    state = np.zeros((sos.shape[0], 2)) if zi is None else np.array(zi, dtype=np.float64)
    if state.shape != (sos.shape[0], 2):
        raise ValueError(f"zi must have shape {(sos.shape[0], 2)}; got {state.shape}")
    state = np.ascontiguousarray(state)
    y = np.empty_like(x)
    _sosfilt(sos, x, state, y)
    return y, state


class StreamingSOS:
    """A streaming SOS filter for a batch of independent channels (Python wrapper).

    Example::

        f = StreamingSOS(weighting_sos("Wk", 100.0), n_channels=1)
        y = f.step(np.array([acc]))     # one sample per channel

    Args:
        sos: Normalised second-order sections, shape (n_sections, 6).
        n_channels: Number of independent channels filtered in parallel.
    """

    def __init__(self, sos: np.ndarray, n_channels: int = 1) -> None:
        self.sos = check_sos(sos)
        if int(n_channels) != n_channels or n_channels < 1:
            raise ValueError(f"n_channels={n_channels!r} must be a positive integer")
        self.zi = np.zeros((int(n_channels), self.sos.shape[0], 2))

    def reset(self) -> None:
        """Zero the state of every channel."""
        self.zi[:] = 0.0

    def step(self, x: np.ndarray) -> np.ndarray:
        """Filter one sample per channel; returns the outputs (n_channels,)."""
        x = np.asarray(x, dtype=np.float64).reshape(-1)
        if x.shape[0] != self.zi.shape[0]:
            raise ValueError(f"expected {self.zi.shape[0]} samples; got {x.shape[0]}")
        out = np.empty_like(x)
        _step_channels(self.sos, self.zi, x, out)
        return out


@njit(cache=True)
def _step_channels(sos, zi, x, out):
    for i in range(x.shape[0]):
        out[i] = sos_step(sos, zi[i], x[i])
