"""Roads named by plain mappings: ``{"type": "sine", "frequency": 2.0, "amplitude": 0.05}``.

:func:`as_road` turns a mapping into a road object (each road's ``to_dict`` is
the way back); :data:`REQUIRED_KEYS` and :func:`road_keys` say which keys each
type takes and what they default to.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import fields
from typing import Any

from hps_gym.roads.base import FlatRoad, Road
from hps_gym.roads.bumps import BumpRoad
from hps_gym.roads.iso8608 import ISO8608Road
from hps_gym.roads.sine import SineRoad

_TYPES = {"flat": FlatRoad, "sine": SineRoad, "half_sine": BumpRoad, "iso8608": ISO8608Road}
_ALIASES = {"iso8608": {"class": "road_class"}, "half_sine": {"height": "amplitude"}}
REQUIRED_KEYS: dict[str, tuple[str, ...]] = {
    "flat": (), "sine": ("amplitude", "frequency"), "half_sine": ("speed",),
    "iso8608": ("class", "speed"),
}
"""Keys a road mapping must give, per type: every field the paper does not fix. The
others default to the dataclass defaults (:func:`road_keys`); a sine by wavelength needs
``amplitude``, ``wavelength`` and ``speed`` (a sine by frequency may give its ``speed``
too, which makes it a road the field tire envelopes, see :class:`SineRoad`)."""
SINE_BY_WAVELENGTH = ("amplitude", "wavelength", "speed")


def road_keys(kind: str) -> dict[str, Any]:
    """The mapping keys of road type ``kind`` with their defaults (None = required)."""
    cls = _TYPES[kind]
    back = {new: old for old, new in _ALIASES.get(kind, {}).items()}
    out: dict[str, Any] = {}
    for f in fields(cls):
        if f.name.startswith("_") or not f.init:
            continue
        key = back.get(f.name, f.name)
        out[key] = None if key in REQUIRED_KEYS[kind] else f.default
    return out


def _check_keys(kind: str, spec: Mapping[str, Any]) -> None:
    """Unknown or missing keys of a road mapping (without ``type``), naming the valid ones."""
    keys = road_keys(kind)
    required: tuple[str, ...] = REQUIRED_KEYS[kind]
    valid = set(keys)
    if kind == "sine" and "wavelength" in spec:
        required, valid = SINE_BY_WAVELENGTH, set(SINE_BY_WAVELENGTH) | {"phase"}
    optional = {k: v for k, v in keys.items() if k in valid and k not in required}
    unknown = sorted(set(spec) - valid)
    if unknown:
        raise ValueError(f"unknown key(s) {unknown} for road type {kind!r}; required: "
                         f"{list(required)}, optional (default): {optional}")
    missing = [k for k in required if k not in spec]
    if missing:
        alt = (f"; or give {list(SINE_BY_WAVELENGTH)} for a sine road by wavelength"
               if kind == "sine" and "wavelength" not in spec else "")
        raise ValueError(f"road type {kind!r} needs key(s) {missing}; required: "
                         f"{list(required)}, optional (default): {optional}{alt}")


def as_road(spec: Road | Mapping[str, Any]) -> Road:
    """A road from a road object or a plain mapping with a ``"type"`` key.

    Mapping keys are the dataclass fields of the type (``"class"`` names the
    ISO 8608 class, ``"height"`` the bump height); a sine may be given by
    ``wavelength`` and ``speed``. The keys of :data:`REQUIRED_KEYS` must be
    given; the others default as :func:`road_keys` lists.

    Raises:
        ValueError: unknown type, an unknown or missing key, or a bad value, naming it.
    """
    if isinstance(spec, Road):
        return spec
    if not isinstance(spec, Mapping):
        raise TypeError(f"a road must be a Road or a mapping, got {spec!r}")
    spec = dict(spec)
    kind = spec.pop("type", None)
    if not isinstance(kind, str) or kind not in _TYPES:
        raise ValueError(f"road type={kind!r} is not one of {list(_TYPES)}")
    _check_keys(kind, spec)
    for old, new in _ALIASES.get(kind, {}).items():
        if old in spec:
            spec[new] = spec.pop(old)
    cls = _TYPES[kind]
    if cls is SineRoad and "wavelength" in spec:
        return SineRoad.from_wavelength(spec["amplitude"], spec["wavelength"], spec["speed"],
                                        spec.get("phase", 0.0))
    return cls(**spec)
