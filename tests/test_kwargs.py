"""Every public function and class of hps_gym that takes ``**kwargs`` rejects an unknown
keyword with an error that names it (the package-wide meta-test of python-control).

:func:`_kwargs_callables` finds them all by introspection; :data:`CALLS` says how
to call each with a misspelt keyword. A new ``**kwargs`` callable fails
:func:`test_every_kwargs_callable_is_checked` until it gets a row here.
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil
from collections.abc import Callable

import pytest

import hps_gym
from hps_gym import controllers, params
from hps_gym.envs.config import EnvConfig
from hps_gym.envs.quarter_car import HPSQuarterCarEnv
from hps_gym.envs.vector import HPSQuarterCarVectorEnv
from hps_gym.half_truck import params as half_params
from hps_gym.half_truck.config import HalfTruckConfig
from hps_gym.half_truck.controllers import PerStrut, WheelbasePreview
from hps_gym.half_truck.env import HPSHalfTruckEnv
from hps_gym.half_truck.vector import HPSHalfTruckVectorEnv
from hps_gym.paper.runs import default_cars

BAD = "bogus_keyword"

CALLS: dict[str, Callable[[], object]] = {
    "hps_gym.controllers.registry.make_controller":
        lambda: controllers.make_controller("skyhook_on_off", None, **{BAD: 1}),
    "hps_gym.envs.config.EnvConfig.coerce": lambda: EnvConfig.coerce(None, **{BAD: 1}),
    "hps_gym.envs.config.EnvConfig.replace": lambda: EnvConfig().replace(**{BAD: 1}),
    "hps_gym.envs.quarter_car.HPSQuarterCarEnv": lambda: HPSQuarterCarEnv(**{BAD: 1}),
    "hps_gym.envs.vector.HPSQuarterCarVectorEnv":
        lambda: HPSQuarterCarVectorEnv(num_envs=1, **{BAD: 1}),
    "hps_gym.paper.runs.default_cars": lambda: default_cars(**{BAD: 1}),
    "hps_gym.params.QuarterCarParams.replace": lambda: params.preset().replace(**{BAD: 1}),
    "hps_gym.params.preset": lambda: params.preset(**{BAD: 1}),
    "hps_gym.half_truck.config.HalfTruckConfig.coerce":
        lambda: HalfTruckConfig.coerce(None, **{BAD: 1}),
    "hps_gym.half_truck.controllers.PerStrut":
        lambda: PerStrut("skyhook_continuous", None, **{BAD: 1}),
    "hps_gym.half_truck.controllers.WheelbasePreview":
        lambda: WheelbasePreview("skyhook_continuous", {"wheelbase_preview": (0.05,)},
                                 **{BAD: 1}),
    "hps_gym.half_truck.env.HPSHalfTruckEnv": lambda: HPSHalfTruckEnv(**{BAD: 1}),
    "hps_gym.half_truck.params.HalfTruckParams.replace":
        lambda: half_params.preset().replace(**{BAD: 1}),
    "hps_gym.half_truck.params.from_quarter_cars":
        lambda: half_params.from_quarter_cars(params.preset("front"), params.preset("rear"),
                                              **{BAD: 1}),
    "hps_gym.half_truck.params.preset": lambda: half_params.preset(**{BAD: 1}),
    "hps_gym.half_truck.vector.HPSHalfTruckVectorEnv":
        lambda: HPSHalfTruckVectorEnv(num_envs=1, **{BAD: 1}),
}
"""Qualified name -> a call with the unknown keyword :data:`BAD`."""


def _takes_kwargs(fn: object) -> bool:
    try:
        sig = inspect.signature(fn)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        return False
    return any(p.kind is p.VAR_KEYWORD for p in sig.parameters.values())


def _members(obj: type) -> dict[str, object]:
    out = {"": obj.__init__} if "__init__" in vars(obj) else {}
    for name, member in vars(obj).items():
        if not name.startswith("_") and isinstance(member, (classmethod, staticmethod)):
            out["." + name] = member.__func__
        elif not name.startswith("_") and inspect.isfunction(member):
            out["." + name] = member
    return out


def _kwargs_callables() -> set[str]:
    """Qualified names of hps_gym's public functions, classes and methods with ``**kwargs``."""
    found = set()
    for info in pkgutil.walk_packages(hps_gym.__path__, "hps_gym."):
        module = importlib.import_module(info.name)
        for name, obj in vars(module).items():
            if name.startswith("_") or getattr(obj, "__module__", None) != module.__name__:
                continue
            members = _members(obj) if inspect.isclass(obj) else {"": obj}
            found |= {f"{module.__name__}.{name}{suffix}" for suffix, fn in members.items()
                      if _takes_kwargs(getattr(fn, "py_func", fn))}
    return found


def test_every_kwargs_callable_is_checked():
    found = _kwargs_callables()
    assert found == set(CALLS), (f"add to CALLS: {sorted(found - set(CALLS))}; "
                                 f"no longer take **kwargs: {sorted(set(CALLS) - found)}")


@pytest.mark.parametrize("name", sorted(CALLS))
def test_unknown_keyword_is_an_error_naming_it(name):
    with pytest.raises((TypeError, ValueError, KeyError)) as err:
        CALLS[name]()
    assert BAD in str(err.value), str(err.value)


@pytest.mark.parametrize("key", controllers.CONTROLLER_KEYS)
def test_every_controller_rejects_an_unknown_gain(key):
    with pytest.raises(TypeError, match=BAD):
        controllers.make_controller(key, None, **{BAD: 1})
