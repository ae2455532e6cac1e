"""The half-truck's controllers, built from their keys and gains.

Keys: ``passive`` (both valves at the paper's 7.5 mm), ``best_fixed`` (one fixed
opening per valve, gains ``front`` and ``rear``), every quarter-car law of
:data:`LAWS` on each strut (:class:`hps_gym.half_truck.controllers.PerStrut`, one gain
set for both struts and both payloads, the laws scaling it with each strut's quarter
car), and :data:`PREVIEW` - a base law per strut plus the rear valve's feed-forward from
the front axle (:class:`hps_gym.half_truck.controllers.WheelbasePreview`, gains
``gain`` and ``lookahead``). :func:`policies` turns a plant's tuning record
(:mod:`hps_gym.analysis.half_truck.tuning`) into the rows the job evaluates, with a row
``agent:<name>`` per shipped half-truck agent (:func:`agent_policy`), and for a residual
agent a row ``base:<name>``: the law it corrects, with its own gains (:func:`base_policy`).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

from hps_gym.analysis import tuning
from hps_gym.analysis.rollout import Policy

__all__ = ["AGENT_PREFIX", "BASE_PREFIX", "DEFAULT_AGENTS", "KEYS", "LAWS", "PREVIEW",
           "agent_policy", "base_policy", "law_label", "load_agent", "own_base", "policies",
           "predictor", "preview_key"]

PREVIEW = "wheelbase_preview"
"""Key of the wheelbase-preview law in :func:`predictor` (its row is
:func:`preview_key` of its base law)."""
LAWS = tuple(tuning.LAWS)
"""The quarter car's tuned laws (:data:`hps_gym.analysis.tuning.LAWS`), run per strut."""
KEYS = ("passive", "best_fixed", *LAWS, PREVIEW)
"""Every key :func:`predictor` accepts."""


def predictor(key: str, config: Any, gains: Mapping[str, Any],
              base: tuple[str, Mapping[str, float]] | None = None) -> Any:
    """The controller ``key`` (see the module) for a half-truck env or config.

    Args:
        key: One of :data:`KEYS`.
        config: The env's :class:`~hps_gym.half_truck.config.HalfTruckConfig`.
        gains: Its gains (``best_fixed``: ``front``, ``rear``; a law: the quarter car's
            gain names; :data:`PREVIEW`: ``gain``, ``lookahead``).
        base: For :data:`PREVIEW`: the base law's key and gains.

    Raises:
        KeyError: an unknown key (the message lists the valid ones).
        ValueError: :data:`PREVIEW` without ``base``.
    """
    from hps_gym.half_truck.controllers import FixedOpenings, PerStrut, WheelbasePreview

    if key == "passive":
        return FixedOpenings(0.0, 0.0)
    if key == "best_fixed":
        return FixedOpenings(gains["front"], gains["rear"])
    if key in LAWS:
        return PerStrut(key, config, **gains)
    if key == PREVIEW:
        if base is None:
            raise ValueError(f"{PREVIEW!r} needs base=(law key, law gains)")
        return WheelbasePreview(base[0], config, gain=gains["gain"],
                                lookahead=gains["lookahead"], **base[1])
    raise KeyError(f"unknown half-truck controller {key!r}; valid: {list(KEYS)}")


AGENT_PREFIX = "agent:"
"""Row key of an agent: ``agent:<name>`` (its name in ``agents.load_pretrained``)."""
BASE_PREFIX = "base:"
"""Row key of a residual agent's own base law: ``base:<name>`` (:func:`base_policy`)."""


def own_base(agent: str) -> str:
    """The row key of agent ``agent:<name>``'s own base law: ``base:<name>``."""
    return BASE_PREFIX + agent[len(AGENT_PREFIX):]


DEFAULT_AGENTS = ("half-truck-td3", "half-truck-residual-paper", "half-truck-residual-field")
"""The agents the job evaluates by default (``agents/pretrained/``): the half-truck TD3
from scratch (``configs/half_truck/td3.yml``, both plants) and the residual specialist of
each plant (``configs/half_truck/residual_*.yml``, docs/agents/half_truck/README.md)."""


def load_agent(spec: str, loaders: Sequence[Callable[[str], Any]] | None = None) -> Any:
    """A half-truck agent by name or path, through the registered agent loaders
    (:mod:`hps_gym.plugins`: the library never imports the ``agents`` package).

    Args:
        spec: A shipped agent's name (``half-truck-td3``) or an exported agent's folder.
        loaders: ``load(spec) -> object with predict`` (default: the registered ones).

    Raises:
        ValueError: no loader could load it, or it was not trained on HPSHalfTruck-v0 (its
            ``meta["env_id"]``).
    """
    from hps_gym.analysis.candidates import CandidateError, _loaders

    errors = []
    for load in (_loaders() if loaders is None else loaders):
        try:
            agent = load(spec)
        except Exception as err:  # noqa: BLE001 - the next loader may know the agent
            errors.append(f"{type(err).__name__}: {err}")
            continue
        env_id = (getattr(agent, "meta", None) or {}).get("env_id")
        if env_id != "HPSHalfTruck-v0":
            raise ValueError(f"agent {spec!r} was not trained on HPSHalfTruck-v0 (env_id "
                             f"{env_id!r})")
        return agent
    raise CandidateError(f"agent {spec!r} could not be loaded: "
                         f"{'; '.join(errors) or 'no agent loader is installed'}")


def agent_policy(spec: str, loaders: Sequence[Callable[[str], Any]] | None = None) -> Policy:
    """The row of a half-truck agent (:func:`agent_rows`' first)."""
    return agent_rows(spec, loaders)[0]


def agent_rows(spec: str, loaders: Sequence[Callable[[str], Any]] | None = None
               ) -> list[Policy]:
    """The row of a half-truck agent (:func:`load_agent`): key ``agent:<name>``, its
    deterministic ``predict`` on the raw observations of an env that observes what it was
    trained to (``env_kwargs``: the agent's
    :data:`~hps_gym.analysis.half_truck.rollout.OBSERVATION_KEYS`; the reward, the truck
    and the valve are the evaluation's). An agent with ``for_env`` (a residual over a
    per-strut law) is bound to each truck it drives
    (:func:`hps_gym.analysis.candidates.bind`); one with ``plants`` (a plant's specialist)
    has rows on those plants only (:func:`policies`). A residual agent's second row is its
    base (:func:`base_policy`).

    Args:
        spec: A shipped agent's name or an exported agent's folder.
        loaders: As :func:`load_agent`'s.
    """
    from hps_gym.analysis.candidates import bind
    from hps_gym.analysis.half_truck.rollout import OBSERVATION_KEYS

    agent = load_agent(spec, loaders)
    name = str(getattr(agent, "name", None) or Path(str(spec).rstrip("/")).name)
    meta = getattr(agent, "meta", None) or {}
    seen = {k: v for k, v in (getattr(agent, "env_kwargs", None) or {}).items()
            if k in OBSERVATION_KEYS}
    what = "; ".join(f"{k} {v}" for k, v in seen.items())
    label = f"Agent {name} ({str(meta.get('algo', 'agent')).upper()})"
    plants = getattr(agent, "plants", None)
    plants = tuple(plants) if plants is not None else None
    knows = "each strut's six sensors and the pitch rate" + (f"; {what}" if what else "")
    phrase = getattr(getattr(agent, "law", None), "phrase", None)
    if phrase is not None:
        knows += f"; {phrase}"
    row = Policy(f"{AGENT_PREFIX}{name}", label, lambda config: bind(agent, config),
                 env_kwargs=seen, knows=knows, kind="agent", gains={}, plants=plants)
    base = base_policy(agent, row)
    return [row] if base is None else [row, base]


def base_policy(agent: Any, row: Policy) -> Policy | None:
    """The law a residual agent corrects, as a row ``base:<name>`` (:func:`own_base` of the
    agent's ``row``): the agent's own law object with no correction (its gains, bound to
    each truck as the agent is), observing what the agent observes and scored on the
    agent's plants; None for an agent that is no residual (no ``law`` with a ``spec``)."""
    from hps_gym.analysis.candidates import bind

    law = getattr(agent, "law", None)
    spec = getattr(law, "spec", None)
    if spec is None or getattr(law, "residual", None) is not None:
        return None
    name = row.key[len(AGENT_PREFIX):]
    return Policy(own_base(row.key), f"{law.base.label}, the base of {name}",
                  lambda config: bind(law, config), env_kwargs=dict(row.env_kwargs),
                  knows=f"as {name}'s law", kind="law", gains=dict(spec["gains"]),
                  plants=row.plants)


def preview_key(base: str) -> str:
    """The row key of the wheelbase-preview law on ``base``."""
    return f"{base}_{PREVIEW}"


def law_label(key: str) -> str:
    """The quarter-car law's label (``hps_gym.controllers``), "per strut"."""
    from hps_gym.controllers import make_controller

    return f"{make_controller(key, {}).label} per strut"


def _policy(key: str, label: str, kind: str, gains: Mapping[str, Any], knows: str,
            base: tuple[str, Mapping[str, float]] | None = None, row: str | None = None
            ) -> Policy:
    return Policy(row or key, label, lambda config: predictor(key, config, gains, base),
                  knows=knows, kind=kind, gains=dict(gains))


def policies(record: Mapping[str, Any], agents: Sequence[str] = (),
             loaders: Sequence[Callable[[str], Any]] | None = None) -> list[Policy]:
    """The rows of one plant, passive first: passive, the best fixed openings, each law
    per strut with its tuned gains, the wheelbase-preview law on the plant's best law
    (``Policy.best`` marks that law, chosen on the validation roads), then one row per
    agent made for the plant (:func:`agent_policy`; a specialist of another plant has
    none).

    Args:
        record: The plant's tuning record (``laws``, ``best_law``, ``fixed``, ``preview``).
        agents: Half-truck agents by name or folder (:func:`agent_policy`).
        loaders: The agent loaders (default: the registered ones).
    """
    out = [_policy("passive", "Passive (paper's 7.5 mm, both struts)", "passive", {},
                   "nothing"),
           _policy("best_fixed", "Best fixed openings (front, rear)", "fixed",
                   record["fixed"]["gains"], "nothing (one orifice per axle and plant)")]
    for key, law in record["laws"].items():
        pol = _policy(key, law_label(key), "law", law["gains"],
                      "each strut's six sensors; the plant, axle and payload")
        pol.best = key == record["best_law"]
        out.append(pol)
    pv = record["preview"]
    base = pv["base"]
    out.append(_policy(PREVIEW, f"{law_label(base)} + wheelbase preview", "law", pv["gains"],
                       "as the base law, and the front strut's deflection rate where the "
                       "rear axle will be",
                       base=(base, record["laws"][base]["gains"]), row=preview_key(base)))
    rows = [p for spec in agents for p in agent_rows(spec, loaders)]
    return out + [p for p in rows if p.plants is None or record["plant"] in p.plants]
