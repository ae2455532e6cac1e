"""Direct multiple shooting over control steps with IPOPT.

One decision per control step (the action a_k in [-1, 1]) and the model state
at every step end as shooting nodes; the dynamics of a step (its RK4 substeps,
the valve, the Wk filter) are :class:`hps_gym.optimal.model.StepModel`. The
objective is minus the mean reward per step. States are scaled by fixed
per-component magnitudes so that IPOPT sees variables of order one.

The problem is parametric in the initial state, the previous action, the
tire road of every step, the reward scales and the model's numbers (the car's
parameters, the env's constants: :attr:`StepModel.theta`), so one solver serves
every start of a ceiling, every step of a receding-horizon controller and, compiled
(``compiled=True``, :mod:`hps_gym.optimal.codegen`), every scenario of a structure.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from hps_gym.optimal.model import StepModel

DEFAULT_IPOPT: dict[str, Any] = {
    "ipopt.print_level": 0,
    "ipopt.sb": "yes",
    "print_time": 0,
    "ipopt.max_iter": 200,
    "ipopt.tol": 1e-5,
    "ipopt.acceptable_tol": 1e-3,
    "ipopt.acceptable_iter": 5,
    "ipopt.linear_solver": "mumps",
    "ipopt.bound_push": 1e-4,
    "ipopt.bound_frac": 1e-4,
}
"""IPOPT options of every solve (CasADi's ``nlpsol`` names); MUMPS runs on one thread.

``bound_push`` and ``bound_frac`` (IPOPT's defaults: 1e-2) let a start stay close to the
action bounds: a classical law's bang-bang commands sit on them, and pushing such a start
1 % into the interior moved IPOPT away from it (measured on a 0.6 s bump episode of the
rear strut: the skyhook start ended in ``Restoration_Failed`` with the defaults and
converged in 149 iterations with 1e-4). The tolerances (1e-5, acceptable 1e-3 after 5
iterations) halve the solve time of a 0.8 s bump episode of the empty rear strut (603 s
with 1e-6 / 1e-4 / 8, 290 s with these) for a ceiling 1e-4 of its gain over passive
lower. A start that needs more than 150 iterations spends them in IPOPT's linear algebra
(about 1 s each on a 2 s episode, against 0.1 s for a converging start) and, where
measured, ended below the best start; at most 200 iterations bounds that."""


@dataclass
class Solution:
    """One IPOPT solve.

    Attributes:
        actions: (n,) optimised actions.
        states: (n + 1, nx) model states (physical units), the initial one first.
        objective: The model's return over the horizon (sum of its rewards).
        status: IPOPT's return status.
        iterations: IPOPT iterations.
        wall_time: Wall time of the solve [s].
        w: The raw decision vector (a warm start for the next solve).
        lam_g: Constraint multipliers (a warm start).
    """

    actions: np.ndarray
    states: np.ndarray
    objective: float
    status: str
    iterations: int
    wall_time: float
    w: np.ndarray
    lam_g: np.ndarray

    @property
    def success(self) -> bool:
        """IPOPT reached its tolerance (or the acceptable one)."""
        return self.status in ("Solve_Succeeded", "Solved_To_Acceptable_Level")


class ShootingProblem:
    """The multiple-shooting NLP over n control steps.

    Args:
        model: The smoothed step.
        n: Control steps of the horizon.
        scale: (nx,) magnitudes of the state components (the NLP uses state / scale).
        options: IPOPT options over :data:`DEFAULT_IPOPT`.
        compiled: Evaluate the NLP's functions as compiled C (built once per structure
            and machine, :func:`hps_gym.optimal.codegen.compiled_nlpsol`) instead of on
            CasADi's virtual machine.
    """

    def __init__(self, model: StepModel, n: int, scale: np.ndarray,
                 options: dict[str, Any] | None = None, compiled: bool = False) -> None:
        ca = model.ca
        self.model, self.n, self.nx = model, int(n), model.nx
        self.scale = np.asarray(scale, dtype=float)
        nx, nr, nu = self.nx, 2 * model.nsub + 1, int(model.nu)
        self.nu = nu
        xs = ca.MX.sym("X", nx, n)
        u = ca.MX.sym("U", nu, n)
        x0 = ca.MX.sym("x0", nx)
        a_prev = ca.MX.sym("a_prev", nu)
        road = ca.MX.sym("road", nr, model.road_columns * n)
        inv = ca.MX.sym("inv", model.n_inv)
        theta = ca.MX.sym("theta", model.n_theta)
        s = ca.MX.sym("scale", nx)  # a parameter too: one compiled solver for every scale
        prev = ca.horzcat(x0 / s, xs[:, : n - 1])
        fmap = model.function.map(n)
        x_next, terms, _, _ = fmap(prev * ca.repmat(s, 1, n), u, road, ca.repmat(inv, 1, n),
                                   ca.repmat(theta, 1, n))
        defects = x_next / ca.repmat(s, 1, n) - xs
        us = ca.horzcat(a_prev, u)
        if nu == 1:
            chatter = model.chatter(us[1:], us[:-1], model.chatter_weight(theta))
        else:  # each input's -w (du / 2)^2, w its chatter weight
            du = 0.5 * (us[:, 1:] - us[:, :-1])
            chatter = -model.chatter_weight(theta) * ca.sum1(du * du)
        total = ca.sum2(ca.sum1(terms)) + ca.sum2(chatter)
        self.w = ca.veccat(xs, u)
        self.p = ca.vertcat(x0, a_prev, ca.vec(road), inv, theta, s)
        nlp = {"x": self.w, "p": self.p, "f": -total / n, "g": ca.vec(defects)}
        opts = dict(DEFAULT_IPOPT, **(options or {}))
        if compiled:
            from hps_gym.optimal.codegen import compiled_nlpsol

            self.solver = compiled_nlpsol(ca, f"{model.prefix}_shooting_n{n}", nlp, opts)
        else:
            self.solver = ca.nlpsol(f"{model.prefix}_shooting", "ipopt", nlp, opts)
        self.n_w = nx * n + nu * n
        lb = np.full(self.n_w, -np.inf)
        ub = np.full(self.n_w, np.inf)
        lb[nx * n:], ub[nx * n:] = -1.0, 1.0
        self.lbw, self.ubw = lb, ub

    def pack(self, states: np.ndarray, actions: np.ndarray) -> np.ndarray:
        """Decision vector from states (n + 1, nx) [physical] and actions (n,) (or
        (n, nu): the nu inputs of every step)."""
        xs = (np.asarray(states, float)[1:] / self.scale).T  # (nx, n)
        return np.concatenate([xs.ravel(order="F"), np.clip(np.ravel(actions), -1, 1)])

    def unpack(self, w: np.ndarray, x0: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(states (n + 1, nx) [physical], actions (n,), or (n, nu) for nu > 1) of a
        decision vector."""
        w = np.asarray(w, float).ravel()
        n, nx = self.n, self.nx
        xs = w[: nx * n].reshape((nx, n), order="F").T * self.scale
        acts = w[nx * n:].copy()
        return np.vstack([x0, xs]), acts if self.nu == 1 else acts.reshape(n, self.nu)

    def params(self, x0: np.ndarray, a_prev: Any, road_windows: np.ndarray,
               inv: Any) -> np.ndarray:
        """Parameter vector: the previous action (nu,), road_windows (n, 2 substeps + 1,
        road_columns), the tire road per step, the reward scales (n_inv,); then the
        model's numbers and the state scale."""
        road = np.concatenate(list(road_windows), axis=1)  # (nr, road_columns n)
        return np.concatenate([x0, np.atleast_1d(a_prev), road.ravel(order="F"), inv,
                               self.model.theta, self.scale])

    def solve(self, w0: np.ndarray, p: np.ndarray, x0: np.ndarray,
              lam_g0: np.ndarray | None = None) -> Solution:
        """Solve from the decision vector w0 with parameters p."""
        args = dict(x0=w0, p=p, lbx=self.lbw, ubx=self.ubw, lbg=0.0, ubg=0.0)
        if lam_g0 is not None:
            args["lam_g0"] = lam_g0
        t0 = time.perf_counter()
        sol = self.solver(**args)
        wall = time.perf_counter() - t0
        st = self.solver.stats()
        w = np.asarray(sol["x"]).ravel()
        states, actions = self.unpack(w, x0)
        return Solution(actions=actions, states=states, objective=-float(sol["f"]) * self.n,
                        status=str(st.get("return_status", "unknown")),
                        iterations=int(st.get("iter_count", -1)), wall_time=wall, w=w,
                        lam_g=np.asarray(sol["lam_g"]).ravel())
