"""What an agent observes and what it was trained on, read from its own files.

The evaluation's ``knows`` column and the report's sentences about agents come from
here (through the ``describe`` method of a loaded policy), never from a fixed text:
the observation keywords of ``agent.yml``'s ``env_kwargs``, the resolved training
config (``config``: ``randomize`` or ``env_variants``) and the reward it was trained
for (``trained_reward``, recorded in full with the rate of its comfort filter).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

__all__ = ["Description", "describe", "reward_record"]

CURRENT_COMFORT_RATE_HZ = 1000.0
"""Rate of the reward's comfort filter at the env's defaults (substeps / dt)."""


@dataclass(frozen=True)
class Description:
    """An agent's information and training, in words.

    Attributes:
        observes: What it sees (``"sensors and strut pressure; history of 8 steps"``).
        trained_on: The plants, struts and payloads of its training.
        reward: ``"the benchmark reward"`` or ``"another reward (...)"``.
        trained_payloads: Its training randomised the payload.
        plants: The plants it was trained on.
    """

    observes: str
    trained_on: str
    reward: str
    trained_payloads: bool
    plants: tuple[str, ...]

    @property
    def knows(self) -> str:
        """The report's ``knows`` cell."""
        return f"{self.observes}; trained on {self.trained_on}; for {self.reward}"


def reward_record(reward: Mapping[str, Any] | None, dt: float = 0.01,
                  substeps: int = 10) -> dict[str, Any]:
    """The full reward an agent is trained for: every ``RewardConfig`` field, and the rate
    of the comfort filter [Hz] (``comfort_rate_hz``), for ``agent.yml``."""
    import dataclasses

    from hps_gym.rewards import RewardConfig

    out = dataclasses.asdict(RewardConfig.coerce(reward))
    out["comfort_rate_hz"] = float(substeps / dt)
    return out


def observation_text(env_kwargs: Mapping[str, Any], frame_stack: int) -> str:
    sees = "full state" if env_kwargs.get("observation") == "full" else "sensors"
    if env_kwargs.get("strut_pressure"):
        sees += " and strut pressure"
    preview = env_kwargs.get("preview") or ()
    if preview:
        sees += f" and road preview ({len(preview)} heights to {max(preview):g} s ahead)"
    if frame_stack > 1:
        sees += f"; history of {frame_stack} steps"
    return sees


def _dist(spec: Any) -> str:
    if isinstance(spec, Mapping) and len(spec) == 1:
        (kind, args), = spec.items()
        return f"{kind} {list(args)}" if isinstance(args, (list, tuple)) else f"{kind} {args}"
    if isinstance(spec, (list, tuple)):
        return ", ".join(str(v) for v in spec)
    return str(spec)


def _trained_on(env_kwargs: Mapping[str, Any], config: Mapping[str, Any],
                record: Mapping[str, Any] | None = None) -> tuple[str, bool, tuple[str, ...]]:
    from .config import RANDOMIZE_DEFAULTS

    if record:  # written by an exporter that is not the trainer (e.g. the distiller)
        return str(record["text"]), bool(record["payloads"]), tuple(record["plants"])
    rnd = config.get("randomize") or {}
    if rnd:
        r = {**RANDOMIZE_DEFAULTS, **rnd}
        plants = tuple(r["plant"]) if isinstance(r["plant"], (list, tuple)) else (r["plant"],)
        parts = [f"{r['n_plants']} randomised plants (plant {_dist(r['plant'])}; axle "
                 f"{_dist(r['axle'])}; payload {_dist(r['load'])}; tire stiffness x "
                 f"{_dist(r['tire_stiffness'])}; gas volume x {_dist(r['gas_volume'])}; "
                 f"valve lag {_dist(r['valve_tau'])} s)"]
        payloads = not isinstance(r["load"], (str, int, float))
        return parts[0], payloads, plants
    base = {**(config.get("env_kwargs") or {}), **env_kwargs}
    variants = config.get("env_variants") or [{}]
    cases = [{**base, **v} for v in variants]
    plants = tuple(dict.fromkeys(str(c.get("plant", "paper")) for c in cases))
    struts = ", ".join(dict.fromkeys(f"{c.get('axle', 'front')} {c.get('load', 'full')}"
                                     for c in cases))
    loads = {c.get("load", "full") for c in cases}
    payloads = any(not isinstance(v, str) for v in loads)
    return f"the {' and '.join(plants)} plant ({struts})", payloads, plants


def _reward(trained: Mapping[str, Any] | None, env_kwargs: Mapping[str, Any]) -> str:
    current = reward_record(None)
    if trained is None:
        trained = reward_record(env_kwargs.get("reward"))
        note = " (recorded without its comfort rate)"
    else:
        trained = dict(trained)
        note = ""
    diff = {k: v for k, v in trained.items() if k in current and current[k] != v}
    if not diff:
        return "the benchmark reward" + note
    items = ", ".join(f"comfort filter at {v:g} Hz" if k == "comfort_rate_hz" else f"{k} {v:g}"
                      if isinstance(v, float) else f"{k} {v}" for k, v in diff.items())
    return f"another reward ({items})" + note


def describe(env_kwargs: Mapping[str, Any], meta: Mapping[str, Any],
             frame_stack: int = 1) -> Description:
    """The :class:`Description` of an exported agent (its ``agent.yml``)."""
    config = meta.get("config") or {}
    trained_on, payloads, plants = _trained_on(env_kwargs, config, meta.get("trained_on"))
    return Description(observation_text(env_kwargs, frame_stack), trained_on,
                       _reward(meta.get("trained_reward"), env_kwargs), payloads, plants)
