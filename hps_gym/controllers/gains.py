"""The tuned gains of the classical laws: one frozen dataclass per gains section, the file.

Each law's gains are a frozen dataclass (:data:`SECTIONS`, one per section of the gains
file): their defaults (untuned textbook starting points), their closed ranges (field
metadata) and the report's gains columns (``dataclasses.asdict``) in one place.
:func:`load_gains` reads and validates a gains file (``hps_gym/data/classical_gains.yaml``
and ``classical_gains_<plant>.yaml``, written by ``scripts/tune_classical.py``).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

__all__ = ["DEFAULT_GAINS", "GAINS_PATH", "GAIN_SCHEMA", "SECTIONS", "BestPassiveGains",
           "GroundhookGains", "HybridGains", "MixedGains", "OnOffGains", "SkyhookGains",
           "gain", "gains_path", "load_gains"]

GAINS_PATH = resources.files("hps_gym") / "data" / "classical_gains.yaml"
"""The tuned gains file of the paper's plant (package data), read by controllers
constructed with defaults."""


def gains_path(plant: str = "paper") -> Any:
    """The tuned gains file (package data) of a plant: :data:`GAINS_PATH` for the paper's
    plant, ``classical_gains_<plant>.yaml`` beside it for any other."""
    if plant == "paper":
        return GAINS_PATH
    return resources.files("hps_gym") / "data" / f"classical_gains_{plant}.yaml"


def gain(default: float, low: float, high: float) -> Any:
    """A gain field: its default and the closed range [low, high] of its values."""
    return dataclasses.field(default=default, metadata={"range": (low, high)})


OPENING = (-1.0, 1.0)


@dataclass(frozen=True)
class BestPassiveGains:
    """A fixed opening per axle (and an axle-free one)."""

    action: float = gain(0.0, *OPENING)
    """Normalised opening used when no axle's is given [-]."""
    front_action: float = gain(0.0, *OPENING)
    """Opening of the front strut [-]."""
    rear_action: float = gain(0.0, *OPENING)
    """Opening of the rear strut [-]."""


@dataclass(frozen=True)
class OnOffGains:
    """The two openings of a two-state law."""

    on_action: float = gain(-1.0, *OPENING)
    """Opening of the hard ("on") state [-]."""
    off_action: float = gain(1.0, *OPENING)
    """Opening of the soft ("off") state [-]."""


@dataclass(frozen=True)
class SkyhookGains:
    """Continuous skyhook."""

    zeta: float = gain(1.0, 0.0, math.inf)
    """Skyhook coefficient as a damping ratio of the body mode, 2 sqrt(k_gas m_b) [-]."""


@dataclass(frozen=True)
class GroundhookGains:
    """Continuous groundhook."""

    zeta: float = gain(0.3, 0.0, math.inf)
    """Groundhook coefficient as a damping ratio of the wheel mode,
    2 sqrt((k_t + k_gas) m_a) [-]."""


@dataclass(frozen=True)
class HybridGains:
    """Hybrid skyhook-groundhook."""

    zeta: float = gain(1.0, 0.0, math.inf)
    """Gain as a body damping ratio [-]."""
    alpha: float = gain(0.5, 0.0, 1.0)
    """Skyhook share [-]."""


@dataclass(frozen=True)
class MixedGains:
    """Mixed skyhook-ADD: the crossover and the two openings."""

    crossover_hz: float = gain(1.0, 0.0, math.inf)
    """Crossover frequency of the one-bit frequency selector [Hz]."""
    on_action: float = gain(-1.0, *OPENING)
    """Opening of the hard state [-]."""
    off_action: float = gain(1.0, *OPENING)
    """Opening of the soft state [-]."""


SECTIONS: dict[str, type] = {
    "best_passive": BestPassiveGains,
    "skyhook_on_off": OnOffGains,
    "skyhook_continuous": SkyhookGains,
    "groundhook_on_off": OnOffGains,
    "groundhook": GroundhookGains,
    "hybrid": HybridGains,
    "add": OnOffGains,
    "mixed_sh_add": MixedGains,
}
"""Section of the gains file -> the dataclass of its gains."""

GAIN_SCHEMA: dict[str, dict[str, tuple[float, float]]] = {
    section: {f.name: f.metadata["range"] for f in dataclasses.fields(cls)}
    for section, cls in SECTIONS.items()}
"""Sections of the gains file, their keys and the closed range of each value."""

DEFAULT_GAINS: dict[str, dict[str, float]] = {
    section: dataclasses.asdict(cls()) for section, cls in SECTIONS.items()}
"""Untuned textbook starting points (used only where the gains file has no value)."""

_TOP_KEYS = ("version", "meta", "gains")


def load_gains(path: str | Path | None = None, plant: str = "paper"
               ) -> dict[str, dict[str, float]]:
    """Read and validate a gains file (PyYAML ``safe_load``).

    The file holds ``version: 1``, an informational ``meta`` mapping and a
    ``gains`` mapping of :data:`GAIN_SCHEMA` sections. Sections the file leaves
    out take :data:`DEFAULT_GAINS` (the package's file leaves out the laws
    ``scripts/tune_classical.py`` does not tune).

    Args:
        path: The YAML file; None reads the plant's package data file (:func:`gains_path`).
        plant: The plant whose file ``path=None`` reads.

    Returns:
        ``{section: {key: value}}`` for every section of :data:`GAIN_SCHEMA`.

    Raises:
        FileNotFoundError: The file does not exist (for None: a broken install).
        ValueError: An unknown section or key, a value out of range, a bad version.
    """
    if path is not None:
        return _cached_gains(Path(path))
    with resources.as_file(gains_path(plant)) as file:
        return _cached_gains(file)


def _cached_gains(file: Path) -> dict[str, dict[str, float]]:
    try:
        st = file.stat()
    except FileNotFoundError:
        raise FileNotFoundError(f"gains file {file} does not exist") from None
    key = (str(file.resolve()), st.st_mtime_ns, st.st_size)
    if key not in _GAINS_CACHE:
        _GAINS_CACHE.clear()
        _GAINS_CACHE[key] = _read_gains(file)
    return {k: dict(v) for k, v in _GAINS_CACHE[key].items()}


_GAINS_CACHE: dict[tuple[str, int, int], dict[str, dict[str, float]]] = {}


def _read_gains(file: Path) -> dict[str, dict[str, float]]:
    import yaml

    gains = {k: dict(v) for k, v in DEFAULT_GAINS.items()}
    data = yaml.safe_load(file.read_text()) or {}
    if not isinstance(data, Mapping):
        raise ValueError(f"{file}: the top level must be a mapping")
    unknown = sorted(set(data) - set(_TOP_KEYS))
    if unknown:
        raise ValueError(f"{file}: unknown top-level key(s) {unknown}; valid: {list(_TOP_KEYS)}")
    if data.get("version", 1) != 1:
        raise ValueError(f"{file}: version={data.get('version')!r} is not supported (1)")
    if not isinstance(data.get("meta", {}), Mapping):
        raise ValueError(f"{file}: 'meta' must be a mapping")
    sections = data.get("gains", {}) or {}
    if not isinstance(sections, Mapping):
        raise ValueError(f"{file}: 'gains' must be a mapping of sections")
    for section, values in sections.items():
        gains[section] = {**gains.get(section, {}), **_check_section(file, section, values)}
    return gains


def _check_section(file: Path, section: str, values: Any) -> dict[str, float]:
    if section not in GAIN_SCHEMA:
        raise ValueError(f"{file}: unknown gains section {section!r}; valid: "
                         f"{sorted(GAIN_SCHEMA)}")
    if not isinstance(values, Mapping):
        raise ValueError(f"{file}: gains.{section} must be a mapping")
    schema = GAIN_SCHEMA[section]
    out = {}
    for key, value in values.items():
        if key not in schema:
            raise ValueError(f"{file}: unknown key {key!r} in gains.{section}; valid: "
                             f"{sorted(schema)}")
        lo, hi = schema[key]
        if isinstance(value, bool) or not isinstance(value, (int, float)) \
                or not math.isfinite(value) or not lo <= value <= hi:
            raise ValueError(f"{file}: gains.{section}.{key}={value!r} must be a number in "
                             f"[{lo}, {hi}]")
        out[key] = float(value)
    return out


