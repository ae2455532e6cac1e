"""The quarter car's road splits as half-truck episodes.

A half-truck episode is a road and a payload; the quarter car's scenarios also name a
strut (``axle``). :func:`as_truck` maps them: the axle becomes ``"truck"``, scenarios
that differ only in their axle become one, and a sine by frequency (a rig input with no
speed, which would shake both axles in phase) is driven at :data:`SINE_SPEED`, so the
rear tire meets it L / v later like every other road. The splits stay the quarter car's
(:mod:`hps_gym.analysis.suite`): tuning sees only :func:`training`, the best law is chosen
on :func:`validation`, results are reported on :func:`evaluation` and :func:`heldout`.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterable
from typing import Any

from hps_gym.analysis import suite
from hps_gym.analysis.suite import Scenario

__all__ = ["AXLE", "SINE_SPEED", "TRAINING_VARIANTS", "as_truck", "evaluation", "heldout",
           "training", "training_env_kwargs", "training_roads", "validation"]

AXLE = "truck"
"""The ``axle`` of every half-truck scenario (both axles at once)."""
SINE_SPEED = 10.0
"""Speed [m/s] at which the half-truck drives the quarter car's sines by frequency (a
sine of f Hz is then a road of wavelength 10 / f m, the rear axle 0.42 s behind)."""


def _with_speed(s: Scenario) -> Scenario:
    road = dict(s.road)
    if road.get("type") == "sine" and not road.get("speed"):
        road["speed"] = SINE_SPEED
    return dataclasses.replace(s, axle=AXLE, road=road)


def as_truck(scenarios: Iterable[Scenario]) -> list[Scenario]:
    """Half-truck scenarios of quarter-car ones (see the module), in their first order;
    two scenarios with the same family, road, load and seed are one episode."""
    out: dict[tuple, Scenario] = {}
    for s in map(_with_speed, scenarios):
        key = (s.family, s.road_name, repr(sorted(s.road.items())), repr(s.load), s.seed)
        out.setdefault(key, s)
    return list(out.values())


def training(n_default: int = 8, n_iso: int = 6) -> list[Scenario]:
    """The tuning roads: :func:`hps_gym.analysis.suite.training_scenarios` (the roads drawn
    for the front and the rear strut, full and empty: 56 episodes of 10 s)."""
    return as_truck(suite.training_scenarios(n_default, n_iso))


def validation(seeds: int = 2) -> list[Scenario]:
    """The model-selection roads: :func:`hps_gym.analysis.suite.validation_scenarios`
    (6 roads x full, empty x ``seeds`` seeds)."""
    return as_truck(suite.validation_scenarios(seeds))


def evaluation(seeds: int | None = None) -> list[Scenario]:
    """The evaluation families ``sine``, ``bump``, ``iso``
    (:func:`hps_gym.analysis.suite.evaluation_suite`: 13 roads x full, empty x seeds)."""
    return as_truck(suite.evaluation_suite(seeds=seeds))


def heldout(seeds: int | None = None) -> list[Scenario]:
    """The ``heldout`` family (:func:`hps_gym.analysis.suite.heldout_scenarios`: 4 roads x
    full, empty, mid payload x seeds)."""
    return as_truck(suite.heldout_scenarios(seeds=seeds))


TRAINING_VARIANTS: tuple[dict[str, str], ...] = tuple(
    {"plant": plant, "load": load} for plant in ("paper", "field")
    for load in dict.fromkeys(load for _, load in suite.AXLE_LOADS))
"""The plants and payloads of the half-truck's training env (the held-out mid payload is
not among them): the quarter car's :data:`hps_gym.analysis.training_env.TRAINING_VARIANTS`
without the strut."""


def training_roads() -> dict[str, Any]:
    """The road distribution an agent trains on: the quarter car's training roads
    (:func:`hps_gym.analysis.training_env.training_roads`, the distribution
    :func:`training` draws from, none of them a validation, evaluation or held-out
    road) with its sines by frequency driven at :data:`SINE_SPEED`, as :func:`as_truck`
    drives them."""
    from hps_gym.analysis.training_env import training_roads as qc_roads

    spec = qc_roads()
    roads = []
    for road in spec["roads"]:
        road = dict(road)
        if road.get("type") == "sine" and not road.get("speed"):
            road["speed"] = SINE_SPEED
        roads.append(road)
    return {**spec, "roads": roads}


def training_env_kwargs() -> dict[str, Any]:
    """The half-truck's training env (``benchmark_env: true`` of an ``HPSHalfTruck-v0``
    training config): ``road`` (:func:`training_roads`) and ``variants``
    (:data:`TRAINING_VARIANTS`, one env per variant; the default reward)."""
    return {"road": training_roads(), "variants": [dict(v) for v in TRAINING_VARIANTS]}
