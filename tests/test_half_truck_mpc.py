"""The half-truck's smoothed step and two-valve MPC (hps_gym.optimal.half_truck).

The model runs on CasADi's virtual machine here (no C compiler needed); the compiled
closed-loop check is marked slow.
"""

from __future__ import annotations

import importlib.util

import numpy as np
import pytest

needs_casadi = pytest.mark.skipif(importlib.util.find_spec("casadi") is None,
                                  reason="needs the optimal extra (CasADi)")

BUMP = {"type": "half_sine", "height": 0.1, "length": 1.0, "speed": 10.0, "start_time": 0.1}


def _env(plant: str = "paper", duration: float = 0.6, road: dict = BUMP):
    import gymnasium as gym

    env = gym.make("HPSHalfTruck-v0", plant=plant, duration=duration)
    obs, _ = env.reset(seed=0, options={"road": road})
    return env, obs


def test_plant_state_is_the_core_and_a_truck_view_reads_the_same():
    from hps_gym.half_truck.core import HalfCore

    env, _ = _env()
    for a in ([0.3, -0.5], [-1.0, 1.0], [0.7, 0.2]):
        env.step(np.array(a, dtype=np.float32))
    ps = env.unwrapped.plant_state()
    assert ps.step == 3 and ps.time == pytest.approx(3 * env.unwrapped.dt)
    np.testing.assert_allclose(ps.last_action, [0.7, 0.2], atol=1e-7)
    assert ps.state.shape == (8,) and np.all(ps.orifice_area > 0)
    ps.state[:] = 99.0  # a copy: the env is untouched
    assert env.unwrapped.plant_state().state[0] != 99.0
    core = HalfCore(env.unwrapped.config, 1)
    view = core.view(0)
    assert view.unwrapped is view and view.config is core.config
    times = np.linspace(0.0, 0.5, 7)
    rows = env.unwrapped.tire_roads(times)
    assert rows.shape == (7, 4) and np.any(rows[:, 0] != 0.0)


@needs_casadi
@pytest.mark.parametrize("plant", ["paper", "field"])
def test_the_smoothed_step_follows_the_env(plant):
    """Random two-valve actions: the smoothed model's return and final state stay within
    the smoothing's reach of the exact env's."""
    from hps_gym.optimal.half_truck import HalfTruckStepModel, half_truck_scenario, model_state

    env, _ = _env(plant)
    sc = half_truck_scenario(env)
    model = HalfTruckStepModel(sc)
    assert model.nu == 2 and model.nx == sc.n_states
    acts = np.random.default_rng(1).uniform(-1.0, 1.0, (sc.n_steps, 2))
    states, ret = model.simulate(acts)
    total = 0.0
    for a in acts:
        total += env.step(a.astype(np.float32))[1]
    assert ret == pytest.approx(total, rel=2e-3)
    x = model_state(env.unwrapped.plant_state(), sc.a_center)
    np.testing.assert_allclose(states[-1][:8], x[:8], atol=2e-3)


@needs_casadi
def test_the_two_valve_fused_step_is_the_stepwise_step():
    from hps_gym.optimal.half_truck import HalfTruckStepModel, half_truck_scenario
    from hps_gym.optimal.sqp import GaussNewtonSQP

    env, _ = _env(duration=0.3)
    sc = half_truck_scenario(env, extra_steps=4)
    model = HalfTruckStepModel(sc)
    n = 3
    x0 = model.simulate(np.zeros((1, 2)))[0][0]
    road = np.concatenate([sc.road_window(k) for k in range(n)], axis=1)
    states = [x0]
    for k in range(n):
        states.append(np.asarray(model.function(states[-1], np.zeros(2), sc.road_window(k),
                                                sc.inv, model.theta)[0]).ravel())
    plans = []
    for fused in (True, False):
        sqp = GaussNewtonSQP(model, n, compiled=False, fused=fused, iterations=2)
        step = sqp.step(x0, np.zeros(2), road, sc.inv, np.array(states), np.full(2 * n, 0.1))
        assert step.qp_success
        plans.append(step)
    assert plans[0].actions.shape == (2 * n,)
    np.testing.assert_allclose(plans[0].actions, plans[1].actions, atol=1e-9)
    np.testing.assert_allclose(plans[0].states, plans[1].states, atol=1e-9)


@needs_casadi
def test_each_preview_knows_only_its_road():
    from hps_gym.optimal.half_truck import HalfTruckMPC, half_truck_scenario

    env, _ = _env(duration=1.0)
    k = 15  # 0.15 s: the front tire on the bump, the rear's half of it still unknown
    for _ in range(k):
        env.step(np.zeros(2, dtype=np.float32))
    horizon = 50  # 0.5 s: beyond the 0.42 s wheelbase delay at 10 m/s
    truth = half_truck_scenario(env, extra_steps=horizon + 1)
    m = 2 * truth.substeps
    exact = truth.tire_road[k * m:(k + horizon) * m + 1]
    known = int(np.floor(env.unwrapped.wheelbase_delay / (0.5 * env.unwrapped.dt
                                                         / truth.substeps)))
    for preview in ("full", "wheelbase", "none"):
        mpc = HalfTruckMPC(env, horizon=horizon, preview=preview, compiled=False)
        mpc.scenario = truth
        w = mpc._windows(k)
        rows = np.concatenate([w[0], *[x[1:] for x in w[1:]]])
        assert rows.shape == exact.shape
        if preview == "full":
            np.testing.assert_array_equal(rows, exact)
            continue
        np.testing.assert_array_equal(rows[:, 0:2], np.tile([exact[0, 0], 0.0], (len(rows), 1)))
        if preview == "none":
            np.testing.assert_array_equal(rows[:, 2:4],
                                          np.tile([exact[0, 2], 0.0], (len(rows), 1)))
        else:
            np.testing.assert_array_equal(rows[:known + 1, 2:4], exact[:known + 1, 2:4])
            assert np.all(rows[known + 1:, 2] == exact[known, 2])
            assert np.all(rows[known + 1:, 3] == 0.0)
            assert np.any(exact[known + 1:, 2] != exact[known, 2])  # it did not know


@needs_casadi
def test_without_a_look_ahead_each_tire_s_unknown_road_is_predicted_from_its_known_road():
    """road_window: the unknown rows are the quarter car's AR(2) prediction from the last
    known row of the same tire (the front's now, the rear's a wheelbase ahead of now)."""
    from hps_gym.optimal.half_truck import HalfTruckMPC, half_truck_scenario
    from hps_gym.optimal.road_prediction import predicted_rows

    env, _ = _env(duration=1.0)
    k, horizon = 15, 50
    for _ in range(k):
        env.step(np.zeros(2, dtype=np.float32))
    truth = half_truck_scenario(env, extra_steps=horizon + 1)
    m, dt = 2 * truth.substeps, env.unwrapped.dt
    exact = truth.tire_road[k * m:(k + horizon) * m + 1]
    n = len(exact)
    known = int(np.floor(env.unwrapped.wheelbase_delay / (dt / m)))
    for preview in ("wheelbase", "none"):
        mpc = HalfTruckMPC(env, horizon=horizon, preview=preview, compiled=False,
                           road_tau=0.1, road_window=30, road_ridge=1e-3)
        assert mpc.key == f"mpc_{preview}_preview_ar2"
        mpc.scenario = truth
        w = mpc._windows(k)
        rows = np.concatenate([w[0], *[x[1:] for x in w[1:]]])
        front = predicted_rows(truth.tire_road, 0, k * m, n, m, dt, 0.1, 30, 1e-3)
        np.testing.assert_array_equal(rows[:, 0:2], front)
        assert np.ptp(front[:, 0]) > 0  # the bump's rise is extrapolated, not held
        if preview == "none":
            np.testing.assert_array_equal(
                rows[:, 2:4], predicted_rows(truth.tire_road, 2, k * m, n, m, dt, 0.1, 30, 1e-3))
        else:
            np.testing.assert_array_equal(rows[:known + 1, 2:4], exact[:known + 1, 2:4])
            rear = predicted_rows(truth.tire_road, 2, k * m + known, n - known, m, dt, 0.1, 30,
                                  1e-3)
            np.testing.assert_array_equal(rows[known + 1:, 2:4], rear[1:])
    with pytest.raises(ValueError, match="road_window=30.*without preview"):
        HalfTruckMPC(env, preview="full", road_window=30)


@needs_casadi
def test_bad_mpc_settings_name_the_value():
    from hps_gym.optimal.half_truck import HalfTruckMPC, HalfTruckMPCBatch

    env, _ = _env()
    with pytest.raises(ValueError, match="preview='ahead'.*full"):
        HalfTruckMPC(env, preview="ahead")
    with pytest.raises(ValueError, match="horizon=0"):
        HalfTruckMPCBatch(horizon=0)
    import gymnasium as gym

    with pytest.raises(ValueError, match="HPSHalfTruck-v0"):
        HalfTruckMPC(gym.make("HPSQuarterCar-v0"))


@needs_casadi
@pytest.mark.slow
def test_preview_mpc_ranks_full_over_wheelbase_over_none_over_passive():
    """Compiled fast MPC on a 2 s bump at 5 m/s (paper plant): knowing more road pays."""
    from hps_gym.optimal.half_truck import HalfTruckMPC

    road = {"type": "half_sine", "height": 0.1, "length": 1.0, "speed": 5.0}
    returns = {}
    for preview in ("full", "wheelbase", "none", None):
        env, obs = _env(duration=2.0, road=road)
        mpc = HalfTruckMPC(env, preview=preview) if preview else None
        total, done = 0.0, False
        while not done:
            a = mpc.predict(obs)[0] if mpc else np.zeros(2, dtype=np.float32)
            obs, r, terminated, truncated, _ = env.step(a)
            total, done = total + r, terminated or truncated
        returns[preview] = total
    assert returns["full"] > returns["wheelbase"] > returns["none"] > returns[None]


@needs_casadi
@pytest.mark.slow
def test_the_ceiling_is_at_least_every_start_and_packs_two_inputs():
    from hps_gym.optimal import half_truck_ceiling as hc

    kw = {"plant": "paper", "duration": 0.2}
    road = {"type": "half_sine", "height": 0.1, "length": 1.0, "speed": 8.0, "start_time": 0.02}
    n = 20
    pair, fixed = hc.best_fixed_pair(kw, road, 0, n_grid=3, refine=1)
    assert fixed >= hc.replay(kw, road, 0, np.zeros((n, 2)))[0]
    starts = {"passive": np.zeros((n, 2)), "best_fixed": np.tile(pair, (n, 1))}
    res = hc.ceiling(kw, road, 0, starts, solve_from=("best_fixed",))
    assert res.actions.shape == (n, 2)
    assert res.episode_return >= max(res.start_returns.values())
    assert res.episode_return == pytest.approx(hc.replay(kw, road, 0, res.actions)[0])
    assert len(res.starts) == 1 and res.starts[0].name == "best_fixed"


def test_headroom_closed_is_zero_at_the_fixed_pair_and_one_at_the_ceiling():
    from hps_gym.optimal.study.half_truck_ceiling import closed

    row = {"best_fixed": -20.0, "ceiling": -10.0, "a": -15.0, "b": -25.0}
    assert closed(row, "best_fixed") == 0.0 and closed(row, "ceiling") == 1.0
    assert closed(row, "a") == 0.5 and closed(row, "b") == -0.5
    assert np.isnan(closed({**row, "ceiling": -20.0}, "a"))


def test_mpc_rows_pair_per_episode():
    from hps_gym.analysis.half_truck.mpc import comparison

    def row(c, fam, road, ret, rear=1.0):
        return {"controller": c, "plant": "paper", "family": fam, "road": road, "load": "full",
                "seed": 0, "return": ret, "aw_rms_rear": rear}

    rows = [row("passive", "bump", "r1", -100.0), row("passive", "bump", "r2", -50.0),
            row("a", "bump", "r1", -80.0, 2.0), row("a", "bump", "r2", -40.0, 2.0),
            row("b", "bump", "r1", -90.0), row("b", "bump", "r2", -45.0),
            row("passive", "iso", "r3", -10.0), row("a", "iso", "r3", -5.0),
            row("b", "iso", "r3", -10.0)]
    mean, lo, hi, n = comparison(rows, "paper", "bump", "a", "b")
    assert (mean, n) == (pytest.approx(10.0), 2) and lo == hi == pytest.approx(10.0)
    mean, *_ = comparison(rows, "paper", "bump", "a", "b", "aw_rms_rear")
    assert mean == pytest.approx(100.0)  # twice the rear Wk RMS: +100 %
    mean, *_ = comparison(rows, "paper", "all", "a", "b")  # families weighted equally
    assert mean == pytest.approx((10.0 + 50.0) / 2)


def _row(controller: str, family: str, ret: float, plant: str = "paper") -> dict:
    from hps_gym.analysis.half_truck.mpc import COLUMNS

    row = dict.fromkeys(COLUMNS, 1.0)
    row.update(controller=controller, plant=plant, family=family, road=f"{family} road",
               load="full", seed=0, **{"return": ret})
    return row


def _result(family: str, ret: float) -> dict:
    lat = {"steps": 10, "p50_ms": 1.0, "p99_ms": 2.0, "max_ms": 3.0, "failed_steps": 0}
    return {"plant": "paper", "rows": [_row("mpc_full", family, ret)],
            "latency": {"mpc_full": lat}, "times": (1.0, 1.0)}


def test_a_stage_keeps_the_mpc_rows_of_other_families_and_reruns_every_law_row(tmp_path):
    import json

    from hps_gym.analysis.half_truck import mpc_stages
    from hps_gym.analysis.half_truck.mpc import RUN, read_episodes

    def stage(command, families):
        return {"command": command, "families": list(families), "seeds": 1,
                "wall_time": 1.0, "load_average_start": 0.5}

    laws = [_row("passive", "bump", -100.0), _row("law", "bump", -50.0)]
    mpc_stages.write(tmp_path, [_result("bump", -10.0)], laws, [], [],
                     stage("first", ["bump"]), {"paper": "law"})
    kept, rows = mpc_stages.earlier(tmp_path, ["heldout"], ["paper"])
    assert [s["command"] for s in kept] == ["first"]
    assert {(r["controller"], r["return"]) for r in rows} == {
        ("mpc_full", -10.0), ("passive", -100.0), ("law", -50.0)}
    assert mpc_stages.earlier(tmp_path, ["heldout"], ["paper", "field"]) == ([], [])
    assert mpc_stages.earlier(tmp_path, ["bump", "iso"], ["paper"]) == ([], [])
    # the next stage's law rows (another tuning: another law) replace the earlier ones
    laws = [_row("passive", "bump", -100.0), _row("other", "bump", -40.0),
            _row("passive", "heldout", -200.0), _row("other", "heldout", -90.0)]
    mpc_stages.check_reproduced(rows, laws)
    mpc_stages.write(tmp_path, [_result("heldout", -20.0)], laws, kept, rows,
                     stage("second", ["heldout"]), {"paper": "other"})
    meta = json.loads((tmp_path / RUN).read_text())
    assert [s["command"] for s in meta["stages"]] == ["first", "second"]
    assert meta["best_law"] == {"paper": "other"}
    assert meta["stages"][1]["latency"]["paper"]["mpc_full"]["p99_ms"] == 2.0
    got = [(r["family"], r["controller"], r["return"])
           for r in read_episodes(tmp_path / "mpc_episodes.csv")]
    assert got == [("bump", "mpc_full", -10.0), ("bump", "passive", -100.0),
                   ("bump", "other", -40.0), ("heldout", "passive", -200.0),
                   ("heldout", "other", -90.0), ("heldout", "mpc_full", -20.0)]


def test_an_earlier_stage_whose_passive_rows_are_not_reproduced_is_refused():
    from hps_gym.analysis.half_truck.mpc_stages import check_reproduced

    old = [_row("passive", "bump", -100.0), _row("mpc_full", "bump", -10.0)]
    check_reproduced(old, [_row("passive", "bump", -100.0004)])  # 6 significant digits
    with pytest.raises(SystemExit, match="returns -100.0, rerun now -101.0.*stale"):
        check_reproduced(old, [_row("passive", "bump", -101.0)])
    with pytest.raises(SystemExit, match="rerun now None"):
        check_reproduced(old, [_row("passive", "iso", -100.0)])
    mid = {**_row("passive", "heldout", -50.0), "load": "0.5"}  # as the episode file has it
    check_reproduced([mid], [{**mid, "load": 0.5}])


def test_mpc_families_parse_and_a_bad_one_is_named():
    from hps_gym.analysis.half_truck.job import main
    from hps_gym.analysis.half_truck.mpc import parse_families, stage_scenarios

    assert parse_families("evaluation") == ("sine", "bump", "iso")
    assert parse_families("heldout, sine") == ("sine", "heldout")
    with pytest.raises(ValueError, match="moon.*valid: sine, bump, iso, heldout"):
        parse_families("sine,moon")
    with pytest.raises(SystemExit, match="--mpc-families.*moon"):
        main(["--mpc", "--mpc-families", "moon", "--out", "unused", "--quiet"])
    scen = stage_scenarios(("bump", "heldout"), 1)
    assert {s.family for s in scen} == {"bump", "heldout"}
    assert len([s for s in scen if s.family == "heldout"]) == 12  # 4 roads x 3 payloads


def test_all_stratifies_the_evaluation_families_only():
    from hps_gym.analysis.half_truck.mpc import comparison

    def row(c, fam, ret):
        return {"controller": c, "plant": "paper", "family": fam, "road": "r", "load": "full",
                "seed": 0, "return": ret}

    rows = [row("passive", "bump", -100.0), row("a", "bump", -80.0),
            row("passive", "heldout", -100.0), row("a", "heldout", -10.0)]
    assert comparison(rows, "paper", "all", "a", "passive")[0] == pytest.approx(20.0)
    assert comparison(rows, "paper", "heldout", "a", "passive")[0] == pytest.approx(90.0)


def test_the_mpc_stage_needs_the_tuning_record(tmp_path):
    from hps_gym.analysis.half_truck.job import main

    with pytest.raises(SystemExit, match="run.json"):
        main(["--mpc", "--out", str(tmp_path), "--quiet"])


def test_the_committed_ceiling_study_is_its_record_rendered():
    import json
    from pathlib import Path

    from hps_gym.optimal.study.half_truck_ceiling import AR_ROWS, closed, columns, render

    base = Path(__file__).resolve().parents[1] / "docs" / "optimal" / "half_truck_ceiling"
    record = json.loads(base.with_suffix(".json").read_text())
    assert render(record) == base.with_suffix(".md").read_text()
    cols = columns(record["rows"])
    assert set(AR_ROWS) <= set(cols)
    for row in record["rows"]:
        assert row["ceiling"] >= max(row[k] for k in cols[:-1] if k in row) - 1e-9
        assert closed(row, "ceiling") == pytest.approx(1.0)


def test_the_headroom_per_family_averages_each_family_s_episodes():
    from hps_gym.optimal.study.half_truck_ceiling import (
        EPISODES,
        FAMILIES,
        HELDOUT_EPISODES,
        family_table,
    )

    assert sorted(set(FAMILIES.values())) == ["bump", "heldout", "iso", "sine"]
    bump = next(name for name, _, _ in EPISODES if FAMILIES[name] == "bump")
    sine = next(name for name, _, _ in EPISODES if FAMILIES[name] == "sine")

    def row(episode, law):
        return {"plant": "paper", "episode": episode, "load": "full", "passive": -100.0,
                "best_fixed": -50.0, "law": law, "law_wheelbase": -50.0, "mpc_none": -50.0,
                "mpc_wheelbase": -50.0, "mpc_full": -50.0, "ceiling": -10.0}

    held = next(name for name, _, _ in HELDOUT_EPISODES)
    # closes 0.5, 1, -0.5 and, held out, 0 (not in `all`: the evaluation families)
    rows = [row(bump, -30.0), row(bump, -10.0), row(sine, -70.0), row(held, -50.0)]
    lines = family_table(rows)
    assert lines[0] == "| plant | controller | sine | bump | heldout | all |"
    law = next(x for x in lines if x.startswith("| paper | law |"))
    assert law == ("| paper | law | -0.50 (-0.50 to -0.50, n = 1) | +0.75 (+0.50 to +1.00, "
                   "n = 2) | +0.00 (+0.00 to +0.00, n = 1) | +0.33 (-0.50 to +1.00, n = 3) |")


def test_the_committed_study_s_law_rows_are_the_committed_tuning_s():
    """--refresh-laws with the committed half-truck tuning reproduces the committed law
    rows; a law row above the ceiling would become the ceiling."""
    import json
    from pathlib import Path

    from hps_gym.optimal.study.half_truck_ceiling import add_laws

    root = Path(__file__).resolve().parents[1]
    record = json.loads((root / "docs" / "optimal" / "half_truck_ceiling.json").read_text())
    tuning = json.loads((root / "docs" / "evaluation" / "half_truck" / "run.json")
                        .read_text())["tuning"]
    fresh = add_laws(record, tuning, "cmd")
    for old, new in zip(record["rows"], fresh["rows"], strict=True):
        assert new["best_law"] == old["best_law"] == tuning[old["plant"]]["best_law"]
        for key in ("law", "law_wheelbase"):
            assert new[key] == pytest.approx(old[key], rel=1e-9, abs=1e-9), (old, key)
    low = {**record["rows"][0], "ceiling": -1e9}
    out = add_laws({**record, "rows": [low], "added": []}, tuning, "cmd")
    row = out["rows"][0]
    assert row["ceiling"] == max(row["law"], row["law_wheelbase"])
    assert row["ceiling_source"] in ("law", "law_wheelbase")
    assert out["added"] == [{**out["added"][0], "command": "cmd", "kind": "laws"}]


def test_the_committed_study_has_the_held_out_episodes_with_every_row():
    """Each plant has every held-out episode at the mid payload, with every controller the
    evaluation families' rows of that plant have (the study's held-out family)."""
    import json
    from pathlib import Path

    from hps_gym.optimal.study.half_truck_ceiling import FAMILIES, HELDOUT_EPISODES, HELDOUT_LOADS

    root = Path(__file__).resolve().parents[1]
    rows = json.loads((root / "docs" / "optimal" / "half_truck_ceiling.json").read_text())["rows"]
    for plant in ("paper", "field"):
        held = [r for r in rows if r["plant"] == plant and FAMILIES[r["episode"]] == "heldout"]
        assert {(r["episode"], r["load"]) for r in held} == {
            (name, load) for name, _, _ in HELDOUT_EPISODES for load in HELDOUT_LOADS}
        keys = set.intersection(*(set(r) for r in rows
                                  if r["plant"] == plant and r not in held))
        assert all(keys <= set(r) for r in held), plant


def test_agent_rows_are_added_on_their_plants_and_read_na_elsewhere():
    import json
    from pathlib import Path

    from agents.pretrained import load
    from hps_gym.analysis.half_truck import policies
    from hps_gym.optimal import half_truck_ceiling as hc
    from hps_gym.optimal.study import half_truck_ceiling as study

    root = Path(__file__).resolve().parents[1]
    record = json.loads((root / "docs" / "optimal" / "half_truck_ceiling.json").read_text())
    first = {k: v for k, v in next(r for r in record["rows"] if r["plant"] == "paper").items()
             if not k.startswith("agent:")}
    small = {**record, "rows": [first], "added": []}
    agent = str(root / "agents" / "pretrained" / "half-truck-td3")
    out = study.add_agents(small, [agent], "cmd", [load])
    row = out["rows"][0]
    pol = policies.agent_policy(agent, [load])
    road = dict(next(rd for name, rd, _ in study.EPISODES if name == first["episode"]))
    kw = {"plant": "paper", "load": first["load"], "duration": first["duration"],
          "wheelbase_preview": study.WHEELBASE_PREVIEW, **pol.env_kwargs}
    want = hc.closed_loop(kw, road, 0, lambda e: pol.make(e.unwrapped.config))[1]
    assert row["agent:half-truck-td3"] == want
    cols = study.columns(out["rows"])
    assert cols[cols.index("law_wheelbase") + 1] == "agent:half-truck-td3"
    assert out["added"][-1]["kind"] == "agents"
    other = {**first, "plant": "field"}
    text = study.render({**out, "rows": [row, other]})
    assert "| field | " + first["episode"] in text and "| n/a |" in text
    assert "| field | agent:half-truck-td3 |" not in text
