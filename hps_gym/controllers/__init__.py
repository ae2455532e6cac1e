"""Classical semi-active suspension laws for HPSQuarterCar-v0, with SB3's ``predict``.

Every controller drives the one action of the env, the normalised valve
opening ``a`` in [-1, 1] (``a = -1`` is the smallest orifice, the hardest
damping; ``a = 0`` the paper's passive 7.5 mm orifice; ``a = +1`` the largest,
the softest). They read only what the truck's sensors give (the env's
``observation="sensors"`` entries, found by name):

* strut deflection x = z_b - z_a [m] and its rate v_rel = dx/dt [m/s],
* body acceleration [m/s^2] and the estimated body velocity v_b [m/s],
* the axle velocity follows as v_a = v_b - v_rel.

A semi-active damper can only choose how hard it resists the relative motion;
its force on the body always opposes v_rel (it never adds energy). The laws
therefore fall into two kinds:

* on-off laws choose between an "on" (hard) and an "off" (soft) opening from
  the sign of a product of measured signals (Skyhook on-off, Groundhook on-off,
  ADD, Mixed SH-ADD);
* continuous laws ask for a damper force magnitude |F| (zero when the wanted
  force would have to push, "clipped" as in Karnopp's skyhook) and invert the
  orifice law of :mod:`hps_gym.physics`,
  |F| = K_d v_rel^2 / A_eff^2 + c_f |v_rel|, A_eff = A_1 (rebound) or
  A_1 + A_2 (compression, check valve open), for the orifice area A_1, clipped
  into [A_min, A_max] and converted to the action (:meth:`StrutModel.area_for_force`).

Gains are dimensionless: a damping coefficient is ``zeta`` times a reference
critical damping of the car the env simulates (body mode 2 sqrt(k_gas m_b),
wheel mode 2 sqrt((k_t + k_gas) m_a)), so one set of gains serves the front and
rear struts, full and empty. Constructed with defaults, a controller reads its
gains from the plant's package data file ``hps_gym/data/classical_gains.yaml`` (or
``classical_gains_<plant>.yaml``, written by
``scripts/tune_classical.py``, tuned on the training roads; see
``docs/evaluation/evaluation.md``); any gain can be given as a keyword instead.

Model-based control is not here: :class:`hps_gym.optimal.MPC` (the ``optimal`` extra)
is full-state nonlinear MPC on the env's own equations; it lives with the optimiser,
which uses these laws' commands as its starts.

All classical controllers are stateless: ``predict`` takes one observation (n_obs,) or a
batch (N, n_obs) and returns the action(s) with shape (1,) or (N, 1) (or an
index / (N,) indices for a discrete-action env).

Modules: :mod:`~hps_gym.controllers.strut` (what a law knows of the strut),
:mod:`~hps_gym.controllers.gains` (the gains, one frozen dataclass per law, and the gains
file), :mod:`~hps_gym.controllers.base` (``predict``), one module per family of laws
(:mod:`~hps_gym.controllers.fixed`, :mod:`~hps_gym.controllers.hooks`,
:mod:`~hps_gym.controllers.hybrid`, :mod:`~hps_gym.controllers.acceleration`) and
:mod:`~hps_gym.controllers.registry` (every key, one class each).

>>> from hps_gym.controllers import make_controller
>>> law = make_controller("mixed_sh_add", {"plant": "field", "axle": "rear"})
>>> sorted(law.gains)
['crossover_hz', 'off_action', 'on_action']
"""

from __future__ import annotations

from hps_gym.controllers.acceleration import ADD, MixedSHADD, add_on, mixed_sh_add_on
from hps_gym.controllers.base import Controller
from hps_gym.controllers.fixed import BestPassive, Passive
from hps_gym.controllers.gains import (
    DEFAULT_GAINS,
    GAIN_SCHEMA,
    GAINS_PATH,
    SECTIONS,
    gains_path,
    load_gains,
)
from hps_gym.controllers.hooks import (
    Groundhook,
    GroundhookOnOff,
    OnOffLaw,
    Skyhook,
    SkyhookOnOff,
    groundhook_force,
    groundhook_on,
    skyhook_force,
    skyhook_on,
)
from hps_gym.controllers.hybrid import Hybrid, hybrid_force
from hps_gym.controllers.registry import (
    CLASSICAL,
    CONTROLLER_KEYS,
    CONTROLLERS,
    classical_controllers,
    make_controller,
)
from hps_gym.controllers.strut import (
    SENSOR_NAMES,
    Sensors,
    StrutModel,
    observation_indices,
    strut_model,
)

__all__ = [
    "ADD", "BestPassive", "CLASSICAL", "CONTROLLERS", "CONTROLLER_KEYS", "Controller",
    "DEFAULT_GAINS", "GAINS_PATH", "GAIN_SCHEMA", "Groundhook", "GroundhookOnOff", "Hybrid",
    "MixedSHADD", "OnOffLaw", "Passive", "SECTIONS", "SENSOR_NAMES", "Sensors", "Skyhook",
    "SkyhookOnOff", "StrutModel", "add_on", "classical_controllers", "gains_path",
    "groundhook_force", "groundhook_on", "hybrid_force", "load_gains", "make_controller",
    "mixed_sh_add_on", "observation_indices", "skyhook_force", "skyhook_on", "strut_model",
]
