"""Every way a controller comes into the benchmark ends in one :class:`Policy`.

* a Python object with SB3's ``predict``, or a callable on batched observations
  (:func:`policy_from`);
* ``module:callable``: the same, imported by name (:func:`load_candidate`);
* anything else (a shipped agent's name, an exported folder, an SB3 ``.zip``, an
  rl-baselines3-zoo log folder): the agent loaders registered as entry points
  (:mod:`hps_gym.plugins`; this repository's agents package registers one), in turn.

A candidate with a ``plants`` attribute (a tuple of plant names) is a specialist of those
plants: the main job scores it there only. A candidate with a ``for_env(env)`` method is
bound to each env it drives (``make`` calls it once per vector env), as a classical law is
built for each env: a residual agent over a law that reads the car's parameters uses it.

What a candidate observes (the env keywords ``observation``, ``preview``,
``strut_pressure``) is read from the candidate (its ``env_kwargs``, from its files) or
must be given (``env_kwargs=``); it is never guessed. A candidate that cannot be loaded
raises :class:`CandidateError`, which says what was looked for; nothing is skipped.
"""

from __future__ import annotations

import importlib
import re
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from hps_gym.analysis.rollout import Policy

__all__ = ["CandidateError", "bind", "load_candidate", "policy_from"]

CALLABLE_SPEC = re.compile(r"^[A-Za-z_][\w.]*:[A-Za-z_]\w*$")
"""``package.module:name``: a Python policy to import."""
OBSERVATION_KEYS = ("observation", "preview", "strut_pressure")
"""The env keywords that set what a controller sees (the rest are the scenario's)."""


class CandidateError(ValueError):
    """A controller that cannot be scored: the message says what was looked for."""


class _Callable:
    """SB3's ``predict`` around a function of a batch of observations (N, n_obs)."""

    def __init__(self, fn: Callable[[np.ndarray], Any]) -> None:
        self.fn = fn

    def predict(self, observation: Any, state: Any = None, episode_start: Any = None,
                deterministic: bool = True) -> tuple[np.ndarray, Any]:
        obs = np.asarray(observation, dtype=np.float32)
        batch = obs.reshape(1, -1) if obs.ndim == 1 else obs
        act = np.asarray(self.fn(batch), dtype=np.float32).reshape(batch.shape[0], -1)
        if act.shape[1] != 1 or not np.all(np.isfinite(act)):
            raise CandidateError(f"the policy returned actions of shape {act.shape} (finite "
                                 "values of shape (N, 1) expected for N observations)")
        return (act[0] if obs.ndim == 1 else act), state


def _fresh(policy: Any) -> Any:
    """The policy with its observation history (if it keeps one) forgotten: every group
    of episodes starts from rest."""
    reset = getattr(policy, "reset", None)
    if callable(reset):
        reset()
    return policy


def _knows(obj: Any, kwargs: Mapping[str, Any]) -> tuple[str, bool]:
    """(``knows`` text, trained on randomised payloads): the candidate's own ``describe()``
    (from its files) when it has one, else what its env keywords say it observes."""
    describe = getattr(obj, "describe", None)
    if callable(describe):
        d = describe()
        return d.knows, bool(d.trained_payloads)
    sees = "full state" if kwargs.get("observation", "sensors") == "full" else "sensors"
    if kwargs.get("strut_pressure"):
        sees += " and strut pressure"
    if kwargs.get("preview"):
        sees += " and road preview"
    text = f"{sees} (from its env keywords); its training is not recorded"
    reward = kwargs.get("reward")
    if reward:
        items = ", ".join(f"{k} {v}" for k, v in dict(reward).items())
        text += f"; its env keywords name another reward ({items})"
    return text, False


def policy_from(obj: Any, name: str | None = None,
                env_kwargs: Mapping[str, Any] | None = None) -> Policy:
    """A :class:`Policy` of an object with SB3's ``predict`` or of a callable on batched
    observations (N, n_obs) -> actions (N, 1).

    Args:
        obj: The controller.
        name: Its name in the report (default: its ``name`` attribute, or its type's).
        env_kwargs: What it observes (default: its ``env_kwargs`` attribute).

    Raises:
        CandidateError: Neither ``predict`` nor callable, or it does not say what it
            observes (no ``env_kwargs`` attribute and none given).
    """
    if callable(getattr(obj, "predict", None)):
        agent = obj
    elif callable(obj):
        agent = _Callable(obj)
    else:
        raise CandidateError(f"{obj!r} has no predict and is not callable")
    kwargs = env_kwargs if env_kwargs is not None else getattr(obj, "env_kwargs", None)
    if kwargs is None:
        raise CandidateError(
            f"{name or obj!r} does not say what it observes: give it an env_kwargs attribute "
            f"or pass env_kwargs (keys {list(OBSERVATION_KEYS)}; {{}} for the default "
            "sensors)")
    kwargs = dict(kwargs)
    bad = sorted(set(kwargs) - {*OBSERVATION_KEYS, "reward", "plant", "axle", "load",
                                "duration", "dt", "substeps"})
    if bad:
        raise CandidateError(f"env_kwargs {bad} do not set what a controller observes; valid: "
                             f"{list(OBSERVATION_KEYS)}")
    knows, payloads = _knows(obj, kwargs)
    label = str(name or getattr(obj, "name", None) or type(obj).__name__)
    observes = {k: v for k, v in kwargs.items() if k in OBSERVATION_KEYS}
    plants = getattr(obj, "plants", None)
    return Policy(f"agent:{label}", f"agent {label}", lambda env, o=agent: _fresh(bind(o, env)),
                  env_kwargs=observes, knows=knows, kind="agent", trained_payloads=payloads,
                  plants=None if plants is None else tuple(plants))


def bind(policy: Any, env: Any) -> Any:
    """The policy for the cars of ``env``: its ``for_env(env)`` when it has one (an agent
    whose base law reads the car's parameters, as a law built for that env does), else the
    policy itself (and for ``env=None``: unbound, for a caller that binds per car)."""
    for_env = getattr(policy, "for_env", None)
    return for_env(env) if callable(for_env) and env is not None else policy


def _import(spec: str) -> Any:
    module, attr = spec.split(":")
    try:
        return getattr(importlib.import_module(module), attr)
    except (ImportError, AttributeError) as err:
        raise CandidateError(f"{spec!r}: cannot import {attr!r} from {module!r} ({err})") \
            from None


def _loaders() -> list[Callable[..., Any]]:
    from hps_gym import plugins

    out = []
    for name, load in sorted(plugins.agent_loaders().items()):
        try:
            out.append(load())
        except Exception as err:  # noqa: BLE001 - a broken plug-in is named in the error
            raise CandidateError(f"agent loader {name!r} failed to import: {err}") from err
    return out


def load_candidate(spec: str | Path, vecnormalize: str | Path | None = None,
                   env_kwargs: Mapping[str, Any] | None = None,
                   loaders: Sequence[Callable[..., Any]] | None = None) -> Policy:
    """A :class:`Policy` for any way in (see the module docstring).

    Args:
        spec: ``module:callable``, a shipped agent's name, an exported folder, an SB3
            ``.zip`` or an rl-baselines3-zoo log folder.
        vecnormalize: With a zip: its saved VecNormalize.
        env_kwargs: What the candidate observes, when its files do not say.
        loaders: ``load(spec, **options) -> object with predict`` (default: the
            registered agent loaders).

    Raises:
        CandidateError: Nothing could load it (the message names what each loader looked
            for, and what a folder must contain).
    """
    text = str(spec)
    name = Path(text.rstrip("/")).name or text
    if CALLABLE_SPEC.match(text) and not Path(text).exists():
        return policy_from(_import(text), text.split(":")[1], env_kwargs)
    loaders = _loaders() if loaders is None else list(loaders)
    if not loaders:
        raise CandidateError(f"agent {text!r}: no agent loader is installed (the agents extra "
                             "provides one: pip install -e '.[agents]'); a Python policy can "
                             "be given as module:callable")
    options = {k: v for k, v in (("vecnormalize", vecnormalize), ("env_kwargs", env_kwargs))
               if v is not None}
    errors = []
    for load in loaders:
        try:
            obj = load(text, **options)
        except Exception as err:  # noqa: BLE001 - the next loader may know the agent
            errors.append(f"{type(err).__name__}: {err}")
            continue
        if obj is not None:
            kwargs = dict(getattr(obj, "env_kwargs", None) or {})
            if env_kwargs is not None:
                kwargs.update(env_kwargs)
            return policy_from(obj, name, kwargs)
    raise CandidateError(f"agent {text!r} could not be loaded: {'; '.join(errors)}")
