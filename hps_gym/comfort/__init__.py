"""Whole-body vibration frequency weightings and ride/road-holding metrics.

Frequency weightings follow ISO 2631-1:1997, Annex A (Table A.2 parameters, the
analog transfer-function definition); the evaluation quantities follow §6
(§6.1 weighted r.m.s., §6.3.1 running r.m.s. and MTVV, §6.3.2 VDV, §6.2 crest
factor) and the comfort scale of Annex C.2.3. Road-holding and packaging
metrics (tire load, lift-off, travel, stops, valve activity) are plain numpy.

Modules, each importing only those before it:

* :mod:`~hps_gym.comfort.records` - validation of the signal records;
* :mod:`~hps_gym.comfort.weighting` - the analog Annex A weightings Wk and Wd
  (:func:`weighting_gain`);
* :mod:`~hps_gym.comfort.design` - their digital second-order sections
  (:func:`weighting_sos`);
* :mod:`~hps_gym.comfort.filtering` - weighting a record (:func:`apply_weighting`);
* :mod:`~hps_gym.comfort.vibration` - §6 quantities (:func:`weighted_rms`,
  :func:`running_rms`, :func:`mtvv`, :func:`vdv`, :func:`crest_factor`);
* :mod:`~hps_gym.comfort.reaction` - the Annex C.2.3 scale (:func:`comfort_reaction`);
* :mod:`~hps_gym.comfort.road_holding` - tire load and lift-off
  (:func:`dynamic_load_ratio`, :func:`lift_off_time`);
* :mod:`~hps_gym.comfort.travel` - strut travel and stops (:func:`travel_stats`,
  :func:`time_on_stops`);
* :mod:`~hps_gym.comfort.valve_motion` - :func:`valve_activity`.
"""

from __future__ import annotations

from hps_gym.comfort.design import weighting_sos
from hps_gym.comfort.filtering import apply_weighting
from hps_gym.comfort.reaction import COMFORT_REACTIONS, comfort_reaction
from hps_gym.comfort.road_holding import dynamic_load_ratio, lift_off_time
from hps_gym.comfort.travel import time_on_stops, travel_stats
from hps_gym.comfort.valve_motion import valve_activity
from hps_gym.comfort.vibration import crest_factor, mtvv, running_rms, vdv, weighted_rms
from hps_gym.comfort.weighting import F1_HIGH_PASS, F2_LOW_PASS, WEIGHTINGS, weighting_gain

__all__ = [
    "COMFORT_REACTIONS",
    "F1_HIGH_PASS",
    "F2_LOW_PASS",
    "WEIGHTINGS",
    "apply_weighting",
    "comfort_reaction",
    "crest_factor",
    "dynamic_load_ratio",
    "lift_off_time",
    "mtvv",
    "running_rms",
    "time_on_stops",
    "travel_stats",
    "valve_activity",
    "vdv",
    "weighted_rms",
    "weighting_gain",
    "weighting_sos",
]
