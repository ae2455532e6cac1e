"""One DAgger episode: roll the mixed policy, label every visited state with the MPC.

At every control step the teacher (:class:`hps_gym.optimal.MPC`, full state) plans from
the plant's state and gives its first action, the label. The step then plays the
teacher's action with probability ``beta`` and the student's otherwise, so the states
come from the mixture the round's schedule asks for (Ross et al., "A reduction of
imitation learning and structured prediction to no-regret online learning", 2011). The
teacher plans at every step, whoever acts, and its warm start is its own last plan
shifted by one step.

Imports neither torch nor SB3: the student is an exported numpy policy, so labelling
processes start quickly.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["EpisodeTask", "label_episode"]


@dataclass(frozen=True)
class EpisodeTask:
    """What a labelling process needs for one episode (plain, picklable data).

    Attributes:
        plant: The plant.
        axle: The strut.
        load: The payload (``"full"``, ``"empty"`` or a fraction).
        road: The road (plain mapping).
        seed: The env's reset seed.
        duration: Episode length [s].
        env_kwargs: What the student observes.
        frame_stack: Observations the student sees side by side.
        teacher: Keywords of :class:`hps_gym.optimal.MPC` (horizon, preview, solver,
            iterations, compiled).
        beta: Probability that a step plays the teacher's action.
        mix_seed: Seed of the per-step teacher-or-student draws.
        student: Folder of the exported student (None: the teacher plays every step).
    """

    plant: str
    axle: str
    load: Any
    road: dict[str, Any]
    seed: int
    duration: float
    env_kwargs: dict[str, Any]
    frame_stack: int
    teacher: dict[str, Any]
    beta: float
    mix_seed: int
    student: str | None = None


def label_episode(task: EpisodeTask) -> dict[str, Any]:
    """Run one episode of the mixed policy and label it.

    Returns:
        ``obs`` (n, frame_stack * n_obs) float32: the student's inputs (raw, stacked);
        ``label`` (n,) float32: the teacher's actions; ``teacher_played`` (n,) bool;
        ``return``: the episode's return (benchmark reward); ``mpc_p50_ms`` and
        ``mpc_p99_ms``: the teacher's whole step after the first; ``wall_s``.
    """
    import gymnasium as gym

    import hps_gym
    from hps_gym.analysis.rollout import env_kwargs
    from hps_gym.optimal import MPC

    from ..pretrained import FrameStack, load_exported

    t0 = time.perf_counter()
    kw = env_kwargs(task.plant, task.axle, task.load, task.duration, extra=task.env_kwargs)
    env = gym.make(hps_gym.ENV_ID, **kw)
    obs, _ = env.reset(seed=task.seed, options={"road": dict(task.road)})
    teacher = MPC(env, **task.teacher)
    student = load_exported(Path(task.student)) if task.student else None
    stack = FrameStack(task.frame_stack)
    rng = np.random.default_rng(task.mix_seed)
    inputs, labels, played = [], [], []
    total, done = 0.0, False
    while not done:
        x = stack(obs)
        label, _ = teacher.predict(obs)
        # the student sees every step, so its own history stays in step with ``stack``
        proposal = None if student is None else student.predict(obs)[0]
        use_teacher = proposal is None or rng.random() < task.beta
        action = label if use_teacher else proposal
        inputs.append(x)
        labels.append(float(label[0]))
        played.append(use_teacher)
        obs, reward, terminated, truncated, _ = env.step(action)
        total += float(reward)
        done = terminated or truncated
    env.close()
    steps = np.asarray(teacher.step_times[1:]) * 1e3
    return {"obs": np.asarray(inputs, np.float32), "label": np.asarray(labels, np.float32),
            "teacher_played": np.asarray(played), "return": total,
            "mpc_p50_ms": float(np.percentile(steps, 50)),
            "mpc_p99_ms": float(np.percentile(steps, 99)),
            "wall_s": time.perf_counter() - t0}
