"""The distillation recipe: one YAML entry keyed by the env id, checked key by key.

A recipe states everything that makes the dataset and the student: the teacher (the
fast MPC's horizon, preview and solver), what the student observes (its env keywords
and frame stack), the roads of every DAgger round (the benchmark's training road set,
:func:`hps_gym.analysis.suite.training_scenarios`, drawn with seed ``road_seed + round``),
the mixing schedule ``beta`` (the probability that a step plays the teacher's action),
the network and its fit. The labels themselves are never committed: the recipe and its
seeds regenerate them.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from hps_gym.optimal.road_prediction import AR_RIDGE, check_road_model

from ..callbacks import OBSERVATION_KEYS
from ..config.files import config_path, read_yaml
from ..config.schema import ConfigError

__all__ = ["DistillConfig", "FitConfig", "ResidualConfig", "TeacherConfig", "load_recipe"]


@dataclass(frozen=True)
class TeacherConfig:
    """The labelling MPC (:class:`hps_gym.optimal.MPC`).

    Attributes:
        horizon: Prediction horizon [control steps].
        preview: The road over the horizon is known (else held flat).
        solver: ``"sqp"`` (the fast MPC) or ``"ipopt"``.
        iterations: QP iterations per step of the SQP.
        compiled: Evaluate the model as compiled C (built at first use and cached).
        road_tau: Without preview, the time constant [s] of the road rate's
            extrapolation (:func:`hps_gym.optimal.road_prediction.extrapolated_road`; 0: held flat,
            ``.inf``: a constant rate).
        road_window: Without preview, the control steps of road driven an AR(2)
            predictor is fitted to (:func:`hps_gym.optimal.road_prediction.ar2_road`;
            0: none).
        road_ridge: The AR(2) fit's relative ridge weight towards its prior.
    """

    horizon: int = 20
    preview: bool = True
    solver: str = "sqp"
    iterations: int = 3
    compiled: bool = True
    road_tau: float = 0.0
    road_window: int = 0
    road_ridge: float = AR_RIDGE


@dataclass(frozen=True)
class FitConfig:
    """Behaviour cloning of the aggregated labels (mean squared action error, Adam).

    Attributes:
        epochs: Passes over the aggregated dataset per round.
        batch_size: Samples per gradient update.
        learning_rate: Adam's step size.
        weight_decay: Adam's L2 weight decay.
        validation_fraction: Share of the episodes held out to report the fit's error.
    """

    epochs: int = 30
    batch_size: int = 512
    learning_rate: float = 1e-3
    weight_decay: float = 0.0
    validation_fraction: float = 0.1


@dataclass(frozen=True)
class ResidualConfig:
    """A residual student: ``action = clip(law(obs) + scale * net(obs), -1, 1)``.

    The network is fitted to the teacher's action minus the law's, divided by ``scale``
    (:mod:`hps_gym.controllers.residual`), so where the network is unsure it stays near
    the law. The law runs with its tuned gains of the recipe's one plant.

    Attributes:
        law: An observation-only law
            (:data:`hps_gym.controllers.residual.OBSERVATION_ONLY_LAWS`).
        scale: The correction's full scale [action units]; 2 reaches every opening from
            every law action, so no target is clipped.
    """

    law: str = "mixed_sh_add"
    scale: float = 2.0


@dataclass(frozen=True)
class DistillConfig:
    """A DAgger recipe (see the module docstring).

    Attributes:
        teacher: The labelling MPC.
        env_kwargs: What the student observes and commands (keys of
            :data:`agents.callbacks.OBSERVATION_KEYS`).
        frame_stack: Observations the student sees side by side (its history).
        plants: Plants the episodes run on.
        rounds: DAgger rounds (round 0 plays the teacher alone when ``beta[0]`` is 1).
        beta: Per round, the probability that a step plays the teacher's action.
        n_default: Default-distribution roads per plant, strut and load, per round.
        n_iso: ISO 8608 roads per plant, strut and load, per round.
        n_sine: Extra sine roads per plant, strut and load, per round, one in each of
            ``n_sine`` frequency strata of the training grid
            (:func:`hps_gym.analysis.suite.stratified_sine_scenarios`; 0: none).
        road_seed: Seed of round 0's training road draw; round r uses ``road_seed + r``.
        payload_fraction: Share of the episodes whose payload is drawn uniform in [0, 1]
            instead of the scenario's full or empty truck.
        duration: Episode length [s].
        net_arch: Hidden layer widths of the student (ReLU; tanh output).
        fit: The fit of every round.
        seed: Seed of the mixing draws, the payload draws and the network.
        workers: Labelling processes.
        validation_seeds: Seeds of the benchmark's validation split each round is scored on.
        residual: A residual student over a law (None: the network gives the action).
    """

    teacher: TeacherConfig = field(default_factory=TeacherConfig)
    env_kwargs: dict[str, Any] = field(default_factory=dict)
    frame_stack: int = 4
    plants: tuple[str, ...] = ("paper", "field")
    rounds: int = 4
    beta: tuple[float, ...] = (1.0, 0.5, 0.25, 0.0)
    n_default: int = 3
    n_iso: int = 2
    n_sine: int = 0
    road_seed: int = 20240
    payload_fraction: float = 0.33
    duration: float = 10.0
    net_arch: tuple[int, ...] = (128, 128)
    fit: FitConfig = field(default_factory=FitConfig)
    seed: int = 0
    workers: int = 2
    validation_seeds: int = 2
    residual: ResidualConfig | None = None

    def __post_init__(self) -> None:
        _check(self)

    def to_dict(self) -> dict[str, Any]:
        """Plain data (the resolved recipe a run folder keeps)."""
        out = asdict(self)
        for k in ("plants", "beta", "net_arch"):
            out[k] = list(out[k])
        return out


def _check(c: DistillConfig) -> None:
    from hps_gym import params

    bad = sorted(set(c.env_kwargs) - set(OBSERVATION_KEYS))
    if bad:
        raise ConfigError(f"env_kwargs: unknown key(s) {bad}; a student sets only "
                          f"{list(OBSERVATION_KEYS)}")
    if c.teacher.solver not in ("sqp", "ipopt"):
        raise ConfigError(f"teacher.solver={c.teacher.solver!r} is not one of ['sqp', 'ipopt']")
    for name in ("frame_stack", "rounds", "workers", "validation_seeds"):
        if int(getattr(c, name)) < 1:
            raise ConfigError(f"{name}={getattr(c, name)!r} must be a positive integer")
    if c.teacher.horizon < 1 or c.teacher.iterations < 1:
        raise ConfigError("teacher.horizon and teacher.iterations must be positive")
    t = c.teacher
    try:
        check_road_model(t.road_tau, t.road_window, t.road_ridge, t.preview)
    except ValueError as exc:
        raise ConfigError(f"teacher.{exc}") from None
    if len(c.beta) != c.rounds or any(not 0.0 <= b <= 1.0 for b in c.beta):
        raise ConfigError(f"beta={list(c.beta)} must hold one probability in [0, 1] per round "
                          f"(rounds={c.rounds})")
    unknown = sorted(set(c.plants) - set(params.PLANTS))
    if unknown or not c.plants:
        raise ConfigError(f"plants: unknown plant(s) {unknown}; available {list(params.PLANTS)}")
    if not 0.0 <= c.payload_fraction <= 1.0:
        raise ConfigError(f"payload_fraction={c.payload_fraction!r} must lie in [0, 1]")
    if c.n_default < 0 or c.n_iso < 0 or c.n_sine < 0 or \
            c.n_default + c.n_iso + c.n_sine == 0:
        raise ConfigError(f"n_default={c.n_default!r}, n_iso={c.n_iso!r} and "
                          f"n_sine={c.n_sine!r} must be >= 0, and not all 0")
    if not c.net_arch or any(int(w) < 1 for w in c.net_arch):
        raise ConfigError(f"net_arch={list(c.net_arch)} must be positive layer widths")
    if c.duration <= 0.0:
        raise ConfigError(f"duration={c.duration!r} must be positive [s]")
    f = c.fit
    if f.epochs < 1 or f.batch_size < 1 or f.learning_rate <= 0.0 or f.weight_decay < 0.0 \
            or not 0.0 <= f.validation_fraction < 1.0:
        raise ConfigError(f"fit={asdict(f)}: epochs and batch_size must be positive, "
                          "learning_rate > 0, weight_decay >= 0, validation_fraction in [0, 1)")
    if c.residual is not None:
        _check_residual(c.residual, c.plants)


def _check_residual(r: ResidualConfig, plants: tuple[str, ...]) -> None:
    from hps_gym.controllers.residual import OBSERVATION_ONLY_LAWS

    if r.law not in OBSERVATION_ONLY_LAWS:  # the labels are fitted with one law per plant
        raise ConfigError(f"residual.law={r.law!r} is not one of {list(OBSERVATION_ONLY_LAWS)} "
                          "(a distilled residual's law commands from the observation alone)")
    if not r.scale > 0.0:
        raise ConfigError(f"residual.scale={r.scale!r} must be positive")
    if len(plants) != 1:
        raise ConfigError(f"residual: the law runs with one plant's tuned gains; plants="
                          f"{list(plants)} must name one plant")


def _sub(cls: type, name: str, value: Any) -> Any:
    if value is None:
        return cls()
    if not isinstance(value, Mapping):
        raise ConfigError(f"{name} must be a mapping; got {value!r}")
    valid = list(cls.__dataclass_fields__)
    bad = sorted(set(value) - set(valid))
    if bad:
        raise ConfigError(f"{name}: unknown key(s) {bad}; valid keys: {valid}")
    return cls(**dict(value))


def recipe_from_mapping(entry: Mapping[str, Any]) -> DistillConfig:
    """A :class:`DistillConfig` from plain data (a config file's env-id entry).

    Raises:
        ConfigError: an unknown key (named, with the valid ones) or an impossible value.
    """
    valid = list(DistillConfig.__dataclass_fields__)
    bad = sorted(set(entry) - set(valid))
    if bad:
        raise ConfigError(f"unknown distillation key(s) {bad}; valid keys: {valid}")
    kw = dict(entry)
    kw["teacher"] = _sub(TeacherConfig, "teacher", kw.get("teacher"))
    kw["fit"] = _sub(FitConfig, "fit", kw.get("fit"))
    if kw.get("residual") is not None:
        kw["residual"] = _sub(ResidualConfig, "residual", kw["residual"])
    for k in ("plants", "beta", "net_arch"):
        if k in kw:
            kw[k] = tuple(kw[k])
    try:
        return DistillConfig(**kw)
    except TypeError as exc:
        raise ConfigError(str(exc)) from None


def load_recipe(config: str | Path) -> DistillConfig:
    """Read a recipe by path or by name (``"distill/mpc_preview"``: a shipped file)."""
    return recipe_from_mapping(read_yaml(config_path(config)))
