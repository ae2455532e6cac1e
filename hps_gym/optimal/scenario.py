"""One episode of the exact env, as the optimiser sees it (no CasADi here).

A :class:`Scenario` fixes everything an open-loop schedule acts on: the env
keywords, the road of the episode (as the env resolved it at reset) and its
seed. From the env after reset it reads what the reward of that episode
depends on (the reward weights of the EnvConfig, the passive normalisation
scales of that road) and the road the tire feels at every RK4 stage time, so
that the model of :mod:`hps_gym.optimal.model` sees the same inputs as the
compiled kernel. :func:`rollout` replays actions through the exact env and
records the states the multiple-shooting problem is initialised from.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import gymnasium as gym
import numpy as np

import hps_gym  # noqa: F401 - registers HPSQuarterCar-v0
from hps_gym.envs import core as env_core
from hps_gym.envs.config import EnvConfig
from hps_gym.roads import Road

N_PHYS = 5
"""Physical states of the model: z_b, z_a [m], dz_b, dz_a [m/s], area / A_c [-]."""

RECORDED_SIGNALS: tuple[str, ...] = (
    "deflection", "deflection_rate", "orifice_area", "damping_force", "stop_force",
    "tire_force", "body_acc", "body_acc_weighted", "road_height", "reward_comfort",
    "reward_travel", "reward_tire_load", "reward_chatter",
)
"""Per-step ``info`` keys a :class:`Rollout` keeps (time histories for figures)."""


def _make_env(env_kwargs: Mapping[str, Any]) -> gym.Env:
    return gym.make("HPSQuarterCar-v0", **dict(env_kwargs))


@dataclass
class Scenario:
    """The exact env's episode on one road, with what the optimal-control model needs.

    Attributes:
        env_kwargs: Keywords of ``gym.make("HPSQuarterCar-v0", ...)``.
        road: The episode's road (as the env resolved it at reset).
        seed: Seed of ``env.reset``.
        config: The validated EnvConfig.
        pv: Packed car parameters (``physics.pack_params``).
        cfg: The env's packed constants (``core.Cfg`` head).
        sos: The Wk filter sections at the RK4 rate substeps / dt (rows b0 b1 b2 1 a1 a2).
        inv_a_ref: 1 / a_ref of this episode [s^2/m] (the comfort normalisation).
        inv_f_ref: 1 / F_ref of this episode [1/N] (the tire-load normalisation).
        tire_road: (2 substeps n_steps + 1, 2) height [m] and rate [m/s] of the road the
            tire feels at t = m h / 2 (every RK4 stage time; h = dt / substeps).
    """

    env_kwargs: dict[str, Any]
    road: Road
    seed: int
    config: EnvConfig
    pv: np.ndarray
    cfg: np.ndarray
    sos: np.ndarray
    inv_a_ref: float
    inv_f_ref: float
    tire_road: np.ndarray
    a_center: float = field(default=0.0)

    @property
    def n_steps(self) -> int:
        """Control steps of the episode."""
        return self.config.n_steps

    @property
    def substeps(self) -> int:
        """RK4 steps per control step."""
        return self.config.substeps

    @property
    def n_filter(self) -> int:
        """States of the Wk filter (2 per section)."""
        return 2 * self.sos.shape[0]

    @property
    def n_states(self) -> int:
        """States of the model: physical (:data:`N_PHYS`) then the Wk filter."""
        return N_PHYS + self.n_filter

    def road_window(self, k: int) -> np.ndarray:
        """Tire road of control step k: (2 substeps + 1, 2) from t_k to t_{k+1}."""
        m = 2 * self.substeps
        return self.tire_road[k * m: (k + 1) * m + 1]

    def make_env(self) -> gym.Env:
        """A fresh env of these keywords (not reset)."""
        return _make_env(self.env_kwargs)

    def reset(self, env: gym.Env) -> tuple[np.ndarray, dict[str, Any]]:
        """Reset ``env`` to the start of this episode."""
        return env.reset(seed=self.seed, options={"road": self.road})


def check_env_kwargs(config: EnvConfig) -> None:
    """Raise ValueError for an env the open-loop optimiser cannot model.

    Fixed-length episodes (no ``terminate_on``) and the continuous action are needed;
    sensor noise is allowed (it changes only the observation).
    """
    if config.terminate_on:
        raise ValueError(f"terminate_on={config.terminate_on!r}: the optimiser needs "
                         "fixed-length episodes; use terminate_on=()")
    if config.action_type != "continuous":
        raise ValueError(f"action_type={config.action_type!r}: the optimiser needs "
                         "action_type='continuous'")


def make_scenario(env_kwargs: Mapping[str, Any], road: Any, seed: int = 0) -> Scenario:
    """Resolve one episode of the env: its road, reward scales and tire road.

    Args:
        env_kwargs: Keywords of ``gym.make("HPSQuarterCar-v0", ...)``.
        road: The episode's road, as ``reset(options={"road": road})`` takes it (a Road,
            a mapping or a distribution; the road drawn at reset is kept).
        seed: Seed of the reset.

    Raises:
        ValueError: An env the optimiser cannot model (see :func:`check_env_kwargs`).
    """
    env = _make_env(env_kwargs)
    check_env_kwargs(env.unwrapped.config)
    env.reset(seed=seed, options={"road": road})
    sc = scenario_of(env, env_kwargs, seed)
    env.close()
    return sc


def scenario_of(env: gym.Env, env_kwargs: Mapping[str, Any] | None = None, seed: int = 0,
                extra_steps: int = 0) -> Scenario:
    """The :class:`Scenario` of the episode a reset env is running.

    Args:
        env: An env after ``reset`` (any wrapper of HPSQuarterCar-v0).
        env_kwargs: Its keywords (default: ``{"config": its EnvConfig}``).
        seed: The seed it was reset with.
        extra_steps: Control steps of tire road beyond the episode end (a horizon
            that looks past it).
    """
    base = env.unwrapped
    config = base.config
    kernel = env_core.Core(config, 1, n_threads=1)  # the constants of this config's kernel
    ps = base.plant_state()
    dt, nsub, n = config.dt, config.substeps, config.n_steps + int(extra_steps)
    t = np.arange(2 * nsub * n + 1) * (0.5 * dt / nsub)
    q, dq = base.road.height_rate(t, contact_length=base.car.contact_length)
    kwargs = dict(env_kwargs) if env_kwargs is not None else {"config": config}
    return Scenario(
        env_kwargs=kwargs, road=base.road, seed=int(seed), config=config,
        pv=kernel.pv[0].copy(), cfg=kernel.cfg, sos=kernel.sos,
        inv_a_ref=ps.inv_a_ref, inv_f_ref=ps.inv_f_ref,
        tire_road=np.stack([q, dq], axis=1), a_center=float(base.a_passive))


@dataclass
class Rollout:
    """One episode of the exact env.

    Attributes:
        actions: (n_steps, 1) float32 actions played.
        rewards: (n_steps,) rewards.
        episode_return: Their sum, accumulated in step order.
        states: (n_steps + 1, n_states) model states at every control instant (the
            physical state, area / A_c and the Wk filter state of the env's kernel).
        signals: Per-step ``info`` values (:data:`RECORDED_SIGNALS`), (n_steps,) each.
    """

    actions: np.ndarray
    rewards: np.ndarray
    episode_return: float
    states: np.ndarray
    signals: dict[str, np.ndarray]


def model_state(ps: Any, a_center: float) -> np.ndarray:
    """The model state of a :class:`~hps_gym.envs.quarter_car.PlantState`: z_b, z_a, dz_b,
    dz_a, area / A_c and the Wk filter state."""
    return np.array([ps.z_b, ps.z_a, ps.dz_b, ps.dz_a, ps.orifice_area / a_center,
                     *ps.comfort_filter])


Policy = Callable[[np.ndarray], Any]


def rollout(scenario: Scenario, actions: Sequence[float] | np.ndarray | None = None,
            policy: Policy | None = None, env: gym.Env | None = None) -> Rollout:
    """Play an episode of ``scenario`` through the exact env.

    Args:
        scenario: The episode.
        actions: Open-loop actions, one per step (any shape with n_steps elements).
        policy: Instead, a closed-loop ``policy(observation) -> action`` (e.g. a
            controller's ``lambda o: ctrl.predict(o)[0]``).
        env: The env to run it in (one a policy reads its state from, e.g.
            :class:`hps_gym.optimal.mpc.MPC`'s); default a fresh one, closed afterwards.

    Returns:
        The :class:`Rollout`; its actions are float32, as a replay feeds them.
    """
    if (actions is None) == (policy is None):
        raise ValueError("give exactly one of actions= and policy=")
    n = scenario.n_steps
    if actions is not None:
        acts = np.asarray(actions, dtype=np.float32).reshape(-1)
        if acts.size != n:
            raise ValueError(f"actions has {acts.size} elements; the episode has {n} steps")
    own = env is None
    env = scenario.make_env() if own else env
    base = env.unwrapped
    obs, _ = scenario.reset(env)
    states = np.empty((n + 1, scenario.n_states))
    states[0] = model_state(base.plant_state(), base.a_passive)
    played = np.empty((n, 1), dtype=np.float32)
    rewards = np.empty(n)
    sig = {k: np.empty(n) for k in RECORDED_SIGNALS}
    total = 0.0
    for k in range(n):
        a = acts[k] if actions is not None else np.asarray(policy(obs), dtype=np.float32)
        played[k] = np.asarray(a, dtype=np.float32).reshape(-1)[:1]
        obs, r, _, _, info = env.step(played[k])
        rewards[k] = r
        total += r
        states[k + 1] = model_state(base.plant_state(), base.a_passive)
        for key in RECORDED_SIGNALS:
            sig[key][k] = info[key]
    if own:
        env.close()
    return Rollout(played, rewards, float(total), states, sig)


def replay_return(env_kwargs: Mapping[str, Any], road: Any, actions: np.ndarray,
                  seed: int = 0) -> float:
    """Return of ``actions`` fed in order to a fresh ``gym.make`` env after
    ``reset(seed=seed, options={"road": road})`` (the check of a schedule)."""
    env = _make_env(env_kwargs)
    env.reset(seed=seed, options={"road": road})
    total = 0.0
    for a in np.asarray(actions, dtype=np.float32).reshape(-1, 1):
        _, r, terminated, truncated, _ = env.step(a)
        total += r
        if terminated or truncated:
            break
    env.close()
    return float(total)


def best_constant(scenario: Scenario, n_grid: int = 21, refine: int = 12
                  ) -> tuple[float, float]:
    """Best fixed action on this episode: a grid over [-1, 1], then golden-section
    refinement around the best grid point (every evaluation an exact env episode).

    Returns:
        (action, episode return).
    """
    n = scenario.n_steps

    def ret(a: float) -> float:
        return rollout(scenario, np.full(n, a)).episode_return

    grid = np.linspace(-1.0, 1.0, n_grid)
    values = [ret(a) for a in grid]
    j = int(np.argmax(values))
    lo, hi = grid[max(j - 1, 0)], grid[min(j + 1, n_grid - 1)]
    best_a, best_v = float(grid[j]), float(values[j])
    g = (np.sqrt(5.0) - 1.0) / 2.0
    c, d = hi - g * (hi - lo), lo + g * (hi - lo)
    fc, fd = ret(c), ret(d)
    for _ in range(refine):
        if fc > fd:
            hi, d, fd = d, c, fc
            c = hi - g * (hi - lo)
            fc = ret(c)
        else:
            lo, c, fc = c, d, fd
            d = lo + g * (hi - lo)
            fd = ret(d)
    for a, v in ((c, fc), (d, fd)):
        if v > best_v:
            best_a, best_v = float(a), float(v)
    return best_a, best_v
