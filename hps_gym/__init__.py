"""hps-gym: a Gymnasium environment for semi-active hydro-pneumatic truck suspensions.

``import hps_gym`` registers ``HPSQuarterCar-v0`` (single env and native vector
env) with Gymnasium; ``gym.make("hps_gym:HPSQuarterCar-v0")`` does the import
for you. The public names below are imported lazily, so registration does not
load numba or scipy.
"""

from __future__ import annotations

from hps_gym._lazy import lazy_getattr

__version__ = "0.1.0"

ENV_ID = "HPSQuarterCar-v0"
"""The registered environment id."""
HALF_TRUCK_ENV_ID = "HPSHalfTruck-v0"
"""The half-truck's environment id (:mod:`hps_gym.half_truck`)."""

__all__ = ["ENV_ID", "HALF_TRUCK_ENV_ID", "ConfigError", "EnvConfig", "HPSQuarterCarEnv",
           "HPSQuarterCarVectorEnv",
           "RewardConfig", "register_envs", "__version__"]


def register_envs() -> None:
    """Register HPSQuarterCar-v0 and HPSHalfTruck-v0 with Gymnasium (idempotent; runs on
    ``import hps_gym``).

    Gymnasium 1.x has no plugin scan: ``gym.make("hps_gym:HPSQuarterCar-v0")`` (its
    ``module:id`` form) imports this package first, which registers the env.

    The episode length is ``duration / dt`` of the keywords an env is made with, and the
    env truncates itself there; the registration therefore holds no fixed
    ``max_episode_steps`` (``gym.spec(ENV_ID).max_episode_steps`` is None before any
    ``make``), so ``make`` adds no ``TimeLimit`` that could disagree with it. The made
    env's ``spec`` says its own length (``env.spec.max_episode_steps``, what
    ``TimeAwareObservation`` reads), and so does the native vector env's. An explicit
    ``gym.make(..., max_episode_steps=n)`` still adds ``TimeLimit(n)``.
    """
    import gymnasium as gym

    if ENV_ID not in gym.registry:
        gym.register(id=ENV_ID, entry_point="hps_gym.envs.quarter_car:HPSQuarterCarEnv",
                     vector_entry_point="hps_gym.envs.vector:HPSQuarterCarVectorEnv",
                     max_episode_steps=None)
    if HALF_TRUCK_ENV_ID not in gym.registry:  # its episode length: as the quarter car's
        gym.register(id=HALF_TRUCK_ENV_ID, entry_point="hps_gym.half_truck.env:HPSHalfTruckEnv",
                     vector_entry_point="hps_gym.half_truck.vector:HPSHalfTruckVectorEnv",
                     max_episode_steps=None)


_LAZY = {
    "ConfigError": "hps_gym.envs.config",
    "EnvConfig": "hps_gym.envs.config",
    "HPSQuarterCarEnv": "hps_gym.envs.quarter_car",
    "HPSQuarterCarVectorEnv": "hps_gym.envs.vector",
    "RewardConfig": "hps_gym.rewards",
}


__getattr__ = lazy_getattr(__name__, _LAZY)


register_envs()
