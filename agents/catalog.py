"""What this package ships, for ``hps-gym list`` (entry point group ``hps_gym.catalog``).

The library finds this through the entry point declared in ``pyproject.toml``
(``[project.entry-points."hps_gym.catalog"]``), never by importing the package
by name, so ``hps_gym`` stays free of SB3 and of the name ``agents``.
"""

from __future__ import annotations

from pathlib import Path

import yaml

from .config import ConfigError, config_root
from .pretrained import PRETRAINED_DIR, available


def _agent_line(name: str) -> str:
    try:
        meta = yaml.safe_load((PRETRAINED_DIR / name / "agent.yml").read_text()) or {}
    except (OSError, yaml.YAMLError) as err:
        return f"unreadable agent.yml ({err})"
    training = meta.get("training") or {}
    steps = training.get("num_timesteps")
    best = training.get("best") or {}
    wk = (training.get("final") or {}).get("val_wk_ratio")
    parts = [str(meta.get("algo", "?")).upper(), f"seed {meta.get('seed', '?')}"]
    if meta.get("env_id"):  # a quarter-car agent's file names no env
        parts.insert(0, str(meta["env_id"]))
    if steps:
        parts.append(f"{steps:,} steps")
    if best.get("val_objective") is not None:
        parts.append(f"validation objective {best['val_objective']:+.1f} % vs passive")
    elif wk is not None:
        parts.append(f"validation Wk ratio to passive {wk:.2f}")
    return ", ".join(parts) + f"  (hps_gym_agents.load_pretrained({name!r}))"


def _config_line(path: Path, rel: str) -> str:
    try:
        data = yaml.safe_load(path.read_text()) or {}
    except (OSError, yaml.YAMLError) as err:
        return f"unreadable ({err})"
    if not isinstance(data, dict) or not data:
        return "empty"
    env_id, body = next(iter(data.items()))
    body = body if isinstance(body, dict) else {}
    if path.parent.name == "search":
        return f"Optuna search space (hps-gym tune --search {rel})"
    if path.parent.name == "zoo":
        return f"{env_id}: rl-baselines3-zoo hyperparameters (python -m rl_zoo3.train -conf ...)"
    algo = body.get("algo", path.stem)
    steps = body.get("n_timesteps")
    what = f"{env_id}: {str(algo).upper()}" + (f", {int(steps):,} steps" if steps else "")
    return what + f" (hps-gym train --config {rel})"


def entries() -> dict[str, list[tuple[str, str]]]:
    """Sections of ``hps-gym list``: the shipped agents and the training configs."""
    agents = [(name, _agent_line(name)) for name in available()]
    configs: list[tuple[str, str]] = []
    try:
        root = config_root()
    except ConfigError:  # a zipped install: no config files to list
        return {"shipped agents": agents, "configs": configs}
    for path in sorted(root.rglob("*.y*ml")):
        rel = "configs/" + path.relative_to(root).as_posix()
        configs.append((rel, _config_line(path, rel)))
    return {"shipped agents": agents, "configs": configs}
