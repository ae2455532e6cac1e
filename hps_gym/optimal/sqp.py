"""Gauss-Newton SQP for the receding-horizon problem: a few QPs per control step.

The receding-horizon problem is :mod:`hps_gym.optimal.nlp`'s: the same smoothed step
(:class:`hps_gym.optimal.model.StepModel`), the same reward over the horizon, multiple
shooting. Instead of iterating IPOPT to convergence at every step, :class:`GaussNewtonSQP`
takes ``iterations`` sequential-quadratic-programming steps from the previous plan shifted
by one step; one iteration is the real-time iteration of Diehl et al. ("Real-time
optimization and nonlinear model predictive control of processes governed by
differential-algebraic equations", 2002). Each iteration:

1. **Linearises** every step of the plan in one call of the compiled step
   (:meth:`StepModel.residual_function` mapped over the horizon, C from
   :func:`hps_gym.optimal.codegen.compiled_function`): next state, residuals and their
   Jacobians.
2. **Condenses** the shooting gaps and state deviations into the actions alone
   (``dx = G du + g``), so the QP has one variable per control step.
3. **Solves** the box-constrained least-squares QP with CasADi's ``conic`` (qrqp by
   default). The reward is a sum of squares (:meth:`StepModel.residual_function`), so the
   Gauss-Newton Hessian ``M^T M`` is positive semi-definite without a Hessian of the
   model; a Levenberg-Marquardt term (``regularisation`` times the Hessian's largest
   diagonal entry) damps the step where the linearisation is poor (the check valve's and
   the stops' kinks).
4. **Updates** the plan by the QP step (states through the linearisation) and keeps it
   as the next step's warm start.

The defaults (3 iterations, regularisation 0.1) were chosen on two 1 s training-type
episodes against IPOPT (``docs/optimal-control.md``, "Fast MPC"); one iteration is
faster but strays from IPOPT's return by up to 30 % on them.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from hps_gym.optimal.model import StepModel

QP_SOLVERS = ("qrqp", "osqp", "daqp", "hpipm", "proxqp")
"""CasADi ``conic`` plugins the SQP accepts (those of the casadi wheel that solve a dense
box QP)."""

_QUIET: dict[str, dict[str, Any]] = {
    "qrqp": {"print_iter": False, "print_header": False, "print_info": False},
    "osqp": {"osqp": {"verbose": False, "eps_abs": 1e-8, "eps_rel": 1e-8}},
}


@dataclass
class SQPStep:
    """The result of one control step's iterations.

    Attributes:
        actions: (n,) the plan's actions after the QP step.
        states: (n + 1, nx) the plan's states (physical units), the initial one first.
        model_return: The linearised model's return of the plan (minus the QP's sum of
            squares at the step; the chatter term included).
        qp_success: The QP solver reached its tolerance.
        wall_time: Wall time of linearise + condense + solve [s].
    """

    actions: np.ndarray
    states: np.ndarray
    model_return: float
    qp_success: bool
    wall_time: float


class GaussNewtonSQP:
    """Gauss-Newton SQP over ``n`` control steps.

    Args:
        model: The smoothed step.
        n: Control steps of the horizon.
        compiled: Evaluate the linearisation as compiled C (cached on disk; CasADi's
            virtual machine when False or without a C compiler).
        qpsol: CasADi ``conic`` plugin of the QP (one of :data:`QP_SOLVERS`).
        iterations: SQP iterations per control step (1: the real-time iteration).
        regularisation: Levenberg-Marquardt damping added to the QP Hessian's diagonal,
            relative to its largest diagonal entry (also keeps the QP strictly convex
            where an action does not move the residuals).
    """

    def __init__(self, model: StepModel, n: int, compiled: bool = True, qpsol: str = "qrqp",
                 iterations: int = 3, regularisation: float = 0.1) -> None:
        if qpsol not in QP_SOLVERS:
            raise ValueError(f"qpsol={qpsol!r} is not one of {list(QP_SOLVERS)}")
        if int(iterations) != iterations or iterations < 1:
            raise ValueError(f"iterations={iterations!r} must be a positive integer")
        ca = model.ca
        self.model, self.n, self.nx = model, int(n), model.nx
        self.iterations = int(iterations)
        self.regularisation = float(regularisation)
        lin = model.residual_function()
        fmap = lin.map(f"hps_step_lin_n{self.n}", "serial", self.n, [3, 4], [])
        if compiled:
            from hps_gym.optimal.codegen import compiled_function

            fmap = compiled_function(ca, fmap)
        self.linearise = fmap
        """``(X (nx, n), U (1, n), road (nr, 2 n), inv, theta) -> (X_next, R, A, B, Cx,
        Cu)``: every step of a plan linearised in one call."""
        self.n_res = model.nsub + 2
        hs = ca.DM.ones(self.n, self.n).sparsity()
        self.qp = ca.conic("hps_sqp_qp", qpsol, {"h": hs},
                           dict(_QUIET.get(qpsol, {}), error_on_fail=False))

    def step(self, x0: np.ndarray, a_prev: float, road: np.ndarray, inv: np.ndarray,
             states: np.ndarray, actions: np.ndarray) -> SQPStep:
        """Improve the plan (states (n + 1, nx), actions (n,)) from state x0.

        Args:
            x0: (nx,) the current model state (replaces the plan's first state).
            a_prev: The action played before this step.
            road: (2 substeps + 1, 2 n) the tire road of the horizon (rows: RK4 stage
                times of a step; columns: height and rate of each step side by side).
            inv: (2,) the reward scales 1 / a_ref, 1 / F_ref.
            states: The plan's states; states[0] is replaced by x0.
            actions: The plan's actions.
        """
        t0 = time.perf_counter()
        xs = np.array(states, dtype=float, copy=True)
        xs[0] = x0
        us = np.clip(np.asarray(actions, dtype=float), -1.0, 1.0)
        ok, value = True, float("nan")
        for _ in range(self.iterations):
            step = self._qp_step(xs, us, a_prev, road, inv)
            if step is None:  # a linearisation that is not finite: stop at the last plan
                ok = False
                break
            du, dx, value, ok = step
            us = np.clip(us + du, -1.0, 1.0)
            xs = xs + dx
        return SQPStep(actions=us, states=xs, model_return=value, qp_success=ok,
                       wall_time=time.perf_counter() - t0)

    def _qp_step(self, xs: np.ndarray, us: np.ndarray, a_prev: float, road: np.ndarray,
                 inv: np.ndarray) -> tuple[np.ndarray, np.ndarray, float, bool] | None:
        n, nx, nr = self.n, self.nx, self.n_res
        out = self.linearise(xs[:n].T, us[None, :], road, inv, self.model.theta)
        x_next, res, a_mat, b_mat, cx, cu = (np.asarray(o) for o in out)
        gaps = x_next.T - xs[1:]  # (n, nx): defects of the shooting nodes
        m_rows, c_rows, g_mat, g_vec = _condense(
            n, nx, nr, gaps, res, a_mat, b_mat, cx, cu)
        # chatter: sqrt(w) (a_k - a_{k-1}) / 2, linear in the actions
        w = np.sqrt(self.model.weights["chatter"]) * 0.5
        d = np.eye(n) - np.eye(n, k=-1)
        prev = np.concatenate([[a_prev], us[:-1]])
        m_all = np.vstack([m_rows, w * d])
        c_all = np.concatenate([c_rows, w * (us - prev)])
        h = m_all.T @ m_all
        if not (np.all(np.isfinite(h)) and np.all(np.isfinite(c_all))
                and np.all(np.isfinite(g_mat)) and np.all(np.isfinite(g_vec))):
            return None
        h[np.diag_indices(n)] += self.regularisation * max(float(np.max(np.diag(h))), 1e-300)
        sol = self.qp(h=h, g=m_all.T @ c_all, lbx=-1.0 - us, ubx=1.0 - us)
        du = np.asarray(sol["x"]).ravel()
        if not np.all(np.isfinite(du)):
            return None
        dx = np.vstack([np.zeros(nx), (g_mat @ du + g_vec).reshape(n, nx)])
        value = -float(np.sum((m_all @ du + c_all) ** 2))
        return du, dx, value, bool(self.qp.stats().get("success", False))


def _condense(n: int, nx: int, nr: int, gaps: np.ndarray, res: np.ndarray, a_mat: np.ndarray,
              b_mat: np.ndarray, cx: np.ndarray, cu: np.ndarray
              ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Eliminate the state deviations: ``dx_k = G_k du + g_k`` (dx_0 = 0), and the
    residual rows ``M du + c``.

    Returns:
        (M (n nr, n), c (n nr,), G of dx_1..dx_n (n nx, n), g (n nx,)).
    """
    g_rows = np.zeros((n * nx, n))
    g_off = np.zeros(n * nx)
    m_rows = np.zeros((n * nr, n))
    c_rows = np.zeros(n * nr)
    gk = np.zeros((nx, n))
    ok = np.zeros(nx)
    for k in range(n):
        ak = a_mat[:, k * nx:(k + 1) * nx]
        cxk = cx[:, k * nx:(k + 1) * nx]
        rows = slice(k * nr, (k + 1) * nr)
        m_rows[rows] = cxk @ gk
        m_rows[rows, k] += cu[:, k]
        c_rows[rows] = res[:, k] + cxk @ ok
        gk = ak @ gk
        gk[:, k] += b_mat[:, k]
        ok = ak @ ok + gaps[k]
        g_rows[k * nx:(k + 1) * nx] = gk
        g_off[k * nx:(k + 1) * nx] = ok
    return m_rows, c_rows, g_rows, g_off
