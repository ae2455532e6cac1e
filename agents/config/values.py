"""Single plain-data values: number-like strings as numbers, integers, mappings.

YAML 1.1 reads ``3e-4`` as a string; :func:`coerce_numbers` turns such strings
into floats wherever a file or an override brings them in. :func:`integer` and
:func:`mapping` check one value for the validators, naming its key on error.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from typing import Any

from .schema import ConfigError

NUMBER = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$")
"""A decimal number as text (``3``, ``-0.5``, ``3e-4``, ``.5E+2``)."""


def coerce_numbers(value: Any) -> Any:
    """Turn number-like strings (``"3e-4"``) into floats, recursively."""
    if isinstance(value, str) and NUMBER.match(value.strip()):
        return float(value)
    if isinstance(value, list):
        return [coerce_numbers(v) for v in value]
    if isinstance(value, dict):
        return {k: coerce_numbers(v) for k, v in value.items()}
    return value


def integer(name: str, value: Any, lo: int) -> int:
    """Check that ``value`` is an integer of at least ``lo`` (a whole float counts).

    Args:
        name: The key, for the message (``"eval.freq"``).
        value: The value given.
        lo: The smallest value allowed.

    Returns:
        The value as an ``int``.

    Raises:
        ConfigError: not an integer (booleans are not), or below ``lo``.
    """
    if isinstance(value, float) and value.is_integer():
        value = int(value)
    if isinstance(value, bool) or not isinstance(value, int) or value < lo:
        raise ConfigError(f"{name}={value!r} must be an integer >= {lo}")
    return value


def mapping(name: str, value: Any) -> dict[str, Any]:
    """Check that ``value`` is a mapping (None counts as an empty one).

    Args:
        name: The key, for the message (``"policy_kwargs"``).
        value: The value given.

    Returns:
        A shallow copy as a ``dict``.

    Raises:
        ConfigError: neither a mapping nor None.
    """
    if value is None:
        return {}
    if not isinstance(value, Mapping):
        raise ConfigError(f"{name}={value!r} must be a mapping")
    return dict(value)
