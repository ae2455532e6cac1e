"""Stable-Baselines3 glue for hps-gym (SB3 imports live here, never in ``hps_gym``).

Installed as ``hps_gym_agents``; in a checkout, the repository root on ``sys.path``
also imports this folder as ``agents`` (docs/agents.md). The modules import each
other relatively, so either name is a complete copy. Public names are imported
lazily, so the import is cheap (no torch, no SB3):

* :func:`load_pretrained` - a shipped agent with SB3's ``predict`` (numpy only);
  :func:`load` - the same from a path (an exported folder or a training run folder);
* :func:`make_sb3_vec_env`, :class:`SB3VecEnvAdapter` - the batched env as an SB3 VecEnv;
* :func:`load_config`, :func:`train` - configs and training (``hps-gym train``).
"""

from __future__ import annotations

from hps_gym._lazy import lazy_getattr

__all__ = ["ExportedPolicy", "SB3VecEnvAdapter", "available", "load", "load_config",
           "load_pretrained", "make_sb3_vec_env", "train"]

_LAZY = {
    "SB3VecEnvAdapter": f"{__name__}.vec_adapter",
    "make_sb3_vec_env": f"{__name__}.vec_adapter",
    "ExportedPolicy": f"{__name__}.pretrained",
    "available": f"{__name__}.pretrained",
    "load_pretrained": f"{__name__}.pretrained",
    "load": f"{__name__}.pretrained",
    "load_config": f"{__name__}.config",
    "train": f"{__name__}.train",
}


__getattr__ = lazy_getattr(__name__, _LAZY)


def __dir__() -> list[str]:
    return sorted(list(globals()) + __all__)
