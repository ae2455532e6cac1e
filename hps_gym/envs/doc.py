"""The documentation of HPSQuarterCar-v0 (Gymnasium's env docstring sections), shared by the
single env's and the vector env's class docstrings."""

__all__ = ["ENV_DOC"]

ENV_DOC = r"""
    ## Description

    A 2-DOF quarter car of a Caterpillar 773E-class mining dump truck with the
    hydro-pneumatic suspension (HPS) strut of Long et al. (Eqs. 1-15, with the
    errata of ``shared/paper/ERRATA.md`` resolved, physics in
    :mod:`hps_gym.physics`). The strut's gas spring and check valve are
    passive; its main orifice A_1 is a semi-active valve that the agent opens
    and closes to improve ride comfort. The paper's fixed 7.5 mm orifice is the
    action 0 of the valve's range. Gravity is balanced at static equilibrium;
    the state is measured from there. The tire can lift off; the strut has bump
    and rebound stops.

    Two plants (``plant=``): ``"paper"`` (default) is the printed model, with
    Table II's stiff point-contact tire; ``"field"`` is the machine as built:
    the 24.00R35 earthmover tires' stiffness, the road averaged over their
    contact patch (enveloping), and the rebound chamber's cavitation limit on
    compression damping (``docs/parameters.md``, ``docs/field-plant.md``). The
    payload ``load`` is ``"full"``, ``"empty"`` or a fraction in [0, 1].

    Time: the agent acts every ``dt`` = 0.01 s (100 Hz); each control step
    integrates ``substeps`` = 10 fixed RK4 steps (h = 1 ms; < 0.1 % RMS
    acceleration error against a tight solve_ivp reference). The valve
    command is held over the control step and filtered by the valve model.

    ## Action Space

    ``Box(-1, 1, (1,), float32)``: the commanded normalised opening a. It maps
    log-linearly to the orifice area between the smallest and largest opening,

        A(a) = sqrt(A_min A_max) (A_max / A_min)^(a / 2),

    with d_min = 3.75 mm (a = -1, A_min = 11.0 mm^2) and d_max = 15 mm (a = +1,
    A_max = 176.7 mm^2), so a = 0 is exactly the paper's passive 7.5 mm orifice
    (44.2 mm^2) and equal action steps are equal factors in damping force
    (F ~ 1/A^2). Finite actions outside [-1, 1] are clipped to it; a NaN or
    infinite action raises ValueError. The check valve (A_2) stays passive.

    Valve model: the area follows the command with a first-order lag
    (``valve_tau`` = 15 ms) and a rate limit (``valve_rate`` = 20 full ranges per
    second, i.e. A_min to A_max in 50 ms), applied at every RK4 substep; both can
    be switched off (``valve_tau=0``, ``valve_rate=math.inf``).

    ``action_type="discrete"`` gives ``Discrete(n)`` over ``discrete_levels``
    normalised openings (default 5: -1, -0.5, 0, 0.5, 1; index 2 is passive).

    ## Observation Space

    ``Box(-bound, bound, (n,), float32)``. Default (``observation="sensors"``),
    what a truck's sensors give:

    | Num | Observation | Unit | Bound |
    |-----|-------------|------|-------|
    | 0 | strut deflection x = z_b - z_a (compression < 0) | m | 0.5 |
    | 1 | deflection rate dx/dt | m/s | 20 |
    | 2 | body (sprung mass) acceleration | m/s^2 | 500 |
    | 3 | axle (unsprung mass) acceleration | m/s^2 | 5000 |
    | 4 | current valve opening (actual area, normalised like the action) | - | 1 |
    | 5 | estimated body velocity (leaky integral of entry 2, tau = 1 s) | m/s | 20 |

    ``observation="full"`` appends the physical state and the road:

    | Num | Observation | Unit | Bound |
    |-----|-------------|------|-------|
    | 6 | body displacement z_b | m | 2 |
    | 7 | axle displacement z_a | m | 2 |
    | 8 | body velocity | m/s | 20 |
    | 9 | axle velocity | m/s | 20 |
    | 10 | road height q | m | 2 |
    | 11 | road rate dq/dt | m/s | 50 |

    ``preview=(tau_1, ...)`` appends the road height q(t + tau_k) [m] (bound 2
    m) for each preview time tau_k [s]. ``strut_pressure=True`` appends, last,
    the strut's gas pressure p = p_0 (V_0 / V)^n [MPa] (bound 200 MPa): the
    transducer a haul truck's payload monitor reads, so a policy can see the load
    (p_0 is 2.1-10.8 MPa from empty to full; noise-free).

    Why the bounds hold: the stroke is 0.15 m to the bump stop and 0.10 m to the
    rebound stop, and the stiff stops (10 MN/m) keep the deflection within a few
    centimetres beyond them (largest seen: 0.20 m). The other bounds are at least
    2.5x the largest values seen in a random-action soak with the valve held
    closed, open and switched bang-bang, over both axles and loads, on the
    default roads, sines up to 6 Hz and 6 cm, 10 cm bumps up to 15 m/s and ISO
    8608 class C-E roads at 5-15 m/s (largest: 7.3 m/s, 200 m/s^2 body, 1070
    m/s^2 axle, 4.4 m/s; ``tests/test_env_soak.py`` checks that nothing is clipped
    there). A value beyond its bound (only on rougher custom roads) is clipped to
    it, so an observation is always inside the Box.

    Sensor noise (``sensor_noise``): Gaussian noise on entries 0-3, drawn from the
    env's ``np_random``; the velocity estimate integrates the noisy
    acceleration. Entries 4 and 6+ are noise-free.

    ## Rewards

    Ride comfort first (see :mod:`hps_gym.rewards`). The default weights are the
    benchmark objective; their rationale is in ``docs/objective.md``. Per step,

        reward = comfort + travel + tire_load + chatter + termination

    * comfort = -1.0 mean(a_w^2) / a_ref^2: a_w is the ISO 2631-1 Wk-weighted
      body acceleration from a streaming filter at the integration rate
      (coefficients from ``hps_gym.comfort.weighting_sos("Wk", substeps/dt)``,
      1 kHz by default) sampled at every RK4 step, the mean is over the control
      step's RK4 steps, and a_ref is the Wk-weighted RMS (at the same rate) of
      the *passive* strut (action 0) on the same road over a full episode.
      The passive strut therefore scores -1 per step on average on every road
      and the mean comfort term of a controller is minus its squared RMS ratio
      to passive.
    * tire_load = -0.5 (F_t / F_ref)^2: dynamic tire load (road friendliness),
      F_ref the passive RMS on the same road.
    * travel = -10.0 max(0, (u - 0.7) / 0.3)^2, u the fraction of the travel to
      the stop on that side: zero in the middle 70 % of each stroke, 1 at a stop.
    * chatter = -0.1 du^2, du the change of the commanded opening (a + 1) / 2.
    * termination = -2.0 x (steps left) on a terminating step (only with
      ``terminate_on``).

    Each term is in ``info["reward_<term>"]``; they sum to the reward. Weights,
    floors and a fixed normalisation are set by ``reward={...}``.

    ## Starting State

    Static equilibrium at rest (x = 0, all velocities 0) at t = 0, valve at the
    passive opening (a = 0), comfort filter and velocity estimate at zero. The
    randomness of an episode is its road.

    ## Episode End

    Truncation at ``duration`` = 10 s (1000 steps), by the env itself. The
    registration has no fixed ``max_episode_steps`` (``gym.spec`` shows None
    before any ``make``), so ``gym.make`` adds no ``TimeLimit``; the made env's
    ``spec.max_episode_steps`` is its own length, ``duration / dt`` of the
    keywords (1000 by default), which spec-based wrappers such as
    ``TimeAwareObservation`` read. Termination only if asked for
    with ``terminate_on``: ``"stop_hit"`` (stop force above ``stop_hit_load`` x
    m_b g) and/or ``"lift_off"`` (the tire load reaches zero).

    Roads: by default each reset draws from the paper's roads (``DEFAULT_ROADS``:
    sine roads 0.5-5 Hz, 1-5 cm, and series of half-sine bumps q0 = 0.065 m,
    L_E = 0.64 m at 2-12 m/s); ``road=...`` sets another road or distribution
    and ``reset(options={"road": ...})`` fixes the road of one episode, e.g.
    ``{"type": "sine", "frequency": 2.0, "amplitude": 0.05}``,
    ``{"type": "half_sine", "height": 0.065, "length": 0.64, "speed": 5.0}``,
    ``{"type": "iso8608", "class": "D", "speed": 10.0}`` (SI units). All
    randomness comes from ``self.np_random``.

    ## Information

    ``info`` of every step (floats, SI units): ``deflection``, ``deflection_rate``,
    ``orifice_area``, ``elastic_force``, ``damping_force``, ``stop_force``,
    ``suspension_force``, ``tire_force`` (dynamic part), ``body_acc``,
    ``axle_acc``, ``body_acc_weighted`` (the Wk-weighted body acceleration at the
    step's last RK4 step [m/s^2]), ``body_acc_weighted_ms`` (its mean square over
    the step's RK4 steps [m^2/s^4], what the comfort term scores), ``road_height``,
    ``time``, and the
    reward terms ``reward_comfort``, ``reward_travel``, ``reward_tire_load``,
    ``reward_chatter``, ``reward_termination``. ``reset`` returns the same keys
    (reward terms 0) plus ``road`` (the road as a mapping),
    ``reference_acceleration`` [m/s^2] and ``reference_tire_load`` [N] (and, with
    ``variants``, ``variant``: the car drawn for the episode).

    ``env.unwrapped.plant_state()`` returns the exact state (a frozen
    :class:`PlantState`: positions, velocities, actual and commanded orifice area,
    time, step, last action, Wk filter state and the episode's reward scales), for
    full-state controllers and analysis; the observation is what a controller on
    the truck would see.

    ## Arguments

    ``gym.make("HPSQuarterCar-v0", **kwargs)``: every field of
    :class:`hps_gym.envs.config.EnvConfig` (``axle``, ``load``, ``gas``, ``plant``,
    ``car_overrides``, ``road``, ``dt``, ``substeps``, ``duration``, ``reward``,
    ``observation``, ``preview``, ``strut_pressure``, ``velocity_filter_tau``, ``sensor_noise``,
    ``action_type``, ``discrete_levels``, ``valve_min_diameter``,
    ``valve_max_diameter``, ``valve_tau``, ``valve_rate``, ``terminate_on``,
    ``stop_hit_load``, ``variants``: car models to draw one of at every reset, so one env
    covers several plants, axles and payloads, e.g. the benchmark's training env
    ``hps_gym.analysis.benchmark_env_kwargs()``; ``env.config`` is then the episode's car,
    ``env.base_config`` the config as made), or ``config=EnvConfig(...)`` / a mapping; plus
    ``render_mode`` (``"rgb_array"`` or ``"human"``). Unknown keys and bad values
    raise ``ConfigError`` (a ValueError) naming them.

    ## Version History

    * v0: initial version (``plant``, ``strut_pressure`` added as keywords
      whose defaults keep the original env).
"""
