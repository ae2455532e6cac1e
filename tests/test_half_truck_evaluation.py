"""The half-truck section of the benchmark (``hps-gym evaluate --model half_truck``).

Fast checks of what the report rests on: the tuning sees only training (and, for the best
law, validation) roads; the replay behind the metrics is the env's trajectory; the paired
comparisons' verdicts follow the metric's direction; the committed report is generated
from its committed CSV files; the CLI names the valid models.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from hps_gym.analysis import suite
from hps_gym.analysis.half_truck import report, scenarios, tables
from hps_gym.analysis.half_truck import rollout as ht_rollout
from hps_gym.analysis.half_truck import tuning as ht_tuning
from hps_gym.analysis.rollout import Policy
from hps_gym.analysis.suite import road_shape

ROOT = Path(__file__).resolve().parents[1]
COMMITTED = ROOT / "docs" / "evaluation" / "half_truck"


def _shapes(scen):
    return {road_shape(s.road) for s in scen}


def test_training_roads_are_none_of_the_validation_evaluation_or_heldout_roads():
    train = scenarios.training()
    reported = _shapes(scenarios.evaluation()) | _shapes(scenarios.heldout())
    assert len(train) == 56 and not _shapes(train) & reported
    assert not _shapes(train) & _shapes(scenarios.validation())
    assert not _shapes(scenarios.validation()) & reported
    iso = [s.road["seed"] for s in train if s.road["type"] == "iso8608"]
    assert iso and max(iso) < suite.TRAINING_SEED_LIMIT
    # every road has a speed, so the rear axle meets it a wheelbase later
    for s in [*train, *scenarios.evaluation(1), *scenarios.heldout(1)]:
        assert s.road.get("speed", 0.0) > 0.0, s


def test_as_truck_merges_the_front_and_rear_scenarios_of_one_road():
    qc = suite.evaluation_suite(seeds=1)
    ht = scenarios.as_truck(qc)
    assert len(ht) == len(qc) // 2  # front and rear of each road and load are one episode
    assert {s.axle for s in ht} == {scenarios.AXLE}
    sine = next(s for s in ht if s.family == "sine")
    assert sine.road["speed"] == scenarios.SINE_SPEED


def test_tuning_runs_only_on_training_and_validation_roads(monkeypatch):
    train, val = _shapes(scenarios.training()), _shapes(scenarios.validation())
    seen: list[set] = []

    def fake_run(policies, scen, plant, progress=True, replay=True):
        seen.append(_shapes(scen))
        out = []
        for p in policies:
            p.make(ht_rollout.env_config(plant, scen[0].load, scen[0].duration))
            out += [{"controller": p.key, "case": s.case, "seed": s.seed,
                     "return": -1000.0 + (0.0 if p.label == "passive" else 100.0),
                     **{f"return_{t}": -1.0 for t in ht_rollout.TERMS}} for s in scen]
        return out

    monkeypatch.setattr(ht_tuning, "run", fake_run)
    record = ht_tuning.tune_plant("paper", laws=("skyhook_continuous",))
    assert seen and all(s <= train or s <= val for s in seen)
    assert any(s <= val for s in seen) and any(s <= train for s in seen)
    assert record["training"]["fingerprint"] == suite.suite_fingerprint(scenarios.training())
    assert record["best_law"] == "skyhook_continuous"
    assert set(record["preview"]["gains"]) == {"gain", "lookahead"}


def test_replay_reproduces_the_env_trajectory():
    """The 1 kHz replay of recorded commands follows the env's states (as the quarter
    car's, ``tests/test_analysis.py``: deflections, tire forces, pitch at every step)."""
    from hps_gym.half_truck.env import HPSHalfTruckEnv

    env = HPSHalfTruckEnv(plant="field", load="empty", duration=1.5)
    env.reset(seed=0, options={"road": {"type": "half_sine", "height": 0.065, "length": 0.64,
                                        "speed": 5.0, "start": 1.0}})
    acts = np.random.default_rng(0).uniform(-1.0, 1.0, (env.config.n_steps, 2))
    keys = ("deflection_front", "deflection_rear", "tire_force_front", "tire_force_rear",
            "pitch")
    rec: dict[str, list[float]] = {k: [] for k in keys}
    for a in acts:
        *_, info = env.step(a)
        for k in keys:
            rec[k].append(info[k])
    sim = ht_rollout.replay(env, [env.road], acts[None])
    nsub = env.config.substeps
    for k in keys:
        v = np.asarray(rec[k])
        assert np.max(np.abs(sim[k][0, nsub::nsub] - v)) < 1e-9 * np.max(np.abs(v)), k


def _rows():
    """Passive, a base law and its preview variant on two families x 3 seeds: the preview
    variant has 10 % less rear Wk RMS and the same everything else."""
    rows = []
    for fam in ("bump", "iso"):
        for seed in range(3):
            for ctrl, f in (("passive", 1.0), ("base", 0.8), ("base_wheelbase_preview", 0.8)):
                wk_rear = f * (1.0 + 0.1 * seed) * (0.9 if ctrl.endswith("preview") else 1.0)
                r = {"controller": ctrl, "label": ctrl, "plant": "paper", "family": fam,
                     "case": f"{fam} road", "seed": seed, "return": -1000.0 * f,
                     "aw_rms": f, "vdv": f, "dlc": f, "travel_peak": f, "stops": 0.0,
                     "lift_off": 0.0, "valve_activity": 0.0, "aw_rms_100hz": f,
                     "pitch_acc_rms": f, "aw_rms_front": f, "aw_rms_rear": wk_rear,
                     "dlc_front": f, "dlc_rear": f, "travel_peak_rear": f}
                for t in ht_rollout.TERMS:
                    r[f"return_{t}"] = -100.0 * f
                rows.append(r)
    return rows


def test_preview_comparison_is_paired_and_its_verdict_follows_the_metric():
    rows = _rows()
    pols = {"paper": [Policy("passive", "p", lambda c: None),
                      Policy("base", "b", lambda c: None, best=True),
                      Policy("base_wheelbase_preview", "w", lambda c: None)]}
    comp = tables.comparison_rows(rows, pols, {"paper": ("base_wheelbase_preview", "base")})
    rear = {r["family"]: r for r in comp if r["metric"] == "aw_rms_rear"}
    assert set(rear) == {"bump", "iso", "all"}
    for r in rear.values():
        assert r["difference"] == pytest.approx(-10.0) and r["verdict"] == "better"
    obj = [r for r in comp if r["metric"] == "objective" and r["versus"] == "base"
           and r["controller"] == "base_wheelbase_preview"]
    assert obj and all(r["difference"] == pytest.approx(0.0) for r in obj)
    summary = {(r["controller"], r["family"]): r for r in tables.summary_rows(rows)}
    assert summary[("base", "all")]["objective"] == pytest.approx(20.0)
    assert summary[("base", "all")]["rear_objective"] == pytest.approx(20.0)
    assert summary[("passive", "bump")]["wk_rear_change"] == pytest.approx(0.0)
    assert set(tables.SUMMARY_COLUMNS) <= set(summary[("base", "all")])


def test_an_agent_is_paired_with_its_own_base_where_it_has_one():
    rows = _rows()
    for r in [r for r in rows if r["controller"] == "base_wheelbase_preview"]:
        worse = {k: 1.1 * v for k, v in r.items() if k.startswith("return")}
        rows += [{**r, "controller": "agent:a"}, {**r, "controller": "agent:b"},
                 {**r, **worse, "controller": "base:a"}]
    pols = {"paper": [Policy("passive", "p", lambda c: None),
                      Policy("base", "b", lambda c: None, best=True)]}
    comp = tables.comparison_rows(rows, pols, {"paper": ("base_wheelbase_preview", "base")})
    own = [r for r in comp if r["versus"] == "base:a"]
    assert {r["controller"] for r in own} == {"agent:a"}  # agent:b has no base row
    assert {r["metric"] for r in own} == {m for m, _, _ in tables.AGENT_METRICS}
    assert {r["family"] for r in own} == {"bump", "iso", "all"}
    assert all(r["difference"] > 0 and r["verdict"] == "better" for r in own)


def test_committed_report_is_generated_from_its_csv_files():
    summary = report.read_csv(COMMITTED / "summary.csv")
    comps = report.read_csv(COMMITTED / "comparisons.csv")
    run = json.loads((COMMITTED / "run.json").read_text())
    from hps_gym.analysis.half_truck.job import mpc_stage

    text = report.markdown(summary, comps, run, mpc_stage(COMMITTED))
    assert text == (COMMITTED / "evaluation.md").read_text()
    header = (COMMITTED / "summary.csv").read_text().splitlines()[0].split(",")
    assert header == list(tables.summary_columns(bool(run.get("frontier"))))
    assert {r["plant"] for r in summary} == {"paper", "field"}
    for plant in ("paper", "field"):
        rear = [r for r in comps if r["plant"] == plant and r["family"] == "all"
                and r["metric"] == "aw_rms_rear"]
        assert len(rear) == 1 and rear[0]["n"] >= 2 and math.isfinite(rear[0]["difference_lo"])


def test_committed_rows_match_a_fresh_run_of_one_family():
    """The bump family of the paper plant rerun with the committed tuning records (passive,
    the best law, its preview variant): a family's rows depend only on its own episodes,
    so they equal the committed ones (tolerances as tests/test_committed_evaluation.py)."""
    from hps_gym.analysis.half_truck import policies

    run = json.loads((COMMITTED / "run.json").read_text())
    key, base = run["preview"]["paper"]
    pols = [p for p in policies.policies(run["tuning"]["paper"])
            if p.key in ("passive", base, key)]
    scen = [s for s in scenarios.evaluation(run["seeds"]) if s.family == "bump"]
    rows = ht_rollout.run(pols, scen, "paper", progress=False)
    fresh = {r["controller"]: r for r in tables.summary_rows(rows)}
    committed = {r["controller"]: r for r in report.read_csv(COMMITTED / "summary.csv")
                 if r["plant"] == "paper" and r["family"] == "bump"}
    for ctrl, r in fresh.items():
        for col in tables.SUMMARY_COLUMNS:
            want = committed[ctrl][col]
            if isinstance(want, float) and math.isfinite(want):
                tol = 0.01 if col.startswith(("objective", "rear_objective")) else \
                    1e-4 * max(1.0, abs(want))
                assert r[col] == pytest.approx(want, abs=tol), (ctrl, col)
    comps = tables.comparison_rows(rows, {"paper": pols}, {"paper": (key, base)})
    old = {(r["controller"], r["versus"], r["metric"]): r
           for r in report.read_csv(COMMITTED / "comparisons.csv")
           if r["plant"] == "paper" and r["family"] == "bump"}
    for r in comps:
        want = old[(r["controller"], r["versus"], r["metric"])]
        assert r["difference"] == pytest.approx(want["difference"], abs=0.01)
        assert r["verdict"] == want["verdict"]


def test_environment_doc_quotes_the_committed_findings():
    comps = report.read_csv(COMMITTED / "comparisons.csv")
    run = json.loads((COMMITTED / "run.json").read_text())
    doc = (ROOT / "docs" / "environment.md").read_text()
    assert run["command"] in doc
    for plant in ("paper", "field"):
        assert report.headline(comps, run, plant) in doc, plant
    from hps_gym.analysis.half_truck import mpc
    from hps_gym.analysis.half_truck.job import mpc_stage

    rows, meta = mpc_stage(COMMITTED)
    evaluation = next(s for s in meta["stages"] if s["families"] == ["sine", "bump", "iso"])
    assert f"{evaluation['wall_time'] / 60:.0f} min on 2 cores for the five MPC rows" in doc
    heldout = next(s for s in meta["stages"] if s["families"] == ["heldout"])
    assert (f"12 episodes per plant, {heldout['wall_time'] / 60:.0f} min (load average "
            f"{heldout['load_average_start']} at its start)") in doc
    for plant in ("paper", "field"):
        assert mpc.headline(rows, plant) in doc, plant
        for metric in ("objective", "rear_objective"):  # "more than twice as large"
            with_ar = mpc.comparison(rows, plant, "all", "mpc_wheelbase_ar2", "mpc_none_ar2",
                                     metric)[0]
            held = mpc.comparison(rows, plant, "all", "mpc_wheelbase", "mpc_none", metric)[0]
            assert held > 2 * with_ar > 0, (plant, metric)


def test_the_committed_mpc_rows_are_of_today_s_episodes_and_tuning():
    """The MPC stage's episodes: their passive returns are today's (what ``--mpc`` checks
    before it keeps a stage), and the law rows beside the MPC are the committed tuning's
    best law and its wheelbase-preview law."""
    from hps_gym.analysis.half_truck import mpc, mpc_stages, policies
    from hps_gym.analysis.half_truck.job import mpc_stage

    rows, meta = mpc_stage(COMMITTED)
    tuning = json.loads((COMMITTED / "run.json").read_text())["tuning"]
    assert meta["best_law"] == {p: r["best_law"] for p, r in tuning.items()}
    scen = [s for st in meta["stages"] for s in mpc.stage_scenarios(st["families"],
                                                                    st["seeds"])]
    fresh = []
    for plant, record in tuning.items():
        passive = [p for p in policies.policies(record) if p.key == "passive"]
        fresh += ht_rollout.run(passive, scen, plant, progress=False)
    mpc_stages.check_reproduced(rows, fresh)
    for plant, best in meta["best_law"].items():
        laws = {r["controller"] for r in rows if r["plant"] == plant} - mpc_stages.MPC_KEYS
        assert laws == {"passive", best, policies.preview_key(best)}, plant


def test_cli_rejects_an_unknown_model_naming_the_valid_ones():
    from hps_gym.analysis import main_job

    with pytest.raises(SystemExit) as err:
        main_job.main(["--model", "full_truck"])
    assert "full_truck" in str(err.value)
    assert "quarter_car" in str(err.value) and "half_truck" in str(err.value)


def test_half_truck_job_rejects_an_unknown_plant():
    from hps_gym.analysis.half_truck import job

    with pytest.raises(SystemExit) as err:
        job.main(["--plants", "moon", "--out", "unused"])
    assert "moon" in str(err.value) and "paper" in str(err.value)


def test_a_ceiling_study_is_refused_when_missing_or_made_with_another_law(tmp_path):
    from hps_gym.analysis.half_truck.job import ceiling_study, check_ceiling

    with pytest.raises(SystemExit, match="no ceiling study"):
        ceiling_study(tmp_path / "none.json", ["paper"])
    path = tmp_path / "study.json"
    path.write_text(json.dumps({"command": "c", "rows": [
        {"plant": "paper", "best_law": "skyhook_continuous"}]}))
    with pytest.raises(SystemExit, match=r"no rows of \['field'\]"):
        ceiling_study(path, ["paper", "field"])
    study = ceiling_study(path, ["paper"])
    assert study == {"source": str(path), "command": "c", "added": [],
                     "rows": [{"plant": "paper", "best_law": "skyhook_continuous"}]}
    check_ceiling(study, {"paper": {"best_law": "skyhook_continuous"}})
    with pytest.raises(SystemExit, match="paper plant's skyhook_continuous.*best law is "
                                         "groundhook"):
        check_ceiling(study, {"paper": {"best_law": "groundhook"}})


def test_the_committed_report_shows_the_ceiling_study_per_plant_and_family():
    from hps_gym.optimal.study.half_truck_ceiling import family_table

    run = json.loads((COMMITTED / "run.json").read_text())
    study = json.loads((ROOT / run["ceiling_study"]["source"]).read_text())
    assert run["ceiling_study"]["rows"] == study["rows"]
    text = (COMMITTED / "evaluation.md").read_text()
    assert "\n".join(family_table(study["rows"])) in text


def test_tuning_reuses_the_committed_records_of_this_versions_roads(tmp_path):
    from hps_gym.analysis.half_truck import job

    records = job.tuning_records(COMMITTED / "run.json", ["paper", "field"])
    committed = json.loads((COMMITTED / "run.json").read_text())["tuning"]
    assert records == {p: committed[p] for p in ("paper", "field")}
    with pytest.raises(SystemExit, match=r"no tuning record of \['moon'\]"):
        job.tuning_records(COMMITTED / "run.json", ["moon"])
    stale = {"tuning": {"paper": {**committed["paper"],
                                  "validation": {"fingerprint": "0" * 16}}}}
    (tmp_path / "run.json").write_text(json.dumps(stale))
    with pytest.raises(SystemExit, match="paper tuning's validation roads"):
        job.tuning_records(tmp_path / "run.json", ["paper"])
    with pytest.raises(SystemExit, match="no tuning file"):
        job.tuning_records(tmp_path / "missing.json", ["paper"])


def test_a_given_tuning_record_is_used_without_tuning(monkeypatch):
    from hps_gym.analysis.half_truck import job

    record = json.loads((COMMITTED / "run.json").read_text())["tuning"]["field"]

    def no_tuning(*args, **kwargs):
        raise AssertionError("tuned although a record was given")

    seen = {}

    def fake_run(policies, scen, plant, progress=True, replay=True):
        seen.update({p.key: p.gains for p in policies})
        return []

    monkeypatch.setattr(job.tuning, "tune_plant", no_tuning)
    monkeypatch.setattr(job, "run", fake_run)
    out = job.run_plant(("field", 1, True, (), False, record))
    assert out["record"] is record
    assert seen["mixed_sh_add"] == record["laws"]["mixed_sh_add"]["gains"]


def test_the_committed_tuning_of_a_law_is_what_its_search_gives_today(capsys):
    """The paper plant's Skyhook per strut: a one-gain Brent search (10 evaluations), rerun
    through the script the docs cite; its gains and objective are the committed record's."""
    import importlib.util

    spec = importlib.util.spec_from_file_location(
        "half_truck_tune_law", ROOT / "scripts" / "half_truck_tune_law.py")
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    assert script.main(["--plant", "paper", "--law", "skyhook_continuous",
                        "--record", str(COMMITTED / "run.json")]) == 0
    rec = json.loads((COMMITTED / "run.json").read_text())["tuning"]["paper"]["laws"]
    rec = rec["skyhook_continuous"]
    line = capsys.readouterr().out.strip()
    assert line.startswith(f"paper skyhook_continuous: {rec['gains']} objective "
                           f"{rec['objective']:+.4f}"), line
    with pytest.raises(KeyError, match="valid"):
        ht_tuning.search_law("paper", "skyhok")
