"""Behaviour cloning: fit the student MLP to the aggregated teacher labels.

The student is the exported policy's network (:class:`agents.pretrained.ExportedPolicy`):
an observation normaliser (mean and variance of the stacked inputs, clipped at 10, as
VecNormalize), ReLU hidden layers and a tanh output in [-1, 1]. The loss is the mean
squared error between the tanh output and the teacher's action. Every round starts from
the previous round's weights and keeps round 0's normaliser, so rounds refine one network.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

import numpy as np

__all__ = ["Normaliser", "Student", "fit_student"]

CLIP_OBS = 10.0
EPSILON = 1e-8


@dataclass(frozen=True)
class Normaliser:
    """Observation normaliser: (x - mean) / sqrt(var + epsilon), clipped to +-clip.

    Attributes:
        mean: Per-input mean.
        var: Per-input variance.
        clip: Clip of the normalised inputs.
        epsilon: Variance floor.
    """

    mean: np.ndarray
    var: np.ndarray
    clip: float = CLIP_OBS
    epsilon: float = EPSILON

    @classmethod
    def of(cls, x: np.ndarray) -> Normaliser:
        """The normaliser of a dataset of inputs (n, d)."""
        x = np.asarray(x, np.float64)
        return cls(x.mean(axis=0), x.var(axis=0))

    def __call__(self, x: np.ndarray) -> np.ndarray:
        z = (np.asarray(x, np.float64) - self.mean) / np.sqrt(self.var + self.epsilon)
        return np.clip(z, -self.clip, self.clip).astype(np.float32)

    def as_tuple(self) -> tuple[np.ndarray, np.ndarray, float, float]:
        """(mean, var, clip, epsilon): :func:`agents.pretrained.write_exported`'s form."""
        return self.mean, self.var, self.clip, self.epsilon


@dataclass
class Student:
    """The student's numpy parameters.

    Attributes:
        layers: (weight (out, in), bias (out,)) per linear layer.
        normaliser: Its input normaliser.
    """

    layers: list[tuple[np.ndarray, np.ndarray]]
    normaliser: Normaliser

    @property
    def activations(self) -> list[str]:
        """ReLU after every hidden layer, none after the last (the tanh is the output)."""
        return ["relu"] * (len(self.layers) - 1) + ["identity"]

    def act(self, x: np.ndarray) -> np.ndarray:
        """Actions (n,) in [-1, 1] for stacked raw inputs (n, d), in float32 as exported."""
        h = self.normaliser(x)
        for (w, b), a in zip(self.layers, self.activations):
            h = h @ w.T + b
            if a == "relu":
                h = np.maximum(h, np.float32(0.0))
        return np.tanh(h[:, 0])


def _module(d: int, net_arch: tuple[int, ...]) -> Any:
    import torch

    mods: list[Any] = []
    width = d
    for w in net_arch:
        mods += [torch.nn.Linear(width, int(w)), torch.nn.ReLU()]
        width = int(w)
    mods.append(torch.nn.Linear(width, 1))
    return torch.nn.Sequential(*mods)


def _load(net: Any, layers: list[tuple[np.ndarray, np.ndarray]]) -> None:
    import torch

    linears = [m for m in net if isinstance(m, torch.nn.Linear)]
    with torch.no_grad():
        for m, (w, b) in zip(linears, layers):
            m.weight.copy_(torch.as_tensor(w))
            m.bias.copy_(torch.as_tensor(b))


def _layers(net: Any) -> list[tuple[np.ndarray, np.ndarray]]:
    import torch

    return [(m.weight.detach().numpy().astype(np.float32).copy(),
             m.bias.detach().numpy().astype(np.float32).copy())
            for m in net if isinstance(m, torch.nn.Linear)]


def fit_student(x: np.ndarray, y: np.ndarray, episode: np.ndarray, net_arch: tuple[int, ...],
                fit: Any, seed: int, start: Student | None = None) -> tuple[Student, dict]:
    """Fit the student to labels.

    Args:
        x: Stacked raw inputs (n, d).
        y: Teacher actions (n,) in [-1, 1].
        episode: Episode index of every sample (n,): the fit's held-out share is whole
            episodes.
        net_arch: Hidden layer widths.
        fit: The :class:`~agents.distill.config.FitConfig`.
        seed: Seed of the initial weights, the split and the batches.
        start: Start from these weights and keep their normaliser (None: a new network
            and the normaliser of ``x``).

    Returns:
        The fitted student and a record: ``train_mse``, ``heldout_mse`` (per sample),
        ``train_samples``, ``updates`` (gradient updates), ``fit_wall_s``.
    """
    import torch

    t0 = time.perf_counter()
    torch.set_num_threads(1)  # a small MLP: one thread is fastest, and robust under load
    torch.manual_seed(seed)
    rng = np.random.default_rng(seed)
    eps = np.unique(episode)
    held = rng.random(len(eps)) < fit.validation_fraction
    mask = np.isin(episode, eps[held])
    norm = start.normaliser if start is not None else Normaliser.of(x[~mask])
    z = torch.as_tensor(norm(x))
    t = torch.as_tensor(np.asarray(y, np.float32)).reshape(-1, 1)
    train = np.flatnonzero(~mask)
    net = _module(x.shape[1], tuple(net_arch))
    if start is not None:
        _load(net, start.layers)
    opt = torch.optim.Adam(net.parameters(), lr=fit.learning_rate,
                           weight_decay=fit.weight_decay)
    updates = 0
    for _ in range(fit.epochs):
        order = train[rng.permutation(len(train))]
        for i in range(0, len(order), fit.batch_size):
            idx = torch.as_tensor(order[i:i + fit.batch_size])
            loss = torch.mean((torch.tanh(net(z[idx])) - t[idx]) ** 2)
            opt.zero_grad()
            loss.backward()
            opt.step()
            updates += 1
    with torch.no_grad():
        err = (torch.tanh(net(z)) - t).pow(2).numpy().ravel()
    student = Student(_layers(net), norm)
    record = {"train_mse": float(err[~mask].mean()),
              "heldout_mse": float(err[mask].mean()) if mask.any() else float("nan"),
              "train_samples": int(len(train)), "updates": updates,
              "fit_wall_s": round(time.perf_counter() - t0, 2)}
    return student, record
