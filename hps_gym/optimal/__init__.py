"""Model-based control on the env's own equations (needs the ``optimal`` extra, CasADi).

* :func:`optimal_schedule`: the semi-active ceiling of one episode, the best
  open-loop valve schedule found by direct multiple shooting with IPOPT on a
  smoothed copy of the env's equations, re-simulated on the exact env.
* :class:`MPC`: receding-horizon nonlinear MPC on the same model, with or
  without a road preview.

Importing this package does not import CasADi; the first solver built does,
and raises an ImportError naming ``pip install -e ".[optimal]"`` when it is
missing.
"""

from __future__ import annotations

from hps_gym._lazy import lazy_getattr

__all__ = ["MPC", "OptimalResult", "Smoothing", "StartReport", "fraction_of_ceiling",
           "headroom_closed", "make_scenario", "optimal_schedule", "replay_return", "rollout"]

_LAZY = {
    "MPC": "hps_gym.optimal.mpc",
    "OptimalResult": "hps_gym.optimal.ceiling",
    "StartReport": "hps_gym.optimal.ceiling",
    "optimal_schedule": "hps_gym.optimal.ceiling",
    "Smoothing": "hps_gym.optimal.model",
    "make_scenario": "hps_gym.optimal.scenario",
    "replay_return": "hps_gym.optimal.scenario",
    "rollout": "hps_gym.optimal.scenario",
    "fraction_of_ceiling": "hps_gym.optimal.yardsticks",
    "headroom_closed": "hps_gym.optimal.yardsticks",
}

__getattr__ = lazy_getattr(__name__, _LAZY)
