"""Reward of HPSQuarterCar-v0: named terms, their weights and their normalisation.

The default weights (:class:`RewardConfig`) are the benchmark objective: every
controller is tuned for them and the evaluation (:mod:`hps_gym.analysis`) ranks
by them. Their rationale (ride comfort first; road holding and the stops as
the costs a mine pays) is in ``docs/objective.md``. At the passive strut they
trade 1 % of Wk-weighted RMS against 2 % of RMS dynamic tire load, and 1 % of
the time on a stop against about 5 % of Wk-weighted RMS.

The reward of one control step is the sum of five named terms (each is also
returned in ``info["reward_<term>"]``)::

    reward = comfort + travel + tire_load + chatter + termination

with, at the end of the step (time t_{k+1}):

* ``comfort  = -w_comfort   mean(a_w^2) / a_ref^2`` - ride comfort first: a_w [m/s^2]
  is the body acceleration weighted with ISO 2631-1 Wk by the streaming filter
  (:mod:`hps_gym.streaming`, coefficients from :func:`hps_gym.comfort.weighting_sos`
  at the integration rate substeps / dt, 1 kHz by default), sampled at every RK4 step
  of the control step, and the mean is over those samples. Summed over an episode
  this is -w_comfort n_steps (a_w,RMS / a_ref)^2 with the 1 kHz RMS of the whole
  record, the same value an offline analysis of the 1 kHz signal gives.
* ``tire_load = -w_tire_load (F_t / F_ref)^2`` - road friendliness: F_t [N] is the
  dynamic tire force (total tire load minus the static load W).
* ``travel   = -w_travel    max(0, (u - u_0) / (1 - u_0))^2`` - travel towards the
  stops: u = -x / bump_travel in compression and x / rebound_travel in
  extension (u = 1 at a stop), u_0 = ``travel_onset``. Zero in the middle of
  the stroke, 1 at a stop, growing beyond.
* ``chatter  = -w_chatter   (du)^2`` - valve chatter: du is the change of the
  commanded normalised opening u = (action + 1) / 2 in [0, 1] since the last
  step (the first step of an episode compares with the passive opening 0.5).
* ``termination = -w_termination * (steps left)`` on a step that terminates the
  episode (only if termination was asked for, see ``EnvConfig.terminate_on``),
  else 0. With every other term <= 0, ending early would otherwise pay; the
  penalty makes ending early cost more than finishing at about twice the
  passive strut's per-step cost.

Normalisation (``normalization``):

* ``"passive"`` (default): a_ref and F_ref are the RMS of a_w and F_t that the
  *passive* strut (action 0, the paper's 7.5 mm orifice) reaches on the *same
  road* over a full episode, computed at reset with the same compiled step
  (and cached per road). Then the passive strut scores exactly
  ``-w_comfort`` and ``-w_tire_load`` per step on average on every road, and a
  controller's mean comfort term is minus its squared weighted-RMS ratio to
  passive. This makes episodes on different roads comparable: the passive
  weighted RMS spans more than two orders of magnitude over the default roads
  (about 0.05 m/s^2 on a 0.5 Hz, 1 cm sine to 15 m/s^2 on a 5 Hz, 5 cm sine), so
  a fixed scale would let the roughest roads dominate every return. Floors
  (``a_ref_floor``, ``tire_ref_floor``) keep the scale finite on flat roads.
* ``"fixed"``: a_ref = ``a_ref`` [m/s^2] and F_ref = ``tire_ref`` x W on every road
  (cheaper resets, rewards in absolute units).

Travel and chatter stay absolute: the stops and the valve's wear are the
same hardware limits on every road.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from numba import njit

from hps_gym.validate import positive

REWARD_TERMS: tuple[str, ...] = ("comfort", "travel", "tire_load", "chatter", "termination")
"""Names of the reward terms, in the order of their ``info`` columns."""

NORMALIZATIONS = ("passive", "fixed")


@dataclass(frozen=True)
class RewardConfig:
    """Weights and scales of the reward terms (see the module docstring)."""

    comfort: float = 1.0
    """Weight w_comfort of the Wk-weighted body acceleration term [-]."""
    travel: float = 10.0
    """Weight w_travel of the travel-towards-the-stops term [-] (``docs/objective.md``)."""
    tire_load: float = 0.5
    """Weight w_tire_load of the dynamic tire load term [-] (``docs/objective.md``)."""
    chatter: float = 0.1
    """Weight w_chatter of the valve chatter term [-]."""
    termination: float = 2.0
    """Penalty w_termination per remaining step when an episode terminates [-]."""
    normalization: str = "passive"
    """``"passive"``: a_ref, F_ref from the passive strut on the same road; ``"fixed"``."""
    a_ref: float = 1.0
    """Reference weighted acceleration for ``normalization="fixed"`` [m/s^2]."""
    tire_ref: float = 0.25
    """Reference dynamic tire load for ``"fixed"``, as a fraction of the static load W [-]."""
    a_ref_floor: float = 0.05
    """Lower bound of the passive a_ref [m/s^2] (flat or nearly flat roads)."""
    tire_ref_floor: float = 0.01
    """Lower bound of the passive F_ref, as a fraction of W [-]."""
    travel_onset: float = 0.7
    """Fraction u_0 of the travel to a stop where the travel penalty starts [-], in [0, 1)."""

    def __post_init__(self) -> None:
        for f in ("comfort", "travel", "tire_load", "chatter", "termination"):
            positive(f"reward.{f}", getattr(self, f), allow_zero=True)
        if self.normalization not in NORMALIZATIONS:
            raise ValueError(f"reward.normalization={self.normalization!r} is not one of "
                             f"{list(NORMALIZATIONS)}")
        for f in ("a_ref", "tire_ref", "a_ref_floor", "tire_ref_floor"):
            positive(f"reward.{f}", getattr(self, f))
        positive("reward.travel_onset", self.travel_onset, allow_zero=True)
        if not self.travel_onset < 1.0:
            raise ValueError(f"reward.travel_onset={self.travel_onset!r} must be < 1")

    @classmethod
    def coerce(cls, spec: RewardConfig | Mapping[str, Any] | None) -> RewardConfig:
        """A RewardConfig from itself, a mapping of its fields, or None (defaults).

        Raises:
            ValueError: an unknown key (named) or a bad value.
        """
        if spec is None:
            return cls()
        if isinstance(spec, cls):
            return spec
        if not isinstance(spec, Mapping):
            raise ValueError(f"reward must be a RewardConfig or a mapping; got {spec!r}")
        valid = {f.name for f in dataclasses.fields(cls)}
        unknown = set(spec) - valid
        if unknown:
            raise ValueError(f"unknown reward key(s) {sorted(unknown)}; valid: {sorted(valid)}")
        return cls(**dict(spec))


# --- the compiled terms (called by hps_gym.envs.core) --------------------------------------


@njit(cache=True)
def comfort_term(weight, a_w_ms, inv_a_ref):
    """-w mean(a_w^2) / a_ref^2 with a_w_ms the mean square of a_w over the control step's
    RK4 steps [m^2/s^4] and 1 / a_ref [s^2/m]."""
    return -weight * (a_w_ms * inv_a_ref * inv_a_ref)


@njit(cache=True)
def tire_load_term(weight, f_t, inv_f_ref):
    """-w (F_t / F_ref)^2 with F_t [N] and 1 / F_ref [1/N]."""
    r = f_t * inv_f_ref
    return -weight * r * r


@njit(cache=True)
def travel_term(weight, x, bump_travel, rebound_travel, onset):
    """-w max(0, (u - u0) / (1 - u0))^2, u = x / travel to the stop on that side (x [m])."""
    u = -x / bump_travel if x < 0.0 else x / rebound_travel
    if u <= onset:
        return 0.0
    e = (u - onset) / (1.0 - onset)
    return -weight * e * e


@njit(cache=True)
def chatter_term(weight, du):
    """-w du^2, du the change of the commanded normalised opening [-]."""
    return -weight * du * du
