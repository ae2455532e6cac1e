"""The half-truck's semi-active ceiling: the best open-loop two-valve schedule found for
one episode.

As the quarter car's (:mod:`hps_gym.optimal.ceiling`): direct multiple shooting
(:class:`hps_gym.optimal.nlp.ShootingProblem`, IPOPT) over the whole episode with full
knowledge of the road, on the smoothed half-truck
(:class:`hps_gym.optimal.half_truck.HalfTruckStepModel`), from given initial schedules;
every optimised schedule is replayed on the exact env and the best replayed return,
starts included, is the ceiling. A feasible schedule found by a local optimiser, not a
proven bound.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import gymnasium as gym
import numpy as np

from hps_gym.optimal.ceiling import FILTER_FLOOR, StartReport
from hps_gym.optimal.half_truck import (
    N_PHYS,
    HalfTruckStepModel,
    half_truck_scenario,
    model_state,
)
from hps_gym.optimal.model import Smoothing
from hps_gym.optimal.nlp import ShootingProblem

__all__ = ["STATE_FLOORS", "HalfTruckCeiling", "best_fixed_pair", "ceiling", "closed_loop",
           "replay"]

STATE_FLOORS = np.array([1e-3, 1e-4, 1e-3, 1e-3, 1e-2, 1e-3, 1e-2, 1e-2, 1.0, 1.0])
"""Smallest NLP scale of bounce [m], pitch [rad], the axles [m], their rates [m/s, rad/s,
m/s, m/s] and the two areas / A_c [-]."""


@dataclass
class HalfTruckCeiling:
    """The ceiling of one half-truck episode.

    Attributes:
        actions: (n_steps, 2) float32, the best schedule found (replay it after
            ``reset(seed=seed, options={"road": road})``).
        episode_return: Its exact return (the ceiling).
        source: ``"optimised from <start>"`` or the start that no optimised schedule beat.
        start_returns: Exact return of every initial schedule.
        starts: One :class:`~hps_gym.optimal.ceiling.StartReport` per optimised start.
        smoothing: The smoothing widths used.
    """

    actions: np.ndarray
    episode_return: float
    source: str
    start_returns: dict[str, float]
    starts: list[StartReport]
    smoothing: Smoothing = field(default_factory=Smoothing)


def _env(env_kwargs: Mapping[str, Any], road: Any, seed: int) -> tuple[gym.Env, np.ndarray]:
    env = gym.make("HPSHalfTruck-v0", **dict(env_kwargs))
    obs, _ = env.reset(seed=seed, options={"road": road})
    return env, obs


def replay(env_kwargs: Mapping[str, Any], road: Any, seed: int, actions: np.ndarray
           ) -> tuple[float, np.ndarray]:
    """Exact return of ``actions`` (n, 2) and the model states at every step."""
    env, _ = _env(env_kwargs, road, seed)
    a_c = float(env.unwrapped.valve.a_center)
    states = [model_state(env.unwrapped.plant_state(), a_c)]
    total = 0.0
    for a in np.asarray(actions, dtype=np.float32).reshape(-1, 2):
        total += float(env.step(a)[1])
        states.append(model_state(env.unwrapped.plant_state(), a_c))
    env.close()
    return total, np.array(states)


def closed_loop(env_kwargs: Mapping[str, Any], road: Any, seed: int,
                make: Callable[[gym.Env], Any]) -> tuple[np.ndarray, float]:
    """The commands (n, 2) a controller ``make(env)`` plays on the episode, and its return."""
    env, obs = _env(env_kwargs, road, seed)
    ctrl = make(env)
    acts, total, done = [], 0.0, False
    while not done:
        a = np.asarray(ctrl.predict(obs)[0], dtype=np.float32).reshape(2)
        obs, r, terminated, truncated, _ = env.step(a)
        acts.append(a)
        total, done = total + float(r), terminated or truncated
    env.close()
    return np.array(acts), total


def best_fixed_pair(env_kwargs: Mapping[str, Any], road: Any, seed: int, n_grid: int = 9,
                    refine: int = 2) -> tuple[tuple[float, float], float]:
    """The best fixed (front, rear) actions on this episode: an n_grid x n_grid grid over
    [-1, 1]^2, then ``refine`` 3 x 3 grids of half the spacing around the best point (every
    evaluation an exact episode)."""
    n = gym.make("HPSHalfTruck-v0", **dict(env_kwargs)).unwrapped.config.n_steps

    def ret(pair: tuple[float, float]) -> float:
        return replay(env_kwargs, road, seed, np.tile(pair, (n, 1)))[0]

    grid = np.linspace(-1.0, 1.0, n_grid)
    best = max(((float(f), float(r)) for f in grid for r in grid), key=ret)
    value, step = ret(best), grid[1] - grid[0]
    for _ in range(refine):
        step /= 2.0
        for df in (-step, 0.0, step):
            for dr in (-step, 0.0, step):
                cand = (float(np.clip(best[0] + df, -1, 1)), float(np.clip(best[1] + dr, -1, 1)))
                v = ret(cand)
                if v > value:
                    best, value = cand, v
    return best, value


def ceiling(env_kwargs: Mapping[str, Any], road: Any, seed: int,
            starts: Mapping[str, np.ndarray], solve_from: tuple[str, ...] | None = None,
            smoothing: Smoothing | None = None,
            ipopt_options: Mapping[str, Any] | None = None) -> HalfTruckCeiling:
    """The best two-valve schedule found for one episode.

    Args:
        env_kwargs: Keywords of ``gym.make("HPSHalfTruck-v0", ...)``.
        road: The episode's road.
        seed: Seed of the reset.
        starts: Initial schedules (n, 2) by name (e.g. passive, the best fixed pair, a
            closed-loop controller's commands); each is a candidate with its exact return.
        solve_from: Optimise from these starts only (None: every start).
        smoothing: Widths of the smoothed model.
        ipopt_options: Extra IPOPT options.

    Returns:
        The :class:`HalfTruckCeiling`; its return is at least every start's.
    """
    env, _ = _env(env_kwargs, road, seed)
    sc = half_truck_scenario(env)
    env.close()
    model = HalfTruckStepModel(sc, smoothing)
    replays = {name: replay(env_kwargs, road, seed, a) for name, a in starts.items()}
    mag = np.max([np.max(np.abs(s), axis=0) for _, s in replays.values()], axis=0)
    floors = np.concatenate([STATE_FLOORS, np.full(mag.size - N_PHYS, FILTER_FLOOR)])
    problem = ShootingProblem(model, sc.n_steps, np.maximum(mag, floors),
                              dict(ipopt_options or {}))
    x0 = next(iter(replays.values()))[1][0]
    p = problem.params(x0, np.zeros(2), [sc.road_window(k) for k in range(sc.n_steps)],
                       sc.inv)
    cands = [(ret, name, np.asarray(starts[name], np.float32))
             for name, (ret, _) in replays.items()]
    reports = []
    for name, (ret, states) in replays.items():
        if solve_from is not None and name not in solve_from:
            continue
        sol = problem.solve(problem.pack(states, starts[name]), p, x0)
        acts = np.clip(sol.actions, -1.0, 1.0).astype(np.float32)
        got, _ = replay(env_kwargs, road, seed, acts)
        reports.append(StartReport(name, ret, sol.objective, got, sol.status, sol.iterations,
                                   sol.wall_time))
        cands.append((got, f"optimised from {name}", acts))
    best = max(cands, key=lambda c: c[0])
    return HalfTruckCeiling(actions=best[2], episode_return=float(best[0]), source=best[1],
                            start_returns={n: float(r) for n, (r, _) in replays.items()},
                            starts=reports, smoothing=model.sm)
