"""The evaluation layer (hps_gym.analysis): suites, replay, statistics, frontier, report."""

from __future__ import annotations

import ast
import csv
import math
from pathlib import Path

import numpy as np
import pytest
from scipy import stats

from hps_gym import controllers
from hps_gym.analysis import (
    candidates,
    ceiling,
    ceiling_section,
    findings,
    frontier,
    phrases,
    rollout,
    suite,
    summary,
)
from hps_gym.analysis import main_job as evaluate
from hps_gym.analysis import statistics as st

ROOT = Path(__file__).resolve().parents[1]

SUITE_FINGERPRINTS = {"3": "dc546e13cfa3a43c"}
"""Pinned fingerprint of the evaluation suite + held-out family per suite version."""


# --------------------------------------------------------------------------- suites


def test_suite_fingerprint_is_pinned_per_version():
    assert suite.suite_fingerprint() == SUITE_FINGERPRINTS[suite.SUITE_VERSION]
    changed = suite.evaluation_suite()
    changed[0] = suite._sine("sine", 1.5, 0, "front", "full")
    assert suite.suite_fingerprint(changed + suite.heldout_scenarios()) != \
        SUITE_FINGERPRINTS[suite.SUITE_VERSION]
    with pytest.raises(ValueError, match="unknown suite version"):
        suite.evaluation_suite(version="1")


def test_evaluation_suite_families_struts_and_seeds():
    s = suite.evaluation_suite()
    assert len(s) == 13 * 4 * suite.N_SEEDS
    assert {x.family for x in s} == set(suite.FAMILIES)
    assert {(x.axle, x.load) for x in s} == set(suite.AXLE_LOADS)
    with pytest.raises(ValueError, match="seeds"):
        suite.evaluation_suite(seeds=0)


def test_heldout_family_lies_outside_every_training_road():
    train = suite.training_scenarios()
    held = suite.heldout_scenarios()
    iso_train = [x.road for x in train if x.road["type"] == "iso8608"]
    lo, hi = suite.TRAINING_SPEEDS
    assert all(lo <= r["speed"] <= hi and r["class"] in "CDE" for r in iso_train)
    iso_held = [x.road for x in held if x.road["type"] == "iso8608"]
    assert {r["class"] for r in iso_held} == {"B", "F"}
    assert all(not lo <= r["speed"] <= hi for r in iso_held)
    bump_train = [x.road for x in train if x.road["type"] == "half_sine"]
    bumps = [x.road for x in held if x.road["type"] == "half_sine"]
    assert min(b["height"] for b in bumps) > max(b["height"] for b in bump_train)
    assert min(b["length"] for b in bumps) > max(b["length"] for b in bump_train)
    assert suite.MID_PAYLOAD in {x.load for x in held}
    assert all(x.family == "heldout" for x in held)
    assert {x.load for x in suite.heldout_scenarios(mid_payload=False)} == {"full", "empty"}


SPLITS = {"train": suite.training_scenarios, "val": suite.validation_scenarios,
          "eval": suite.evaluation_suite, "held": suite.heldout_scenarios}


@pytest.mark.parametrize("other", ["val", "eval", "held"])
def test_no_training_road_equals_another_split_in_every_defining_field(other):
    """Every family: a training road never equals a validation, evaluation or held-out
    road field for field (and, stronger, never has its shape: timing aside)."""
    train = SPLITS["train"]()
    roads = SPLITS[other]()
    full = {tuple(sorted(x.road.items())) for x in roads}
    shapes = {suite.road_shape(x.road) for x in roads}
    assert {x.road["type"] for x in train} == {"sine", "half_sine", "iso8608"}
    for x in train:
        assert tuple(sorted(x.road.items())) not in full, (x.road_name, other)
        assert suite.road_shape(x.road) not in shapes, (x.road_name, x.road, other)


def test_stratified_training_sines_cover_every_frequency_stratum_and_no_other_split():
    from hps_gym.envs.road_dist import DEFAULT_ROADS

    grid = next(r for r in DEFAULT_ROADS["roads"] if r["type"] == "sine")
    sines = suite.stratified_sine_scenarios(6, seed=7)
    assert len(sines) == 6 * len(suite.AXLE_LOADS)
    strata = np.array_split(np.asarray(grid["frequency"]), 6)
    held = suite.held_out_shapes()
    for axle, load in suite.AXLE_LOADS:
        freqs = [x.road["frequency"] for x in sines if (x.axle, x.load) == (axle, load)]
        assert [any(np.isclose(f, s).any() for f in freqs) for s in strata] == [True] * 6
        assert all(np.isclose(f, s).any() for f, s in zip(freqs, strata))
    assert all(x.road["amplitude"] in grid["amplitude"] for x in sines)
    assert all(suite.road_shape(x.road) not in held for x in sines)
    assert suite.stratified_sine_scenarios(6, seed=7) == sines
    assert suite.stratified_sine_scenarios(0) == []
    with pytest.raises(ValueError, match="n_sine=-1"):
        suite.stratified_sine_scenarios(-1)


def test_validation_evaluation_and_heldout_roads_are_disjoint_in_shape():
    shapes = {name: {suite.road_shape(x.road) for x in SPLITS[name]()}
              for name in ("val", "eval", "held")}
    assert not shapes["val"] & shapes["eval"]
    assert not shapes["val"] & shapes["held"]
    assert not shapes["eval"] & shapes["held"]
    seeds = [x.road["seed"] for x in SPLITS["train"]() if x.road["type"] == "iso8608"]
    assert max(seeds) < suite.TRAINING_SEED_LIMIT


def test_road_shape_ignores_timing_only():
    a = {"type": "sine", "frequency": 3.5, "amplitude": 0.04, "phase": 0.0}
    assert suite.road_shape(a) == suite.road_shape({**a, "phase": 1.0})
    assert suite.road_shape(a) != suite.road_shape({**a, "amplitude": 0.05})
    # the training road that equals a validation road of suite version 2 is now excluded
    assert suite.road_shape(a) not in {suite.road_shape(x.road)
                                       for x in suite.validation_scenarios()}


def test_seed_draws_are_random_draws_by_seed():
    draws = [suite.seed_draws(k) for k in range(suite.N_SEEDS)]
    assert len(set(draws)) == suite.N_SEEDS
    assert all(0.0 <= p < 2 * math.pi and 2.0 <= t <= 3.0 for p, t in draws)
    assert suite.seed_draws(0) == suite.seed_draws(0)
    assert suite.seed_draws(0, suite.VALIDATION_DRAW_BASE) != suite.seed_draws(0)
    sines = [x for x in suite.evaluation_suite() if x.family == "sine"]
    by_seed = {}
    for x in sines:
        by_seed.setdefault(x.seed, set()).add(x.road["phase"])
    assert all(len(v) == 1 for v in by_seed.values())  # one draw per seed, every road


# --------------------------------------------------------------------------- rollouts


@pytest.mark.parametrize("plant", rollout.plants())
def test_replay_at_the_integration_step_reproduces_the_env(plant):
    """The 1 kHz replay of recorded commands follows the env's own trajectory."""
    scen = [x for x in suite.evaluation_suite(seeds=1)
            if x.axle == "rear" and x.load == "empty" and x.duration == suite.SHORT][:4]
    kw = rollout.env_kwargs(plant, "rear", "empty", suite.SHORT)
    venv = rollout._vector_env(kw, len(scen), 1)
    law = controllers.make_controller("skyhook_on_off", venv, on_action=-1.0, off_action=1.0)
    obs, _ = venv.reset(seed=[x.seed for x in scen], options={"road": scen[0].road})
    for i in range(1, len(scen)):
        mask = np.arange(len(scen)) == i
        obs, _ = venv.reset(options={"road": scen[i].road, "reset_mask": mask})
    roads = list(venv.roads)
    n = venv.config.n_steps
    acts, x, ft = (np.empty((len(scen), n)) for _ in range(3))
    for k in range(n):
        a, _ = law.predict(obs)
        acts[:, k] = a.reshape(-1)
        obs, _, _, trunc, info = venv.step(a)
        src = info["final_info"] if trunc.any() else info
        x[:, k], ft[:, k] = src["deflection"], src["tire_force"]
    sim = rollout.replay(venv, roads, acts)
    nsub = venv.config.substeps
    assert np.max(np.abs(sim["deflection"][:, nsub::nsub] - x)) < 1e-9 * np.max(np.abs(x))
    assert np.max(np.abs(sim["tire_force"][:, nsub::nsub] - ft)) < 1e-9 * np.max(np.abs(ft))


def test_passive_rollout_scores_zero_and_metrics_are_finite():
    scen = suite.evaluation_suite(quick=True, seeds=2)
    pols = evaluate.classical_policies("paper", ["passive"], extras=False)
    rows = rollout.run(pols, scen, progress=False)
    assert len(rows) == len(scen)
    assert st.objective(rows, "passive").mean == 0.0
    for r in rows:
        assert r["return"] < 0 and math.isfinite(r["aw_rms"]) and r["aw_rms"] > 0
        assert r["return"] == pytest.approx(sum(r[f"return_{t}"] for t in rollout.TERMS))


def test_sweep_openings_cover_and_pass_the_valve_range():
    d = [x for x, _ in rollout.sweep_openings()]
    inside = [x for x, v in rollout.sweep_openings() if not v]
    assert min(inside) == pytest.approx(3.75e-3) and max(inside) == pytest.approx(15e-3)
    assert min(d) < 3.75e-3 and max(d) > 15e-3
    assert d == sorted(d)


# --------------------------------------------------------------------------- statistics


def test_t_interval_matches_student_t():
    x = [1.0, 2.0, 4.0, 3.5]
    e = st.t_interval(x)
    half = stats.t.ppf(0.975, 3) * np.std(x, ddof=1) / 2.0
    assert e.mean == pytest.approx(np.mean(x))
    assert (e.low, e.high) == pytest.approx((np.mean(x) - half, np.mean(x) + half))
    assert e.n == 4 and e.excludes(0.0) and not e.excludes(2.5)
    one = st.t_interval([0.5])
    assert one.mean == 0.5 and math.isnan(one.low) and not one.excludes(0.0)
    assert math.isnan(st.t_interval([]).mean)


def _rows(values, controller, returns=None):
    """Episode rows: values[case][seed] -> aw_rms, dlc, stops."""
    out = []
    for case, per_seed in values.items():
        fam = case.split()[0]
        for seed, (aw, dlc, stops) in enumerate(per_seed):
            out.append({"controller": controller, "label": controller, "plant": "paper",
                        "family": fam, "case": case, "seed": seed, "aw_rms": aw, "dlc": dlc,
                        "stops": stops, "lift_off": 0.0, "travel_peak": 0.1, "vdv": aw,
                        "valve_activity": 0.0, "aw_rms_100hz": aw,
                        "return": -100.0 if returns is None else returns[case][seed]})
    return out


def test_objective_is_paired_normalised_and_seeded():
    ref = _rows({"iso a": [(1, 1, 0)] * 3, "iso b": [(1, 1, 0)] * 3}, "passive",
                {"iso a": [-100, -200, -100], "iso b": [-50, -50, -50]})
    ctl = _rows({"iso a": [(1, 1, 0)] * 3, "iso b": [(1, 1, 0)] * 3}, "ctl",
                {"iso a": [-90, -180, -80], "iso b": [-40, -45, -50]})
    e = st.objective(ref + ctl, "ctl")
    per_seed = [np.mean([10.0, 20.0]), np.mean([10.0, 10.0]), np.mean([20.0, 0.0])]
    assert e.mean == pytest.approx(np.mean(per_seed))
    assert e == pytest.approx(tuple(st.t_interval(per_seed)))


# --------------------------------------------------------------------------- frontier


def test_frontier_interpolates_a_synthetic_curve():
    # a passive curve y = 1 / x on x in [0.5, 2], plus dominated openings
    x = [0.5, 1.0, 2.0, 3.0, 0.8]
    y = [2.0, 1.0, 0.5, 0.7, 2.5]
    ex, ey = frontier.efficient(x, y)
    assert list(ex) == [0.5, 1.0, 2.0] and list(ey) == [2.0, 1.0, 0.5]
    assert frontier.frontier_at(x, y, 1.5) == pytest.approx(0.75)  # linear between points
    assert frontier.frontier_at(x, y, 2.5) == pytest.approx(0.5)  # flat past the least Wk
    assert math.isnan(frontier.frontier_at(x, y, 0.4))  # below the least tire load
    assert frontier.frontier_gain(x, y, 1.5, 0.6) == pytest.approx(100 * (0.6 / 0.75 - 1))
    assert frontier.frontier_gain(x, y, 1.0, 1.1) > 0
    with pytest.raises(ValueError, match="finite"):
        frontier.efficient([math.nan], [1.0])


def test_sign_rule_withholds_a_change_whose_sign_flips_between_families():
    ref = _rows({"sine a": [(1, 1, 0)] * 3, "iso a": [(1, 1, 0)] * 3}, "passive")
    ctl = _rows({"sine a": [(0.5, 0.6, 0)] * 3, "iso a": [(0.5, 1.4, 0)] * 3}, "ctl")
    table, _ = summary.summarise(ref + ctl)
    row = {(r["controller"], r["family"]): r for r in table}
    assert math.isnan(row[("ctl", "all")]["dlc_change"])
    assert "dlc_change" in row[("ctl", "all")]["withheld"]
    assert row[("ctl", "all")]["wk_change"] == pytest.approx(-50.0)
    assert row[("ctl", "sine")]["dlc_change"] == pytest.approx(-40.0)


# --------------------------------------------------------------------------- report


def test_report_says_better_only_when_the_interval_excludes_zero():
    assert phrases.verdict(st.Estimate(2.0, 0.5, 3.5, 5)) == "better"
    assert phrases.verdict(st.Estimate(-2.0, -3.5, -0.5, 5)) == "worse"
    assert phrases.verdict(st.Estimate(2.0, -0.1, 4.1, 5)) == "not distinguishable"
    assert phrases.verdict(st.Estimate(2.0, math.nan, math.nan, 1)) == "not distinguishable"
    assert phrases.frontier_verdict(st.Estimate(-3, -5, -1, 5)).startswith("more comfortable")
    assert phrases.frontier_verdict(st.Estimate(-3, -5, 1, 5)).startswith("on the passive")
    assert phrases.frontier_verdict(st.Estimate(3, 1, 5, 5)).startswith("less comfortable")
    assert "one seed only" in phrases.frontier_verdict(st.Estimate(-3, math.nan, math.nan, 1))
    assert "no frontier" in phrases.frontier_verdict(st.Estimate(math.nan, math.nan, math.nan, 0))


def test_report_prose_follows_the_numbers():
    """A controller clearly ahead of the best fixed opening is called better; one whose
    lead is within the seed noise is not."""
    cases = {"iso a": [(1, 1, 0)] * 4}
    ref = _rows(cases, "passive", {"iso a": [-100.0] * 4})
    fixed = _rows(cases, "best_passive", {"iso a": [-80.0] * 4})
    clear = _rows(cases, "law", {"iso a": [-60.0, -61.0, -59.0, -60.0]})
    noisy = _rows(cases, "law", {"iso a": [-60.0, -95.0, -62.0, -97.0]})
    pols = [rollout.Policy("passive", "Passive", None, kind="passive"),
            rollout.Policy("best_passive", "Best fixed", None, kind="fixed"),
            rollout.Policy("law", "Law", None, kind="law")]
    for rows, word in ((ref + fixed + clear, "it is better"),
                       (ref + fixed + noisy, "it is not distinguishable")):
        table, _ = summary.summarise(rows)
        text = "\n".join(findings.prose(rows, table, pols, "paper"))
        assert word in text, text


def test_layer_rule_imports_point_one_way():
    def imports(path):
        tree = ast.parse(path.read_text())
        names = set()
        for node in ast.walk(tree):
            if isinstance(node, ast.Import):
                names |= {a.name for a in node.names}
            elif isinstance(node, ast.ImportFrom) and node.module:
                names.add(node.module)
                names |= {f"{node.module}.{a.name}" for a in node.names}
        return names

    pkg = ROOT / "hps_gym"
    for path in pkg.rglob("*.py"):
        assert not any(n == "agents" or n.startswith("agents.") for n in imports(path)), path
    fig = imports(pkg / "analysis" / "figures.py")
    assert not any(n.startswith(("hps_gym.analysis.report", "hps_gym.analysis.rollout"))
                   for n in fig)
    for low in ("suite", "metrics", "frontier", "statistics", "ceiling"):
        assert not any(n.startswith(("hps_gym.analysis.report", "hps_gym.analysis.rollout",
                                     "hps_gym.analysis.main_job"))
                       for n in imports(pkg / "analysis" / f"{low}.py")), low


def test_agent_policy_from_a_loader_drops_its_reward():
    class Stub:
        env_kwargs = {"observation": "sensors", "reward": {"travel": 3.0}}

        def predict(self, observation, state=None, episode_start=None, deterministic=True):
            return np.zeros((len(observation), 1), np.float32), state

    def boom(spec):
        raise FileNotFoundError(spec)

    pol = evaluate.agent_policy("stub", loaders=[boom, lambda spec: Stub()])
    assert pol is not None and pol.key == "agent:stub" and pol.kind == "agent"
    assert pol.env_kwargs == {"observation": "sensors"}
    assert "another reward" in pol.knows
    with pytest.raises(candidates.CandidateError, match="FileNotFoundError: missing"):
        evaluate.agent_policy("missing", loaders=[boom])


def test_a_candidate_with_for_env_is_bound_to_each_env_it_drives():
    seen = []

    class PerCar:
        env_kwargs = {}

        def __init__(self, car=None):
            self.car = car

        def for_env(self, env):
            seen.append(env)
            return PerCar(env["axle"])

        def predict(self, observation, state=None, episode_start=None, deterministic=True):
            return np.zeros((len(observation), 1), np.float32), state

    pol = candidates.policy_from(PerCar(), "per_car")
    assert pol.make({"axle": "rear"}).car == "rear" and seen == [{"axle": "rear"}]
    assert pol.make(None).car is None  # no env: unbound (the caller binds per car)


def test_a_plants_specialist_is_scored_on_its_plants_only(tmp_path):
    pytest.importorskip("stable_baselines3")
    pol = candidates.policy_from(type("Field", (), {
        "env_kwargs": {}, "plants": ("field",),
        "predict": lambda self, o, state=None, episode_start=None, deterministic=True:
        (np.zeros((len(o), 1), np.float32), state)})(), "f")
    assert pol.plants == ("field",)
    assert candidates.policy_from(lambda o: np.zeros((len(o), 1)), "g", {}).plants is None
    assert evaluate.main(["--quick", "--seeds", "2", "--families", "sine", "--no-plots",
                          "--quiet", "--agent", "residual-field", "--agent", "td3",
                          "--out", str(tmp_path)]) == 0
    with open(tmp_path / "summary.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    plants = {c: {r["plant"] for r in rows if r["controller"] == c}
              for c in ("agent:residual-field", "agent:td3")}
    assert plants == {"agent:residual-field": {"field"}, "agent:td3": {"paper", "field"}}


def test_evaluate_writes_summary_csv_with_the_required_columns(tmp_path, capsys):
    assert evaluate.main(["--quick", "--seeds", "2", "--out", str(tmp_path), "--quiet",
                          "--controllers", "best_passive,skyhook_continuous",
                          "--no-agent"]) == 0
    assert "Report:" in capsys.readouterr().out
    with open(tmp_path / "summary.csv", newline="") as f:
        reader = csv.DictReader(f)
        rows = list(reader)
    required = ["controller", "plant", "family", "objective", "objective_lo", "objective_hi",
                "wk_change", "dlc_change", "stops_s", "liftoff_s", "peak_travel_change",
                "frontier_gain", "frontier_gain_lo", "frontier_gain_hi"]
    assert all(c in reader.fieldnames for c in required)
    keys = [(r["controller"], r["plant"], r["family"]) for r in rows]
    assert len(keys) == len(set(keys))
    assert {r["family"] for r in rows} == {"sine", "bump", "iso", "heldout", "all",
                                           *(ceiling.set_name(f) for f in suite.FAMILIES)}
    assert {r["controller"] for r in rows} == {"passive", "best_passive", "skyhook_continuous",
                                                *ceiling.OFFLINE}
    passive = [r for r in rows if r["controller"] == "passive" and r["objective"] != ""]
    assert len(passive) == 10  # per plant: one per family and all
    assert all(float(r["objective"]) == 0.0 for r in passive)
    md = (tmp_path / "evaluation.md").read_text()
    assert "## paper plant" in md and "objective_paper.png" in md  # quick: no sweep
    _check_ceiling_columns(reader.fieldnames, rows, md)
    assert (tmp_path / "objective_paper.png").stat().st_size > 1000
    assert not (tmp_path / "frontier.csv").exists()
    assert not list(tmp_path.rglob(".*tmp*"))


def _check_ceiling_columns(columns, rows, md):
    """summary.csv's yardsticks: rows of their own for the committed ceiling sets."""
    assert columns[-5:] == ["fraction_of_ceiling", "headroom_closed", "n_used",
                            "frontier_inside", "headroom_pct_passive"]
    by = {(r["controller"], r["plant"], r["family"]): r for r in rows}
    for fam in ("sine", "bump", "iso", "all", "heldout"):  # whole-family rows: none
        assert by[("skyhook_continuous", "paper", fam)]["fraction_of_ceiling"] == ""
        assert by[("skyhook_continuous", "paper", fam)]["headroom_pct_passive"] == ""
    y = _recomputed("skyhook_continuous", "field", "iso")
    row = by[("skyhook_continuous", "field", ceiling.set_name("iso"))]
    assert float(row["fraction_of_ceiling"]) == pytest.approx(y[0], rel=1e-5)
    assert float(row["headroom_pct_passive"]) == pytest.approx(y[2], rel=1e-5)
    if y[2] >= ceiling.MIN_HEADROOM_PCT:
        assert float(row["headroom_closed"]) == pytest.approx(y[1], rel=1e-5)
    else:
        assert row["headroom_closed"] == ""
    assert row["objective"] == row["frontier_gain"] == ""
    assert int(row["n_episodes"]) == len(ceiling.load().sets()[("field", "iso")])
    mpc = by[("mpc_preview", "paper", ceiling.set_name("bump"))]
    assert mpc["objective"] == mpc["frontier_gain"] == ""
    assert float(by[("ceiling", "field", ceiling.set_name("sine"))]["fraction_of_ceiling"]) == 1.0
    assert not any(k[2] in ("all", "heldout") for k in by if k[0] in ceiling.OFFLINE)
    assert f"## {ceiling_section.CEILING_TITLE}" in md
    assert ceiling.load().meta["code_version"] in md
    assert "not a proven global bound" in md and "Per road and case" in md
    assert "1/a_ref" in md  # what the MPC rows are given


def _recomputed(controller, plant, family):
    """(fraction_of_ceiling, headroom_closed, headroom in % of passive) from ceiling.csv,
    by hand."""
    text = (ceiling.DATA / ceiling.CSV_NAME).read_text()
    rets = {}
    for r in csv.DictReader(text.splitlines()):
        if r["plant"] == plant and r["family"] == family:
            rets.setdefault(r["controller"], []).append(float(r["episode_return"]))
    j = {k: np.mean(v) for k, v in rets.items()}
    assert len(rets[controller]) == len(rets["ceiling"]) >= 2
    return ((j[controller] - j["passive"]) / (j["ceiling"] - j["passive"]),
            (j[controller] - j["best_constant"]) / (j["ceiling"] - j["best_constant"]),
            100 * (j["ceiling"] - j["best_constant"]) / abs(j["passive"]))


CEILING_CSV = """scenario,plant,family,road,axle,load,duration,controller,episode_return
paper-iso-a,paper,iso,ISO D,front,full,2.0,passive,-100
paper-iso-a,paper,iso,ISO D,front,full,2.0,best_constant,-60
paper-iso-a,paper,iso,ISO D,front,full,2.0,law,-70
paper-iso-a,paper,iso,ISO D,front,full,2.0,mpc_preview,-40
paper-iso-a,paper,iso,ISO D,front,full,2.0,only_here,-50
paper-iso-a,paper,iso,ISO D,front,full,2.0,ceiling,-20
paper-iso-b,paper,iso,ISO C,rear,empty,2.0,passive,-200
paper-iso-b,paper,iso,ISO C,rear,empty,2.0,best_constant,-100
paper-iso-b,paper,iso,ISO C,rear,empty,2.0,law,-110
paper-iso-b,paper,iso,ISO C,rear,empty,2.0,mpc_preview,-80
paper-iso-b,paper,iso,ISO C,rear,empty,2.0,ceiling,-95
"""


def test_ceiling_yardsticks_use_the_set_means_and_withhold_small_headroom():
    c = ceiling.parse(CEILING_CSV, {"code_version": "abc"})
    # means: passive -150, best constant -80, law -90, MPC -60, ceiling -57.5
    y = c.yardsticks("law", "paper", "iso")
    assert y.fraction_of_ceiling == pytest.approx(60 / 92.5)
    assert y.headroom_pct_passive == pytest.approx(100 * 22.5 / 150)
    assert y.headroom_closed == pytest.approx(-10 / 22.5)
    assert c.yardsticks("ceiling", "paper", "iso").fraction_of_ceiling == 1.0
    for key in (("only_here", "paper", "iso"), ("law", "field", "iso"), ("law", "paper", "all")):
        assert math.isnan(c.yardsticks(*key).fraction_of_ceiling), key
    # scenario b alone: headroom 5 % of passive's cost -> headroom closed withheld
    b = c.scenario_yardsticks("law", "paper-iso-b")
    assert b.headroom_pct_passive == pytest.approx(2.5) and b.small_headroom
    assert math.isnan(b.headroom_closed) and math.isfinite(b.fraction_of_ceiling)
    assert c.roads("paper", "iso") == ["ISO D", "ISO C"]
    table = [{"controller": "law", "label": "Law", "plant": "paper", "family": "iso"}]
    rows = ceiling.summary_rows(table, c)
    assert [(r["controller"], r["family"]) for r in rows] == [
        ("law", "ceiling:iso"), ("best_constant", "ceiling:iso"),
        ("mpc_preview", "ceiling:iso"), ("ceiling", "ceiling:iso")]
    assert rows[0]["label"] == "Law" and rows[0]["n_episodes"] == 2
    assert rows[0]["headroom_closed"] == pytest.approx(-10 / 22.5)


def test_ceiling_file_errors_name_the_column_and_the_line():
    with pytest.raises(ValueError, match=r"missing column\(s\) \['episode_return'\]"):
        ceiling.parse("scenario,plant,family,duration,controller\n")
    with pytest.raises(ValueError, match="line 3: episode_return 'x'"):
        ceiling.parse("scenario,plant,family,duration,controller,episode_return\n" + "\n".join(
            ["s,paper,iso,2,passive,-1", "s,paper,iso,2,ceiling,x"]) + "\n")


def test_ceiling_section_prose_follows_the_numbers():
    c = ceiling.parse(CEILING_CSV, {"command": "python scripts/optimal_ceiling.py",
                                    "code_version": "abc"})
    pols = {"paper": [rollout.Policy("passive", "Passive", None, kind="passive"),
                      rollout.Policy("law", "Law", None, kind="law", best=True),
                      rollout.Policy("agent:x", "agent x", None, kind="agent")]}
    text = "\n".join(ceiling_section.ceiling_section(c, pols))
    assert "on 2 short scenarios (2 s episodes" in text
    assert "code version `abc`" in text and "not a proven global bound" in text
    assert ("Law (the best law on the validation roads) closes -0.44 of the headroom, so it "
            "is worse than the best constant opening (0.65 of the ceiling's gain") in text
    assert "MPC with road preview (full state, offline) closes 0.89 of the headroom" in text
    assert "MPC without preview (full state, offline): not in the committed results" in text
    assert "| Law (the best law on the validation roads) | 0.65 / -0.44 |" in text
    assert "| headroom [% of passive's cost] | 15.0 |" in text
    assert "2 scenarios on 2 roads (ISO D, ISO C)" in text
    assert "| ISO C | rear empty | 2.5 | 0.86 / n/a | 1.14 / n/a |" in text  # 2.5 % < 10 %
    assert "Not in the committed results (no yardsticks): agent x." in text
    empty = "\n".join(ceiling_section.ceiling_section(None, pols))
    assert "No committed ceiling results" in empty


def test_unknown_names_are_clear_errors():
    with pytest.raises(SystemExit, match="unknown controller"):
        evaluate.main(["--quick", "--controllers", "fuzzy"])
    with pytest.raises(SystemExit, match="unknown plant"):
        evaluate.main(["--quick", "--plants", "moon"])
    with pytest.raises(ValueError, match="plant"):
        rollout.env_kwargs("moon", "front", "full", 1.0)


# --------------------------------------------------------------------------- controllers


@pytest.mark.parametrize("plant", rollout.plants())
def test_gains_files_were_tuned_for_this_objective_on_training_roads(plant):
    import yaml

    path = controllers.gains_path(plant)
    meta = yaml.safe_load(path.read_text())["meta"]
    assert meta["plant"] == plant and meta["suite_version"] == suite.SUITE_VERSION
    assert "training_scenarios" in meta["procedure"]
    laws = meta["laws"]
    assert set(laws) == set(evaluate.LAWS)
    assert meta["best_law"] == max(laws, key=lambda k: laws[k]["validation_objective"])
    assert evaluate.best_law(plant) == meta["best_law"]
    gains = controllers.load_gains(plant=plant)["best_passive"]
    for axle in ("front", "rear"):
        env = {"axle": axle, "plant": plant}
        assert controllers.BestPassive(env).action == gains[f"{axle}_action"]


def test_load_blind_row_models_the_full_truck():
    pols = {p.key: p for p in evaluate.classical_policies("paper")}
    blind = [p for k, p in pols.items() if k.endswith("_load_blind")]
    assert len(blind) == 1 and blind[0].key[: -len("_load_blind")] not in evaluate.MODEL_FREE
    base = pols[blind[0].key[: -len("_load_blind")]]
    empty = rollout._vector_env(rollout.env_kwargs("paper", "front", "empty", 1.0), 1, 1)
    full = rollout._vector_env(rollout.env_kwargs("paper", "front", "full", 1.0), 1, 1)
    assert blind[0].make(empty).model.c_body == base.make(full).model.c_body
    assert blind[0].make(empty).model.c_body != base.make(empty).model.c_body
    assert sum(p.best for p in pols.values()) == 1


def test_no_agent_loader_is_an_error_that_says_how_to_get_one(monkeypatch):
    from hps_gym import plugins

    monkeypatch.setattr(plugins, "agent_loaders", lambda: {})
    with pytest.raises(candidates.CandidateError, match="no agent loader is installed"):
        evaluate.agent_policy("td3-long")


def test_evaluate_script_help():
    import subprocess
    import sys

    res = subprocess.run([sys.executable, str(ROOT / "scripts" / "evaluate.py"), "--help"],
                         capture_output=True, text=True, timeout=60)
    assert res.returncode == 0 and "--quick" in res.stdout and "--agent" in res.stdout
