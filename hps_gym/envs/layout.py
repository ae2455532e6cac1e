"""The named layout of the env kernel's packed arrays, and the observation table.

The compiled step (:mod:`hps_gym.envs.kernels`) reads and writes flat float64 arrays;
their offsets are named here once: :class:`Work` (the per-car scalars of ``work``),
:class:`Out` (the rows of ``out``: the physics signals, the weighted acceleration, the
reward terms, the flags, the time), :class:`Cfg` (the head of ``cfg``), and the entries
of the observation (:func:`observation_table`). The readable name is the API; the offset
is the kernel's business.
"""

from __future__ import annotations

from enum import IntEnum

import numpy as np

from hps_gym import physics
from hps_gym.envs.config import EnvConfig
from hps_gym.rewards import REWARD_TERMS

__all__ = ["CFG_HEAD", "C_HEAD", "Cfg", "INFO_COLS", "INFO_KEYS", "NOISE_BLOCK", "N_OUT",
           "OBS_FULL", "OBS_PRESSURE", "OBS_SENSORS", "OUT_NAMES", "Out", "PHYSICS_BLOCK",
           "PREVIEW_BOUND", "WORK_COLUMNS", "Work", "observation_table"]

# --- layout ----------------------------------------------------------------------------

WORK_COLUMNS: tuple[str, ...] = (
    "ACT", "UPREV", "VEST", "INV_AREF", "INV_FREF", "STEP", "NPTR", "AW_MS", "AW", "FILT")
"""Columns of ``work`` (the per-car scalars after the physics state, see Core.buf):
the action, the last opening, the body velocity estimate, 1 / a_ref, 1 / F_ref, the
step count, the noise pointer, the mean square of the Wk-weighted body acceleration over
the last step's RK4 steps and its last sample, then (from FILT on) the Wk filter state,
2 per section, and the noise block."""
Work = IntEnum("Work", [(name, k) for k, name in enumerate(WORK_COLUMNS)])
"""Named columns of ``work`` (generated from :data:`WORK_COLUMNS`)."""

OUT_NAMES: tuple[str, ...] = (
    physics.SIGNALS + ("body_acc_weighted", "body_acc_weighted_ms")
    + tuple(f"reward_{t}" for t in REWARD_TERMS) + ("reward", "terminated", "truncated", "time"))
"""Rows of ``out``: the physics signals, then the weighted acceleration (the last RK4
step's sample and the mean square over the control step), the reward terms, the reward,
the flags and the time."""
Out = IntEnum("Out", [(name.upper(), k) for k, name in enumerate(OUT_NAMES)])
"""Named rows of ``out`` (generated from :data:`OUT_NAMES`, e.g. ``Out.BODY_ACC``)."""
N_OUT = len(OUT_NAMES)

CFG_HEAD: tuple[str, ...] = (
    "DT", "H", "NSUB", "ALPHA", "MAXDA", "AC", "LOGR", "LAMV", "WC", "WT", "WTIRE", "WCH",
    "WTERM", "ONSET", "TSTOP", "TLIFT", "STOPHIT", "NSTEPS", "FULL", "NPREV", "NOISE", "NBLOCK",
    "NOBS", "NSOS", "SOS", "PREV", "LOW", "HIGH", "AWBUF", "NOISEOFF", "PGAS0", "PGASK")
"""Scalars at the head of ``cfg`` (see :meth:`Core._pack_cfg`); SOS, PREV, LOW and HIGH
hold the offsets of the variable-length sections that follow the head (the Wk
sections at the RK4 rate, the preview times, the observation bounds); AWBUF and NOISEOFF
are the ``work`` columns of the acceleration scratch and of the noise block."""
Cfg = IntEnum("Cfg", [(name, k) for k, name in enumerate(CFG_HEAD)])
"""Named slots of the ``cfg`` head (generated from :data:`CFG_HEAD`)."""
C_HEAD = len(CFG_HEAD)

NOISE_BLOCK = 256
"""Noise samples drawn per car at a time (refilled from the env's generator)."""

INFO_KEYS: tuple[str, ...] = (
    "deflection", "deflection_rate", "orifice_area", "elastic_force", "damping_force",
    "stop_force", "suspension_force", "tire_force", "body_acc", "axle_acc",
    "body_acc_weighted", "body_acc_weighted_ms", "road_height", "time",
) + tuple(f"reward_{t}" for t in REWARD_TERMS)
"""Keys of the per-step ``info`` (each a float [SI units]), in this order."""
INFO_COLS = np.array([OUT_NAMES.index(k) for k in INFO_KEYS], dtype=np.int64)

# --- observation table -----------------------------------------------------------------

OBS_SENSORS: tuple[tuple[str, str, float], ...] = (
    ("deflection", "m", 0.5),
    ("deflection_rate", "m/s", 20.0),
    ("body_acc", "m/s^2", 500.0),
    ("axle_acc", "m/s^2", 5000.0),
    ("valve_opening", "-", 1.0),
    ("body_vel_est", "m/s", 20.0),
)
"""(name, unit, bound) of the sensor observation; the Box is [-bound, bound]."""
OBS_FULL: tuple[tuple[str, str, float], ...] = (
    ("body_pos", "m", 2.0),
    ("axle_pos", "m", 2.0),
    ("body_vel", "m/s", 20.0),
    ("axle_vel", "m/s", 20.0),
    ("road_height", "m", 2.0),
    ("road_rate", "m/s", 50.0),
)
"""Extra entries of ``observation="full"``."""
PREVIEW_BOUND = 2.0
"""Bound of each road-preview height [m]."""
OBS_PRESSURE: tuple[str, str, float] = ("strut_pressure", "MPa", 200.0)
"""The entry ``strut_pressure=True`` appends (last)."""


def observation_table(config: EnvConfig) -> list[tuple[str, str, float]]:
    """(name, unit, bound) of every observation entry of a config, in order."""
    rows = list(OBS_SENSORS)
    if config.observation == "full":
        rows += list(OBS_FULL)
    rows += [(f"road_preview_{tau:g}s", "m", PREVIEW_BOUND) for tau in config.preview]
    if config.strut_pressure:
        rows.append(OBS_PRESSURE)
    return rows



PHYSICS_BLOCK = 7
"""Per-car floats of ``buf`` ahead of ``work``: the state (4), t, area and cmd."""
