"""Agents v2 training pieces: randomised plants, the suite validation, the objective score."""

from __future__ import annotations

import math

import numpy as np
import pytest

from agents.config import ConfigError, load_config, randomized_variants, variant_kwargs
from hps_gym import params


def _entry(**changes):
    entry = {"algo": "td3", "n_timesteps": 100, "n_envs": 8, "randomize": {"n_plants": 4}}
    entry.update(changes)
    return entry


def test_randomize_draws_plants_within_the_stated_ranges():
    spec = load_config(data=_entry(n_envs=64, randomize={"n_plants": 64})).randomize
    variants = randomized_variants(spec, seed=3)
    assert len(variants) == 64
    assert {v["plant"] for v in variants} == {"paper", "field"}
    assert {v["axle"] for v in variants} == {"front", "rear"}
    for v in variants:
        car = params.preset(v["axle"], v["load"], plant=v["plant"])
        kt = v["car_overrides"]["tire_stiffness"] / car.tire_stiffness
        gv = v["car_overrides"]["v_static"] / car.strut.v_static
        assert 0.0 <= v["load"] <= 1.0
        assert 0.7 - 1e-3 <= kt <= 1.3 + 1e-3 and 0.85 - 1e-3 <= gv <= 1.15 + 1e-3
        assert 0.005 <= v["valve_tau"] <= 0.03
    loads = [v["load"] for v in variants]
    assert np.ptp(loads) > 0.8  # spread over the payload range, not one value
    assert randomized_variants(spec, seed=3) == variants  # the run's seed fixes the draw
    assert randomized_variants(spec, seed=4) != variants


def test_randomize_seed_key_overrides_the_run_seed_and_fixed_values_stay_fixed():
    spec = load_config(data=_entry(randomize={"n_plants": 4, "seed": 11, "plant": "field",
                                              "axle": ["rear"], "valve_tau": 0.02})).randomize
    a, b = randomized_variants(spec, seed=0), randomized_variants(spec, seed=99)
    assert a == b
    assert all(v["plant"] == "field" and v["axle"] == "rear" and v["valve_tau"] == 0.02
               for v in a)


def test_randomized_variants_build_the_training_env():
    from agents.build import make_vec_env

    cfg = load_config(data=_entry(env_kwargs={"strut_pressure": True}))
    kw = variant_kwargs(cfg)
    assert len(kw) == 4 and all(k["strut_pressure"] for k in kw)
    venv = make_vec_env(cfg, seed=0)
    assert venv.num_envs == 8
    parts = venv.venv.venvs
    stiff = [p.env.car.tire_stiffness for p in parts]
    assert stiff == [k["car_overrides"]["tire_stiffness"] for k in kw]
    obs = venv.reset()
    assert obs.shape == (8, 7)


@pytest.mark.parametrize("randomize, key", [
    ({"n_plant": 4}, "n_plant"),
    ({"n_plants": 3}, "n_plants"),  # 8 cars are not a multiple of 3
    ({"load": {"uniform": [0.5, 0.1]}}, "load"),
    ({"gas_volume": {"normal": [1, 0.1]}}, "gas_volume"),
    ({"tire_stiffness": {"loguniform": [0.0, 1.0]}}, "tire_stiffness"),
    ({"plant": []}, "plant"),
    ({"plant": ["paper", "mars"]}, "plant"),  # the env's own validation names it
])
def test_bad_randomize_specs_are_errors_naming_the_key(randomize, key):
    with pytest.raises(ConfigError, match=key):
        load_config(data=_entry(randomize={"n_plants": 4, **randomize}))


def test_randomize_and_env_variants_exclude_each_other():
    with pytest.raises(ConfigError, match="env_variants"):
        load_config(data=_entry(env_variants=[{"axle": "front"}, {"axle": "rear"}]))


def test_suite_validation_keeps_only_what_the_policy_observes():
    from agents.callbacks import validation_scenarios
    from hps_gym.analysis.suite import validation_scenarios as suite_validation

    kw = {"observation": "sensors", "strut_pressure": True, "reward": {"travel": 10.0},
          "plant": "paper", "valve_tau": 0.03, "road": {"type": "sine"}}
    sc = validation_scenarios([], "suite", kw)
    n = len(suite_validation(2))
    assert len(sc) == 2 * n
    assert [s["plant"] for s in sc] == ["paper"] * n + ["field"] * n
    for s in sc:
        assert s["strut_pressure"] is True and "reward" not in s and "valve_tau" not in s
    assert [s["road"] for s in sc[:n]] == [dict(s.road) for s in suite_validation(2)]


def test_objective_score_is_the_benchmarks_percentage():
    from agents.callbacks import objective_score

    got = objective_score(np.array([-50.0, -300.0, -450.0]), np.array([-100.0, -300.0, -300.0]))
    assert np.allclose(got, [50.0, 0.0, -50.0])


def test_a_randomized_agent_names_no_plant():
    from agents.train import shipped_env_kwargs

    cfg = load_config("v2/td3")
    kw = shipped_env_kwargs(cfg)
    assert "plant" not in kw and "road" not in kw and kw["strut_pressure"] is True
    assert cfg.eval["scenarios"] == "suite" and "reward" not in cfg.env_kwargs
    assert math.isclose(cfg.n_envs / cfg.randomize["n_plants"], 2)


def _ttq():
    from agents import quality

    return quality


def test_agent_table_reads_the_paired_comparisons_of_a_report(tmp_path):
    (tmp_path / "summary.csv").write_text(
        "controller,plant,family,objective,objective_lo,objective_hi,frontier_gain\n"
        "hybrid,field,bump,40,39,41,-5\n"
        "agent:x,field,bump,42,40,44,-7\n")
    (tmp_path / "comparisons.csv").write_text(
        "plant,family,controller,versus,difference,difference_lo,difference_hi,n,verdict\n"
        "field,bump,agent:x,hybrid,2,0.5,3.5,5,better\n")
    text = _ttq().agent_table(tmp_path)
    assert "| field | bump | hybrid +40.0 [+39.0, +41.0] | +42.0; +2.0 [+0.5, +3.5] n = 5, " \
           "better; fg -7.0 |" in text


def test_time_to_quality_bar_is_the_best_law_per_plant_and_the_first_crossing():
    ttq = _ttq()
    scores = {"paper": {"passive": 0.0, "best_passive": 30.0, "hybrid": 35.0, "add": 40.0},
              "field": {"passive": 0.0, "best_passive": 10.0, "hybrid": 44.0, "add": 20.0}}
    bar = ttq.bars(scores)
    assert bar["best_law"] == {"paper": "add", "field": "hybrid"}
    assert bar["best_classical"] == pytest.approx(42.0)
    assert bar["every"]["hybrid"] == pytest.approx(39.5)
    curve = {"name": "r", "algo": "td3", "seed": 0, "wall": np.array([0.0, 60.0, 120.0, 180.0]),
             "steps": np.array([0, 1e5, 2e5, 3e5]), "objective": np.array([-5.0, 43.0, 41.0, 50.0])}
    assert ttq.time_to(curve, 42.0) == (60.0, 1e5)
    assert all(math.isnan(x) for x in ttq.time_to(curve, 60.0))
    text = ttq.table([curve], bar)
    assert "| r | td3 | 0 | 300,000 | 3.0 | +50.00 | 300,000 | 3.0 | 1.0 | 1.0 | 100,000 |" in text


def test_frame_stack_matches_sb3_vecframestack_across_resets():
    from stable_baselines3.common.vec_env import VecFrameStack

    from agents.build import make_vec_env
    from agents.pretrained import FrameStack

    cfg = load_config(data={"algo": "td3", "n_timesteps": 100, "n_envs": 3,
                            "env_kwargs": {"duration": 0.05}})
    raw = make_vec_env(cfg, seed=0)
    stacked = VecFrameStack(make_vec_env(cfg, seed=0), 3)
    mine = FrameStack(3)
    got = mine(raw.reset())
    assert np.array_equal(got, stacked.reset())
    rng = np.random.default_rng(0)
    crossed = False
    for _ in range(12):  # 5-step episodes: crosses two autoresets
        a = rng.uniform(-1, 1, (3, 1)).astype(np.float32)
        o_raw, _, d_raw, _ = raw.step(a)
        o_st, _, d_st, infos = stacked.step(a)
        assert np.array_equal(d_raw, d_st)
        got = mine(o_raw, episode_start=d_raw)
        assert np.array_equal(got, o_st)
        crossed |= bool(d_raw.any())
    assert crossed


def test_exported_policy_with_frame_stack_keeps_and_resets_its_history(tmp_path):
    from agents.pretrained import ExportedPolicy

    d, k = 2, 3
    w = np.arange(d * k, dtype=np.float32).reshape(1, d * k)
    pol = ExportedPolicy([(w, np.zeros(1, np.float32))], ["identity"], "clip", None, None,
                         10.0, 1e-8, np.array([-1e9], np.float32), np.array([1e9], np.float32),
                         {}, frame_stack=k)
    assert pol.obs_dim == d
    o1, o2 = np.array([1.0, 2.0]), np.array([3.0, 4.0])
    a1 = pol.predict(o1)[0]
    assert a1[0] == pytest.approx(float(w[0, 4:] @ o1))  # zeros before the first step
    a2 = pol.predict(o2)[0]
    assert a2[0] == pytest.approx(float(w[0, 2:4] @ o1 + w[0, 4:] @ o2))
    pol.reset()
    assert pol.predict(o2)[0][0] == pytest.approx(float(w[0, 4:] @ o2))
