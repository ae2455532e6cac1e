"""Measure the speed of HPSQuarterCar-v0 and write docs/benchmarks.md.

Three figures, each against its target:

1. single env through ``gym.make`` (default wrappers) vs ``gym.make("CartPole-v1")``,
   steps per second measured interleaved in the same process (target: >= 3x),
   with the lower bound of any env of this API and integrator: an API floor (the
   same step without physics) plus the physics of one step in compiled code;
2. the native vector env, car-steps per second for N = 1 ... 16384 (target:
   >= 1.5 M at N = 4096 on 2 cores), next to the bare physics kernel;
3. first import plus first step in a fresh interpreter on a warm numba cache
   (target: < 2 s).

Usage::

    python scripts/benchmark.py            # everything, writes docs/benchmarks.md
    python scripts/benchmark.py --quick    # fewer repetitions, no file written
    python scripts/benchmark.py --no-write
    python scripts/benchmark.py --training         # SB3 training throughput only
    python scripts/benchmark.py --training-quick --doc /tmp/b.md   # tiny budgets

``--training`` times ``model.learn`` of PPO, SAC and TD3 in four groups of
setups: (a) SB3 as its docs show on HPSQuarterCar-v0, (b) the same on a
classic-control peer, (c) the shipped configs as ``hps-gym train`` builds them
(default reward), (d) the shipped configs with throughput knobs set; it
rewrites only the marked training section of docs/benchmarks.md, and the other
modes keep that section.

Every step uses pre-generated random actions; episodes end and reset as they
would in training (CartPole every ~20 steps, HPSQuarterCar every 1000 steps),
so reset costs are included in both figures. Run it on a quiet machine: the
script prints the load average before and after and records them in the doc.
"""

from __future__ import annotations

import argparse
import datetime as _dt
import gc
import math
import os
import platform
import statistics
import subprocess
import sys
import time
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
DOC = ROOT / "docs" / "benchmarks.md"
VECTOR_SIZES = (1, 4, 16, 64, 256, 1024, 4096, 16384)
FIRST_STEP_CODE = (
    "import time; t0, c0 = time.perf_counter(), time.process_time()\n"
    "import gymnasium as gym, numpy as np, hps_gym\n"
    "env = gym.make('HPSQuarterCar-v0'); env.reset(seed=0)\n"
    "env.step(np.zeros(1, np.float32))\n"
    "print(time.perf_counter() - t0, time.process_time() - c0)\n"
)


def loadavg() -> str:
    try:
        return " ".join(f"{x:.2f}" for x in os.getloadavg())
    except OSError:  # pragma: no cover - not on Linux
        return "n/a"


def cpu_name() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:  # pragma: no cover
        pass
    return platform.processor() or "unknown"


def time_steps(env, actions: list, n: int) -> tuple[float, float]:
    """(wall, CPU) seconds per step over n steps, resetting when an episode ends."""
    env.reset(seed=0)
    step, reset = env.step, env.reset
    k = len(actions)
    t0, c0 = time.perf_counter(), time.process_time()
    for i in range(n):
        _, _, terminated, truncated, _ = step(actions[i % k])
        if terminated or truncated:
            reset()
    return (time.perf_counter() - t0) / n, (time.process_time() - c0) / n


FLOOR_ID = "HPSApiFloor-v0"
"""Private id of the API-floor env of :func:`make_floor_env` (never used outside this script)."""


def make_floor_env():
    """``gym.make`` of an env with HPSQuarterCar-v0's spaces and API but no physics.

    Its step does what the real step does around the physics and nothing else:
    the action check, one compiled call returning a fresh float32 observation,
    and the same fresh info dict of 18 floats (built by the env's own
    ``_unpack`` from a row like the env's). Its rate bounds what any env with
    this API can reach through ``gym.make`` on this machine.
    """
    import gymnasium as gym
    from numba import njit

    from hps_gym.envs.quarter_car import _unpack

    real = gym.make("HPSQuarterCar-v0").unwrapped
    real.reset(seed=0)
    row = real._row.copy()
    obs_space, act_space = real.observation_space, real.action_space

    @njit(cache=False)
    def kernel(buf, a):
        buf[0] = a
        obs = np.empty(buf.shape[0], dtype=np.float32)
        for j in range(buf.shape[0]):
            obs[j] = buf[j]
        return obs

    buf = np.zeros(obs_space.shape[0])
    call = kernel  # the dispatcher, as the env calls its kernel

    class ApiFloorEnv(gym.Env):
        observation_space, action_space = obs_space, act_space

        def reset(self, *, seed=None, options=None):
            super().reset(seed=seed)
            return np.zeros(obs_space.shape, dtype=np.float32), {}

        def step(self, action):
            a = action.item()
            if a - a != 0.0:
                raise ValueError(f"action={action!r} is not finite")
            obs = call(buf, a)
            reward, terminated, truncated, info = _unpack(row.tolist())
            return obs, reward, terminated, truncated, info

    if FLOOR_ID not in gym.registry:  # the real env's wrappers, TimeLimit included
        gym.register(FLOOR_ID, entry_point=ApiFloorEnv,
                     max_episode_steps=gym.spec("HPSQuarterCar-v0").max_episode_steps)
    return gym.make(FLOOR_ID)


def bench_single(rounds: int, n: int) -> dict:
    """Steps/s through ``gym.make`` of CartPole-v1, HPSQuarterCar-v0 and the API floor.

    The three are timed in interleaved rounds (medians) so that they see the
    same machine state.
    """
    import gymnasium as gym

    import hps_gym  # noqa: F401

    cart = gym.make("CartPole-v1")
    hps = gym.make("HPSQuarterCar-v0")
    floor = make_floor_env()
    rng = np.random.default_rng(0)
    cart_actions = [int(a) for a in rng.integers(0, 2, 4096)]
    hps_actions = [a.astype(np.float32) for a in rng.uniform(-1, 1, (4096, 1))]
    envs = {"cartpole": (cart, cart_actions), "hps": (hps, hps_actions),
            "floor": (floor, hps_actions)}
    for env, actions in envs.values():
        time_steps(env, actions, 2000)
    times: dict[str, list[tuple[float, float]]] = {k: [] for k in envs}
    for _ in range(rounds):
        for key, (env, actions) in envs.items():
            times[key].append(time_steps(env, actions, n))
    wall = {k: statistics.median(w for w, _ in v) for k, v in times.items()}
    cpu = {k: statistics.median(u for _, u in v) for k, v in times.items()}
    c, h, f = wall["cartpole"], wall["hps"], wall["floor"]
    return {"cartpole_sps": 1.0 / c, "hps_sps": 1.0 / h, "ratio": c / h,
            "cartpole_us": c * 1e6, "hps_us": h * 1e6, "ratio_cpu": cpu["cartpole"] / cpu["hps"],
            "cartpole_cpu_us": cpu["cartpole"] * 1e6, "hps_cpu_us": cpu["hps"] * 1e6,
            "floor_us": f * 1e6, "floor_ratio": c / f, "wrappers": str(hps)}


BOUND_ROADS = {
    "sine 2 Hz, 0.05 m": {"type": "sine", "frequency": 2.0, "amplitude": 0.05},
    "paper half-sine bump, 5 m/s": {"type": "half_sine", "height": 0.065, "length": 0.64,
                                    "speed": 5.0},
    "ISO 8608 class D, 10 m/s": {"type": "iso8608", "class": "D", "speed": 10.0},
}
"""Roads of :func:`bench_physics_one_car` (a paper sine and bump, a haul road)."""


def bench_physics_one_car(steps: int = 1000, repeats: int = 20,
                          plants: tuple[str, ...] = ("paper",),
                          road_specs: dict | None = None) -> dict[str, float]:
    """Microseconds of ``physics.advance`` per control step for one car, no call overhead.

    One front/full car of each plant, the env's default step (10 RK4 substeps of
    1 ms), advanced ``steps`` control steps inside one compiled loop (best of
    ``repeats``, the plants interleaved round by round), so the figure is the
    arithmetic alone: the least physics any single-env step with this integrator
    must pay. Keys are the road names, suffixed ``" [plant]"`` when more than one
    plant is timed.
    """
    from numba import njit

    from hps_gym import physics
    from hps_gym.envs.config import EnvConfig
    from hps_gym.params import preset
    from hps_gym.roads import as_road, pack_roads

    config = EnvConfig()
    dt, nsub = config.dt, config.substeps
    cars = {plant: preset("front", "full", plant=plant) for plant in plants}

    @njit(cache=False)
    def run(pv, s, t, area, cmd, kinds, rps, prof, n, h, nsub, dt):
        for k in range(n):
            physics.advance(pv, s, t, h, nsub, area, cmd, 1.0, np.inf, kinds, rps, prof)
            t[0] = (k + 1) * dt

    out = {}
    for name, spec in (road_specs or BOUND_ROADS).items():
        packed = {plant: pack_roads([as_road(spec)], steps * dt + 1.0, car.contact_length)
                  for plant, car in cars.items()}
        best = dict.fromkeys(plants, math.inf)
        for r in range(repeats + 1):
            for plant, car in cars.items():
                kinds, rps, prof = packed[plant]
                area = np.full(1, car.strut.orifice_area)
                s, t = np.zeros((1, 4)), np.zeros(1)
                t0 = time.perf_counter()
                run(car.to_vector()[None], s, t, area, area.copy(), kinds, rps, prof, steps,
                    dt / nsub, nsub, dt)
                if r:  # the first run compiles
                    best[plant] = min(best[plant], time.perf_counter() - t0)
        for plant in plants:
            key = name if len(plants) == 1 else f"{name} [{plant}]"
            out[key] = best[plant] / steps * 1e6
    return out


PLANT_ROADS = {
    **BOUND_ROADS,
    "sine by wavelength 2.5 m, 10 m/s": {"type": "sine", "wavelength": 2.5, "speed": 10.0,
                                         "amplitude": 0.05},
    "ISO 8608 class E, 15 m/s": {"type": "iso8608", "class": "E", "speed": 15.0},
}
"""Roads of the plant comparison (``--plants``): every road type, enveloped or not."""


def bench_plants(quick: bool = False) -> str:
    """Step cost of the field plant against the paper plant, same process, interleaved.

    Returns the Markdown of ``docs/benchmarks-plants.md``.
    """
    phys = bench_physics_one_car(steps=300 if quick else 1000, repeats=10 if quick else 30,
                                 plants=("paper", "field"), road_specs=PLANT_ROADS)
    env_us = bench_env_plants(n=5_000 if quick else 30_000, rounds=3 if quick else 7)
    lines = [
        "# Step cost of the two plants",
        "",
        f"Generated by `python scripts/benchmark.py --plants` on {_dt.date.today().isoformat()} "
        f"({cpu_name()}, {os.cpu_count()} cores; {versions()}); load average {loadavg()}.",
        "The plants are timed in the same process, interleaved round by round (best of the",
        "rounds), so the ratio holds on any machine even when the absolute figures move.",
        "",
        "## Physics of one control step (one car, 10 RK4 substeps, no call overhead)",
        "",
        "| road | paper [us] | field [us] | field / paper |",
        "|---|---|---|---|",
    ]
    worst = 0.0
    for name in PLANT_ROADS:
        p, f = phys[f"{name} [paper]"], phys[f"{name} [field]"]
        worst = max(worst, f / p)
        lines.append(f"| {name} | {p:.3f} | {f:.3f} | {f / p:.2f}x |")
    lines += [
        "",
        "## One env step through `gym.make` (ISO 8608 class D, 10 m/s)",
        "",
        "| plant | us/step | field / paper |",
        "|---|---|---|",
        f"| paper | {env_us['paper']:.2f} | |",
        f"| field | {env_us['field']:.2f} | {env_us['field'] / env_us['paper']:.2f}x |",
        "",
        f"Largest physics ratio over the roads: {worst:.2f}x (target: within 1.3x: "
        f"{'met' if worst <= 1.3 and env_us['field'] / env_us['paper'] <= 1.3 else 'not met'}).",
        "",
    ]
    return "\n".join(lines)


def bench_env_plants(n: int, rounds: int) -> dict[str, float]:
    """Median us per ``env.step`` of each plant on an ISO road, interleaved rounds."""
    import gymnasium as gym

    import hps_gym  # noqa: F401

    road = {"type": "iso8608", "class": "D", "speed": 10.0}
    envs = {p: gym.make("HPSQuarterCar-v0", plant=p, road=road) for p in ("paper", "field")}
    rng = np.random.default_rng(0)
    actions = list(rng.uniform(-1, 1, (1000, 1)).astype(np.float32))
    times: dict[str, list[float]] = {p: [] for p in envs}
    for env in envs.values():
        time_steps(env, actions, 1000)  # warm-up
    for _ in range(rounds):
        for p, env in envs.items():
            wall, _ = time_steps(env, actions, n)
            times[p].append(wall * 1e6)
    return {p: float(np.median(v)) for p, v in times.items()}


def bench_vector(sizes: tuple[int, ...], steps: int, repeats: int = 2) -> list[dict]:
    """Car-steps/s of the vector env over full episodes, and of the bare physics call.

    Each N runs ``repeats`` episodes of ``steps`` steps (every car autoresets at
    the end of each) and keeps the best; the physics comparison advances the
    same cars over one episode from rest with the passive valve command.
    """
    from hps_gym import physics
    from hps_gym.envs import core
    from hps_gym.envs.vector import HPSQuarterCarVectorEnv

    rows = []
    for n in sizes:
        env = HPSQuarterCarVectorEnv(num_envs=n)
        rng = np.random.default_rng(0)
        acts = [rng.uniform(-1, 1, (n, 1)).astype(np.float32) for _ in range(8)]
        env.reset(seed=0)
        for k in range(3):
            env.step(acts[k])
        best = (math.inf, 0.0)
        for _ in range(repeats):
            env.reset(seed=0)
            t0, c0 = time.perf_counter(), time.process_time()
            for k in range(steps):
                env.step(acts[k % 8])
            best = min(best, (time.perf_counter() - t0, time.process_time() - c0))
        dt, dc = best
        c = env._core
        state, t = np.zeros_like(c.state), np.zeros_like(c.t)
        area = np.full_like(c.area, c.a_center)
        args = (c.pv, state, t, c.cfg[core.Cfg.H], int(c.cfg[core.Cfg.NSUB]), area, area.copy(),
                c.cfg[core.Cfg.ALPHA], c.cfg[core.Cfg.MAXDA], c.kinds, c.rps, c.prof)
        kernel = physics.advance_parallel if c.parallel else physics.advance
        extra = (c.n_chunks,) if c.parallel else ()
        kernel(*args, *extra)
        state[:], t[:] = 0.0, 0.0
        step_dt = float(c.cfg[core.Cfg.DT])
        t0 = time.perf_counter()
        for k in range(steps):
            kernel(*args, *extra)
            t[:] = (k + 1) * step_dt
        dk = time.perf_counter() - t0
        rows.append({"n": n, "threads": c.n_chunks if c.parallel else 1,
                     "env_cps": n * steps / dt, "kernel_cps": n * steps / dk,
                     "cpu_ns": dc / (n * steps) * 1e9, "step_ms": dt / steps * 1e3})
        print(f"  N = {n:6d}: {n * steps / dt / 1e6:7.3f} M car-steps/s "
              f"(physics.advance alone {n * steps / dk / 1e6:6.3f} M; "
              f"{dc / (n * steps) * 1e9:6.0f} CPU-ns per car-step)", flush=True)
    return rows


def bench_first_step(repeats: int) -> tuple[list[float], list[float]]:
    """Wall and CPU seconds of import + make + reset + step in fresh interpreters."""
    wall, cpu = [], []
    for _ in range(repeats):
        res = subprocess.run([sys.executable, "-c", FIRST_STEP_CODE], capture_output=True,
                             text=True, check=True, cwd=ROOT)
        w, c = res.stdout.strip().splitlines()[-1].split()
        wall.append(float(w))
        cpu.append(float(c))
    return wall, cpu


def versions() -> str:
    import gymnasium
    import numba
    import scipy

    try:
        layer = numba.threading_layer()  # initialised by the parallel vector runs
    except ValueError:
        layer = "not initialised"
    return (f"Python {platform.python_version()}, numpy {np.__version__}, numba "
            f"{numba.__version__} (threading layer {layer}, {numba.get_num_threads()} threads), "
            f"scipy {scipy.__version__}, gymnasium {gymnasium.__version__}")


def write_doc(single: dict, vector: list[dict], first_step: tuple[list[float], list[float]],
              meta: dict) -> None:
    first, first_cpu = first_step
    v4096 = next((r for r in vector if r["n"] == 4096), None)
    ok = lambda cond: "met" if cond else "**not met**"  # noqa: E731
    lines = [
        "# Benchmarks",
        "",
        f"Generated by `python scripts/benchmark.py` on {meta['date']} "
        f"({meta['cpu']}, {meta['cores']} cores; {meta['versions']}).",
        f"Load average before / after: {meta['load_before']} / {meta['load_after']} "
        "(1, 5, 15 min); numbers are only comparable on a quiet machine.",
        "",
        "How: pre-generated random actions, episodes reset when they end (CartPole",
        "about every 20 steps, HPSQuarterCar every 1000), so reset costs are included.",
        "The single-env figures are medians of interleaved rounds of CartPole and",
        "HPSQuarterCar in the same process; the vector figures time one full",
        "1000-step episode per N (best of two; every car autoresets at its end) after a",
        "warm-up, and the bare physics call over one episode from rest; first",
        "step is a fresh `python -c` process (import, `gym.make`, `reset`, `step`)",
        "with warm numba caches.",
        "",
        "## Summary",
        "",
        "| figure | measured | target | |",
        "|---|---|---|---|",
        f"| single env via `gym.make`, steps/s | {single['hps_sps']:,.0f} "
        f"({single['hps_us']:.2f} us/step) = {single['ratio']:.2f}x CartPole-v1 "
        f"({single['cartpole_sps']:,.0f}/s, {single['cartpole_us']:.2f} us); in CPU time "
        f"{single['hps_cpu_us']:.2f} vs {single['cartpole_cpu_us']:.2f} us = "
        f"{single['ratio_cpu']:.2f}x | >= 3x CartPole | {ok(single['ratio'] >= 3)} |",
    ]
    lines.append(f"| API floor via `gym.make`: same spaces, fresh obs and info dict, no physics "
                 f"| {single['floor_us']:.2f} us/step = {single['floor_ratio']:.2f}x CartPole "
                 "| (bound) | |")
    phys = single["physics_us"]
    cheapest = min(phys.values())
    bound = single["cartpole_us"] / (single["floor_us"] + cheapest)
    lines.append(f"| best possible single env = API floor + physics of one step "
                 f"({cheapest:.2f} us on the cheapest road below) | "
                 f"{single['floor_us'] + cheapest:.2f} us/step = {bound:.2f}x CartPole | "
                 f">= 3x CartPole | {ok(bound >= 3)} |")
    if v4096:
        lines.append(f"| vector env, N = 4096, car-steps/s | {v4096['env_cps'] / 1e6:.2f} M "
                     f"({v4096['threads']} threads) | >= 1.5 M | "
                     f"{ok(v4096['env_cps'] >= 1.5e6)} |")
    lines += [
        f"| first import + first step (warm cache) | median {statistics.median(first):.2f} s "
        f"(min {min(first):.2f}, max {max(first):.2f}, {len(first)} runs; CPU median "
        f"{statistics.median(first_cpu):.2f} s) | < 2 s | {ok(statistics.median(first) < 2.0)} |",
        "",
        f"Single env wrappers: `{single['wrappers']}`.",
        "",
        "## Single env: why 3x CartPole is out of reach",
        "",
        "The API floor is an env with HPSQuarterCar-v0's spaces whose step does only",
        "what the real step does around the physics: the action check, one compiled",
        "call returning a fresh float32 observation, and the fresh info dict of 18",
        "floats the env returns (`scripts/benchmark.py: make_floor_env`). The physics",
        "is `physics.advance` for one car and one 10 ms control step (10 RK4 substeps",
        "of 1 ms, the step docs/integrator.md verifies), looped inside compiled code, so no call",
        "overhead is counted. Their sum is a lower bound of any single-env step with",
        "this API and this integrator:",
        "",
        "| road | physics per control step, us | floor + physics, us | bound vs CartPole |",
        "|---|---|---|---|",
    ]
    for name, us in phys.items():
        lines.append(f"| {name} | {us:.2f} | {single['floor_us'] + us:.2f} | "
                     f"{single['cartpole_us'] / (single['floor_us'] + us):.2f}x |")
    lines += [
        "",
        "## Vector env: car-steps per second",
        "",
        "`HPSQuarterCarVectorEnv(num_envs=N)` with default settings (serial kernel",
        "below 64 cars, else one chunk per numba thread), next to the bare",
        "`physics.advance` / `advance_parallel` call on the same cars and roads over",
        "one episode (valve and RK4 only: no outputs, filter, reward, observation,",
        "info or resets). CPU ns per car-step is the process CPU time (all threads)",
        "per car-step of the env run.",
        "",
        "| N | threads | env, M car-steps/s | ms per step | CPU ns per car-step | "
        "physics.advance alone, M/s | env / physics |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in vector:
        lines.append(f"| {r['n']} | {r['threads']} | {r['env_cps'] / 1e6:.3f} | "
                     f"{r['step_ms']:.3f} | {r['cpu_ns']:.0f} | {r['kernel_cps'] / 1e6:.3f} | "
                     f"{r['env_cps'] / r['kernel_cps']:.2f} |")
    lines += ["", "## Reading", "", meta.get("reading", "").strip(), ""]
    DOC.parent.mkdir(parents=True, exist_ok=True)
    from hps_gym.files import write_atomic

    text = "\n".join(lines).rstrip() + "\n"
    kept = training_block(DOC.read_text()) if DOC.exists() else None
    write_atomic(DOC, text if kept is None else splice_training(text, kept))
    print(f"wrote {DOC}")


READING = """
Where the time goes in one single-env step (the tables above give the
figures). The physics kernel (`physics.advance`) runs 10 RK4 substeps = 40
force evaluations, each with a log and an exp (gas law), plus up to 21 road
evaluations. For one car these are one long chain of dependent arithmetic
(each RK4 stage needs the previous one), so the cost is latency, not
throughput: about 0.9-1.1 us per control step even with no call overhead
(the gas law's log and exp alone are about a third of it). The rest of the
compiled call (output signals, Wk filter, reward terms, observation) and
numba's call take about 1.3 us,
and the Python side (action check, the fresh 18-float info dict, the two
default wrappers) about 2 us. CartPole-v1's step is one Euler step in plain
Python.

The bound row above is the point: an env with this API and no physics at all
runs at only about 3.4x CartPole here, so the 3x target leaves about 0.2 us
for 10 RK4 substeps of a nonlinear 2-DOF model, several times less than the
substeps cost inside compiled code. Fewer substeps do not help either:
h <= 1.5-2.4 ms is RK4's stability limit with the valve nearly closed
(`physics.max_stable_step`), and h = 2 ms would cost 16x the integration
error docs/integrator.md verifies. This machine runs CartPole-v1 at about
140-170k steps/s and HPSQuarterCar-v0 at about 220-240k steps/s.

The vector env does everything per car in one parallel numba call; its rate
follows the physics kernel ("env / physics" above). All scalar helpers of the
force laws and roads are inlined (`inline="always"`, bit-identical results,
about 1.3x faster than calls), and the integrator advances a sine road's
phase by a rotation between half steps instead of a sin and a cos at each
(`roads.sine_rotate`; about 1.4x faster serial at N = 4096 per
`docs/integrator.md`, trajectories within 3e-12 of the previous kernel after
13 s, integrator accuracy unchanged at its printed precision).

On a busy machine use `n_threads=1`: the parallel kernel synchronises its
threads every step and degrades badly when another process holds a core.
Even idle, this 2-vCPU VM varies by 10-25 % between runs of the same build
(2026-12-13, this build: N = 4096 at 1.42 and 1.76 M car-steps/s in two full
runs, 1.81-1.98 M in five `--quick` runs; CartPole-v1 at 6.7-9.0 us per
step); rerun a few times before comparing builds.
"""


# --- training throughput (--training) -------------------------------------------------

TRAIN_BEGIN = "<!-- begin: training throughput (python scripts/benchmark.py --training) -->"
TRAIN_END = "<!-- end: training throughput -->"
"""Markers of the training section of docs/benchmarks.md (the only part --training writes)."""

PEERS = {"ppo": "CartPole-v1", "sac": "Pendulum-v1", "td3": "Pendulum-v1"}
"""Classic-control peer of each algorithm (SAC and TD3 need a Box action space)."""

DOCS_N_ENVS = 8
"""``make_vec_env(env_id, n_envs=8)`` of the "SB3 as its docs show" rows."""

EXPLORE: dict[str, tuple[tuple[str, ...], ...]] = {
    "ppo": (("n_envs=16",), ("n_envs=256",), ("hyperparameters.batch_size=4096",),
            ("torch_threads=2",), ("policy_kwargs.net_arch={pi: [32, 32], vf: [32, 32]}",),
            ("n_envs=256", "hyperparameters.batch_size=8192")),
    "sac": (("n_envs=64",), ("n_envs=256",), ("hyperparameters.train_freq=4",),
            ("hyperparameters.batch_size=64",), ("torch_threads=2",),
            ("policy_kwargs.net_arch=[64, 64]",),
            ("n_envs=256", "policy_kwargs.net_arch=[64, 64]")),
}
EXPLORE["td3"] = EXPLORE["sac"]
"""``hps-gym train --set`` overrides of the shipped config explored in group (d)."""


class TrainBudget(NamedTuple):
    """Env steps per training measurement.

    Attributes:
        on_policy: PPO steps (SB3 rounds up to whole rollouts).
        off_policy: SAC/TD3 steps after the untimed ``learning_starts`` phase.
        min_vector_steps: SAC/TD3 measure at least this many steps of the vector env.
        ppo_n_steps: PPO's ``n_steps`` (quick mode only; None: as configured).
        learning_starts: SAC/TD3 ``learning_starts`` (quick mode only; None: as configured).
        collect_garbage: ``gc.collect()`` before each timed call.
        max_wall: SAC/TD3 timed calls stop at the first vector step after this many
            seconds (None: no cap); PPO always completes its rollouts.
    """

    on_policy: int
    off_policy: int
    min_vector_steps: int
    ppo_n_steps: int | None = None
    learning_starts: int | None = None
    collect_garbage: bool = True
    max_wall: float | None = None


FULL_BUDGET = TrainBudget(on_policy=16_384, off_policy=3_000, min_vector_steps=64,
                          max_wall=20.0)
QUICK_BUDGET = TrainBudget(on_policy=128, off_policy=32, min_vector_steps=2, ppo_n_steps=8,
                           learning_starts=32, collect_garbage=False)


class TrainSetup(NamedTuple):
    """One measured training setup.

    Attributes:
        algo: ``ppo``, ``sac`` or ``td3`` (always the same SB3 class).
        group: ``a`` SB3 as its docs show on HPSQuarterCar-v0, ``b`` the same on the
            peer env, ``c`` the shipped config as ``hps-gym train`` builds it (default
            reward), ``d`` the shipped config with ``overrides``.
        env_id: Gymnasium id of the env.
        overrides: ``hps-gym train --set`` strings (group d).
    """

    algo: str
    group: str
    env_id: str = "HPSQuarterCar-v0"
    overrides: tuple[str, ...] = ()

    @property
    def label(self) -> str:
        """Short name of the setup for the tables."""
        if self.group in ("a", "b"):
            return f"({self.group}) SB3 docs, {self.env_id}"
        if not self.overrides:
            return f"(c) configs/{self.algo}.yml"
        return "(d) " + ", ".join(f"`{o}`" for o in self.overrides)


def training_setups(algos: tuple[str, ...] = ("ppo", "sac", "td3")) -> list[TrainSetup]:
    """The setups of ``--training`` in run order: per algorithm a, b, c, then each d."""
    out = []
    for algo in algos:
        out += [TrainSetup(algo, "a"), TrainSetup(algo, "b", PEERS[algo]), TrainSetup(algo, "c")]
        out += [TrainSetup(algo, "d", overrides=o) for o in EXPLORE[algo]]
    return out


def build_docs_model(setup: TrainSetup, budget: TrainBudget) -> Any:
    """``Algo("MlpPolicy", make_vec_env(env_id, n_envs=8), seed=0)``, SB3's defaults.

    torch runs one thread (``torch.set_num_threads(1)``), like the shipped configs.
    """
    import stable_baselines3 as sb3
    import torch
    from stable_baselines3.common.env_util import make_vec_env

    import hps_gym  # noqa: F401  (registers HPSQuarterCar-v0)

    torch.set_num_threads(1)
    env = make_vec_env(setup.env_id, n_envs=DOCS_N_ENVS)
    extra = {k.split(".")[1]: v for k, v in budget_overrides(setup.algo, budget).items()}
    return getattr(sb3, setup.algo.upper())("MlpPolicy", env, seed=0, **extra)


def build_config_model(setup: TrainSetup, budget: TrainBudget) -> Any:
    """The shipped config built as ``hps-gym train`` builds it, with the env's default reward.

    ``env_kwargs.reward`` is removed from ``configs/<algo>.yml``, the overrides are
    applied by :func:`agents.config.load_config`, then torch threads, vector env,
    VecNormalize and model come from the functions :func:`agents.train.train` calls.
    """
    import torch

    from agents.build import build_model, make_vec_env, wrap_normalize
    from agents.config import config_path, load_config, read_yaml

    data = read_yaml(config_path(setup.algo))
    data.get("env_kwargs", {}).pop("reward", None)
    extra = [f"{k}={v}" for k, v in budget_overrides(setup.algo, budget).items()]
    cfg = load_config(data=data, overrides=[*setup.overrides, *extra])
    torch.set_num_threads(cfg.torch_threads)
    venv = wrap_normalize(make_vec_env(cfg, seed=cfg.seed), cfg)
    return build_model(cfg, venv, seed=cfg.seed)


def budget_overrides(algo: str, budget: TrainBudget) -> dict[str, int]:
    """Hyperparameters a (quick) budget sets, as dotted config keys."""
    key, value = ("n_steps", budget.ppo_n_steps) if algo == "ppo" else \
        ("learning_starts", budget.learning_starts)
    return {} if value is None else {f"hyperparameters.{key}": value}


def build_setup_model(setup: TrainSetup, budget: TrainBudget) -> Any:
    """The model of a setup (groups a, b: SB3 docs; c, d: the shipped config)."""
    build = build_docs_model if setup.group in ("a", "b") else build_config_model
    return build(setup, budget)


def grad_steps_per_1k(model: Any) -> float:
    """Gradient steps per 1000 env steps of a PPO, SAC or TD3 model's settings."""
    if hasattr(model, "n_epochs"):  # on-policy: n_epochs passes over each rollout
        rollout = model.n_steps * model.n_envs
        return 1000.0 * model.n_epochs * math.ceil(rollout / model.batch_size) / rollout
    per = model.train_freq.frequency * model.n_envs
    grads = per if model.gradient_steps < 0 else model.gradient_steps
    return 1000.0 * grads / per


def net_name(model: Any) -> str:
    """The policy's hidden layers, e.g. ``64-64`` or ``pi 64-64, vf 64-64``."""
    arch = model.policy.net_arch
    if isinstance(arch, dict):
        return ", ".join(f"{k} {'-'.join(map(str, v))}" for k, v in arch.items())
    return "-".join(map(str, arch))


def stop_after(seconds: float | None) -> Any:
    """An SB3 callback that stops ``learn`` at its first step after ``seconds`` (None: never)."""
    from stable_baselines3.common.callbacks import BaseCallback

    class StopAfter(BaseCallback):
        def _on_training_start(self) -> None:
            self.deadline = time.perf_counter() + (math.inf if seconds is None else seconds)

        def _on_step(self) -> bool:
            return time.perf_counter() < self.deadline

    return StopAfter()


def measure_learn(model: Any, algo: str, budget: TrainBudget) -> dict[str, float]:
    """Env steps, wall and process CPU seconds of one timed ``model.learn``.

    SAC and TD3 first learn untimed through ``learning_starts`` and their first
    gradient step; the timed call then continues (``reset_num_timesteps=False``)
    and stops early at ``budget.max_wall`` (``capped``). PPO learns from its fresh
    model (the first rollout included).
    """
    on_policy = algo == "ppo"
    callback = None if on_policy else stop_after(budget.max_wall)
    if on_policy:
        goal = budget.on_policy
    else:
        model.learn(model.learning_starts + model.n_envs * model.train_freq.frequency)
        goal = max(budget.off_policy, budget.min_vector_steps * model.n_envs)
    if budget.collect_garbage:
        gc.collect()
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else math.nan
    n0 = model.num_timesteps
    t0, c0 = time.perf_counter(), time.process_time()
    model.learn(goal, reset_num_timesteps=on_policy, callback=callback)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    steps = model.num_timesteps - n0
    return {"steps": steps, "wall": wall, "cpu": cpu, "load": load, "capped": steps < goal}


def run_setup(setup: TrainSetup, budget: TrainBudget) -> dict[str, Any]:
    """Build, measure and close one setup; its settings and one measurement."""
    import torch

    model = build_setup_model(setup, budget)
    out = {"cars": model.n_envs, "threads": torch.get_num_threads(), "net": net_name(model),
           "batch": model.batch_size, "grads_per_1k": grad_steps_per_1k(model)}
    out.update(measure_learn(model, setup.algo, budget))
    model.env.close()
    return out


def summarise(setup: TrainSetup, runs: list[dict[str, Any]]) -> dict[str, Any]:
    """One table row from the rounds of a setup (medians of steps/s over the rounds)."""
    sps = [r["steps"] / r["wall"] for r in runs]
    cpu_sps = [r["steps"] / r["cpu"] for r in runs]
    first = runs[0]
    return {"setup": setup, "label": setup.label, "algo": setup.algo, "group": setup.group,
            "env_id": setup.env_id, **{k: first[k] for k in ("cars", "threads", "net", "batch",
                                                          "grads_per_1k")},
            "steps": statistics.median(r["steps"] for r in runs),
            "wall": statistics.median(r["wall"] for r in runs),
            "cpu": statistics.median(r["cpu"] for r in runs),
            "load": statistics.median(r["load"] for r in runs),
            "sps": statistics.median(sps), "sps_min": min(sps), "sps_max": max(sps),
            "cpu_sps": statistics.median(cpu_sps), "cpu_sps_min": min(cpu_sps),
            "cpu_sps_max": max(cpu_sps), "rounds": len(runs),
            "capped": any(r.get("capped", False) for r in runs)}


def add_ratios(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Set each row's ``vs_a`` / ``cpu_vs_a``: its steps/s over its algorithm's row (a)."""
    ref = {r["algo"]: r for r in rows if r["group"] == "a"}
    for r in rows:
        a = ref[r["algo"]]
        r["vs_a"] = r["sps"] / a["sps"]
        r["cpu_vs_a"] = r["cpu_sps"] / a["cpu_sps"]
    return rows


def warm_up_training() -> None:
    """One short learn of each kind of setup, so no measurement pays first-call costs."""
    for setup in (TrainSetup("ppo", "a"), TrainSetup("ppo", "c"), TrainSetup("sac", "a"),
                  TrainSetup("sac", "c")):
        run_setup(setup, QUICK_BUDGET)


def bench_training(budget: TrainBudget, rounds: int = 1,
                   setups: list[TrainSetup] | None = None) -> list[dict[str, Any]]:
    """Measure every setup ``rounds`` times (round by round, setups in order); table rows."""
    setups = training_setups() if setups is None else setups
    warm_up_training()
    runs: dict[TrainSetup, list[dict[str, Any]]] = {s: [] for s in setups}
    for k in range(rounds):
        for s in setups:
            m = run_setup(s, budget)
            runs[s].append(m)
            print(f"  round {k + 1}: {s.algo} {s.label}: {m['steps']} steps in {m['wall']:.2f} s "
                  f"= {m['steps'] / m['wall']:,.0f} steps/s (CPU {m['cpu']:.2f} s; load "
                  f"{m['load']:.2f})", flush=True)
    return add_ratios([summarise(s, runs[s]) for s in setups])


def training_versions() -> str:
    """Versions of the packages a training measurement depends on."""
    from importlib.metadata import version

    return (f"Python {platform.python_version()}, torch {version('torch')}, "
            f"stable-baselines3 {version('stable-baselines3')}, gymnasium "
            f"{version('gymnasium')}, numpy {np.__version__}, numba {version('numba')}")


def _fmt_rate(x: float) -> str:
    return f"{x:,.0f}"


def training_table(rows: list[dict[str, Any]]) -> list[str]:
    """The Markdown table of every row."""
    spread = any(r["rounds"] > 1 for r in rows)
    head = ("| algo | setup | env | cars | torch threads | net | batch | grad steps / 1k env "
            "steps | env steps timed | wall s | steps/s | vs (a) | steps / CPU s | CPU vs (a) "
            "| load 1 min |")
    if spread:
        head = head.replace("| steps/s |", "| steps/s | min-max over rounds |")
    lines = [head, "|" + "---|" * (head.count("|") - 1)]
    for r in rows:
        rng = f" {_fmt_rate(r['sps_min'])}-{_fmt_rate(r['sps_max'])} |" if spread else ""
        lines.append(
            f"| {r['algo'].upper()} | {r['label']} | {r['env_id']} | {r['cars']} | "
            f"{r['threads']} | {r['net']} | {r['batch']} | {r['grads_per_1k']:.1f} | "
            f"{r['steps']:.0f}{' (cap)' if r['capped'] else ''} | {r['wall']:.2f} | "
            f"{_fmt_rate(r['sps'])} |{rng} "
            f"{r['vs_a']:.2f}x | {_fmt_rate(r['cpu_sps'])} | {r['cpu_vs_a']:.2f}x | "
            f"{r['load']:.2f} |")
    return lines


def peer_table(rows: list[dict[str, Any]]) -> list[str]:
    """(a) against its classic-control peer (b), per algorithm."""
    lines = ["| algo | (a) HPSQuarterCar-v0, steps/s | peer (b) | peer, steps/s | (a) / (b) | "
             "(a) / (b) in CPU time |", "|---|---|---|---|---|---|"]
    for algo in dict.fromkeys(r["algo"] for r in rows):
        a = next(r for r in rows if r["algo"] == algo and r["group"] == "a")
        b = next(r for r in rows if r["algo"] == algo and r["group"] == "b")
        lines.append(f"| {algo.upper()} | {_fmt_rate(a['sps'])} | {b['env_id']} | "
                     f"{_fmt_rate(b['sps'])} | {a['sps'] / b['sps']:.2f}x | "
                     f"{a['cpu_sps'] / b['cpu_sps']:.2f}x |")
    return lines


def _pair(x: float, y: float) -> str:
    """``"1.23x (CPU 1.10x)"``: a wall-clock ratio and its CPU-time ratio."""
    return f"{x:.2f}x (CPU {y:.2f}x)"


def spread_line(rows: list[dict[str, Any]]) -> str | None:
    """Round-to-round spread of the rates (max / min - 1), or None for one round."""
    if not any(r["rounds"] > 1 for r in rows):
        return None
    wall = {f"{r['algo'].upper()} {r['label']}": r["sps_max"] / r["sps_min"] - 1 for r in rows}
    cpu = [r["cpu_sps_max"] / r["cpu_sps_min"] - 1 for r in rows]
    worst = max(wall, key=wall.get)
    mid_wall, mid_cpu = statistics.median(wall.values()), statistics.median(cpu)
    return (f"- Noise: between rounds the same row's steps/s differed by {mid_wall:.0%} in "
            f"the median row and by {wall[worst]:.0%} at most ({worst}); its steps per CPU "
            f"second by {mid_cpu:.0%} in the median row and {max(cpu):.0%} at most. Ratios "
            "within that spread do not separate two setups.")


def training_reading(rows: list[dict[str, Any]]) -> list[str]:
    """One paragraph per algorithm and one on the noise, every figure taken from the rows."""
    out = []
    for algo in dict.fromkeys(r["algo"] for r in rows):
        mine = [r for r in rows if r["algo"] == algo]
        a, b, c = (next(r for r in mine if r["group"] == g) for g in "abc")
        best = max(mine, key=lambda r: r["sps"])
        knobs = ", ".join(f"{r['label'][4:]} "
                          f"{_pair(r['sps'] / c['sps'], r['cpu_sps'] / c['cpu_sps'])}"
                          for r in mine if r["group"] == "d")
        out.append(
            f"- {algo.upper()}: SB3's documented setup runs HPSQuarterCar-v0 at "
            f"{_fmt_rate(a['sps'])} env steps/s, "
            f"{_pair(a['sps'] / b['sps'], a['cpu_sps'] / b['cpu_sps'])} its peer {b['env_id']} "
            f"({_fmt_rate(b['sps'])}/s). configs/{algo}.yml as `hps-gym train` builds it runs "
            f"at {_pair(c['vs_a'], c['cpu_vs_a'])} (a), with {c['cars']} cars and "
            f"{c['grads_per_1k']:.1f} gradient steps per 1k env steps against "
            f"{a['grads_per_1k']:.1f} for (a). Against (c): {knobs}. Fastest row: "
            f"{best['label']}, {best['vs_a']:.2f}x (a), at {best['grads_per_1k']:.1f} gradient "
            "steps per 1k env steps.")
    noise = spread_line(rows)
    return out + ([noise] if noise else [])


TRAINING_HOW = """\
How: every row is one `model.learn` of the SB3 class named in its algo column,
timed with `time.perf_counter` (wall) and `time.process_time` (CPU of this
process, all its threads), in one process, the setups back to back in the
order of the table after one short warm-up learn of each kind of setup (numba
and torch first calls). Steps/s are env steps (summed over the cars) per
second of the timed call, including rollouts, gradient steps and SB3's
bookkeeping; validation, checkpoints and the run folder's CSV/TensorBoard
logger of `hps-gym train` are not part of it (SB3's default logger, no output).
PPO learns from a fresh model (SB3 completes the last rollout, so the step
count is a whole number of rollouts); SAC and TD3 first learn untimed through
`learning_starts` and their first gradient step, then the timed call goes on
for the step budget or until the time cap, whichever comes first ("(cap)"
after the step count; the rate is then over the steps done).

- (a) SB3 as its docs show: `make_vec_env("HPSQuarterCar-v0", n_envs=8)`
  (DummyVecEnv over `gym.make`, default env keywords and reward) and
  `Algo("MlpPolicy", env, seed=0)` with SB3's default hyperparameters.
- (b) the same on the peer: CartPole-v1 for PPO; Pendulum-v1 for SAC and TD3,
  which need a Box action space.
- (c) configs/<algo>.yml built by `agents.build` as `hps-gym train` builds it
  (batched native vector env, VecNormalize, the config's hyperparameters and
  torch threads), with `env_kwargs.reward` removed, i.e. the env's default reward.
- (d) (c) with the `hps-gym train --set` overrides named in the setup column.

All rows run torch with one thread except `torch_threads=2`: rows (a) and (b)
call `torch.set_num_threads(1)` (the machine line gives torch's thread count at
the start of the process, its default unless OMP_NUM_THREADS is set).
"grad steps / 1k env steps" is what the settings prescribe (PPO: n_epochs x
minibatches per rollout; SAC/TD3: gradient_steps per train_freq x cars); a row
with fewer of them learns less per env step, so its speed is not a free gain.
Ratios "vs (a)" divide by row (a) of the same algorithm. Other processes share
the machine; the load column is the 1-minute load average when each timed call
started.
"""


def budget_line(budget: TrainBudget) -> str:
    """The step budgets of a run, in words."""
    cap = "no time cap" if budget.max_wall is None else f"time cap {budget.max_wall:g} s"
    quick = [f"{k.split('.')[1]}={v}" for algo in ("ppo", "sac")
             for k, v in budget_overrides(algo, budget).items()]
    return (f"Budget per measurement: PPO {budget.on_policy:,} env steps (whole rollouts); "
            f"SAC/TD3 the larger of {budget.off_policy:,} env steps and "
            f"{budget.min_vector_steps} steps of the vector env after learning_starts, {cap}"
            + (f"; quick mode, every model with {', '.join(quick)}" if quick else "") + ".")


def training_section(rows: list[dict[str, Any]], meta: dict[str, Any]) -> str:
    """The marked training section of docs/benchmarks.md."""
    lines = [
        TRAIN_BEGIN,
        "## Training throughput (SB3 learn loop)",
        "",
        f"Generated by `{meta['command']}` on {meta['date']} ({meta['cpu']}, "
        f"{meta['cores']} cores; {meta['versions']}; torch threads at start "
        f"{meta['torch_default_threads']}; {meta['thread_env']}).",
        f"Load average before / after: {meta['load_before']} / {meta['load_after']} "
        f"(1, 5, 15 min); {meta['rounds']} round(s), {meta['elapsed']:.0f} s in all.",
        budget_line(meta["budget"]),
        "",
        TRAINING_HOW,
        "### Every setup",
        "",
        *training_table(rows),
        "",
        "### HPSQuarterCar-v0 (a) against its classic-control peer (b)",
        "",
        *peer_table(rows),
        "",
        "### Reading (figures from the tables above)",
        "",
        *training_reading(rows),
        TRAIN_END,
    ]
    return "\n".join(lines)


def training_block(text: str) -> str | None:
    """The marked training section of a document (markers included), or None."""
    i, j = text.find(TRAIN_BEGIN), text.find(TRAIN_END)
    if i < 0 or j < i:
        return None
    return text[i:j + len(TRAIN_END)]


def splice_training(text: str, section: str) -> str:
    """``text`` with its training section replaced by ``section`` (appended if absent)."""
    old = training_block(text)
    if old is not None:
        return text.replace(old, section, 1)
    return (text.rstrip("\n") + "\n\n" if text.strip() else "") + section + "\n"


def run_training(budget: TrainBudget, rounds: int, doc: Path | None,
                 command: str) -> list[dict[str, Any]]:
    """Measure, print, and (``doc`` given) write the training section of ``doc``."""
    import torch

    meta = {"date": _dt.date.today().isoformat(), "cpu": cpu_name(), "cores": os.cpu_count(),
            "load_before": loadavg(), "torch_default_threads": torch.get_num_threads(),
            "thread_env": ", ".join(f"{k}={os.environ.get(k, 'unset')}"
                                    for k in ("OMP_NUM_THREADS", "NUMBA_NUM_THREADS")),
            "rounds": rounds, "command": command, "budget": budget}
    print(f"load average: {meta['load_before']}", flush=True)
    t0 = time.perf_counter()
    rows = bench_training(budget, rounds)
    meta.update(load_after=loadavg(), elapsed=time.perf_counter() - t0,
                versions=training_versions())
    print(f"load average: {meta['load_after']}")
    section = training_section(rows, meta)
    print(section)
    if doc is not None:
        from hps_gym.files import write_atomic

        old = doc.read_text() if doc.exists() else ""
        write_atomic(doc, splice_training(old, section))
        print(f"wrote the training section of {doc}")
    return rows


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="short run, no doc written")
    parser.add_argument("--no-write", action="store_true", help="do not write the doc")
    parser.add_argument("--sizes", type=int, nargs="*", default=list(VECTOR_SIZES))
    parser.add_argument("--plants", action="store_true",
                        help="only the field vs paper plant step cost (docs/benchmarks-plants.md)")
    parser.add_argument("--training", action="store_true",
                        help="only SB3 training throughput (the training section of the doc)")
    parser.add_argument("--training-quick", action="store_true",
                        help="the --training setups with tiny budgets (a test of the script; "
                             "writes only to an explicit --doc)")
    parser.add_argument("--rounds", type=int, default=None,
                        help="--training: rounds over all setups, medians reported "
                             "(default 2; 1 with --training-quick)")
    parser.add_argument("--doc", type=Path, default=None,
                        help=f"--training: document to write (default {DOC.relative_to(ROOT)})")
    args = parser.parse_args(argv)
    quick = args.quick
    if args.training or args.training_quick:
        budget = QUICK_BUDGET if args.training_quick else FULL_BUDGET
        doc = args.doc if (args.doc or args.training_quick) else DOC
        command = " ".join(["python scripts/benchmark.py", *(argv if argv is not None
                                                              else sys.argv[1:])])
        rounds = args.rounds or (1 if args.training_quick else 2)
        run_training(budget, max(1, rounds), None if args.no_write else doc, command)
        return 0
    if args.plants:
        text = bench_plants(quick)
        print(text)
        if not (quick or args.no_write):
            out = Path("docs/benchmarks-plants.md")
            tmp = out.with_suffix(".md.tmp")
            tmp.write_text(text)
            tmp.replace(out)
        return 0
    meta = {"date": _dt.date.today().isoformat(), "cpu": cpu_name(), "cores": os.cpu_count(),
            "load_before": loadavg(), "reading": READING}
    print(f"load average: {meta['load_before']}")
    print("first import + first step (fresh interpreters) ...", flush=True)
    bench_first_step(1)  # make sure the caches are warm
    first, first_cpu = bench_first_step(2 if quick else 5)
    print(f"  wall {', '.join(f'{x:.2f}' for x in first)} s; "
          f"CPU {', '.join(f'{x:.2f}' for x in first_cpu)} s")
    print("single env vs CartPole-v1 ...", flush=True)
    single = bench_single(rounds=3 if quick else 7, n=10_000 if quick else 40_000)
    print(f"  HPSQuarterCar-v0 {single['hps_sps']:,.0f} steps/s ({single['hps_us']:.2f} us), "
          f"CartPole-v1 {single['cartpole_sps']:,.0f} steps/s ({single['cartpole_us']:.2f} us): "
          f"ratio {single['ratio']:.2f}x (target >= 3x); CPU time {single['hps_cpu_us']:.2f} vs "
          f"{single['cartpole_cpu_us']:.2f} us = {single['ratio_cpu']:.2f}x")
    print(f"  API floor (same spaces, obs and info, no physics): {single['floor_us']:.2f} us "
          f"= {single['floor_ratio']:.2f}x CartPole")
    print("physics alone, one car, one control step ...", flush=True)
    physics_us = bench_physics_one_car(steps=300 if quick else 1000)
    for name, us in physics_us.items():
        print(f"  {name}: {us:.2f} us")
    single["physics_us"] = physics_us
    print("vector env ...", flush=True)
    vector = bench_vector(tuple(args.sizes), steps=200 if quick else 1000)
    meta["load_after"] = loadavg()
    meta["versions"] = versions()
    print(f"load average: {meta['load_after']}")
    if not (quick or args.no_write):
        write_doc(single, vector, (first, first_cpu), meta)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
