"""scripts/benchmark.py keeps working and its API floor stays the real env's API.

No timing is asserted here (speed targets live in the script and its recorded
results, docs/benchmarks.md); these tests only keep the script honest.
"""

from __future__ import annotations

import importlib.util
import math
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import hps_gym  # noqa: F401

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def bench():
    spec = importlib.util.spec_from_file_location("benchmark", ROOT / "scripts" / "benchmark.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_api_floor_env_has_the_real_envs_spaces_wrappers_and_info(bench):
    floor = bench.make_floor_env()
    real = gym.make("HPSQuarterCar-v0")
    assert floor.observation_space == real.observation_space
    assert floor.action_space == real.action_space
    assert [type(w) for w in _wrappers(floor)] == [type(w) for w in _wrappers(real)]
    floor.reset(seed=0)
    real.reset(seed=0)
    action = np.array([0.3], dtype=np.float32)
    f_obs, f_rew, *_, f_info = floor.step(action)
    r_obs, r_rew, *_, r_info = real.step(action)
    assert f_obs.dtype == r_obs.dtype and f_obs.shape == r_obs.shape
    assert floor.observation_space.contains(f_obs)
    assert list(f_info) == list(r_info)
    assert all(type(v) is float for v in f_info.values())
    obs2 = floor.step(action)[0]
    assert obs2 is not f_obs  # a fresh array each step, like the real env
    with pytest.raises(ValueError, match="not finite"):
        floor.step(np.array([np.nan], dtype=np.float32))


def _wrappers(env):
    out = []
    while isinstance(env, gym.Wrapper):
        out.append(env)
        env = env.env
    return out


def test_physics_bound_reports_every_road(bench):
    figures = bench.bench_physics_one_car(steps=20, repeats=1)
    assert set(figures) == set(bench.BOUND_ROADS)
    assert all(math.isfinite(us) and us > 0 for us in figures.values())


# --- training throughput (--training) -------------------------------------------------

OLD_SECTION_BODY = "stale training figures"


@pytest.fixture(scope="module")
def quick_training(bench, tmp_path_factory):
    """``--training-quick`` run once into a doc that already holds other content."""
    doc = tmp_path_factory.mktemp("bench") / "benchmarks.md"
    doc.write_text(f"# Benchmarks\n\nenv figures stay\n\n{bench.TRAIN_BEGIN}\n"
                   f"{OLD_SECTION_BODY}\n{bench.TRAIN_END}\n\n## After\n\ntail stays\n")
    captured = {}
    run = bench.run_training

    def spy(*args, **kwargs):
        captured["rows"] = run(*args, **kwargs)
        return captured["rows"]

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(bench, "run_training", spy)
        assert bench.main(["--training-quick", "--doc", str(doc)]) == 0
    return doc.read_text(), captured["rows"]


def _table(text: str, heading: str) -> list[dict[str, str]]:
    """The Markdown table under ``heading`` as one dict per row, keyed by the header."""
    lines = text.split(heading, 1)[1].strip().splitlines()
    cells = [[c.strip() for c in line.strip().strip("|").split("|")]
             for line in lines[:next(i for i, x in enumerate(lines) if not x.startswith("|"))]]
    header, body = cells[0], cells[2:]
    return [dict(zip(header, row, strict=True)) for row in body]


def test_training_quick_replaces_only_its_section(bench, quick_training):
    text, _ = quick_training
    assert text.startswith("# Benchmarks\n\nenv figures stay\n")
    assert text.rstrip().endswith("## After\n\ntail stays")
    assert OLD_SECTION_BODY not in text
    assert text.count(bench.TRAIN_BEGIN) == 1 and text.count(bench.TRAIN_END) == 1


def test_training_table_is_computed_from_the_measurements(bench, quick_training):
    text, rows = quick_training
    table = _table(text, "### Every setup")
    assert [r["setup"] for r in table] == [s.label for s in bench.training_setups()]
    assert list(table[0]) == [
        "algo", "setup", "env", "cars", "torch threads", "net", "batch",
        "grad steps / 1k env steps", "env steps timed", "wall s", "steps/s", "vs (a)",
        "steps / CPU s", "CPU vs (a)", "load 1 min"]
    ref = {r["algo"]: r for r in rows if r["group"] == "a"}
    for cells, row in zip(table, rows, strict=True):
        assert row["steps"] > 0 and row["wall"] > 0 and row["cpu"] > 0
        sps, cpu_sps = row["steps"] / row["wall"], row["steps"] / row["cpu"]
        a = ref[row["algo"]]
        assert cells["steps/s"] == f"{sps:,.0f}"
        assert cells["steps / CPU s"] == f"{cpu_sps:,.0f}"
        assert cells["vs (a)"] == f"{sps / (a['steps'] / a['wall']):.2f}x"
        assert cells["CPU vs (a)"] == f"{cpu_sps / (a['steps'] / a['cpu']):.2f}x"
        assert cells["env steps timed"] == f"{row['steps']:.0f}"
        assert cells["cars"] == str(row["cars"])
    peers = _table(text, "### HPSQuarterCar-v0 (a) against its classic-control peer (b)")
    assert [p["peer (b)"] for p in peers] == ["CartPole-v1", "Pendulum-v1", "Pendulum-v1"]
    for p in peers:
        a, b = (next(r for r in rows if r["algo"] == p["algo"].lower() and r["group"] == g)
                for g in "ab")
        assert p["(a) / (b)"] == f"{a['sps'] / b['sps']:.2f}x"
        pair = f"{a['sps'] / b['sps']:.2f}x (CPU {a['cpu_sps'] / b['cpu_sps']:.2f}x)"
        assert p["(a) / (b) in CPU time"] == f"{a['cpu_sps'] / b['cpu_sps']:.2f}x"
        assert f"{pair} its peer {b['env_id']}" in text


def test_training_setups_apply_their_overrides(quick_training):
    _, rows = quick_training
    by_label = {r["label"]: r for r in rows}
    assert by_label["(c) configs/ppo.yml"]["cars"] == 64
    assert by_label["(d) `n_envs=256`"]["cars"] == 256
    sac = {r["label"]: r for r in rows if r["algo"] == "sac"}
    assert sac["(d) `torch_threads=2`"]["threads"] == 2
    assert sac["(c) configs/sac.yml"]["threads"] == 1
    assert sac["(d) `hyperparameters.batch_size=64`"]["batch"] == 64
    assert sac["(d) `policy_kwargs.net_arch=[64, 64]`"]["net"] == "64-64"
    assert sac["(d) `hyperparameters.train_freq=4`"]["grads_per_1k"] == pytest.approx(
        sac["(c) configs/sac.yml"]["grads_per_1k"] / 4)


def test_ratios_follow_the_numbers(bench):
    setups = [bench.TrainSetup("ppo", g, env) for g, env in
              (("a", "HPSQuarterCar-v0"), ("b", "CartPole-v1"), ("c", "HPSQuarterCar-v0"))]
    runs = {"a": (1000, 2.0, 4.0), "b": (1000, 1.0, 1.0), "c": (3000, 1.5, 2.0)}
    rows = []
    for s in setups:
        steps, wall, cpu = runs[s.group]
        rows.append(bench.summarise(s, [{"steps": steps, "wall": wall, "cpu": cpu, "load": 1.0,
                                         "cars": 8, "threads": 1, "net": "64-64", "batch": 64,
                                         "grads_per_1k": 1.0}]))
    bench.add_ratios(rows)
    assert [r["vs_a"] for r in rows] == pytest.approx([1.0, 2.0, 4.0])
    assert [r["cpu_vs_a"] for r in rows] == pytest.approx([1.0, 4.0, 6.0])
    assert "| PPO | 500 | CartPole-v1 | 1,000 | 0.50x | 0.25x |" in bench.peer_table(rows)
    assert bench.spread_line(rows) is None  # one round


def test_rounds_give_medians_and_their_spread(bench):
    setup = bench.TrainSetup("ppo", "a")
    common = {"load": 1.0, "cars": 8, "threads": 1, "net": "64-64", "batch": 64,
              "grads_per_1k": 1.0}
    runs = [{"steps": 1000, "wall": w, "cpu": c, **common} for w, c in ((1.0, 1.0), (2.0, 1.25))]
    row = bench.add_ratios([bench.summarise(setup, runs)])[0]
    assert (row["sps"], row["sps_min"], row["sps_max"]) == (750.0, 500.0, 1000.0)
    assert (row["cpu_sps_min"], row["cpu_sps_max"]) == (800.0, 1000.0)
    line = bench.spread_line([row])
    assert "by 100% in the median row" in line and "by 25% in the median row" in line
    assert "500-1,000" in "\n".join(bench.training_table([row]))


def test_env_benchmark_doc_keeps_the_training_section(bench, tmp_path, monkeypatch):
    doc = tmp_path / "benchmarks.md"
    section = f"{bench.TRAIN_BEGIN}\nthe training table\n{bench.TRAIN_END}"
    doc.write_text(f"# Benchmarks\n\nold env figures\n\n{section}\n")
    monkeypatch.setattr(bench, "DOC", doc)
    single = {"hps_sps": 2e5, "hps_us": 5.0, "ratio": 1.6, "cartpole_sps": 1.2e5,
              "cartpole_us": 8.0, "hps_cpu_us": 5.0, "cartpole_cpu_us": 8.0, "ratio_cpu": 1.6,
              "floor_us": 2.5, "floor_ratio": 3.2, "wrappers": "<env>",
              "physics_us": {"sine": 0.9}}
    vector = [{"n": 4096, "threads": 2, "env_cps": 1.7e6, "step_ms": 2.3, "cpu_ns": 1100,
               "kernel_cps": 2.1e6}]
    meta = {"date": "today", "cpu": "cpu", "cores": 2, "versions": "v", "load_before": "0",
            "load_after": "0", "reading": "new reading"}
    bench.write_doc(single, vector, ([1.0], [1.0]), meta)
    text = doc.read_text()
    assert "old env figures" not in text and "new reading" in text
    assert text.count(section) == 1
    assert bench.splice_training("# Doc\n", section) == f"# Doc\n\n{section}\n"
