"""Config files: the shipped ``configs/`` folder, names to paths, reading one file.

A config is given by path or by name: a bare name (``"ppo"``, ``"search/ppo"``)
is a file shipped in the repository's ``configs/`` folder, installed as the
package ``hps_gym_agents.configs`` (:func:`config_root`, :func:`config_path`,
:func:`config_names`). A file is a mapping keyed by the env id
(:data:`~agents.config.schema.ENV_IDS`); :func:`read_config` returns it and that entry,
:func:`read_yaml` the entry of a quarter-car file.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path
from typing import Any

import yaml

from .schema import ENV_ID, ENV_IDS, ConfigError
from .values import coerce_numbers

INSTALLED_NAME = "hps_gym_agents"
"""The import name of the ``agents/`` folder in an install (wheel or editable, setup.py)."""

CONFIG_PACKAGE = f"{INSTALLED_NAME}.configs"
"""The package of the shipped config files (the repository's ``configs/``) in an install."""

CONFIG_SUFFIXES = (".yml", ".yaml")
"""Suffixes that mark a ``--config`` value as a file path rather than a name."""


def config_root() -> Path:
    """The folder of the shipped config files (the repository's ``configs/``).

    Imported as ``hps_gym_agents`` (an install), it is the package
    :data:`CONFIG_PACKAGE`, found with :mod:`importlib.resources`; imported as
    ``agents`` from a checkout, it is the folder ``configs/`` beside ``agents/`` at
    the repository root.

    Raises:
        ConfigError: the install is zipped (the files cannot be listed).
    """
    if __package__.partition(".")[0] != INSTALLED_NAME:
        return Path(__file__).resolve().parents[2] / "configs"  # agents/config/ -> root
    root = resources.files(CONFIG_PACKAGE)
    if not isinstance(root, Path):
        raise ConfigError(f"{CONFIG_PACKAGE} is not installed as files ({root!r}); config "
                          "names need an unzipped install")
    return root


def config_names(folder: str = "") -> list[str]:
    """Names of the shipped config files in ``configs/`` (or its subfolder ``folder``).

    Args:
        folder: A subfolder of ``configs/`` (``"search"``), or ``""`` for the top level.

    Returns:
        The file stems, sorted (``["ppo", "sac", "td3"]``).
    """
    root = config_root() / folder
    return sorted(p.stem for p in root.glob("*.yml")) if root.is_dir() else []


def config_path(config: str | Path, folder: str = "") -> Path:
    """The YAML file of a config given by path or by name.

    A :class:`~pathlib.Path`, a string ending in ``.yml``/``.yaml`` or naming an
    existing file is a path. Any other string is the name of a shipped file:
    ``"ppo"`` is ``configs/ppo.yml``; with ``folder="search"``, ``"ppo"`` is
    ``configs/search/ppo.yml``; a name may hold a subfolder (``"search/ppo"``).

    Args:
        config: A path or a name.
        folder: The subfolder of ``configs/`` names are looked up in.

    Returns:
        The file (not read).

    Raises:
        ConfigError: a path that does not exist, or an unknown name (listing the
            available names).
    """
    path = Path(config)
    if isinstance(config, Path) or path.suffix in CONFIG_SUFFIXES or path.is_file():
        if not path.is_file():
            raise ConfigError(f"config file {str(config)!r} does not exist; shipped configs "
                              f"by name: {config_names(folder)}")
        return path
    name = f"{folder}/{config}" if folder else str(config)
    file = config_root() / f"{name}.yml"
    if not file.is_file():
        parent = name.rpartition("/")[0]
        raise ConfigError(f"unknown config name {str(config)!r}; available: "
                          f"{config_names(parent)} (or give a YAML file path)")
    return file


def read_config(path: str | Path) -> tuple[str, dict[str, Any]]:
    """Read a config file: its env id (one of :data:`~agents.config.schema.ENV_IDS`) and
    that entry (plain data).

    Raises:
        ConfigError: the file is not a mapping, has an unknown env id key (named, with
            the valid ones) or more than one, or its entry is not a mapping.
    """
    with open(path, encoding="utf-8") as fh:
        data = yaml.safe_load(fh)
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: a config file must be a mapping keyed by env id")
    unknown = sorted(set(data) - set(ENV_IDS))
    if unknown:
        raise ConfigError(f"{path}: unknown env id key(s) {unknown}; expected one of "
                          f"{list(ENV_IDS)}")
    if len(data) != 1:
        raise ConfigError(f"{path}: one env id key (one of {list(ENV_IDS)}); got "
                          f"{sorted(data) or 'none'}")
    (env_id, entry), = data.items()
    if not isinstance(entry, dict):
        raise ConfigError(f"{path}: no mapping under {env_id!r}")
    return env_id, coerce_numbers(entry)


def read_yaml(path: str | Path) -> dict[str, Any]:
    """Read a config file and return its ``HPSQuarterCar-v0`` entry (plain data).

    Raises:
        ConfigError: the file has no entry for the env id or is not a mapping.
    """
    env_id, entry = read_config(path)
    if env_id != ENV_ID:
        raise ConfigError(f"{path}: no mapping under {ENV_ID!r} (a {env_id} config)")
    return entry
