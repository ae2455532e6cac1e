"""Command-line overrides: ``--set key=value`` with a dotted key path.

``hyperparameters.learning_rate=1.0e-4`` or ``env_kwargs.reward.tire_load=0.5``
addresses one key; the value is parsed with ``yaml.safe_load`` (number-like
strings read as numbers) and the whole entry is validated again afterwards.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import yaml

from .schema import ConfigError, TrainConfig
from .values import coerce_numbers


def parse_override(text: str) -> tuple[list[str], Any]:
    """Split ``"a.b.c=value"`` into the key path and the value (``yaml.safe_load``).

    Raises:
        ConfigError: no ``=`` or an empty key.
    """
    if "=" not in text:
        raise ConfigError(f"--set {text!r}: expected key=value")
    key, raw = text.split("=", 1)
    path = [p for p in key.strip().split(".")]
    if not key.strip() or any(not p for p in path):
        raise ConfigError(f"--set {text!r}: empty key")
    try:
        value = yaml.safe_load(raw) if raw.strip() else None
    except yaml.YAMLError as err:
        raise ConfigError(f"--set {key}: cannot parse value {raw!r}: {err}") from None
    return path, coerce_numbers(value)


def apply_override(data: dict[str, Any], path: list[str], value: Any) -> None:
    """Set ``data[path[0]][path[1]]... = value`` in place (intermediate mappings created).

    The top-level key must be a :class:`TrainConfig` field; deeper keys are checked by
    :func:`validate` afterwards.

    Raises:
        ConfigError: unknown top-level key, or a path through a non-mapping.
    """
    top = {f.name for f in dataclasses.fields(TrainConfig)}
    if path[0] not in top:
        raise ConfigError(f"--set: unknown config key {path[0]!r}; valid: {sorted(top)}")
    node = data
    for k, part in enumerate(path[:-1]):
        nxt = node.get(part)
        if nxt is None:
            nxt = node[part] = {}
        if not isinstance(nxt, dict):
            raise ConfigError(f"--set {'.'.join(path)}: {'.'.join(path[:k + 1])} is not a "
                              "mapping")
        node = nxt
    node[path[-1]] = value
