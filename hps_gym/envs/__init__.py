"""The HPSQuarterCar-v0 environments: single (:mod:`.quarter_car`) and vector (:mod:`.vector`).

Names are imported lazily so that ``import hps_gym`` (registration) stays cheap.
"""

from __future__ import annotations

from hps_gym._lazy import lazy_getattr

__all__ = ["ConfigError", "DEFAULT_ROADS", "EnvConfig", "HPSQuarterCarEnv",
           "HPSQuarterCarVectorEnv", "RoadSampler"]

_LAZY = {
    "ConfigError": "hps_gym.envs.config",
    "EnvConfig": "hps_gym.envs.config",
    "DEFAULT_ROADS": "hps_gym.envs.road_dist",
    "RoadSampler": "hps_gym.envs.road_dist",
    "HPSQuarterCarEnv": "hps_gym.envs.quarter_car",
    "HPSQuarterCarVectorEnv": "hps_gym.envs.vector",
}


__getattr__ = lazy_getattr(__name__, _LAZY)
