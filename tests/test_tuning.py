"""The tuning of the classical laws (hps_gym.analysis.tuning), unit by unit."""

from __future__ import annotations

import math

import pytest
import yaml

from hps_gym import controllers
from hps_gym.analysis import suite, tuning


def test_gains_of_a_search_point_undo_the_log_scale():
    assert tuning._gains(("log10_zeta", "alpha"), (-1.0, 0.25)) == {"zeta": 0.1, "alpha": 0.25}


def test_minimise_finds_a_quadratic_minimum_and_checks_the_ends():
    one = tuning._minimise(lambda x: (x[0] - 0.3) ** 2, ((-1.0, 1.0),), 0, xatol=1e-4)
    assert one[0] == pytest.approx(0.3, abs=1e-3)
    edge = tuning._minimise(lambda x: x[0], ((-1.0, 1.0),), 0)
    assert edge == [-1.0]  # Brent never evaluates the bounds: the ends are checked
    two = tuning._minimise(lambda x: (x[0] - 0.2) ** 2 + (x[1] + 0.4) ** 2,
                           ((-1.0, 1.0), (-1.0, 1.0)), 5)
    assert two == pytest.approx([0.2, -0.4], abs=0.05)


def test_every_law_searches_its_own_gains_section():
    for key, (section, names, bounds, _) in tuning.LAWS.items():
        schema = controllers.GAIN_SCHEMA[section]
        assert {n[6:] if n.startswith("log10_") else n for n in names} == set(schema), key
        assert len(bounds) == len(names)


def test_a_fixed_opening_is_tuned_on_the_given_roads_only():
    scen = [s for s in suite.training_scenarios() if s.axle == "front"][:2]
    scen = [suite.Scenario(s.family, s.road_name, s.axle, s.load, s.seed, s.road, 1.0, 0.0)
            for s in scen]
    obj = tuning.Objective(scen, "paper", lambda msg: None)
    res = tuning.tune("best_passive", obj, ("action",), ((-1.0, 1.0),), 0, xatol=0.05)
    assert -1.0 <= res["gains"]["action"] <= 1.0 and res["evaluations"] > 3
    at = obj.score("best_passive", res["gains"])["objective"]
    assert res["objective"] == pytest.approx(round(at, 4))
    assert at >= obj.score("best_passive", {"action": 0.0})["objective"] - 1e-9


def test_the_gains_file_names_the_best_law_on_validation():
    result = {"laws": {"add": {"section": "add", "gains": {"on_action": -1.0, "off_action": 1.0},
                               "objective": 50.0, "validation_objective": 10.0, "terms": {},
                               "evaluations": 3},
                       "hybrid": {"section": "hybrid", "gains": {"zeta": 1.0, "alpha": 0.5},
                                  "objective": 40.0, "validation_objective": 20.0,
                                  "terms": {}, "evaluations": 3}},
              "fixed": {}}
    doc = yaml.safe_load(tuning._yaml(result, None, "paper"))
    assert doc["meta"]["best_law"] == "hybrid"  # not add, the best on the training roads
    assert doc["gains"]["add"] == {"on_action": -1.0, "off_action": 1.0}
    assert math.isclose(doc["meta"]["laws"]["hybrid"]["validation_objective"], 20.0)
