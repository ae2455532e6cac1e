"""Loading a config: a file (by path or name) or data, then overrides, then validation."""

from __future__ import annotations

import copy
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from .files import config_path, read_config
from .overrides import apply_override, parse_override
from .schema import ENV_ID, ConfigError, TrainConfig
from .validate import validate


def load_config(path: str | Path | None = None, overrides: list[str] | tuple[str, ...] = (),
                data: Mapping[str, Any] | None = None, env_id: str = ENV_ID,
                **changes: Any) -> TrainConfig:
    """Load, override and validate a training config.

    Args:
        path: A YAML file keyed by env id, or the name of a shipped config
            (``"ppo"``: see :func:`~agents.config.files.config_path`); None with
            ``data``.
        overrides: ``key=value`` strings (dotted keys), applied in order.
        data: The env id entry as a mapping (instead of a file).
        env_id: The env of ``data`` (a file names its own).
        **changes: Top-level keys to set last (e.g. ``seed=3``).

    Returns:
        The validated config.

    Raises:
        ConfigError: an unknown key (named) or an invalid value.
    """
    if data is None:
        if path is None:
            raise ConfigError("give a config file or data")
        env_id, data = read_config(config_path(path))
    entry = copy.deepcopy(dict(data))
    for text in overrides:
        apply_override(entry, *parse_override(text))
    for key, value in changes.items():
        if value is not None:
            apply_override(entry, [key], value)
    return validate(entry, env_id)
