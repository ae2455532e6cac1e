"""The env's control step as a smooth CasADi function (the optimiser's model).

The equations are those of :mod:`hps_gym.physics` and :mod:`hps_gym.envs.core`,
term for term: the gas law, the orifice with its check valve, the relief cap,
the cavitation cap (field plant), the stops, tire lift-off, the valve's
first-order lag and rate limit before every RK4 substep, RK4 with the env's
substeps, the streaming Wk filter at the RK4 rate on the body acceleration at the
start of every substep (its sections as a linear state-space; the comfort term is
the mean square over the substeps, as in :func:`hps_gym.physics.advance_weighted`)
and the other reward terms of :mod:`hps_gym.rewards` at the end of the step. The tire
road is an input (the road the tire feels at each RK4 stage time).

The non-smooth parts are smoothed with the widths of :class:`Smoothing`
(softplus ``sp_w(y) = w log(1 + exp(y / w))``):

* ``v|v|`` -> ``v sqrt(v^2 + w_v^2)``;
* check valve: the compression factor is blended in by
  ``(1 - tanh(v / w_cv)) / 2``;
* relief cap ``clip(f, -F_r, F_r)`` -> ``f - sp(f - F_r) + sp(-f - F_r)`` with width
  ``relief`` x F_r; cavitation cap ``max(f, -F_cav)`` -> ``-F_cav + sp(f + F_cav)``
  with width ``cavitation`` x F_r;
* stops: the penetration ``max(0, x_b - x)`` -> ``sp(x_b - x)`` of width ``stop`` [m],
  and the never-pulls clip of ``k pen (1 - (c / k) v)`` -> ``k pen sp(1 - (c / k) v)``
  of width ``stop_rate`` [-];
* lift-off ``max(F, -W)`` -> ``-W + sp(F + W)`` with width ``lift_off`` x W;
* valve rate limit: ``clip(d, -m, m)`` as for the relief cap with width
  ``rate_limit`` x m.

The travel term ``max(0, e)^2`` is already continuously differentiable and the
gas volume floor is a guard the stops never let the stroke reach; both are used
as the env has them.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from hps_gym import physics as ph
from hps_gym.envs import core as env_core
from hps_gym.optimal._casadi import casadi
from hps_gym.optimal.scenario import N_PHYS, Scenario


@dataclass(frozen=True)
class Smoothing:
    """Widths of the smoothed non-smooth parts (see the module docstring)."""

    velocity: float = 1e-3
    """v|v| -> v sqrt(v^2 + w^2): w [m/s]."""
    check_valve: float = 1e-3
    """Width of the tanh blend of the check valve [m/s]."""
    relief: float = 0.01
    """Width of the relief cap, as a fraction of the relief force F_r [-]."""
    cavitation: float = 0.01
    """Width of the cavitation cap, as a fraction of F_r [-]."""
    stop: float = 2e-4
    """Width of the stop penetration softplus [m]."""
    stop_rate: float = 0.01
    """Width of the stops' never-pulls clip, on the factor 1 - (c / k) v [-]."""
    lift_off: float = 0.005
    """Width of the lift-off softplus, as a fraction of the static tire load W [-]."""
    rate_limit: float = 0.02
    """Width of the valve's rate-limit saturation, as a fraction of the limit [-]."""


def _softplus(ca: Any, y: Any, w: float) -> Any:
    """w log(1 + exp(y / w)), written to stay finite for any y."""
    return ca.fmax(y, 0) + w * ca.log1p(ca.exp(-ca.fabs(y) / w))


def _smooth_clip(ca: Any, y: Any, m: float, w: float) -> Any:
    return y - _softplus(ca, y - m, w) + _softplus(ca, -y - m, w)


THETA_HEAD: tuple[str, ...] = ("h", "alpha", "max_da", "log_r", "w_comfort", "w_travel",
                                "w_tire_load", "w_chatter", "onset", "a_center")
"""The env constants of :attr:`StepModel.theta` after the car's packed parameters (then the
Wk sections): the RK4 step [s], the valve's lag factor, its rate limit per substep in units
of A_c, the action's scale ln(d_max/d_min), the four reward weights, the travel onset and
the area of action 0 [m^2]."""


class StepModel:
    """The smoothed control step of one scenario's car and env constants.

    The numbers (the car's packed parameters, the env's constants, the Wk sections) are an
    input of :attr:`function`, ``theta``, not constants of its expressions: one function,
    and one compiled copy of it (:mod:`hps_gym.optimal.codegen`), serves every car and
    payload of a plant. Only the structure is fixed: the substeps, the Wk sections and
    which limits exist (relief, cavitation, lift-off, rate limit), :attr:`structure`.

    Args:
        scenario: The episode (car parameters, env constants, Wk sections).
        smoothing: Widths of the smoothed parts.
    """

    nu = 1
    """Inputs per control step (the one valve)."""
    n_inv = 2
    """Reward scales of ``inv``: 1 / a_ref, 1 / F_ref."""
    road_columns = 2
    """Columns of a step's tire road: height [m], rate [m/s]."""
    prefix = "hps"
    """Prefix of the names of the functions built on this model (and their compiled C)."""

    def __init__(self, scenario: Scenario, smoothing: Smoothing | None = None) -> None:
        self.ca = casadi()
        self.sc = scenario
        self.sm = smoothing or Smoothing()
        c = scenario.cfg
        self.nsub = int(c[env_core.Cfg.NSUB])
        self.n_sos = int(scenario.sos.shape[0])
        pv = np.asarray(scenario.pv, dtype=float)
        head = {"h": c[env_core.Cfg.H], "alpha": c[env_core.Cfg.ALPHA],
                "max_da": c[env_core.Cfg.MAXDA] / scenario.a_center,
                "log_r": c[env_core.Cfg.LOGR], "w_comfort": c[env_core.Cfg.WC],
                "w_travel": c[env_core.Cfg.WT], "w_tire_load": c[env_core.Cfg.WTIRE],
                "w_chatter": c[env_core.Cfg.WCH], "onset": c[env_core.Cfg.ONSET],
                "a_center": scenario.a_center}
        self.theta = np.concatenate([pv, [float(head[k]) for k in THETA_HEAD],
                                     np.asarray(scenario.sos, dtype=float).ravel()])
        """The numbers of this scenario, in :attr:`function`'s ``theta`` layout."""
        self.structure = (self.nsub, self.n_sos, bool(np.isfinite(pv[ph.FR])),
                          bool(np.isfinite(pv[ph.PMIN])), bool(np.isfinite(pv[ph.W])),
                          bool(np.isfinite(head["max_da"])))
        """What shapes the expressions: substeps, Wk sections, and whether the relief cap,
        the cavitation cap, lift-off and the valve's rate limit exist."""
        self._finish(head, scenario.n_states)

    def _finish(self, head: dict[str, float], n_states: int) -> None:
        """The reward weights, sizes and :attr:`function` once ``theta`` and
        ``structure`` are set."""
        self.weights = {k: float(head[f"w_{k}"]) for k in ("comfort", "travel", "tire_load",
                                                          "chatter")}
        self.nx = n_states
        self.n_theta = self.theta.size
        self.function = self._build()

    @property
    def n_residuals(self) -> int:
        """Rows of :meth:`residual_function`'s ``r``: the substeps' comfort, travel, tire."""
        return self.nsub + 2

    def _split(self, th: Any) -> tuple[Any, dict[str, Any], Any]:
        """(car parameters, env constants by name, Wk sections (n_sos, 6)) of a symbolic
        ``theta``."""
        n = ph.N_PARAMS
        head = {k: th[n + i] for i, k in enumerate(THETA_HEAD)}
        o = n + len(THETA_HEAD)
        sos = [[th[o + 6 * s + j] for j in range(6)] for s in range(self.n_sos)]
        return th[:n], head, sos

    # -- force laws ----------------------------------------------------------------

    def _forces(self, p: Any, a_center: Any, x: Any, v: Any, za: Any, va: Any, area: Any,
                q: Any, dq: Any) -> tuple[Any, Any]:
        """(F_h on the body, F_t on the axle) [N], smoothed; area in units of A_c."""
        ca, sm = self.ca, self.sm
        _, _, relief, cavitation, lift_off, _ = self.structure
        a1 = area * a_center
        vol = p[ph.VS] + p[ph.AB] * x
        lv = ca.log(ca.fmax(vol, p[ph.VMIN]))
        ratio = ca.exp(p[ph.NPOLY] * (p[ph.LVS] - lv))
        fk = p[ph.PS] * p[ph.AB] * (ratio - 1.0)
        inv_reb = 1.0 / (a1 * a1)
        inv_comp = 1.0 / ((a1 + p[ph.A2]) * (a1 + p[ph.A2]))
        s = 0.5 * (1.0 + ca.tanh(v / sm.check_valve))
        inv = s * inv_reb + (1.0 - s) * inv_comp
        f = p[ph.KD] * v * ca.sqrt(v * v + sm.velocity ** 2) * inv
        fr = p[ph.FR]
        if relief:
            f = _smooth_clip(ca, f, fr, sm.relief * fr)
        if cavitation:
            cav = (p[ph.PS] * ratio - p[ph.PMIN]) * p[ph.AANN]
            f = -cav + _softplus(ca, f + cav, sm.cavitation * fr)
        fc = -f - p[ph.CF] * v
        ratio_cs = p[ph.CS] / p[ph.KS]
        pen_b = _softplus(ca, p[ph.XB] - x, sm.stop)
        pen_r = _softplus(ca, x - p[ph.XR], sm.stop)
        fs = p[ph.KS] * (pen_b * _softplus(ca, 1.0 - ratio_cs * v, sm.stop_rate)
                         - pen_r * _softplus(ca, 1.0 + ratio_cs * v, sm.stop_rate))
        ft = p[ph.KT] * (q - za) + p[ph.CT] * (dq - va)
        if lift_off:
            w = p[ph.W]
            ft = -w + _softplus(ca, ft + w, sm.lift_off * w)
        return fk + fc + fs, ft

    def _acc(self, p: Any, a_center: Any, s: Any, area: Any, q: Any, dq: Any
             ) -> tuple[Any, Any, Any]:
        zb, za, vb, va = s[0], s[1], s[2], s[3]
        fh, ft = self._forces(p, a_center, zb - za, vb - va, za, va, area, q, dq)
        return fh * p[ph.IMB], (ft - fh) * p[ph.IMA], ft

    # -- the step ------------------------------------------------------------------

    def _symbols(self) -> tuple[Any, Any, Any, Any, Any]:
        """The step's inputs: state, action, tire road, reward scales, numbers."""
        ca = self.ca
        return (ca.SX.sym("x", self.nx), ca.SX.sym("a"),
                ca.SX.sym("road", 2 * self.nsub + 1, 2),
                ca.SX.sym("inv", 2),  # 1 / a_ref, 1 / F_ref
                ca.SX.sym("theta", self.n_theta))

    def _step(self, xs: Any, act: Any, road: Any, inv: Any, th: Any) -> dict[str, Any]:
        """The step's expressions: next state, the Wk-weighted accelerations of the
        substeps, the sum of their squares, the travel excess and the tire force."""
        ca, sm = self.ca, self.sm
        nsub = self.nsub
        rate_limit = self.structure[5]
        p, c, sos = self._split(th)
        h = c["h"]
        hh = 0.5 * h
        ac = c["a_center"]
        zb, za, vb, va, area = (xs[i] for i in range(N_PHYS))
        filt = xs[N_PHYS:]
        aw2 = 0.0
        aws = []
        cmd = ca.exp(act * c["log_r"])
        for j in range(nsub):
            d = c["alpha"] * (cmd - area)
            if rate_limit:
                d = _smooth_clip(ca, d, c["max_da"], sm.rate_limit * c["max_da"])
            area = area + d
            q0, q1, q2 = road[2 * j, 0], road[2 * j + 1, 0], road[2 * j + 2, 0]
            r0, r1, r2 = road[2 * j, 1], road[2 * j + 1, 1], road[2 * j + 2, 1]
            ab1, aa1, _ = self._acc(p, ac, (zb, za, vb, va), area, q0, r0)
            aw, filt = self._wk(sos, filt, ab1)
            aws.append(aw)
            aw2 = aw2 + aw * aw
            vb2, va2 = vb + hh * ab1, va + hh * aa1
            ab2, aa2, _ = self._acc(p, ac, (zb + hh * vb, za + hh * va, vb2, va2), area, q1, r1)
            vb3, va3 = vb + hh * ab2, va + hh * aa2
            ab3, aa3, _ = self._acc(p, ac, (zb + hh * vb2, za + hh * va2, vb3, va3), area, q1,
                                    r1)
            vb4, va4 = vb + h * ab3, va + h * aa3
            ab4, aa4, _ = self._acc(p, ac, (zb + h * vb3, za + h * va3, vb4, va4), area, q2, r2)
            zb, za, vb, va = (zb + h / 6 * (vb + 2 * vb2 + 2 * vb3 + vb4),
                              za + h / 6 * (va + 2 * va2 + 2 * va3 + va4),
                              vb + h / 6 * (ab1 + 2 * ab2 + 2 * ab3 + ab4),
                              va + h / 6 * (aa1 + 2 * aa2 + 2 * aa3 + aa4))
        _, _, ft = self._acc(p, ac, (zb, za, vb, va), area, road[2 * nsub, 0],
                             road[2 * nsub, 1])
        x = zb - za
        u = ca.fmax(x / p[ph.XB], x / p[ph.XR])  # x_b < 0: -x / bump_travel
        e = ca.fmax(0.0, (u - c["onset"]) / (1.0 - c["onset"]))
        return {"x_next": ca.vertcat(zb, za, vb, va, area, filt), "aws": aws, "aw2": aw2,
                "e": e, "ft": ft, "c": c}

    def _build(self) -> Any:
        ca = self.ca
        xs, act, road, inv, th = self._symbols()
        st = self._step(xs, act, road, inv, th)
        c, aw2, e, ft = st["c"], st["aw2"], st["e"], st["ft"]
        terms = ca.vertcat(-c["w_comfort"] * (aw2 / self.nsub) * inv[0] ** 2,
                           -c["w_travel"] * e * e,
                           -c["w_tire_load"] * (ft * inv[1]) ** 2)
        return ca.Function("hps_step", [xs, act, road, inv, th],
                           [st["x_next"], terms, st["aws"][-1], ft],
                           ["x", "a", "road", "inv", "theta"], ["x_next", "terms", "aw", "ft"])

    def residual_function(self) -> Any:
        """The step in least-squares form, with its derivatives (for Gauss-Newton).

        The step's reward terms are minus the sum of squares of ``r``: the Wk-weighted
        acceleration of each substep times ``sqrt(w_comfort / substeps) / a_ref``, the
        travel excess times ``sqrt(w_travel)``, the tire force times
        ``sqrt(w_tire_load) / F_ref``.

        Returns:
            ``hps_step_lin(x, a, road, inv, theta) -> (x_next, r, A, B, Cx, Cu)`` with
            ``A = d x_next / d x``, ``B = d x_next / d a``, ``Cx = d r / d x`` and
            ``Cu = d r / d a``.
        """
        ca = self.ca
        xs, act, road, inv, th = self._symbols()
        st = self._step(xs, act, road, inv, th)
        c = st["c"]
        wc = ca.sqrt(c["w_comfort"] / self.nsub) * inv[0]
        r = ca.vertcat(*[wc * aw for aw in st["aws"]], ca.sqrt(c["w_travel"]) * st["e"],
                       ca.sqrt(c["w_tire_load"]) * inv[1] * st["ft"])
        xn = st["x_next"]
        return ca.Function("hps_step_lin", [xs, act, road, inv, th],
                           [xn, r, ca.jacobian(xn, xs), ca.jacobian(xn, act),
                            ca.jacobian(r, xs), ca.jacobian(r, act)],
                           ["x", "a", "road", "inv", "theta"],
                           ["x_next", "r", "A", "B", "Cx", "Cu"])

    def _wk(self, sos: Any, z: Any, x: Any) -> tuple[Any, Any]:
        """One sample through the Wk sections (transposed direct form II, as
        :func:`hps_gym.streaming.sos_step_flat`): (output, next filter state)."""
        out = []
        for s, (b0, b1, b2, _, a1, a2) in enumerate(sos):
            y = b0 * x + z[2 * s]
            out += [b1 * x - a1 * y + z[2 * s + 1], b2 * x - a2 * y]
            x = y
        return x, self.ca.vertcat(*out)

    def chatter(self, a: Any, a_prev: Any, weight: Any = None) -> Any:
        """The chatter term of action a after a_prev (u = (a + 1) / 2); ``weight``: the
        chatter weight (a number or a symbol; default this scenario's)."""
        du = 0.5 * (a - a_prev)
        w = self.weights["chatter"] if weight is None else weight
        return -w * du * du

    def chatter_weight(self, theta: Any) -> Any:
        """The chatter weight inside a (symbolic) ``theta``."""
        return theta[ph.N_PARAMS + THETA_HEAD.index("w_chatter")]

    def simulate(self, actions: np.ndarray, x0: np.ndarray | None = None
                 ) -> tuple[np.ndarray, float]:
        """Run the smoothed model over the scenario: (states (n + 1, nx), return)."""
        sc = self.sc
        x = np.zeros(self.nx) if x0 is None else np.asarray(x0, float)
        if x0 is None:
            x[N_PHYS - 1] = 1.0
        inv = [sc.inv_a_ref, sc.inv_f_ref]
        states = [x]
        total, a_prev = 0.0, 0.0
        for k, a in enumerate(np.asarray(actions, float).reshape(-1)):
            a = float(np.clip(a, -1.0, 1.0))
            xn, terms, _, _ = self.function(x, a, sc.road_window(k), inv, self.theta)
            x = np.asarray(xn).ravel()
            states.append(x)
            total += float(np.sum(np.asarray(terms))) + float(self.chatter(a, a_prev))
            a_prev = a
        return np.array(states), total
