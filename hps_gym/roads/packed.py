"""The packed form of a road that the compiled kernels read.

A road is packed as its kind (:data:`FLAT`, :data:`SINE`, :data:`BUMPS` or
:data:`PROFILE`), a row of :data:`N_ROAD_PARAMS` floats whose slots are named
per kind (:class:`Sine`, :class:`Bump`, :class:`Profile`) and, for a sampled
profile, its samples in a profile bank shared by a batch of roads
(:func:`pack_roads`). The kernels of :mod:`hps_gym.roads.kernels` evaluate it.
"""

from __future__ import annotations

from enum import IntEnum

import numpy as np

from hps_gym.roads.envelope import check_contact_length

FLAT, SINE, BUMPS, PROFILE = 0, 1, 2, 3
N_ROAD_PARAMS = 8
"""Length of a packed road's parameter row; its slots are named per kind below."""


class Sine(IntEnum):
    """Slots of a packed sine road: amplitude [m], omega [rad/s], phase [rad], and the
    amplitude the tire feels [m] (enveloped)."""

    AMPLITUDE = 0
    OMEGA = 1
    PHASE = 2
    TIRE_AMPLITUDE = 3


class Bump(IntEnum):
    """Slots of a packed bump series: height [m], length [m], speed [m/s], start of the
    first bump [m], spacing [m], count, half the tire's contact length [m], and the end
    of the last bump from the start of the first [m]."""

    HEIGHT = 0
    LENGTH = 1
    SPEED = 2
    START = 3
    SPACING = 4
    COUNT = 5
    HALF_CONTACT = 6
    END = 7


class Profile(IntEnum):
    """Slots of a packed sampled profile: speed [m/s], sample spacing [m], start offset
    [m], samples, its row of the profile bank, and the bank channel the tire reads (0:
    the road, 2: the enveloped road)."""

    SPEED = 0
    DX = 1
    X0 = 2
    N = 3
    ROW = 4
    TIRE_CHANNEL = 5


def set_profile_row(rp: np.ndarray, row: int) -> None:
    """Point a packed profile road's parameter row ``rp`` at row ``row`` of the bank."""
    rp[Profile.ROW] = row


def pack_roads(roads, duration: float, contact_lengths=0.0
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Pack roads for the kernel: kinds (N,), params (N, 8), profile bank (K, M, C).

    Args:
        roads: Road objects.
        duration: Time span the profiles must cover [s].
        contact_lengths: Tire contact length of each road's car [m] (scalar or
            one per road); 0 = point contact.
    """
    lengths = np.broadcast_to(np.asarray(contact_lengths, dtype=float), (len(roads),))
    kinds = np.zeros(len(roads), dtype=np.int64)
    rps = np.zeros((len(roads), N_ROAD_PARAMS))
    profiles = []
    for i, road in enumerate(roads):
        kinds[i], rps[i], prof = road.encode(duration, check_contact_length(lengths[i]))
        if prof is not None:
            set_profile_row(rps[i], len(profiles))
            profiles.append(prof)
    if not profiles:
        return kinds, rps, np.zeros((1, 1, 2))
    m = max(p.shape[0] for p in profiles)
    bank = np.zeros((len(profiles), m, max(p.shape[1] for p in profiles)))
    for k, p in enumerate(profiles):
        bank[k, : p.shape[0], : p.shape[1]] = p
    return kinds, rps, bank
