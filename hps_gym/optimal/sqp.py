"""Gauss-Newton SQP for the receding-horizon problem: a few QPs per control step.

The receding-horizon problem is :mod:`hps_gym.optimal.nlp`'s: the same smoothed step
(:class:`hps_gym.optimal.model.StepModel`), the same reward over the horizon, multiple
shooting. Instead of iterating IPOPT to convergence at every step, :class:`GaussNewtonSQP`
takes ``iterations`` sequential-quadratic-programming steps from the previous plan shifted
by one step; one iteration is the real-time iteration of Diehl et al. ("Real-time
optimization and nonlinear model predictive control of processes governed by
differential-algebraic equations", 2002). Each iteration:

1. **Linearises** every step of the plan (:meth:`StepModel.residual_function`, its
   common subexpressions eliminated, mapped over the horizon): next state, residuals and
   their Jacobians.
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

All of it is one CasADi expression graph. By default (``fused=True``) the whole control
step, every iteration with its QP, is one CasADi function, generated as C and compiled
(:func:`hps_gym.optimal.codegen.compiled_function`), so a step is one call from Python.
With ``fused=False`` each iteration's QP data (steps 1-2) is one compiled call and the QP
is solved from Python, which reads the QP solver's status and accepts every plugin of
:data:`QP_SOLVERS` (the fused step needs one whose C can be generated: qrqp). Both paths
evaluate the same graph (``tests/test_sqp.py`` checks they agree to 1e-9).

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

FUSED_QP_SOLVERS = ("qrqp",)
"""The plugins whose C CasADi generates, so the fused step can embed them."""

_QUIET: dict[str, dict[str, Any]] = {
    "qrqp": {"print_iter": False, "print_header": False, "print_info": False},
    "osqp": {"osqp": {"verbose": False, "eps_abs": 1e-8, "eps_rel": 1e-8}},
}


@dataclass
class SQPStep:
    """The result of one control step's iterations.

    Attributes:
        actions: (n nu,) the plan's actions after the QP step (the nu inputs of every step,
            step by step).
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
        compiled: Evaluate the step as compiled C (cached on disk; CasADi's virtual
            machine when False or without a C compiler).
        qpsol: CasADi ``conic`` plugin of the QP (one of :data:`QP_SOLVERS`).
        iterations: SQP iterations per control step (1: the real-time iteration).
        regularisation: Levenberg-Marquardt damping added to the QP Hessian's diagonal,
            relative to its largest diagonal entry (also keeps the QP strictly convex
            where an action does not move the residuals).
        fused: The whole control step (every iteration and its QP) in one function call;
            False: one call per iteration for the QP data and the QP solved from Python
            (reads the QP's status; any plugin of :data:`QP_SOLVERS`).
    """

    def __init__(self, model: StepModel, n: int, compiled: bool = True, qpsol: str = "qrqp",
                 iterations: int = 3, regularisation: float = 0.1, fused: bool = True) -> None:
        if qpsol not in QP_SOLVERS:
            raise ValueError(f"qpsol={qpsol!r} is not one of {list(QP_SOLVERS)}")
        if int(iterations) != iterations or iterations < 1:
            raise ValueError(f"iterations={iterations!r} must be a positive integer")
        if fused and qpsol not in FUSED_QP_SOLVERS:
            raise ValueError(f"qpsol={qpsol!r} cannot run in the fused step (its C is not "
                             f"generated); use one of {list(FUSED_QP_SOLVERS)} or "
                             "fused=False")
        ca = model.ca
        self.model, self.n, self.nx = model, int(n), model.nx
        self.nu = int(model.nu)
        self.iterations = int(iterations)
        self.regularisation = float(regularisation)
        self.fused = bool(fused)
        self.n_res = model.n_residuals
        self.n_u = self.n * self.nu
        self.qp = ca.conic(f"{model.prefix}_sqp_qp_n{self.n}", qpsol,
                           {"h": ca.DM.ones(self.n_u, self.n_u).sparsity()},
                           dict(_QUIET.get(qpsol, {}), error_on_fail=self.fused))
        self._lin = _linearisation_map(model, self.n)
        function = self._fused_function() if self.fused else self._qp_data_function()
        if compiled:
            from hps_gym.optimal.codegen import compiled_function

            function = compiled_function(ca, function)
        self.function = function
        """The compiled step: ``fused``: ``(x0, X, U, a_prev, road, inv, theta) -> (U_next,
        X_next, value)``; else ``(X, U, a_prev, road, inv, theta) -> (H, g, M, c, G,
        g_x)`` (:meth:`_qp_data`)."""

    # -- the graph -----------------------------------------------------------------

    def _symbols(self) -> tuple[Any, ...]:
        ca, m, n = self.model.ca, self.model, self.n
        return (ca.MX.sym("X", self.nx, n + 1), ca.MX.sym("U", self.n_u),
                ca.MX.sym("a_prev", self.nu),
                ca.MX.sym("road", 2 * m.nsub + 1, m.road_columns * n),
                ca.MX.sym("inv", m.n_inv), ca.MX.sym("theta", m.n_theta))

    def _qp_data(self, xs: Any, us: Any, a_prev: Any, road: Any, inv: Any, th: Any
                 ) -> tuple[Any, ...]:
        """One iteration's QP in the action step du (symbolic): minimise
        ``|M du + c|^2`` within the valve's range, and the states' step ``G du + g_x``.

        Returns:
            (H (n nu, n nu) the damped Gauss-Newton Hessian M^T M, g (n nu,) = M^T c, M,
            c, G (n nx, n nu), g_x (n nx,)).
        """
        ca, n, nx, nu = self.model.ca, self.n, self.nx, self.nu
        x_next, res, a_mat, b_mat, cx, cu = self._lin(xs[:, :n], ca.reshape(us, nu, n), road,
                                                      inv, th)
        m_rows, c_rows, g_mat, g_vec = _condense(ca, n, nx, nu, self.n_res,
                                                 x_next - xs[:, 1:], res, a_mat, b_mat, cx, cu)
        # chatter: sqrt(w) (a_k - a_{k-1}) / 2 per input, linear in the actions
        w = ca.sqrt(self.model.chatter_weight(th)) * 0.5
        d = np.eye(self.n_u) - np.eye(self.n_u, k=-nu)
        m_all = ca.vertcat(m_rows, w * d)
        c_all = ca.vertcat(c_rows, w * (us - ca.vertcat(a_prev, us[:-nu])))
        h = ca.mtimes(m_all.T, m_all)
        h = h + self.regularisation * ca.fmax(ca.mmax(ca.diag(h)), 1e-300) * \
            ca.DM.eye(self.n_u)
        return h, ca.mtimes(m_all.T, c_all), m_all, c_all, g_mat, g_vec

    def _qp_data_function(self) -> Any:
        ca = self.model.ca
        xs, us, a_prev, road, inv, th = self._symbols()
        return ca.Function(f"{self.model.prefix}_sqp_qp_data_n{self.n}",
                           [xs, us, a_prev, road, inv, th],
                           list(self._qp_data(xs, us, a_prev, road, inv, th)),
                           ["X", "U", "a_prev", "road", "inv", "theta"],
                           ["H", "g", "M", "c", "G", "g_x"])

    def _fused_function(self) -> Any:
        ca, n, nx = self.model.ca, self.n, self.nx
        x0 = ca.MX.sym("x0", nx)
        xs_in, us_in, a_prev, road, inv, th = self._symbols()
        xs = ca.horzcat(x0, xs_in[:, 1:])
        us = ca.fmin(ca.fmax(us_in, -1.0), 1.0)
        value = ca.MX(0.0)
        for _ in range(self.iterations):
            h, g, m_all, c_all, g_mat, g_vec = self._qp_data(xs, us, a_prev, road, inv, th)
            du = self.qp(h=h, g=g, lbx=-1.0 - us, ubx=1.0 - us)["x"]
            value = -ca.sumsqr(ca.mtimes(m_all, du) + c_all)
            us = ca.fmin(ca.fmax(us + du, -1.0), 1.0)
            xs = xs + ca.horzcat(ca.MX(nx, 1), ca.reshape(ca.mtimes(g_mat, du) + g_vec, nx, n))
        return ca.Function(f"{self.model.prefix}_sqp_step_n{n}_it{self.iterations}",
                           [x0, xs_in, us_in, a_prev, road, inv, th], [us, xs, value],
                           ["x0", "X", "U", "a_prev", "road", "inv", "theta"],
                           ["U_next", "X_next", "value"])

    # -- a control step ------------------------------------------------------------

    def step(self, x0: np.ndarray, a_prev: Any, road: np.ndarray, inv: np.ndarray,
             states: np.ndarray, actions: np.ndarray, theta: np.ndarray | None = None
             ) -> SQPStep:
        """Improve the plan (states (n + 1, nx), actions (n nu,)) from state x0.

        Args:
            x0: (nx,) the current model state (replaces the plan's first state).
            a_prev: The action (nu,) played before this step (a number when nu = 1).
            road: (2 substeps + 1, road_columns n) the tire road of the horizon (rows: RK4
                stage times of a step; columns: each step's road columns (height and rate
                of each tire) side by side).
            inv: (n_inv,) the model's reward scales (1 / a_ref, 1 / F_ref ...).
            states: The plan's states; states[0] is replaced by x0.
            actions: The plan's actions, the nu inputs of every step, step by step.
            theta: The model's numbers (default :attr:`model`'s): one problem serves every
                car of its structure.

        Returns:
            The improved plan. When a QP of the fused step fails (its solver raises, e.g.
            at its iteration limit where a linearisation is far off) or the plan is not
            finite, the step returns the plan it was given with ``qp_success`` False.
        """
        t0 = time.perf_counter()
        xs = np.array(states, dtype=float, copy=True)
        xs[0] = x0
        us = np.clip(np.asarray(actions, dtype=float), -1.0, 1.0)
        theta = self.model.theta if theta is None else theta
        if self.fused:
            try:
                out = self.function(x0, xs.T, us, a_prev, road, inv, theta)
                us_new, xs_new = np.asarray(out[0]).ravel(), np.asarray(out[1]).T
                ok = bool(np.all(np.isfinite(us_new)) and np.all(np.isfinite(xs_new)))
            except RuntimeError:  # a QP failed inside the step
                ok = False
            if not ok:  # hand back the plan it was given
                us_new, xs_new, out = us, xs, (None, None, float("nan"))
            return SQPStep(actions=us_new, states=xs_new, model_return=float(out[2]),
                           qp_success=ok, wall_time=time.perf_counter() - t0)
        ok, value = True, float("nan")
        for _ in range(self.iterations):
            data = [np.asarray(o) for o in self.function(xs.T, us, a_prev, road, inv, theta)]
            h, g, m_all, c_all, g_mat, g_vec = data
            if not all(np.all(np.isfinite(o)) for o in data):
                ok = False  # a linearisation that is not finite: stop at the last plan
                break
            sol = self.qp(h=h, g=g, lbx=-1.0 - us, ubx=1.0 - us)
            du = np.asarray(sol["x"]).ravel()
            if not np.all(np.isfinite(du)):
                ok = False
                break
            ok = bool(self.qp.stats().get("success", False))
            value = -float(np.sum((m_all @ du + c_all.ravel()) ** 2))
            us = np.clip(us + du, -1.0, 1.0)
            xs = xs + np.vstack([np.zeros(self.nx),
                                 (g_mat @ du + g_vec.ravel()).reshape(self.n, self.nx)])
        return SQPStep(actions=us, states=xs, model_return=value, qp_success=ok,
                       wall_time=time.perf_counter() - t0)


def _linearisation_map(model: StepModel, n: int) -> Any:
    """:meth:`StepModel.residual_function` with its common subexpressions eliminated
    (half the instructions), mapped over ``n`` steps (the reward scales and the numbers
    shared)."""
    ca = model.ca
    lin = model.residual_function()
    sym = [ca.SX.sym(lin.name_in(i), lin.sparsity_in(i)) for i in range(lin.n_in())]
    cse = ca.Function(f"{lin.name()}_cse", sym, lin(*sym), lin.name_in(), lin.name_out(),
                      {"cse": True})
    return cse.map(f"{model.prefix}_step_lin_n{n}", "serial", n, [3, 4], [])


def _condense(ca: Any, n: int, nx: int, nu: int, nr: int, gaps: Any, res: Any, a_mat: Any,
              b_mat: Any, cx: Any, cu: Any) -> tuple[Any, Any, Any, Any]:
    """Eliminate the state deviations (symbolic): ``dx_k = G_k du + g_k`` (dx_0 = 0), and
    the residual rows ``M du + c``; ``du`` holds the nu inputs of every step, step by step.

    Args:
        gaps: (nx, n) the shooting defects (next state of step k minus node k + 1).
        res, a_mat, b_mat, cx, cu: The mapped linearisation's outputs, side by side per
            step (columns).

    Returns:
        (M (n nr, n nu), c (n nr,), G of dx_1..dx_n (n nx, n nu), g (n nx,)).
    """
    gk, ok = ca.MX(nx, n * nu), ca.MX(nx, 1)
    m_rows, c_rows, g_rows, g_off = [], [], [], []
    for k in range(n):
        ak = a_mat[:, k * nx:(k + 1) * nx]
        cxk = cx[:, k * nx:(k + 1) * nx]
        m_rows.append(ca.mtimes(cxk, gk) + _block(ca, cu[:, k * nu:(k + 1) * nu], k, n))
        c_rows.append(res[:, k] + ca.mtimes(cxk, ok))
        gk = ca.mtimes(ak, gk) + _block(ca, b_mat[:, k * nu:(k + 1) * nu], k, n)
        ok = ca.mtimes(ak, ok) + gaps[:, k]
        g_rows.append(gk)
        g_off.append(ok)
    return ca.vertcat(*m_rows), ca.vertcat(*c_rows), ca.vertcat(*g_rows), ca.vertcat(*g_off)


def _block(ca: Any, block: Any, k: int, n: int) -> Any:
    """A (rows, n nu) matrix that is ``block`` (rows, nu) in step k's columns and zero
    elsewhere."""
    rows, nu = block.shape
    out = ca.MX(rows, n * nu)
    out[:, k * nu:(k + 1) * nu] = block
    return out
