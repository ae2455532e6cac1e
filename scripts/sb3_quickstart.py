"""Plain Stable-Baselines3 on the benchmark's training env: the README's quickstart.

SB3's own tools only (``make_vec_env``, ``VecNormalize``, PPO) on
``benchmark_env_kwargs()`` (both plants, both struts, full and empty, the training roads,
the default reward), saved as a user would; then score it with the benchmark:

    python scripts/sb3_quickstart.py --out runs/ppo-quickstart   # 200k steps
    hps-gym evaluate --quick --agent runs/ppo-quickstart/model.zip
    python scripts/sb3_quickstart.py --timesteps 2048 --out /tmp/q  # a smoke run

VecNormalize is what makes it learn: the raw observations span five orders of
magnitude (deflection std about 0.02 m, axle acceleration std about 50 m/s^2).
``hps-gym evaluate`` finds the ``vecnormalize.pkl`` saved beside the zip.
"""

from __future__ import annotations

import argparse
import pickle
import sys
import time
from pathlib import Path


def train(timesteps: int, n_envs: int, seed: int) -> tuple[object, object, float]:
    """Train PPO as the README shows; returns (model, VecNormalize, env steps per second)."""
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import VecNormalize

    import hps_gym  # noqa: F401 - registers HPSQuarterCar-v0
    from hps_gym.analysis import benchmark_env_kwargs

    torch.set_num_threads(1)  # small MLPs: more threads only contend for the cores
    venv = VecNormalize(make_vec_env("HPSQuarterCar-v0", n_envs=n_envs, seed=seed,
                                     env_kwargs=benchmark_env_kwargs()),
                        gamma=0.98, clip_obs=10.0)
    model = PPO("MlpPolicy", venv, n_steps=256, batch_size=1024, n_epochs=5, gamma=0.98,
                learning_rate=3e-4, policy_kwargs={"log_std_init": -1.0}, seed=seed,
                verbose=0)
    start = time.perf_counter()
    model.learn(total_timesteps=timesteps)
    return model, venv, model.num_timesteps / (time.perf_counter() - start)


def save(model: object, venv: object, out: Path) -> Path:
    """``out/model.zip`` and ``out/vecnormalize.pkl``, each written whole or not at all."""
    from hps_gym.files import atomic_write

    with atomic_write(out / "model.zip") as fh:
        model.save(fh)
    with atomic_write(out / "vecnormalize.pkl") as fh:
        pickle.dump(venv, fh)  # what VecNormalize.save writes
    return out / "model.zip"


def main(argv: list[str] | None = None) -> int:
    """Train, save, and print the command that scores the model."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--timesteps", type=int, default=200_000)
    parser.add_argument("--n-envs", type=int, default=16)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", type=Path, default=Path("runs") / "ppo-quickstart")
    args = parser.parse_args(argv)
    model, venv, rate = train(args.timesteps, args.n_envs, args.seed)
    path = save(model, venv, args.out)
    print(f"training: {model.num_timesteps:,} env steps at {rate:.0f} steps/s "
          f"({args.n_envs} envs, DummyVecEnv, torch threads 1)")
    print(f"saved {path} and its vecnormalize.pkl; score it with:\n"
          f"  hps-gym evaluate --quick --agent {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
