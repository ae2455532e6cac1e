"""The half-truck's control step as a smooth CasADi function, and its two-valve MPC.

:class:`HalfTruckStepModel` is :class:`hps_gym.optimal.model.StepModel` for
HPSHalfTruck-v0: the same strut, tire and valve laws with the same smoothing (it calls the
quarter car's force law once per strut), the body's bounce and pitch of
:mod:`hps_gym.half_truck.physics`, RK4 with the env's substeps, the Wk filter on the seat
point's vertical acceleration at the start of every substep, and the reward terms of
:mod:`hps_gym.half_truck.kernels` (comfort at the seat; travel, tire load and chatter the
mean of the two axles'). Its inputs are two valve actions and the four road columns of
both tires; its reward scales are 1 / a_ref and each axle's 1 / F_ref.

:class:`HalfTruckMPC` runs it in :class:`hps_gym.optimal.sqp.GaussNewtonSQP` (the fast
MPC: a few condensed QPs per step, one compiled call) on the truck's exact state, with
one of three road previews (:data:`PREVIEWS`):

* ``"full"``: the road both tires will feel over the horizon (a perfect look-ahead);
* ``"wheelbase"``: what a truck can know without a look-ahead sensor: the rear tire's
  road over the horizon as far as the front axle has already driven it (the rear tire is
  a wheelbase behind), the front tire's road and the rest of the rear's predicted from
  the last known road;
* ``"none"``: both tires' roads predicted from the road now and driven.

The prediction is the quarter car's (:func:`hps_gym.optimal.road_prediction.
predicted_rows`): by default held at the last known height with zero rate; ``road_tau``
and ``road_window`` as for :class:`hps_gym.optimal.MPC`.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from hps_gym import physics as ph
from hps_gym.half_truck import kernels as hk
from hps_gym.half_truck import physics as hphys
from hps_gym.optimal.model import THETA_HEAD, Smoothing, StepModel, _smooth_clip
from hps_gym.optimal.road_prediction import AR_RIDGE, check_road_model, predicted_rows
from hps_gym.optimal.sqp import GaussNewtonSQP

__all__ = ["HALF_SLOTS", "PREVIEWS", "HalfTruckMPC", "HalfTruckScenario", "HalfTruckStepModel",
           "half_truck_scenario", "model_state"]

N_PHYS = 10
"""Physical states of the model: the 8 of :mod:`hps_gym.half_truck.physics`, then the
front and rear area / A_c [-]."""
HALF_SLOTS = ("inv_m", "inv_i", "a", "b", "n", "seat")
"""The body's constants in ``theta`` after the two struts' packed parameters: 1 / M, 1 / I,
a, b, struts per axle, seat lever (:data:`hps_gym.half_truck.physics.HALF_SLOTS`)."""
_HP = {"inv_m": hphys.INV_M, "inv_i": hphys.INV_I, "a": hphys.A, "b": hphys.B, "n": hphys.N,
       "seat": hphys.SEAT}
PREVIEWS = ("full", "wheelbase", "none")
"""Road previews of :class:`HalfTruckMPC` (see the module)."""


@dataclass
class HalfTruckScenario:
    """What the model of one half-truck episode needs (numbers, no CasADi).

    Attributes:
        pv: (2, N_PARAMS) the front and rear strut's packed quarter car.
        hp: (N_HALF,) the body's packed constants (:func:`hps_gym.half_truck.physics.pack_half`).
        cfg: The kernel's constants (:data:`hps_gym.half_truck.kernels.CFG`).
        sos: (n_sos, 6) the Wk sections at the RK4 rate.
        inv: (3,) the episode's reward scales 1 / a_ref, 1 / F_ref front, rear.
        tire_road: (2 substeps (n_steps + extra) + 1, 4) the road both tires feel at every
            RK4 stage time (front height, rate, rear height, rate).
        n_steps: Control steps of the episode.
    """

    pv: np.ndarray
    hp: np.ndarray
    cfg: np.ndarray
    sos: np.ndarray
    inv: np.ndarray
    tire_road: np.ndarray
    n_steps: int

    @property
    def substeps(self) -> int:
        """RK4 steps per control step."""
        return int(self.cfg[hk.NSUB])

    @property
    def a_center(self) -> float:
        """The area of action 0 [m^2]."""
        return float(self.cfg[hk.AC])

    @property
    def n_states(self) -> int:
        """States of the model: physical (:data:`N_PHYS`), then the Wk filter."""
        return N_PHYS + 2 * self.sos.shape[0]

    def road_window(self, k: int) -> np.ndarray:
        """Tire road of control step k: (2 substeps + 1, 4) from t_k to t_{k+1}."""
        m = 2 * self.substeps
        return self.tire_road[k * m: (k + 1) * m + 1]


def half_truck_scenario(env: Any, extra_steps: int = 0) -> HalfTruckScenario:
    """The :class:`HalfTruckScenario` of the episode a reset HPSHalfTruck-v0 is running.

    Args:
        env: The env after ``reset`` (any wrapper).
        extra_steps: Control steps of tire road beyond the episode end (a horizon that
            looks past it; the road kernels hold a profile's last height there).
    """
    from hps_gym.half_truck.core import HalfCore

    base = env.unwrapped
    config = base.config
    core = HalfCore(config, 1)  # the packed constants of this config (road-independent)
    ps = base.plant_state()
    dt, nsub = config.dt, config.substeps
    n = config.n_steps + int(extra_steps)
    times = np.arange(2 * nsub * n + 1) * (0.5 * dt / nsub)
    hp = core.hp[0].copy()
    hp[hphys.DELAY] = base.wheelbase_delay
    return HalfTruckScenario(pv=core.pv[:2].copy(), hp=hp, cfg=core.cfg.copy(),
                             sos=core.sos.copy(), inv=ps.reward_scales.copy(),
                             tire_road=base.tire_roads(times), n_steps=config.n_steps)


def model_state(ps: Any, a_center: float) -> np.ndarray:
    """The model state of a :class:`~hps_gym.half_truck.env.HalfTruckPlantState`."""
    return np.concatenate([ps.state, ps.orifice_area / a_center, ps.comfort_filter])


class HalfTruckStepModel(StepModel):
    """The smoothed control step of one half-truck episode (see the module).

    ``theta`` holds the front and the rear strut's packed parameters, the body's
    :data:`HALF_SLOTS`, the env constants of :data:`hps_gym.optimal.model.THETA_HEAD` and the
    Wk sections, so one compiled function serves every truck and payload of a plant.

    Args:
        scenario: The episode's numbers.
        smoothing: Widths of the smoothed parts.

    Raises:
        ValueError: The two struts differ in which limits exist (relief, cavitation,
            lift-off): the expressions of both struts share one structure.
    """

    nu = 2
    n_inv = 3
    road_columns = 4
    prefix = "hps_ht"

    def __init__(self, scenario: HalfTruckScenario, smoothing: Smoothing | None = None
                 ) -> None:
        from hps_gym.optimal._casadi import casadi

        self.ca = casadi()
        self.sc = scenario
        self.sm = smoothing or Smoothing()
        c = scenario.cfg
        self.nsub = int(c[hk.NSUB])
        self.n_sos = int(scenario.sos.shape[0])
        pv = np.asarray(scenario.pv, dtype=float)
        limits = [tuple(bool(np.isfinite(row[k])) for k in (ph.FR, ph.PMIN, ph.W)) for row in pv]
        if limits[0] != limits[1]:
            raise ValueError(f"the front and rear strut differ in their limits (relief, "
                             f"cavitation, lift-off): {limits[0]} and {limits[1]}")
        a_c = float(c[hk.AC])
        head = {"h": c[hk.H], "alpha": c[hk.ALPHA], "max_da": c[hk.MAXDA] / a_c,
                "log_r": c[hk.LOGR], "w_comfort": c[hk.WC], "w_travel": c[hk.WT],
                "w_tire_load": c[hk.WTIRE], "w_chatter": c[hk.WCH], "onset": c[hk.ONSET],
                "a_center": a_c}
        hp = np.asarray(scenario.hp, dtype=float)
        self.theta = np.concatenate([pv[0], pv[1], [hp[_HP[k]] for k in HALF_SLOTS],
                                     [float(head[k]) for k in THETA_HEAD],
                                     np.asarray(scenario.sos, dtype=float).ravel()])
        """The numbers of this episode, in :attr:`function`'s ``theta`` layout."""
        self.structure = (self.nsub, self.n_sos, *limits[0],
                          bool(np.isfinite(head["max_da"])))
        self._finish(head, scenario.n_states)

    @property
    def n_residuals(self) -> int:
        """Rows of ``r``: the substeps' comfort, each axle's travel, each axle's tire."""
        return self.nsub + 4

    def _split(self, th: Any) -> tuple[Any, Any, dict[str, Any], dict[str, Any], Any]:
        """(front parameters, rear parameters, body constants, env constants, Wk sections)."""
        n = ph.N_PARAMS
        body = {k: th[2 * n + i] for i, k in enumerate(HALF_SLOTS)}
        o = 2 * n + len(HALF_SLOTS)
        head = {k: th[o + i] for i, k in enumerate(THETA_HEAD)}
        o += len(THETA_HEAD)
        sos = [[th[o + 6 * s + j] for j in range(6)] for s in range(self.n_sos)]
        return th[:n], th[n:2 * n], body, head, sos

    def _acc8(self, pf: Any, pr: Any, body: Any, a_c: Any, s: list[Any], af: Any, ar: Any,
              road: tuple[Any, Any, Any, Any]) -> tuple[list[Any], tuple[Any, Any]]:
        """(accelerations of bounce, pitch, front and rear axle), (front, rear tire force
        of one side) [N], as :func:`hps_gym.half_truck.physics.accelerations`."""
        z, th, zf, zr, vz, vth, vf, vr = s
        a, b = body["a"], body["b"]
        fhf, ftf = self._forces(pf, a_c, z + a * th - zf, vz + a * vth - vf, zf, vf, af,
                                road[0], road[1])
        fhr, ftr = self._forces(pr, a_c, z - b * th - zr, vz - b * vth - vr, zr, vr, ar,
                                road[2], road[3])
        n = body["n"]
        return [n * (fhf + fhr) * body["inv_m"], n * (a * fhf - b * fhr) * body["inv_i"],
                (ftf - fhf) * pf[ph.IMA], (ftr - fhr) * pr[ph.IMA]], (ftf, ftr)

    def _symbols(self) -> tuple[Any, Any, Any, Any, Any]:
        ca = self.ca
        return (ca.SX.sym("x", self.nx), ca.SX.sym("a", 2),
                ca.SX.sym("road", 2 * self.nsub + 1, 4), ca.SX.sym("inv", 3),
                ca.SX.sym("theta", self.n_theta))

    def _step(self, xs: Any, act: Any, road: Any, inv: Any, th: Any) -> dict[str, Any]:
        ca, sm, nsub = self.ca, self.sm, self.nsub
        rate_limit = self.structure[5]
        pf, pr, body, c, sos = self._split(th)
        h = c["h"]
        ac = c["a_center"]
        s = [xs[i] for i in range(8)]
        areas = [xs[8], xs[9]]
        filt = xs[N_PHYS:]
        cmds = [ca.exp(act[k] * c["log_r"]) for k in range(2)]
        aws, aw2 = [], 0.0

        def row(m: int) -> tuple[Any, Any, Any, Any]:
            return road[m, 0], road[m, 1], road[m, 2], road[m, 3]

        for j in range(nsub):
            for k in range(2):
                d = c["alpha"] * (cmds[k] - areas[k])
                if rate_limit:
                    d = _smooth_clip(ca, d, c["max_da"], sm.rate_limit * c["max_da"])
                areas[k] = areas[k] + d
            ks, y = [], s
            for stage, (m, f) in enumerate(((2 * j, 0.0), (2 * j + 1, 0.5), (2 * j + 1, 0.5),
                                            (2 * j + 2, 1.0))):
                if stage:
                    y = [s[i] + f * h * ks[-1][i] for i in range(8)]
                acc, _ = self._acc8(pf, pr, body, ac, y, areas[0], areas[1], row(m))
                ks.append([y[4], y[5], y[6], y[7], *acc])
                if stage == 0:
                    aw, filt = self._wk(sos, filt, acc[0] + body["seat"] * acc[1])
                    aws.append(aw)
                    aw2 = aw2 + aw * aw
            s = [s[i] + h / 6 * (ks[0][i] + 2 * ks[1][i] + 2 * ks[2][i] + ks[3][i])
                 for i in range(8)]
        _, fts = self._acc8(pf, pr, body, ac, s, areas[0], areas[1], row(2 * nsub))
        z, th_, zf, zr = s[:4]
        es = []
        for x, p in ((z + body["a"] * th_ - zf, pf), (z - body["b"] * th_ - zr, pr)):
            u = ca.fmax(x / p[ph.XB], x / p[ph.XR])
            es.append(ca.fmax(0.0, (u - c["onset"]) / (1.0 - c["onset"])))
        ft = [body["n"] * f for f in fts]  # each axle's tires
        return {"x_next": ca.vertcat(*s, *areas, filt), "aws": aws, "aw2": aw2, "e": es,
                "ft": ft, "c": c}

    def _build(self) -> Any:
        ca = self.ca
        xs, act, road, inv, th = self._symbols()
        st = self._step(xs, act, road, inv, th)
        c, (ef, er), (ff, fr) = st["c"], st["e"], st["ft"]
        terms = ca.vertcat(-c["w_comfort"] * (st["aw2"] / self.nsub) * inv[0] ** 2,
                           -c["w_travel"] * 0.5 * (ef * ef + er * er),
                           -c["w_tire_load"] * 0.5 * ((ff * inv[1]) ** 2 + (fr * inv[2]) ** 2))
        return ca.Function("hps_ht_step", [xs, act, road, inv, th],
                           [st["x_next"], terms, st["aws"][-1], ca.vertcat(ff, fr)],
                           ["x", "a", "road", "inv", "theta"], ["x_next", "terms", "aw", "ft"])

    def residual_function(self) -> Any:
        """The step in least-squares form with its Jacobians (see
        :meth:`StepModel.residual_function`): the substeps' comfort rows, each axle's
        travel excess times ``sqrt(w_travel / 2)`` and tire force times
        ``sqrt(w_tire_load / 2) / F_ref``."""
        ca = self.ca
        xs, act, road, inv, th = self._symbols()
        st = self._step(xs, act, road, inv, th)
        c = st["c"]
        wc = ca.sqrt(c["w_comfort"] / self.nsub) * inv[0]
        wt, wf = ca.sqrt(0.5 * c["w_travel"]), ca.sqrt(0.5 * c["w_tire_load"])
        r = ca.vertcat(*[wc * aw for aw in st["aws"]], wt * st["e"][0], wt * st["e"][1],
                       wf * inv[1] * st["ft"][0], wf * inv[2] * st["ft"][1])
        xn = st["x_next"]
        return ca.Function("hps_ht_step_lin", [xs, act, road, inv, th],
                           [xn, r, ca.jacobian(xn, xs), ca.jacobian(xn, act),
                            ca.jacobian(r, xs), ca.jacobian(r, act)],
                           ["x", "a", "road", "inv", "theta"],
                           ["x_next", "r", "A", "B", "Cx", "Cu"])

    def chatter(self, a: Any, a_prev: Any, weight: Any = None) -> Any:
        """The chatter term of actions a (2,) after a_prev: the mean of the two valves'."""
        du = 0.5 * (np.asarray(a, float) - np.asarray(a_prev, float))
        w = self.weights["chatter"] if weight is None else weight
        return -0.5 * w * float(np.sum(du * du))

    def chatter_weight(self, theta: Any) -> Any:
        """Each valve's chatter weight inside a (symbolic) ``theta``: half the env's (the
        term is the mean of the two valves')."""
        return 0.5 * theta[2 * ph.N_PARAMS + len(HALF_SLOTS) + THETA_HEAD.index("w_chatter")]

    def simulate(self, actions: np.ndarray, x0: np.ndarray | None = None
                 ) -> tuple[np.ndarray, float]:
        """Run the smoothed model over the episode: (states (n + 1, nx), return)."""
        sc = self.sc
        x = np.zeros(self.nx) if x0 is None else np.asarray(x0, float)
        if x0 is None:
            x[8:10] = 1.0
        states, total, a_prev = [x], 0.0, np.zeros(2)
        for k, a in enumerate(np.asarray(actions, float).reshape(-1, 2)):
            a = np.clip(a, -1.0, 1.0)
            xn, terms, _, _ = self.function(x, a, sc.road_window(k), sc.inv, self.theta)
            x = np.asarray(xn).ravel()
            states.append(x)
            total += float(np.sum(np.asarray(terms))) + self.chatter(a, a_prev)
            a_prev = a
        return np.array(states), total


def _check_settings(horizon: Any, preview: Any) -> None:
    if preview not in PREVIEWS:
        raise ValueError(f"preview={preview!r} is not one of {list(PREVIEWS)}")
    if isinstance(horizon, bool) or int(horizon) != horizon or horizon < 1:
        raise ValueError(f"horizon={horizon!r} must be a positive integer (control steps)")


class HalfTruckMPC:
    """Two-valve fast MPC of one HPSHalfTruck-v0 env, with SB3's ``predict``.

    Full state (it reads ``env.unwrapped.plant_state()``); the road as :data:`PREVIEWS`
    says. The objective is the env's reward over the horizon with the episode's scales.

    Args:
        env: The single env it drives (any wrapper of HPSHalfTruck-v0).
        horizon: Prediction horizon [control steps].
        preview: One of :data:`PREVIEWS`.
        smoothing: Widths of the smoothed model.
        iterations: QP iterations per control step.
        regularisation: Levenberg-Marquardt damping of the QP.
        compiled: Evaluate the step as compiled C (cached on disk).
        problem: A :class:`GaussNewtonSQP` of the same settings to share (it is
            parametric in the truck's numbers), e.g. between the trucks of a batch.
        road_tau, road_window, road_ridge: The road's prediction beyond what is known
            (:class:`hps_gym.optimal.MPC`'s; 0 and 0 with ``preview="full"``).
    """

    def __init__(self, env: Any, horizon: int = 20, preview: str = "full",
                 smoothing: Smoothing | None = None, iterations: int = 3,
                 regularisation: float = 0.1, compiled: bool = True,
                 problem: GaussNewtonSQP | None = None, road_tau: float = 0.0,
                 road_window: int = 0, road_ridge: float = AR_RIDGE) -> None:
        _check_settings(horizon, preview)
        self.road = check_road_model(road_tau, road_window, road_ridge, preview == "full")
        base = getattr(env, "unwrapped", env)
        if not callable(getattr(base, "tire_roads", None)):
            raise ValueError("HalfTruckMPC drives one single HPSHalfTruck-v0 env; got "
                             f"{type(base).__name__}")
        self.env, self.horizon, self.preview = env, int(horizon), preview
        self.key = f"mpc_{preview}_preview" + ("_ar2" if self.road[1] else
                                               "_rate" if self.road[0] else "")
        self.label = f"MPC ({preview} preview, {self.horizon} steps" + (
            f", road AR(2) over {self.road[1]} steps)" if self.road[1] else
            f", road rate tau {self.road[0]:g} s)" if self.road[0] else ")")
        self.smoothing, self.iterations = smoothing, int(iterations)
        self.regularisation, self.compiled = float(regularisation), bool(compiled)
        self.problem: GaussNewtonSQP | None = problem
        self.step_times: list[float] = []
        self.failures = 0
        self._episode: Any = None
        self._plan: tuple[np.ndarray, np.ndarray] | None = None

    def _start_episode(self, key: Any) -> None:
        self.scenario = half_truck_scenario(self.env, extra_steps=self.horizon + 1)
        self.model = model = HalfTruckStepModel(self.scenario, self.smoothing)
        if self.problem is None or self.problem.model.structure != model.structure:
            self.problem = GaussNewtonSQP(model, self.horizon, compiled=self.compiled,
                                          iterations=self.iterations,
                                          regularisation=self.regularisation)
        self._episode, self._plan = key, None

    def _windows(self, k: int) -> np.ndarray:
        """(horizon, 2 substeps + 1, 4): the tire roads the plan assumes from step k."""
        sc = self.scenario
        m = 2 * sc.substeps
        rows = np.arange(k * m, (k + self.horizon) * m + 1)
        road = sc.tire_road[rows].copy()
        dt = self.env.unwrapped.config.dt

        def predict(col: int, row: int, n: int) -> np.ndarray:
            return predicted_rows(sc.tire_road, col, row, n, m, dt, *self.road)

        if self.preview != "full":
            road[:, 0:2] = predict(0, k * m, rows.size)
        if self.preview == "none":
            road[:, 2:4] = predict(2, k * m, rows.size)
        elif self.preview == "wheelbase":
            # known where the front axle has been: stage times up to now + the delay
            known = int(np.floor(sc.hp[hphys.DELAY] / (dt / m) + 1e-9))
            if known + 1 < rows.size:
                road[known + 1:, 2:4] = predict(2, k * m + known, rows.size - known)[1:]
        return np.stack([road[j * m:(j + 1) * m + 1] for j in range(self.horizon)])

    def _shifted_plan(self, x0: np.ndarray, windows: np.ndarray
                      ) -> tuple[np.ndarray, np.ndarray]:
        if self._plan is None:  # the model from x0 with the centre openings held
            model = self.model
            states = [x0]
            for w in windows:
                states.append(np.asarray(model.function(states[-1], np.zeros(2), w,
                                                        self.scenario.inv,
                                                        model.theta)[0]).ravel())
            return np.array(states), np.zeros(2 * self.horizon)
        states, actions = self._plan
        return (np.vstack([x0, states[2:], states[-1:]]),
                np.concatenate([actions[2:], actions[-2:]]))

    def plan(self) -> np.ndarray:
        """Optimise from the env's current state: the planned actions (horizon, 2)."""
        t0 = time.perf_counter()
        base = self.env.unwrapped
        ps = base.plant_state()
        key = (id(base.road), float(ps.reward_scales[0]))
        if ps.step == 0 or key != self._episode:
            self._start_episode(key)
        prob = self.problem
        assert prob is not None
        x0 = model_state(ps, self.scenario.a_center)
        windows = self._windows(ps.step)
        states, actions = self._shifted_plan(x0, windows)
        step = prob.step(x0, ps.last_action, np.concatenate(list(windows), axis=1),
                         self.scenario.inv, states, actions, theta=self.model.theta)
        if step.qp_success:
            self._plan = (step.states, step.actions)
        else:  # play the shifted plan; start afresh from the model's run next step
            self.failures += 1
            self._plan = None
        self.step_times.append(time.perf_counter() - t0)
        return step.actions.reshape(self.horizon, 2)

    def predict(self, observation: Any, state: Any = None, episode_start: Any = None,
                deterministic: bool = True) -> tuple[np.ndarray, Any]:
        """SB3-style prediction for the env's current step (one observation; not read:
        the state comes from the env).

        Returns:
            ``(action (2,) float32 in [-1, 1], state)``.
        """
        obs = np.asarray(observation)
        if obs.ndim != 1:
            raise ValueError(f"HalfTruckMPC.predict takes one observation (n_obs,); got shape "
                             f"{obs.shape}")
        return np.clip(self.plan()[0], -1.0, 1.0).astype(np.float32), state


class HalfTruckMPCBatch:
    """:class:`HalfTruckMPC` on every truck of a :class:`hps_gym.half_truck.core.HalfCore`
    (one QP problem shared), with a batched ``predict``.

    :meth:`bind` attaches the batch before its first ``predict`` (the evaluation's batched
    rollouts call it after their reset). The arguments are :class:`HalfTruckMPC`'s.
    """

    def __init__(self, horizon: int = 20, preview: str = "full",
                 smoothing: Smoothing | None = None, iterations: int = 3,
                 regularisation: float = 0.1, compiled: bool = True, road_tau: float = 0.0,
                 road_window: int = 0, road_ridge: float = AR_RIDGE) -> None:
        _check_settings(horizon, preview)
        self.kwargs = {"horizon": horizon, "preview": preview, "smoothing": smoothing,
                       "iterations": iterations, "regularisation": regularisation,
                       "compiled": compiled, "road_tau": road_tau, "road_window": road_window,
                       "road_ridge": road_ridge}
        self.mpcs: list[HalfTruckMPC] = []
        self.problem: GaussNewtonSQP | None = None

    def bind(self, core: Any) -> None:
        """Drive the trucks of ``core`` (a HalfCore), one MPC each."""
        self.mpcs = [HalfTruckMPC(core.view(i), **self.kwargs) for i in range(core.n)]

    def predict(self, observation: Any, state: Any = None, episode_start: Any = None,
                deterministic: bool = True) -> tuple[np.ndarray, Any]:
        """Actions (N, 2) of the N trucks bound (observations (N, n_obs); not read)."""
        obs = np.asarray(observation)
        if obs.ndim != 2 or obs.shape[0] != len(self.mpcs):
            raise ValueError(f"predict takes the observations (N, n_obs) of the {len(self.mpcs)} "
                             f"trucks bound; got shape {obs.shape}")
        out = []
        for m, o in zip(self.mpcs, obs):
            m.problem = m.problem or self.problem
            out.append(m.predict(o)[0])
            self.problem = m.problem
        return np.stack(out), state

    @property
    def step_times(self) -> list[float]:
        """Every truck's control-step wall times [s]."""
        return [t for m in self.mpcs for t in m.step_times]
