"""hps_gym.bench: each measurement on tiny sizes, and the Markdown written from numbers.

No speed is asserted: the measurements are checked for the figures they return
and how those figures relate; the writers for the text they make of given numbers.
"""

from __future__ import annotations

import ast
import math
import re
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import hps_gym  # noqa: F401
from hps_gym import cli, roads
from hps_gym.bench import cli as bench_cli
from hps_gym.bench import (
    integrator,
    kernel,
    kernel_timing,
    machine,
    markdown,
    plants,
    report,
    single,
    startup,
    timing,
    vector,
)

ROOT = Path(__file__).resolve().parents[1]


# --- machine facts and the step loop --------------------------------------------------------


def test_machine_facts():
    assert re.fullmatch(r"\d+\.\d\d \d+\.\d\d \d+\.\d\d", machine.loadavg())
    assert machine.cpu_name()
    assert re.match(r"Python \d+\.\d+\.\d+, numpy .+, numba .+ \(threading layer .+, \d+ "
                    r"threads\), scipy .+, gymnasium .+", machine.versions())
    meta = machine.machine_meta()
    assert set(meta) == {"date", "cpu", "cores", "load_before"}


class _Counting(gym.Env):
    """An env whose episodes last two steps, counting its resets."""

    def __init__(self):
        self.resets = self.steps = 0

    def reset(self, *, seed=None, options=None):
        self.resets += 1
        return 0, {}

    def step(self, action):
        self.steps += 1
        return 0, 0.0, self.steps % 2 == 0, False, {}


def test_time_steps_resets_when_an_episode_ends():
    env = _Counting()
    wall, cpu = timing.time_steps(env, [0], 7)
    assert env.steps == 7 and env.resets == 1 + 3
    assert wall > 0 and cpu >= 0


# --- single env, kernel, vector, plants, first step -----------------------------------------


def _wrappers(env):
    out = []
    while isinstance(env, gym.Wrapper):
        out.append(env)
        env = env.env
    return out


def test_api_floor_env_has_the_real_envs_spaces_wrappers_and_info():
    floor = single.make_floor_env()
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


def test_single_env_figures_are_consistent():
    out = single.bench_single(rounds=1, n=30)
    assert out["hps_sps"] == pytest.approx(1e6 / out["hps_us"])
    assert out["cartpole_sps"] == pytest.approx(1e6 / out["cartpole_us"])
    assert out["ratio"] == pytest.approx(out["cartpole_us"] / out["hps_us"])
    assert out["ratio_cpu"] == pytest.approx(out["cartpole_cpu_us"] / out["hps_cpu_us"])
    assert out["floor_ratio"] == pytest.approx(out["cartpole_us"] / out["floor_us"])
    assert "HPSQuarterCar" in out["wrappers"]


def test_physics_bound_reports_every_road():
    figures = kernel.bench_physics_one_car(steps=20, repeats=1)
    assert set(figures) == set(kernel.BOUND_ROADS)
    assert all(math.isfinite(us) and us > 0 for us in figures.values())


def test_vector_rows_per_size_and_their_progress():
    seen = []
    rows = vector.bench_vector((1, 3), steps=4, repeats=1, on_row=seen.append)
    assert seen == rows and [r["n"] for r in rows] == [1, 3]
    for r in rows:
        assert r["threads"] == 1  # serial below 64 cars
        assert r["env_cps"] == pytest.approx(r["n"] / (r["step_ms"] / 1e3))
        assert r["kernel_cps"] > 0 and r["cpu_ns"] >= 0


def test_env_step_cost_of_both_plants():
    us = plants.bench_env_plants(n=20, rounds=1)
    assert list(us) == list(plants.PLANTS) and all(v > 0 for v in us.values())


def test_first_step_in_a_fresh_interpreter():
    wall, cpu = startup.bench_first_step(1)
    assert len(wall) == len(cpu) == 1 and wall[0] > 0 and cpu[0] > 0


# --- Markdown -------------------------------------------------------------------------------


def test_one_table_writer():
    assert markdown.table(["a", "b", ""], [[1, "x", ""], ["", 2.5, "y"]]) == [
        "| a | b | |", "|---|---|---|", "| 1 | x | |", "| | 2.5 | y |"]


def test_the_training_section_is_found_replaced_or_appended():
    section = f"{markdown.TRAIN_BEGIN}\nnew\n{markdown.TRAIN_END}"
    doc = f"# Doc\n\n{markdown.TRAIN_BEGIN}\nold\n{markdown.TRAIN_END}\n\ntail\n"
    assert markdown.training_block(doc) == f"{markdown.TRAIN_BEGIN}\nold\n{markdown.TRAIN_END}"
    assert markdown.training_block(f"{markdown.TRAIN_END}\n{markdown.TRAIN_BEGIN}") is None
    assert markdown.splice_training(doc, section) == f"# Doc\n\n{section}\n\ntail\n"
    assert markdown.splice_training("", section) == section + "\n"
    assert markdown.keep_training("# New\n", doc) == \
        f"# New\n\n{markdown.TRAIN_BEGIN}\nold\n{markdown.TRAIN_END}\n"
    assert markdown.keep_training("# New\n", None) == "# New\n"
    assert markdown.keep_training("# New\n", "# Old, no section\n") == "# New\n"


SINGLE = {"hps_sps": 2e5, "hps_us": 5.0, "ratio": 1.6, "cartpole_sps": 1.25e5,
          "cartpole_us": 8.0, "hps_cpu_us": 4.0, "cartpole_cpu_us": 8.0, "ratio_cpu": 2.0,
          "floor_us": 2.0, "floor_ratio": 4.0, "wrappers": "<TimeLimit<env>>",
          "physics_us": {"sine": 0.5, "bump": 1.0}}
META = {"command": "hps-gym bench", "date": "2026-01-02", "cpu": "CPU", "cores": 2,
        "versions": "V", "load_before": "1.00 1.00 1.00", "load_after": "2.00 2.00 2.00"}


def _vector_row(n, env_cps):
    return {"n": n, "threads": 2, "env_cps": env_cps, "step_ms": 2.0, "cpu_ns": 1000.0,
            "kernel_cps": 2 * env_cps}


def test_benchmarks_doc_from_numbers():
    text = report.render_benchmarks(SINGLE, [_vector_row(16, 1e5), _vector_row(4096, 2e6)],
                                    ([1.0, 3.0, 1.5], [0.5, 0.7, 0.6]), META)
    assert text.startswith("# Benchmarks\n\nGenerated by `hps-gym bench` on 2026-01-02 "
                           "(CPU, 2 cores; V).\n")
    assert text.endswith(report.READING.strip() + "\n")
    assert "= 1.60x CartPole-v1 (125,000/s, 8.00 us)" in text
    assert "| >= 3x CartPole | **not met** |" in text
    # floor 2.0 + cheapest physics 0.5 us against CartPole's 8.0 us: 3.20x, met
    assert "| 2.50 us/step = 3.20x CartPole | >= 3x CartPole | met |" in text
    assert "| sine | 0.50 | 2.50 | 3.20x |" in text and "| bump | 1.00 | 3.00 | 2.67x |" in text
    assert "| 2.00 M (2 threads) | >= 1.5 M | met |" in text
    assert "| median 1.50 s (min 1.00, max 3.00, 3 runs; CPU median 0.60 s) | < 2 s | met |" \
        in text
    assert "| 4096 | 2 | 2.000 | 2.000 | 1000 | 4.000 | 0.50 |" in text
    assert "Single env wrappers: `<TimeLimit<env>>`." in text


def test_benchmarks_doc_without_n_4096_has_no_vector_target():
    text = report.render_benchmarks(SINGLE, [_vector_row(16, 1e5)], ([3.0], [1.0]),
                                    {**META, "reading": "short reading"})
    assert "N = 4096" not in text and "| < 2 s | **not met** |" in text
    assert text.endswith("## Reading\n\nshort reading\n")


def test_plants_doc_from_numbers(tmp_path, monkeypatch):
    names = list(plants.PLANT_ROADS)
    phys = {f"{n} [paper]": 1.0 for n in names} | {f"{n} [field]": 1.2 for n in names}
    phys[f"{names[1]} [field]"] = 1.25
    meta = {"command": "hps-gym bench --plants", "date": "d", "cpu": "c", "cores": 2,
            "versions": "v", "load": "0.50 0.50 0.50"}
    text = report.render_plants(phys, {"paper": 4.0, "field": 5.0}, names, meta)
    assert f"| {names[1]} | 1.000 | 1.250 | 1.25x |" in text
    assert "| paper | 4.00 | |" in text and "| field | 5.00 | 1.25x |" in text
    assert "Largest physics ratio over the roads: 1.25x (target: within 1.3x: met)." in text
    slow = report.render_plants(phys, {"paper": 4.0, "field": 6.0}, names, meta)
    assert slow.endswith("(target: within 1.3x: not met).\n")
    monkeypatch.setattr(bench_cli, "bench_plants",
                        lambda quick: (phys, {"paper": 4.0, "field": 5.0}))
    assert bench_cli.main(["--plants"], root=tmp_path) == 0
    written = (tmp_path / "docs" / "benchmarks-plants.md").read_text()
    assert "Generated by `hps-gym bench --plants` on " in written and \
        "1.25x (target: within 1.3x: met)" in written


# --- the command ----------------------------------------------------------------------------


def test_hps_gym_bench_is_a_command(capsys):
    assert cli.COMMANDS["bench"][0] == "hps_gym.bench.cli"
    with pytest.raises(SystemExit) as stop:
        cli.main(["bench", "--help"])
    assert stop.value.code == 0
    out = capsys.readouterr().out
    assert out.startswith("usage: hps-gym bench")
    for option in ("--quick", "--no-write", "--sizes", "--plants", "--training",
                   "--training-quick", "--rounds", "--doc"):
        assert option in out


# --- integrator accuracy and kernel timing --------------------------------------------------


def test_integrator_accuracy_rows_table_and_reading():
    case = [("sine 2 Hz", roads.SineRoad(0.05, 2.0))]
    rows = integrator.accuracy(case, plants=("paper",), axles=("front",), duration=0.5)
    assert [(r["plant"], r["case"], r["axle"]) for r in rows] == [("paper", "sine 2 Hz", "front")]
    errors = rows[0]["errors"]
    assert len(errors) == len(integrator.SUBSTEPS)
    assert all(0 <= e < integrator.TARGET for pair in errors for e in pair)
    table = integrator.accuracy_table(rows)
    assert table[0] == ("| plant | case | axle | body / axle, h = 2 ms | body / axle, h = 1 ms "
                        "| body / axle, h = 0.5 ms |")
    assert "(!)" not in table[2]
    assert integrator.reading(rows)[0].endswith("Every case is within the 0.1 % target.")


def test_integrator_reading_names_the_cases_above_target():
    rows = [{"plant": "paper", "case": "bump 5 m/s", "axle": "rear",
             "errors": [(0.5, 0.3), (0.2, 0.05), (0.01, 0.01)]},
            {"plant": "paper", "case": "sine", "axle": "front",
             "errors": [(0.01, 0.01), (0.00004, 0.01), (0.0, 0.0)]}]
    assert integrator.accuracy_table(rows)[2].endswith("| 0.2000 % / 0.0500 % (!) | "
                                                       "0.0100 % / 0.0100 % |")
    text = integrator.reading(rows)[0]
    assert "the largest error is 0.200 % on the paper plant (bump 5 m/s, rear)" in text
    assert "Above the 0.1 % target: paper bump 5 m/s rear (0.200 %)." in text


def test_integrator_doc_from_numbers():
    rows = [{"plant": "paper", "case": "sine", "axle": "front", "errors": [(0.01, 0.02)] * 3}]
    text = integrator.render(rows, {1: 900.4, 64: 400.0}, "cmd", "x86_64", "2026-01-02")
    assert "Generated by `cmd` on x86_64 (2026-01-02)." in text
    assert "| paper | sine | front | 0.0100 % / 0.0200 % |" in text
    assert "median of 30 calls: N = 1: 900 ns, N = 64: 400 ns." in text
    costs = integrator.kernel_costs((1, 2), reps=2)
    assert list(costs) == [1, 2] and all(c > 0 for c in costs.values())


def test_kernel_timing_figures():
    assert kernel_timing.single_step_us(steps=20, rounds=1, warm_up=5) > 0
    assert kernel_timing.core_step_ns(2, steps=3, rounds=1, warm_up=1) > 0


def test_kernel_timing_runs_against_a_checkout_without_hps_gym_bench():
    """scripts/kernel_timing.py runs the module as a file: it imports no hps_gym.bench."""
    tree = ast.parse((ROOT / "hps_gym" / "bench" / "kernel_timing.py").read_text())
    names = [a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names]
    names += [n.module or "" for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)]
    assert {n for n in names if n.split(".")[0] == "hps_gym"} == {"hps_gym",
                                                                  "hps_gym.envs.vector"}
