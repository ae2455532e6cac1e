"""The half-truck's controllers, built from their keys and gains.

Keys: ``passive`` (both valves at the paper's 7.5 mm), ``best_fixed`` (one fixed
opening per valve, gains ``front`` and ``rear``), every quarter-car law of
:data:`LAWS` on each strut (:class:`hps_gym.half_truck.controllers.PerStrut`, one gain
set for both struts and both payloads, the laws scaling it with each strut's quarter
car), and :data:`PREVIEW` - a base law per strut plus the rear valve's feed-forward from
the front axle (:class:`hps_gym.half_truck.controllers.WheelbasePreview`, gains
``gain`` and ``lookahead``). :func:`policies` turns a plant's tuning record
(:mod:`hps_gym.analysis.half_truck.tuning`) into the rows the job evaluates.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from hps_gym.analysis import tuning
from hps_gym.analysis.rollout import Policy

__all__ = ["KEYS", "LAWS", "PREVIEW", "law_label", "policies", "predictor", "preview_key"]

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


def policies(record: Mapping[str, Any]) -> list[Policy]:
    """The rows of one plant, passive first: passive, the best fixed openings, each law
    per strut with its tuned gains, and the wheelbase-preview law on the plant's best law
    (``Policy.best`` marks that law, chosen on the validation roads).

    Args:
        record: The plant's tuning record (``laws``, ``best_law``, ``fixed``, ``preview``).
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
    return out
