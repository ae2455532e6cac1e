"""The compiled road kernels: height [m] and rate [m/s] of a packed road at time t [s].

Every road is evaluated by :func:`road_eval` and, as the tire feels it, by
:func:`tire_road_eval` (the contact-patch average of
:mod:`hps_gym.roads.envelope` when the car has a contact length, else the road
itself). Both are inlined into the physics and env kernels, which call them at
each RK4 stage; the sine helpers (:func:`sine_phase`, :func:`sine_rotation`,
:func:`sine_rotate`, :func:`sine_from_phase`, :func:`sine_tire_from_phase`)
let a kernel advance a sine's phase by rotation instead of calling sin and cos
at every stage. The Python methods of the road classes call :func:`eval_many`.
The arguments are the packed form of :mod:`hps_gym.roads.packed`: the kind,
the parameter rows ``rps`` (N, 8), the row ``i`` and the profile bank ``prof``.
"""

from __future__ import annotations

import math

from numba import njit

from hps_gym._numba_cache import bind_caches
from hps_gym.roads.packed import BUMPS, PROFILE, SINE, Bump, Profile, Sine


@njit(cache=True, inline="always")
def sine_phase(rps, i, t):
    """(sin, cos) of packed sine road i's phase omega t + phase at time t [s]."""
    arg = rps[i, Sine.OMEGA] * t + rps[i, Sine.PHASE]
    return math.sin(arg), math.cos(arg)


@njit(cache=True, inline="always")
def sine_rotation(rps, i, dt):
    """(cos, sin) of the phase advance omega dt of packed sine road i over dt [s]."""
    return math.cos(rps[i, Sine.OMEGA] * dt), math.sin(rps[i, Sine.OMEGA] * dt)


@njit(cache=True, inline="always")
def sine_rotate(sn, cs, cr, sr):
    """(sin, cos) of the phase advanced by the rotation (cr, sr) of :func:`sine_rotation`."""
    return sn * cr + cs * sr, cs * cr - sn * sr


@njit(cache=True, inline="always")
def sine_from_phase(rps, i, sn, cs):
    """Height [m] and rate [m/s] of packed sine road i (Eq. 14) from (sin, cos) of its phase."""
    return rps[i, Sine.AMPLITUDE] * sn, rps[i, Sine.AMPLITUDE] * rps[i, Sine.OMEGA] * cs


@njit(cache=True, inline="always")
def road_eval(kind, rps, i, prof, t):
    """Height [m] and rate [m/s] at time t [s] of packed road i (kind, rps (N, 8), prof)."""
    if kind == SINE:
        sn, cs = sine_phase(rps, i, t)
        return sine_from_phase(rps, i, sn, cs)
    if kind == BUMPS:
        x = rps[i, Bump.SPEED] * t - rps[i, Bump.START]
        if x < 0.0:
            return 0.0, 0.0
        k = math.floor(x / rps[i, Bump.SPACING])
        if k >= rps[i, Bump.COUNT]:
            return 0.0, 0.0
        loc = x - k * rps[i, Bump.SPACING]
        if loc > rps[i, Bump.LENGTH]:
            return 0.0, 0.0
        a = math.pi * loc / rps[i, Bump.LENGTH]
        amp, v, ln = rps[i, Bump.HEIGHT], rps[i, Bump.SPEED], rps[i, Bump.LENGTH]
        return amp * math.sin(a), amp * math.pi * v / ln * math.cos(a)
    if kind == PROFILE:
        return _hermite(rps, i, prof, t, 0)
    return 0.0, 0.0


@njit(cache=True, inline="always")
def sine_tire_from_phase(rps, i, sn, cs):
    """Like :func:`sine_from_phase` with the enveloped amplitude the tire feels."""
    return rps[i, Sine.TIRE_AMPLITUDE] * sn, rps[i, Sine.TIRE_AMPLITUDE] * rps[i, Sine.OMEGA] * cs


@njit(cache=True, inline="always")
def _bump_point(rps, i, s):
    """(integral of the height from the first bump to s [m^2], height at s [m]) of packed
    bump series i, s [m] measured from the start of its first bump."""
    if s <= 0.0:
        return 0.0, 0.0
    full = 2.0 * rps[i, Bump.HEIGHT] * rps[i, Bump.LENGTH] / math.pi
    if s >= rps[i, Bump.END]:  # past the last bump (no division on the flat)
        return rps[i, Bump.COUNT] * full, 0.0
    k = math.floor(s / rps[i, Bump.SPACING])
    if k >= rps[i, Bump.COUNT]:
        return rps[i, Bump.COUNT] * full, 0.0
    loc = s - k * rps[i, Bump.SPACING]
    if loc >= rps[i, Bump.LENGTH]:
        return (k + 1.0) * full, 0.0
    a = math.pi * loc / rps[i, Bump.LENGTH]
    return k * full + 0.5 * full * (1.0 - math.cos(a)), rps[i, Bump.HEIGHT] * math.sin(a)


@njit(cache=True, inline="always")
def tire_road_eval(kind, rps, i, prof, t):
    """Height [m] and rate [m/s] of the road the tire feels at time t [s] (enveloped).

    Without a contact length (the paper's point-contact tire) this is
    :func:`road_eval` exactly.
    """
    if kind == SINE:
        sn, cs = sine_phase(rps, i, t)
        return sine_tire_from_phase(rps, i, sn, cs)
    if kind == BUMPS:
        w = rps[i, Bump.HALF_CONTACT]
        if w == 0.0:
            return road_eval(kind, rps, i, prof, t)
        x = rps[i, Bump.SPEED] * t - rps[i, Bump.START]
        i1, h1 = _bump_point(rps, i, x + w)
        i0, h0 = _bump_point(rps, i, x - w)
        inv = 0.5 / w
        return (i1 - i0) * inv, rps[i, Bump.SPEED] * (h1 - h0) * inv
    if kind == PROFILE:
        return _hermite(rps, i, prof, t, int(rps[i, Profile.TIRE_CHANNEL]))
    return 0.0, 0.0


@njit(cache=True, inline="always")
def _hermite(rps, i, prof, t, c):
    v = rps[i, Profile.SPEED]
    dx = rps[i, Profile.DX]
    u = (v * t + rps[i, Profile.X0]) / dx
    n = int(rps[i, Profile.N])
    row = int(rps[i, Profile.ROW])
    if u <= 0.0:
        return prof[row, 0, c], 0.0
    k = int(math.floor(u))
    if k >= n - 1:
        return prof[row, n - 1, c], 0.0
    s = u - k
    h0, h1 = prof[row, k, c], prof[row, k + 1, c]
    m0, m1 = prof[row, k, c + 1] * dx, prof[row, k + 1, c + 1] * dx
    s2 = s * s
    s3 = s2 * s
    q = (2 * s3 - 3 * s2 + 1) * h0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * h1 \
        + (s3 - s2) * m1
    dqds = (6 * s2 - 6 * s) * h0 + (3 * s2 - 4 * s + 1) * m0 + (-6 * s2 + 6 * s) * h1 \
        + (3 * s2 - 2 * s) * m1
    return q, dqds / dx * v


@njit(cache=True)
def eval_many(kind, rps, prof, t, q, dq, tire):
    """Fill q [m] and dq [m/s] at the times t [s] of packed road 0: the road, or with
    ``tire`` the road the tire feels."""
    for k in range(t.shape[0]):
        if tire:
            q[k], dq[k] = tire_road_eval(kind, rps, 0, prof, t[k])
        else:
            q[k], dq[k] = road_eval(kind, rps, 0, prof, t[k])


# the kernels read the kinds and slots of hps_gym.roads.packed as compile-time constants:
# recompile them when it changes.
bind_caches(globals(), __name__, ("hps_gym.roads.packed",))
