"""Shipped agents: a compact, numpy-only export of a trained SB3 policy.

An exported agent is a folder with two small files:

* ``policy.npz``: the deterministic actor's layers (weights and biases), the
  observation normaliser's mean and variance, and its clip and epsilon;
* ``agent.yml``: the algorithm, the layer activations, the output transform,
  the env keywords it was trained for (``env_kwargs``), the full reward it was
  trained for (``trained_reward``: every ``RewardConfig`` field and the rate of the
  comfort filter), the resolved training config, the seed, the training budget and
  wall time, and the command that reproduces it.

Loading needs neither torch nor SB3 (so ``hps-gym evaluate`` stays light) and
no replay buffer. :class:`ExportedPolicy` has SB3's ``predict`` signature and
takes the env's *raw* observations: it normalises them exactly as VecNormalize
does, runs the actor in float32 and maps the output as SB3 does (PPO/A2C: the
Gaussian mean clipped to the action box; SAC/TD3/DDPG: the tanh-squashed
output, the box being [-1, 1]).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import yaml

from .exported_policy import ExportedPolicy, FrameStack
from .residual_policy import ResidualExportedPolicy

__all__ = ["PRETRAINED_DIR", "DEFAULT_AGENT", "ExportedPolicy", "FrameStack",
           "ResidualExportedPolicy", "available", "export_policy", "load", "load_pretrained",
           "write_exported"]

PRETRAINED_DIR = Path(__file__).resolve().parent / "pretrained"
"""Folder of the shipped agents (one sub-folder each)."""
DEFAULT_AGENT = "sensors-v2"
"""Name of the agent ``load_pretrained()`` returns."""

# --- export from SB3 --------------------------------------------------------------------


def _norm_affine(m: Any) -> tuple[np.ndarray, np.ndarray] | None:
    """``(a, b)`` with ``m(x) = a x + b`` in eval mode, for a batch-norm layer (torch's
    BatchNorm1d, or sb3-contrib's BatchRenorm1d of CrossQ: running statistics); else None."""
    stats = {"BatchNorm1d": ("running_mean", "running_var", "weight", "bias"),
             "BatchRenorm1d": ("ra_mean", "ra_var", "scale", "bias")}.get(type(m).__name__)
    if stats is None:
        return None
    mean, var = (getattr(m, k).detach().cpu().double().numpy() for k in stats[:2])
    a = 1.0 / np.sqrt(var + float(m.eps))
    if getattr(m, "affine", True):
        w, b = (getattr(m, k).detach().cpu().double().numpy() for k in stats[2:])
        return a * w, b - mean * a * w
    return a, -mean * a


def _sequential(module: Any) -> tuple[list[tuple[np.ndarray, np.ndarray]], list[str]]:
    """Linear layers and the activation after each, from a torch Sequential, a Linear or a
    list of modules. A batch-norm layer (eval mode) is folded into the next Linear."""
    import torch.nn as nn

    names = {nn.Tanh: "tanh", nn.ReLU: "relu", nn.ELU: "elu", nn.LeakyReLU: "leaky_relu",
             nn.Identity: "identity"}
    mods = list(module) if isinstance(module, (nn.Sequential, list)) else [module]
    layers: list[tuple[np.ndarray, np.ndarray]] = []
    acts: list[str] = []
    pending: tuple[np.ndarray, np.ndarray] | None = None
    for m in mods:
        affine = _norm_affine(m)
        if affine is not None:
            if pending is not None:
                affine = (affine[0] * pending[0], affine[0] * pending[1] + affine[1])
            pending = affine
        elif isinstance(m, nn.Linear):
            w = m.weight.detach().cpu().double().numpy()
            b = m.bias.detach().cpu().double().numpy()
            if pending is not None:
                w, b, pending = w * pending[0][None, :], b + w @ pending[1], None
            layers.append((w.astype(np.float32), b.astype(np.float32)))
            acts.append("identity")
        elif type(m) in names and layers and pending is None:
            acts[-1] = names[type(m)]
        else:
            raise ValueError(f"cannot export layer {m!r}")
    if pending is not None:
        raise ValueError("cannot export a network that ends in a batch-norm layer")
    return layers, acts


def _flax_actor(policy: Any) -> tuple[list[tuple[np.ndarray, np.ndarray]], list[str], str]:
    """(layers, activations, output) of an SBX TD3 actor: ``Dense_0 .. Dense_n`` with the
    policy's activation after each hidden one, tanh at the output."""
    act = getattr(policy, "activation_fn", None)
    name = getattr(act, "__name__", None)
    if not hasattr(policy, "net_arch_pi") or name not in ("relu", "tanh", "elu"):
        raise ValueError(f"cannot export the SBX policy {type(policy).__name__} "
                         f"(only TD3's actor with relu, tanh or elu; activation {act!r})")
    inner = policy.actor_state.params["params"]
    dense = sorted((k for k in inner if k.startswith("Dense_")), key=lambda k: int(k[6:]))
    layers = [(np.asarray(inner[k]["kernel"], dtype=np.float32).T.copy(),
               np.asarray(inner[k]["bias"], dtype=np.float32).copy()) for k in dense]
    acts = [name] * (len(layers) - 1) + ["identity"]
    return layers, acts, "tanh"


def actor_layers(model: Any) -> tuple[list[tuple[np.ndarray, np.ndarray]], list[str], str]:
    """(layers, activations, output) of an SB3 (or SBX TD3) model's deterministic actor."""
    from stable_baselines3.common.policies import ActorCriticPolicy

    policy = model.policy
    if hasattr(policy, "actor_state"):  # SBX: flax parameters
        return _flax_actor(policy)
    if isinstance(policy, ActorCriticPolicy):
        if getattr(policy, "use_sde", False):
            raise ValueError("gSDE policies are not exportable")
        hidden, acts = _sequential(policy.mlp_extractor.policy_net)
        head, head_acts = _sequential(policy.action_net)
        return hidden + head, acts + head_acts, "clip"
    actor = policy.actor
    if hasattr(actor, "latent_pi"):  # SAC, CrossQ: latent_pi -> mu -> tanh
        layers, acts = _sequential(list(actor.latent_pi) + [actor.mu])
        return layers, acts, "tanh"
    layers, acts = _sequential(actor.mu)  # TD3 / DDPG: mu ends with Tanh
    if acts and acts[-1] == "tanh":
        acts[-1] = "identity"
    return layers, acts, "tanh"


def export_policy(model: Any, vecnormalize: Any, out_dir: str | Path, env_kwargs: dict[str, Any],
                  meta: dict[str, Any], frame_stack: int = 1) -> Path:
    """Write ``policy.npz`` and ``agent.yml`` of a trained SB3 model into ``out_dir``.

    Args:
        model: The SB3 model.
        vecnormalize: Its VecNormalize (or None).
        out_dir: Target folder (created).
        env_kwargs: Env keywords the agent runs with (without a road).
        meta: Extra plain data for ``agent.yml`` (config, seed, timing, command).
        frame_stack: Observations the network sees side by side (the config's).

    Returns:
        The folder.
    """
    layers, acts, output = actor_layers(model)
    space = model.action_space
    norm = vecnormalize is not None and vecnormalize.norm_obs
    normaliser = None
    if norm:
        normaliser = (vecnormalize.obs_rms.mean, vecnormalize.obs_rms.var,
                      float(vecnormalize.clip_obs), float(vecnormalize.epsilon))
    return write_exported(out_dir, layers, acts, output, space.low, space.high, normaliser,
                          env_kwargs, meta, frame_stack)


def write_exported(out_dir: str | Path, layers: list[tuple[np.ndarray, np.ndarray]],
                   activations: list[str], output: str, low: np.ndarray, high: np.ndarray,
                   normaliser: tuple[np.ndarray, np.ndarray, float, float] | None,
                   env_kwargs: dict[str, Any], meta: dict[str, Any],
                   frame_stack: int = 1) -> Path:
    """Write an exported policy (``policy.npz`` and ``agent.yml``) from its numpy parts.

    Both files are written atomically; :func:`load_exported` reads them back.

    Args:
        out_dir: Target folder (created).
        layers: (weight (out, in), bias (out,)) per linear layer.
        activations: Activation name after each layer.
        output: ``"tanh"`` or ``"clip"`` (see :class:`ExportedPolicy`).
        low: Action lower bound.
        high: Action upper bound.
        normaliser: (mean, variance, clip, epsilon) of the observation normaliser, or None.
        env_kwargs: Env keywords the agent runs with (without a road).
        meta: Extra plain data for ``agent.yml``.
        frame_stack: Observations the network sees side by side.

    Returns:
        The folder.
    """
    from hps_gym.files import atomic_write

    ExportedPolicy(layers, activations, output, None, None, 10.0, 1e-8, low, high, env_kwargs)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    arrays: dict[str, np.ndarray] = {}
    for k, (w, b) in enumerate(layers):
        arrays[f"w{k}"] = np.asarray(w, np.float32)
        arrays[f"b{k}"] = np.asarray(b, np.float32)
    arrays["low"] = np.asarray(low, np.float32)
    arrays["high"] = np.asarray(high, np.float32)
    if normaliser is not None:
        arrays["obs_mean"] = np.asarray(normaliser[0], np.float64)
        arrays["obs_var"] = np.asarray(normaliser[1], np.float64)
    with atomic_write(out / "policy.npz") as fh:
        np.savez(fh, **arrays)
    info = {
        "format": 1,
        "activations": list(activations),
        "output": output,
        "normalize_obs": normaliser is not None,
        "clip_obs": float(normaliser[2]) if normaliser is not None else 10.0,
        "epsilon": float(normaliser[3]) if normaliser is not None else 1e-8,
        "frame_stack": int(frame_stack),
        "env_kwargs": env_kwargs,
        **meta,
    }
    if "trained_reward" not in info:
        from .describe import reward_record

        info["trained_reward"] = reward_record(env_kwargs.get("reward"),
                                               env_kwargs.get("dt", 0.01),
                                               env_kwargs.get("substeps", 10))
    with atomic_write(out / "agent.yml", "w") as fh:
        yaml.safe_dump(_plain(info), fh, sort_keys=False)
    return out


def _plain(x: Any) -> Any:
    """Plain YAML data (tuples -> lists, numpy scalars -> Python)."""
    if isinstance(x, dict):
        return {str(k): _plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_plain(v) for v in x]
    if isinstance(x, np.generic):
        return x.item()
    return x


# --- loading --------------------------------------------------------------------------


def load_exported(folder: str | Path) -> ExportedPolicy:
    """Load an exported agent folder (``policy.npz`` + ``agent.yml``)."""
    folder = Path(folder)
    with open(folder / "agent.yml", encoding="utf-8") as fh:
        info = yaml.safe_load(fh)
    with np.load(folder / "policy.npz") as data:
        n = len(info["activations"])
        layers = [(data[f"w{k}"], data[f"b{k}"]) for k in range(n)]
        mean = data["obs_mean"] if info["normalize_obs"] else None
        var = data["obs_var"] if info["normalize_obs"] else None
        low, high = data["low"], data["high"]
    meta = {k: v for k, v in info.items()
            if k not in ("activations", "output", "env_kwargs", "frame_stack")}
    meta["name"] = folder.parent.name if folder.name == "export" else folder.name
    args = (layers, info["activations"], info["output"], mean, var, info["clip_obs"],
            info["epsilon"], low, high, info.get("env_kwargs") or {}, meta,
            int(info.get("frame_stack", 1)))
    if info.get("residual"):
        return ResidualExportedPolicy(*args, residual=info["residual"])
    return ExportedPolicy(*args)


def load(path: str | Path) -> ExportedPolicy:
    """An exported agent from a folder: an export (``agent.yml`` + ``policy.npz``) or a
    training run folder (its ``export/``).

    Raises:
        FileNotFoundError: neither.
    """
    path = Path(path)
    for candidate in (path, path / "export"):
        if (candidate / "agent.yml").is_file():
            return load_exported(candidate)
    raise FileNotFoundError(f"{path}: no agent.yml (an exported agent or a run folder)")


def available() -> list[str]:
    """Names of the shipped agents."""
    if not PRETRAINED_DIR.is_dir():
        return []
    return sorted(p.name for p in PRETRAINED_DIR.iterdir() if (p / "agent.yml").is_file())


def load_pretrained(name: str | None = None) -> ExportedPolicy:
    """A shipped agent, ready for ``predict`` on the env's raw observations.

    Args:
        name: Sub-folder of ``agents/pretrained`` (None: :data:`DEFAULT_AGENT`, or the
            only one shipped), or a path to an exported folder or a training run
            folder (its ``export/``).

    Returns:
        The policy; ``policy.env_kwargs`` holds the env settings it was trained for.

    Raises:
        FileNotFoundError: no such agent (the message lists the shipped ones).
    """
    names = available()
    if name is None:
        name = DEFAULT_AGENT if DEFAULT_AGENT in names else (names[0] if names else DEFAULT_AGENT)
    path = Path(name)
    for candidate in (PRETRAINED_DIR / name, path, path / "export"):
        if (candidate / "agent.yml").is_file():
            return load_exported(candidate)
    raise FileNotFoundError(f"no shipped agent {name!r}; available: {names}")
