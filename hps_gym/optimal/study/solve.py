"""One scenario's controllers and its ceiling, and the study over many scenarios."""

from __future__ import annotations

import time
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from hps_gym.optimal.study.cases import Case
from hps_gym.optimal.study.files import COLUMNS

__all__ = ["AGENT_PREFIX", "BEST_START", "FIXED_OPENINGS", "agent_kwargs", "agent_row",
           "horizon_study", "run_agent", "run_case", "run_mpc", "solve_all",
           "validation_best_law", "yardstick_columns"]


AGENT_PREFIX = "agent:"
"""Controller name of a shipped agent: ``agent:NAME`` (as ``hps-gym evaluate`` names it)."""


FIXED_OPENINGS = ("passive", "best_passive")
"""Classical controllers that hold one opening (the best law is chosen among the others)."""


def yardstick_columns(ret: float, j_p: float, j_b: float, j_c: float) -> dict[str, float]:
    """``fraction_of_ceiling``, ``headroom_closed`` (NaN where the headroom is below
    ``hps_gym.analysis.ceiling.MIN_HEADROOM_PCT`` % of passive's cost) and
    ``headroom_pct_passive`` of a return on one scenario."""
    from hps_gym.analysis.ceiling import yardsticks

    y = yardsticks({"x": ret, "passive": j_p, "best_constant": j_b, "ceiling": j_c}, "x")
    return {"fraction_of_ceiling": y.fraction_of_ceiling, "headroom_closed": y.headroom_closed,
            "headroom_pct_passive": y.headroom_pct_passive}


BEST_START = "best classical law on this episode (a start of the ceiling)"
"""Note of the law whose commands start the ceiling's optimisation."""


def _row(case: Case, controller: str, ret: float, **extra: Any) -> dict[str, Any]:
    row = {k: "" for k in COLUMNS}
    row.update(scenario=case.name, plant=case.plant, family=case.family, road=case.road_name,
               axle=case.axle, load=case.load, duration=case.duration, controller=controller,
               episode_return=ret)
    row.update(extra)
    return row


def validation_best_law(plant: str) -> str:
    """The plant's best law on the validation roads (its gains file): the "best law"
    column, never chosen on these episodes."""
    from hps_gym.analysis.main_job import best_law

    return best_law(plant)


COMPILED = {"on": True}
"""Whether the study's NLPs run as compiled C (:mod:`hps_gym.optimal.codegen`; ``--no-compile``
turns it off)."""


def run_mpc(scenario: Any, preview: bool, horizon: int, solver: str = "ipopt",
            road: Mapping[str, Any] | None = None) -> tuple[Any, Any]:
    """Exact-env episode of full-state MPC (``solver``: ``"ipopt"``, the committed rows
    ``mpc_*``, or ``"sqp"``, the fast MPC's ``sqp_*``; ``road``: its road model without
    preview, ``MPC``'s ``road_tau`` etc.): (rollout, the MPC with its times)."""
    from hps_gym.optimal.mpc import MPC
    from hps_gym.optimal.scenario import rollout

    env = scenario.make_env()
    mpc = MPC(env, horizon=horizon, preview=preview, compiled=COMPILED["on"], solver=solver,
              **dict(road or {}))
    ro = rollout(scenario, policy=lambda obs: mpc.predict(obs)[0], env=env)
    env.close()
    return ro, mpc


def fast_mpc_row(case: Case, scenario: Any, preview: bool, horizon: int, j_p: float,
                 j_b: float, j_c: float, road: Mapping[str, Any] | None = None
                 ) -> tuple[dict[str, Any], Any]:
    """The fast MPC's row (``sqp_preview``, ``sqp_flat``, or with a ``road`` model
    ``sqp_rate`` / ``sqp_ar2``) of one scenario with its
    yardsticks and the latency of a control step (the whole ``predict``: p50, p99 and max
    after the first step, which builds the solver; the mean solve time and real-time factor
    over the same steps); and its rollout."""
    ro, m = run_mpc(scenario, preview, horizon, solver="sqp", road=road)
    steps = np.asarray(m.step_times[1:]) * 1e3
    note = (f"horizon {horizon} steps; Gauss-Newton SQP, {m.sqp_iterations} QPs per step; "
            f"step p50 {np.percentile(steps, 50):.2f} ms, p99 {np.percentile(steps, 99):.2f} "
            f"ms, max {steps.max():.2f} ms")
    if ro.episode_return > j_c:
        note += "; above the ceiling (re-solve to re-optimise from it)"
    mean_step = float(np.mean(steps)) / 1e3  # after the first step, as the latency
    return _row(case, m.key, ro.episode_return, **yardstick_columns(ro.episode_return, j_p,
                                                                     j_b, j_c),
                solve_time_s=mean_step, real_time_factor=mean_step / scenario.config.dt,
                iterations=float(m.sqp_iterations), note=note), ro


def agent_kwargs(case: Case, policy: Any) -> dict[str, Any]:
    """Env keywords of an agent's episode: what it observes (its own keywords, less the
    reward) on the scenario's plant, axle, load and duration, with the benchmark reward."""
    from hps_gym.analysis.rollout import env_kwargs

    return env_kwargs(case.plant, case.axle, case.load, case.duration,
                      extra=getattr(policy, "env_kwargs", None))


def run_agent(case: Case, policy: Any, passive_return: float | None = None) -> Any:
    """Exact-env episode of a policy (SB3 ``predict``) on the scenario's road.

    Args:
        case: The scenario.
        policy: The agent; its ``env_kwargs`` set what it observes.
        passive_return: The scenario's passive return; when given, the passive strut in
            the agent's env must score it (the agent is scored by the same reward).

    Raises:
        SystemExit: The agent's env scores the passive strut differently.
    """
    from hps_gym.analysis.candidates import bind
    from hps_gym.optimal.scenario import make_scenario, rollout

    sc = make_scenario(agent_kwargs(case, policy), case.road)
    if passive_return is not None:
        j = rollout(sc, np.zeros(sc.n_steps)).episode_return
        if abs(j - passive_return) > 1e-9 * max(1.0, abs(passive_return)):
            raise SystemExit(f"{case.name}: the passive strut scores {j!r} in the env of "
                             f"{sc.env_kwargs}, not the scenario's {passive_return!r}")
    policy = bind(policy, sc.env_kwargs)  # an agent over a law that reads the car
    if callable(getattr(policy, "reset", None)):
        policy.reset()  # an agent that keeps an observation history starts from rest
    return rollout(sc, policy=lambda obs: policy.predict(obs)[0])


def agent_row(case: Case, name: str, policy: Any, ro: Any, j_p: float, j_b: float,
              j_c: float) -> dict[str, Any]:
    """The ``agent:NAME`` row of one scenario, with its yardsticks."""
    kw = {k: v for k, v in agent_kwargs(case, policy).items()
          if k not in ("plant", "axle", "load", "duration")}
    note = f"shipped agent; env keywords {kw}" if kw else "shipped agent; default sensors"
    if ro.episode_return > j_c:
        note += "; above the ceiling (re-solve with --agents to re-optimise from it)"
    return _row(case, AGENT_PREFIX + name, ro.episode_return,
                **yardstick_columns(ro.episode_return, j_p, j_b, j_c), note=note)


def run_case(case: Case, horizon: int, mpc: bool, agents: dict[str, Any] | None = None
             ) -> tuple[list[dict[str, Any]], dict]:
    """Every controller's return on one scenario; (rows, time histories by controller).

    ``agents`` (name -> policy) are rolled too (rows ``agent:NAME``); a controller or
    agent that beats the first ceiling becomes a start of a second solve."""
    from hps_gym.controllers import CLASSICAL
    from hps_gym.optimal import optimal_schedule
    from hps_gym.optimal.ceiling import controller_start
    from hps_gym.optimal.scenario import make_scenario

    sc = make_scenario(case.env_kwargs, case.road)
    laws = {key: controller_start(sc, key) for key in CLASSICAL if key != "passive"}
    best_law = max((k for k in laws if k not in FIXED_OPENINGS),
                   key=lambda k: laws[k].episode_return)
    closed: dict[str, tuple[Any, dict[str, Any]]] = {}
    if mpc:
        for preview in (True, False):
            ro, m = run_mpc(sc, preview, horizon)
            times = np.asarray(m.solve_times)
            closed[m.key] = (ro, {"solve_time_s": float(times.mean()),
                                  "real_time_factor": m.real_time_factor,
                                  "iterations": float(np.mean(m.iterations)),
                                  "note": f"horizon {horizon} steps; max solve "
                                          f"{times.max():.3f} s"})
    rolled = {AGENT_PREFIX + n: run_agent(case, pol) for n, pol in (agents or {}).items()}
    t0 = time.perf_counter()
    res = optimal_schedule(case.env_kwargs, case.road, laws=(best_law,),
                           compiled=COMPILED["on"])
    played = {**laws, **{k: ro for k, (ro, _) in closed.items()}, **rolled}
    beaten = {k: ro.actions for k, ro in played.items()
              if k != best_law and ro.episode_return > res.episode_return}
    if beaten:  # optimise from the controllers that beat it too, and keep the best of both
        again = optimal_schedule(case.env_kwargs, case.road, laws=(best_law,),
                                 extra_starts=beaten, compiled=COMPILED["on"],
                                 solve_from=list(beaten))
        starts = res.starts + again.starts
        res = again if again.episode_return > res.episode_return else res
        res.starts = starts
    wall = time.perf_counter() - t0
    j_p, j_c = res.start_return("passive"), res.episode_return
    j_b = res.start_return("best_constant")
    rows = []

    def add(name: str, ret: float, **extra: Any) -> None:
        rows.append(_row(case, name, ret, **yardstick_columns(ret, j_p, j_b, j_c), **extra))

    add("passive", j_p)
    add("best_constant", j_b, note=f"action {float(np.float32(res.best_constant_action))!r}")
    for key, ro in laws.items():
        note = BEST_START if key == best_law else ""
        if key == "best_passive":
            note = "fixed opening tuned on the training roads"
        add(key, ro.episode_return, note=note)
    for key, (ro, extra) in closed.items():
        add(key, ro.episode_return, **extra)
    for name, pol in (agents or {}).items():
        rows.append(agent_row(case, name, pol, rolled[AGENT_PREFIX + name], j_p, j_b, j_c))
    starts = "; ".join(f"{s.name}: {s.status} {s.iterations} it {s.wall_time:.1f} s -> "
                       f"{s.replayed_return:.4f} (model {s.model_objective:.4f})"
                       for s in res.starts)
    add("ceiling", j_c, solve_time_s=wall, iterations=res.iterations,
        note=f"{res.source}; {starts}")
    hist = {"passive": None, "best_constant": None, best_law: laws[best_law].signals,
            "ceiling": res.rollout.signals}
    from hps_gym.optimal.scenario import rollout

    hist["passive"] = rollout(sc, np.zeros(sc.n_steps)).signals
    hist["best_constant"] = rollout(sc, np.full(sc.n_steps, res.best_constant_action)).signals
    for key, ro in {**{k: ro for k, (ro, _) in closed.items()}, **rolled}.items():
        hist[key] = ro.signals
    return rows, {"histories": hist, "best_law": best_law, "dt": sc.config.dt,
                  "schedule": res.actions.ravel()}


_SOLVE: dict[str, Any] = {}
"""The solve a worker runs (set by :func:`_init_solve` in each worker)."""


def _init_solve(horizon: int, mpc: bool, agents: dict[str, Any] | None) -> None:
    _SOLVE.update(horizon=horizon, mpc=mpc, agents=agents)


def _solve_one(case: Case) -> tuple[Case, list[dict[str, Any]], dict, float]:
    t1 = time.perf_counter()
    case_rows, data = run_case(case, _SOLVE["horizon"], _SOLVE["mpc"], _SOLVE["agents"])
    return case, case_rows, data, time.perf_counter() - t1


def solve_all(todo: Sequence[Case], horizon: int, mpc: bool, agents: dict[str, Any] | None,
              jobs: int = 1) -> Any:
    """:func:`run_case` of every scenario, in order: ``(case, rows, data, wall time [s])``
    as each one finishes, from ``jobs`` worker processes (1: in this process). The workers
    are spawned, not forked: a fork of a process that runs threads (torch, BLAS) can
    leave a child waiting on a lock no thread will release."""
    import multiprocessing

    if jobs <= 1:
        _init_solve(horizon, mpc, agents)
        yield from (_solve_one(c) for c in todo)
        return
    ctx = multiprocessing.get_context("spawn")
    with ctx.Pool(jobs, initializer=_init_solve, initargs=(horizon, mpc, agents)) as pool:
        yield from pool.imap(_solve_one, todo, chunksize=1)


def horizon_study(case: Case, horizons: Sequence[int], solvers: Sequence[str] = ("ipopt",)
                  ) -> list[str]:
    """MPC with preview on one scenario at each horizon and solver (``"ipopt"``, ``"sqp"``):
    return, median time of a control step (the whole ``predict``, after the first, which
    builds the solver) and that over the control interval."""
    from hps_gym.optimal.scenario import make_scenario

    sc = make_scenario(case.env_kwargs, case.road)
    lines = [f"MPC with preview on {case.name}, {case.duration:g} s:",
             "| solver | horizon [steps] | return | median step [s] | RTF |",
             "|---|---|---|---|---|"]
    for solver in solvers:
        for h in horizons:
            ro, m = run_mpc(sc, True, h, solver=solver)
            t = float(np.median(m.step_times[1:]))
            lines.append(f"| {solver} | {h} | {ro.episode_return:.3f} | {t:.4f} | "
                         f"{t / sc.config.dt:.2f} |")
            print(lines[-1], flush=True)
    return lines

