"""Full-state nonlinear MPC of the valve, with or without a road preview.

At every control step :class:`MPC` optimises the multiple-shooting problem of
:mod:`hps_gym.optimal.nlp` over ``horizon`` steps from the plant's current
state, plays the first action and keeps the rest of the plan as the warm
start of the next step (shifted by one step). The model is the smoothed copy
of the env's equations (:mod:`hps_gym.optimal.model`); the objective is the
env's own reward over the horizon, with the episode's reward scales.

Two solvers of the same problem:

* ``solver="sqp"`` (default): the fast MPC, a few Gauss-Newton QPs per step warm-started
  from the last plan (:mod:`hps_gym.optimal.sqp`: compiled linearisation, condensed QP,
  qrqp);
* ``solver="ipopt"``: IPOPT to convergence at every step (:data:`MPC_IPOPT`), the accurate
  reference and the solver of the committed ceiling study's ``mpc_*`` rows.

What it knows (label it so in any comparison):

* **full state**: it reads the plant's exact state (body and axle positions
  and velocities, the valve's actual area, the Wk filter state and the last
  command) from the env it drives (``env.unwrapped.plant_state()``), not from
  the sensors;
* **road**: with ``preview=True`` the road the tire will feel over the horizon,
  from the episode's road object (a perfect road map or look-ahead sensor);
  with ``preview=False`` only the road's height and rate under the tire now and the
  road it has driven, predicted over the horizon (:mod:`hps_gym.optimal.road_prediction`):
  held flat (``road_tau=0``, the default), rising at the current rate, which decays with
  the time constant ``road_tau`` (``inf``: a constant rate), or (``road_window`` > 0) an
  AR(2) fit of the last ``road_window`` steps driven, pulled towards that decaying rate.
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from hps_gym.optimal.model import Smoothing, StepModel
from hps_gym.optimal.nlp import ShootingProblem
from hps_gym.optimal.road_prediction import AR_RIDGE, check_road_model, predicted_rows
from hps_gym.optimal.scenario import N_PHYS, model_state, rollout, scenario_of
from hps_gym.optimal.sqp import GaussNewtonSQP

MPC_IPOPT: dict[str, Any] = {"ipopt.max_iter": 60, "ipopt.tol": 1e-5,
                             "ipopt.acceptable_tol": 1e-3, "ipopt.acceptable_iter": 3}
"""IPOPT options of the receding-horizon solves (over the shooting defaults)."""

SOLVERS = ("ipopt", "sqp")
"""The solvers of :class:`MPC`."""


class MPC:
    """Receding-horizon nonlinear MPC of one env, with SB3's ``predict``.

    Args:
        env: The single env it drives (any wrapper of HPSQuarterCar-v0); its state is
            read at every ``predict``.
        horizon: Prediction horizon [control steps].
        preview: True: the road over the horizon is known; False: only the road under the
            tire now and the road driven, extrapolated (``road_tau``, ``road_window``).
        smoothing: Widths of the smoothed model.
        ipopt_options: Extra IPOPT options over :data:`MPC_IPOPT` (``solver="ipopt"``).
        compiled: Evaluate the model as compiled C (:mod:`hps_gym.optimal.codegen`); None:
            compiled for ``"sqp"``, CasADi's virtual machine for ``"ipopt"``.
        solver: ``"sqp"`` (a few QPs per step, the default) or ``"ipopt"`` (converged NLP
            per step, the accurate reference).
        qpsol: The QP solver of ``"sqp"`` (:data:`hps_gym.optimal.sqp.QP_SOLVERS`).
        iterations: QP iterations per step of ``"sqp"`` (1: the real-time iteration).
        regularisation: Levenberg-Marquardt damping of ``"sqp"``'s QP (relative to its
            Hessian's largest diagonal entry).
        fused: ``"sqp"``'s whole control step in one compiled call (the default); False:
            one call per iteration and the QP from Python, which records the QP solver's
            status in :attr:`statuses` (the fused step records whether its plan is finite).
        road_tau: Without preview, the time constant [s] over which the road's current rate
            is extrapolated (:func:`~hps_gym.optimal.road_prediction.extrapolated_road`):
            0 holds the road flat at its current height, ``math.inf`` keeps the rate
            constant. Must be 0 with preview.
        road_window: Without preview, the control steps of road driven that an AR(2)
            predictor is fitted to at every step (:func:`~hps_gym.optimal.road_prediction.
            ar2_road`, its prior the ``road_tau`` decay); 0: no fit. Must be 0 with preview.
        road_ridge: The AR(2) fit's ridge weight towards its prior, relative to the
            window's regressor energy.
    """

    key = "mpc"
    label = "MPC"

    def __init__(self, env: Any, horizon: int = 20, preview: bool = True,
                 smoothing: Smoothing | None = None,
                 ipopt_options: dict[str, Any] | None = None, compiled: bool | None = None,
                 solver: str = "sqp", qpsol: str = "qrqp", iterations: int = 3,
                 regularisation: float = 0.1, fused: bool = True,
                 road_tau: float = 0.0, road_window: int = 0,
                 road_ridge: float = AR_RIDGE) -> None:
        if solver not in SOLVERS:
            raise ValueError(f"solver={solver!r} is not one of {list(SOLVERS)}")
        if int(horizon) != horizon or horizon < 1:
            raise ValueError(f"horizon={horizon!r} must be a positive integer (control steps)")
        base = getattr(env, "unwrapped", env)
        if not callable(getattr(base, "plant_state", None)):
            raise ValueError("MPC drives one single env (gym.make('HPSQuarterCar-v0')); got "
                             f"{type(base).__name__}")
        self.env = env
        self.horizon = int(horizon)
        self.preview = bool(preview)
        self.road_tau, self.road_window, self.road_ridge = check_road_model(
            road_tau, road_window, road_ridge, self.preview)
        self.solver = solver
        what = "preview" if self.preview else "ar2" if self.road_window else \
            "flat" if self.road_tau == 0 else "rate"
        self.key = f"mpc_{what}" if solver == "ipopt" else f"sqp_{what}"
        road = "preview" if self.preview else "no preview"
        if what == "rate":
            road += f", road rate tau {self.road_tau:g} s"
        elif what == "ar2":
            road += f", road AR(2) over {self.road_window} steps, tau {self.road_tau:g} s, " \
                    f"ridge {self.road_ridge:g}"
        self.label = f"MPC ({'SQP' if solver == 'sqp' else 'IPOPT'}, {road}, " \
                     f"{self.horizon} steps)"
        self.smoothing = smoothing
        self.options = dict(MPC_IPOPT, **(ipopt_options or {}))
        self.compiled = (solver == "sqp") if compiled is None else bool(compiled)
        self.qpsol, self.sqp_iterations = qpsol, int(iterations)
        self.regularisation = float(regularisation)
        self.fused = bool(fused)
        self.problem: ShootingProblem | GaussNewtonSQP | None = None
        self.solve_times: list[float] = []
        self.step_times: list[float] = []
        self.iterations: list[int] = []
        self.statuses: list[str] = []
        self._road_key: Any = None
        self._plan: tuple[np.ndarray, np.ndarray] | None = None

    # -- episode set-up --------------------------------------------------------------

    def _start_episode(self, key: Any) -> None:
        sc = scenario_of(self.env, extra_steps=self.horizon + 1)
        self.scenario = sc
        model = StepModel(sc, self.smoothing)
        prob = self.problem
        if prob is None or prob.model.structure != model.structure:
            if self.solver == "sqp":
                prob = GaussNewtonSQP(model, self.horizon, compiled=self.compiled,
                                      qpsol=self.qpsol, iterations=self.sqp_iterations,
                                      regularisation=self.regularisation,
                                      fused=self.fused)
            else:
                prob = ShootingProblem(model, self.horizon, rollout_scale(sc), self.options,
                                       compiled=self.compiled)
        else:  # the solver is parametric in the numbers: swap in this episode's car
            prob.model = model
            if isinstance(prob, ShootingProblem):
                prob.scale = rollout_scale(sc)
        self.problem = prob
        self._road_key = key
        self._plan = None

    def _windows(self, k: int) -> np.ndarray:
        sc = self.scenario
        if self.preview:
            return np.stack([sc.road_window(j) for j in range(k, k + self.horizon)])
        m = 2 * sc.substeps
        rows = predicted_rows(sc.tire_road, 0, k * m, self.horizon * m + 1, m, sc.config.dt,
                              self.road_tau, self.road_window, self.road_ridge)
        return np.stack([rows[j * m: (j + 1) * m + 1] for j in range(self.horizon)])

    def _state(self, ps: Any) -> tuple[np.ndarray, float]:
        """Model state and last action from a :class:`~hps_gym.envs.quarter_car.PlantState`."""
        return model_state(ps, self.env.unwrapped.a_passive), ps.last_action

    def _shifted_plan(self, x0: np.ndarray, a_prev: float, windows: np.ndarray
                      ) -> tuple[np.ndarray, np.ndarray]:
        """The warm start: the last plan shifted by one step (x0 first). At an episode's
        start: for IPOPT x0 at every node (the committed study's start), for the SQP the
        model run from x0 with the centre opening held (its one QP step needs a plan near
        the dynamics)."""
        if self._plan is None and self.solver == "ipopt":
            return np.repeat(x0[None], self.horizon + 1, axis=0), np.zeros(self.horizon)
        if self._plan is None:
            model = self.problem.model  # type: ignore[union-attr]
            inv = [self.scenario.inv_a_ref, self.scenario.inv_f_ref]
            states = [x0]
            for w in windows:
                states.append(np.asarray(model.function(states[-1], 0.0, w, inv,
                                                        model.theta)[0]).ravel())
            return np.array(states), np.zeros(self.horizon)
        states, actions = self._plan
        return (np.vstack([x0, states[2:], states[-1:]]),
                np.concatenate([actions[1:], actions[-1:]]))

    # -- the controller -------------------------------------------------------------

    def plan(self) -> tuple[np.ndarray, float]:
        """Optimise from the env's current state: (planned actions (horizon,), solver
        time [s]). The whole call's time is appended to :attr:`step_times`."""
        t_call = time.perf_counter()
        base = self.env.unwrapped
        ps = base.plant_state()
        k = ps.step
        key = (id(base.road), ps.inv_a_ref)
        if k == 0 or key != self._road_key:
            self._start_episode(key)
        prob = self.problem
        assert prob is not None
        x0, a_prev = self._state(ps)
        sc = self.scenario
        windows = self._windows(k)
        inv = np.array([sc.inv_a_ref, sc.inv_f_ref])
        states, actions = self._shifted_plan(x0, a_prev, windows)
        t0 = time.perf_counter()
        if isinstance(prob, GaussNewtonSQP):
            road = np.concatenate(list(windows), axis=1)
            step = prob.step(x0, a_prev, road, inv, states, actions)
            plan, iters = (step.states, step.actions), prob.iterations
            status = (("Finite" if step.qp_success else "Not_Finite") if prob.fused
                      else ("QP_Succeeded" if step.qp_success else "QP_Failed"))
            finite = step.qp_success and bool(np.all(np.isfinite(step.actions))
                                              and np.all(np.isfinite(step.states)))
        else:
            p = prob.params(x0, a_prev, windows, (sc.inv_a_ref, sc.inv_f_ref))
            sol = prob.solve(prob.pack(states, actions), p, x0)
            plan, iters, status = (sol.states, sol.actions), sol.iterations, sol.status
            finite = bool(np.all(np.isfinite(sol.w)))
        wall = time.perf_counter() - t0
        if finite:
            self._plan = plan
        elif isinstance(prob, GaussNewtonSQP):
            # play the shifted plan; start the next step afresh from the model's run
            self._plan = None
            plan = (states, actions)
        else:
            plan = self._plan
        actions = plan[1] if plan is not None else np.zeros(self.horizon)
        self.solve_times.append(wall)
        self.iterations.append(iters)
        self.statuses.append(status)
        self.step_times.append(time.perf_counter() - t_call)
        return actions, wall

    def predict(self, observation: Any, state: Any = None, episode_start: Any = None,
                deterministic: bool = True) -> tuple[np.ndarray, Any]:
        """SB3-style prediction for the env's current step (one observation (n_obs,)).

        The observation is not read (this is full-state MPC: the state comes from the
        env); a batch of observations is an error.

        Returns:
            ``(action, state)``: action (1,) float32 in [-1, 1]; state passed through.
        """
        obs = np.asarray(observation)
        if obs.ndim != 1:
            raise ValueError(f"MPC.predict takes one observation (n_obs,); got shape "
                             f"{obs.shape}")
        actions, _ = self.plan()
        return np.array([np.clip(actions[0], -1.0, 1.0)], dtype=np.float32), state

    @property
    def real_time_factor(self) -> float:
        """Mean solve time over the control interval dt (1 = just real time)."""
        if not self.solve_times:
            return float("nan")
        return float(np.mean(self.solve_times)) / self.env.unwrapped.config.dt

    def __repr__(self) -> str:
        road = "" if self.preview else \
            f", road_tau={self.road_tau:g}, road_window={self.road_window}, " \
            f"road_ridge={self.road_ridge:g}"
        return f"MPC(horizon={self.horizon}, preview={self.preview}{road})"


def rollout_scale(scenario: Any) -> np.ndarray:
    """NLP state scale from the passive episode of ``scenario`` (floored as the ceiling's)."""
    from hps_gym.optimal.ceiling import state_scale

    n = scenario.config.n_steps
    states = rollout(scenario, np.zeros(n)).states
    assert states.shape[1] >= N_PHYS
    return state_scale([states])
