"""The semi-active ceiling: the best open-loop valve schedule found for one episode.

:func:`optimal_schedule` maximises the env's own reward over a whole episode
with full knowledge of the road, by direct multiple shooting
(:mod:`hps_gym.optimal.nlp`) on the smoothed model of
:mod:`hps_gym.optimal.model`, from several initial schedules, and re-simulates
every optimised schedule on the exact env. The best replayed return is the
ceiling. It is a feasible, achievable schedule found by a local optimiser: no
controller on the same valve can do worse than it *could*, but it is not a
proven global bound.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from hps_gym.optimal.model import Smoothing, StepModel
from hps_gym.optimal.nlp import ShootingProblem
from hps_gym.optimal.scenario import (
    N_PHYS,
    Rollout,
    Scenario,
    best_constant,
    make_scenario,
    rollout,
)

STATE_FLOORS = np.array([1e-3, 1e-3, 1e-2, 1e-2, 1.0])
"""Smallest scale of z_b, z_a [m], dz_b, dz_a [m/s] and area / A_c [-] in the NLP."""
FILTER_FLOOR = 1e-2
"""Smallest scale of a Wk filter state [m/s^2]."""


@dataclass
class StartReport:
    """One initial schedule and what the optimiser made of it.

    Attributes:
        name: ``"passive"``, ``"best_constant"`` or a controller key.
        start_return: Exact-env return of the initial schedule.
        model_objective: The smoothed model's return of the optimised schedule.
        replayed_return: Exact-env return of the optimised schedule.
        status: IPOPT's return status.
        iterations: IPOPT iterations.
        wall_time: Solve time [s].
    """

    name: str
    start_return: float
    model_objective: float
    replayed_return: float
    status: str
    iterations: int
    wall_time: float


@dataclass
class OptimalResult:
    """The ceiling of one episode.

    Attributes:
        actions: (n_steps, 1) float32: feed them to ``env.step`` in order after
            ``env.reset(seed=seed, options={"road": road})``.
        episode_return: The exact env's return of that replay (the ceiling).
        source: Which schedule it is: ``"optimised from <start>"``, or ``"<start>"`` when
            no optimised schedule beat its start (the optimiser failed there).
        model_objective: The smoothed model's return of the optimised winner (NaN if a
            start won).
        starts: One :class:`StartReport` per initial schedule.
        best_constant_action: The best fixed action of the 1-D scan.
        rollout: The exact-env rollout of ``actions`` (time histories).
        smoothing: The smoothing widths used.
    """

    actions: np.ndarray
    episode_return: float
    source: str
    model_objective: float
    starts: list[StartReport]
    best_constant_action: float
    rollout: Rollout
    smoothing: Smoothing = field(default_factory=Smoothing)

    @property
    def wall_time(self) -> float:
        """Total solve time over the starts [s]."""
        return float(sum(s.wall_time for s in self.starts))

    @property
    def iterations(self) -> int:
        """Total IPOPT iterations over the starts."""
        return int(sum(s.iterations for s in self.starts))

    def start_return(self, name: str) -> float:
        """Exact return of the initial schedule ``name``."""
        return next(s.start_return for s in self.starts if s.name == name)


def state_scale(states: Sequence[np.ndarray]) -> np.ndarray:
    """Per-component NLP scale: the largest magnitude over the given trajectories,
    floored (:data:`STATE_FLOORS`, :data:`FILTER_FLOOR`)."""
    mag = np.max([np.max(np.abs(s), axis=0) for s in states], axis=0)
    floors = np.concatenate([STATE_FLOORS, np.full(mag.size - N_PHYS, FILTER_FLOOR)])
    return np.maximum(mag, floors)


def controller_start(scenario: Scenario, key: str) -> Rollout:
    """Exact-env rollout of the classical controller ``key`` (its commands as a start)."""
    from hps_gym.controllers import make_controller

    env = scenario.make_env()
    ctrl = make_controller(key, env)
    env.close()
    return rollout(scenario, policy=lambda obs: ctrl.predict(obs)[0])


def initial_schedules(scenario: Scenario, laws: Sequence[str] = (),
                      extra: Mapping[str, np.ndarray] | None = None
                      ) -> tuple[dict[str, Rollout], float]:
    """Exact-env rollouts of the starts: passive, the best constant, each law, then
    each extra schedule."""
    n = scenario.n_steps
    a_best, _ = best_constant(scenario)
    starts = {"passive": rollout(scenario, np.zeros(n)),
              "best_constant": rollout(scenario, np.full(n, a_best))}
    for key in laws:
        starts[key] = controller_start(scenario, key)
    for key, actions in (extra or {}).items():
        starts[key] = rollout(scenario, actions)
    return starts, a_best


def optimal_schedule(env_kwargs: Mapping[str, Any], road: Any, seed: int = 0,
                     laws: Sequence[str] = (),
                     extra_starts: Mapping[str, np.ndarray] | None = None,
                     smoothing: Smoothing | None = None,
                     ipopt_options: Mapping[str, Any] | None = None,
                     compiled: bool = False, solve_from: Sequence[str] | None = None
                     ) -> OptimalResult:
    """The best valve schedule found for one episode (the semi-active ceiling).

    Args:
        env_kwargs: Keywords of ``gym.make("HPSQuarterCar-v0", ...)`` (fixed-length
            episodes, continuous action).
        road: The episode's road (as ``reset(options={"road": road})`` takes it).
        seed: Seed of the reset.
        laws: Classical controllers (``hps_gym.controllers`` keys) whose commands on
            this road are extra initial schedules, besides passive and the best
            constant opening.
        extra_starts: More initial schedules by name (actions, one per step), e.g. the
            commands a closed-loop controller played on this episode.
        smoothing: Widths of the smoothed model (default :class:`Smoothing`).
        ipopt_options: Extra IPOPT options (CasADi ``nlpsol`` names).
        compiled: Solve with the NLP compiled to C (:mod:`hps_gym.optimal.codegen`; the same
            results, faster, after a one-time compile per structure and machine).
        solve_from: Optimise only from these starts (None: from every start); the others
            are still candidates with their exact returns.

    Returns:
        The :class:`OptimalResult`; its return is at least every start's return.
    """
    scenario = make_scenario(env_kwargs, road, seed)
    starts, a_best = initial_schedules(scenario, laws, extra_starts)
    model = StepModel(scenario, smoothing)
    problem = ShootingProblem(model, scenario.n_steps,
                              state_scale([r.states for r in starts.values()]),
                              dict(ipopt_options or {}), compiled=compiled)
    x0 = starts["passive"].states[0]
    p = problem.params(x0, 0.0, [scenario.road_window(k) for k in range(scenario.n_steps)],
                       (scenario.inv_a_ref, scenario.inv_f_ref))
    reports: list[StartReport] = []
    candidates: list[tuple[float, str, float, Rollout]] = []
    for name, start in starts.items():
        candidates.append((start.episode_return, name, float("nan"), start))
        if solve_from is not None and name not in solve_from:
            continue
        sol = problem.solve(problem.pack(start.states, start.actions), p, x0)
        replay = rollout(scenario, sol.actions)
        reports.append(StartReport(name, start.episode_return, sol.objective,
                                   replay.episode_return, sol.status, sol.iterations,
                                   sol.wall_time))
        candidates.append((replay.episode_return, f"optimised from {name}", sol.objective,
                           replay))
    best = max(candidates, key=lambda c: c[0])
    return OptimalResult(actions=best[3].actions, episode_return=best[0], source=best[1],
                         model_objective=best[2], starts=reports, best_constant_action=a_best,
                         rollout=best[3], smoothing=model.sm)
