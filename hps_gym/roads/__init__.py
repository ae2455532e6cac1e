"""Road inputs: height q(t) [m] and its rate dq/dt [m/s] at any time.

Road types (all SI units):

* :class:`FlatRoad` - q = 0.
* :class:`SineRoad` - Eq. 14, q = q0 sin(2 pi f t + phase), by frequency or by
  wavelength and speed (f = v / L).
* :class:`BumpRoad` - Eq. 15, half-sine bumps of height q0 and length L_E
  passed at speed v, the first starting at position x0, ``count`` bumps
  ``spacing`` metres apart (one bump by default).
* :class:`ISO8608Road` - a random profile of an ISO 8608:2016 class (A-H) with
  displacement PSD G_d(n) = G_d(n0) (n / n0)^-w, n0 = 0.1 cycle/m, synthesised
  by the inverse FFT of random-phase harmonics: a periodic profile fixed by
  its fields (seed, class, speed, period), whatever span is simulated.

Every road is evaluated by the one compiled function :func:`road_eval`; the
Python methods call it too. What the tire feels is :func:`tire_road_eval`: the
same road averaged over the tire's contact patch (enveloping, see
:func:`envelope_factor`) when the car has a contact length, else the road
itself. The physics kernel calls it at each RK4 stage; previews,
:meth:`Road.height` and the ``road_height`` signal stay the raw road.
A road is also named by a plain mapping (:func:`as_road`), e.g.
``{"type": "sine", "frequency": 2.0, "amplitude": 0.05}``.

Modules, each importing only those before it:

* :mod:`~hps_gym.roads.envelope` - tire enveloping (:func:`envelope_factor`);
* :mod:`~hps_gym.roads.packed` - the packed form the kernels read (kinds,
  parameter slots, :func:`pack_roads`);
* :mod:`~hps_gym.roads.kernels` - the compiled kernels (:func:`road_eval`,
  :func:`tire_road_eval`, the sine phase helpers), inlined by the physics and
  env kernels;
* :mod:`~hps_gym.roads.base` - the :class:`Road` base class and :class:`FlatRoad`;
* :mod:`~hps_gym.roads.sine`, :mod:`~hps_gym.roads.bumps`,
  :mod:`~hps_gym.roads.iso8608` - the road types;
* :mod:`~hps_gym.roads.mapping` - roads from plain mappings (:func:`as_road`).

The physics and env kernels inline the kernels of this package and read its
constants, so their numba caches are bound to every file of the package
(:func:`hps_gym._numba_cache.bind_caches`).
"""

from __future__ import annotations

from hps_gym.roads.base import FlatRoad, Road
from hps_gym.roads.bumps import BumpRoad
from hps_gym.roads.envelope import envelope_factor
from hps_gym.roads.iso8608 import (
    ISO8608_CLASSES,
    ISO8608_MIN_PERIOD,
    ISO8608_N0,
    ISO8608_PERIOD_TIME,
    ISO8608Road,
    iso8608_profile,
    iso8608_psd,
)
from hps_gym.roads.kernels import (
    road_eval,
    sine_from_phase,
    sine_phase,
    sine_rotate,
    sine_rotation,
    sine_tire_from_phase,
    tire_road_eval,
)
from hps_gym.roads.mapping import REQUIRED_KEYS, SINE_BY_WAVELENGTH, as_road, road_keys
from hps_gym.roads.packed import (
    BUMPS,
    FLAT,
    N_ROAD_PARAMS,
    PROFILE,
    SINE,
    Bump,
    Profile,
    Sine,
    pack_roads,
    set_profile_row,
)
from hps_gym.roads.sine import SineRoad

__all__ = [
    "BUMPS",
    "FLAT",
    "ISO8608_CLASSES",
    "ISO8608_MIN_PERIOD",
    "ISO8608_N0",
    "ISO8608_PERIOD_TIME",
    "N_ROAD_PARAMS",
    "PROFILE",
    "REQUIRED_KEYS",
    "SINE",
    "SINE_BY_WAVELENGTH",
    "Bump",
    "BumpRoad",
    "FlatRoad",
    "ISO8608Road",
    "Profile",
    "Road",
    "Sine",
    "SineRoad",
    "as_road",
    "envelope_factor",
    "iso8608_profile",
    "iso8608_psd",
    "pack_roads",
    "road_eval",
    "road_keys",
    "set_profile_row",
    "sine_from_phase",
    "sine_phase",
    "sine_rotate",
    "sine_rotation",
    "sine_tire_from_phase",
    "tire_road_eval",
]
