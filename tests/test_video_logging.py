"""Video recording (extra ``video``), render_fps = control rate, TensorBoard (``agents``)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import hps_gym  # noqa: F401
from hps_gym.envs.vector import HPSQuarterCarVectorEnv

ROOT = Path(__file__).resolve().parents[1]
SINE = {"type": "sine", "amplitude": 0.05, "frequency": 2.0}


@pytest.mark.parametrize("dt, substeps, fps", [(0.01, 10, 100), (0.02, 20, 50),
                                               (0.004, 4, 250), (0.03, 30, 1 / 0.03)])
def test_render_fps_is_the_control_rate(dt, substeps, fps) -> None:
    env = gym.make("HPSQuarterCar-v0", dt=dt, substeps=substeps, duration=dt * 300)
    assert env.unwrapped.metadata["render_fps"] == pytest.approx(fps)
    venv = HPSQuarterCarVectorEnv(num_envs=2, dt=dt, substeps=substeps, duration=dt * 300)
    assert venv.metadata["render_fps"] == env.unwrapped.metadata["render_fps"]
    assert gym.make("HPSQuarterCar-v0").metadata["render_fps"] == 100


def test_record_video_writes_one_frame_per_step(tmp_path) -> None:
    pytest.importorskip("moviepy", reason="extra 'video' not installed")
    import imageio

    env = gym.wrappers.RecordVideo(
        gym.make("HPSQuarterCar-v0", render_mode="rgb_array", road=SINE, duration=0.5),
        video_folder=str(tmp_path), episode_trigger=lambda episode: True, disable_logger=True)
    env.reset(seed=0)
    done = False
    while not done:
        _, _, terminated, truncated, _ = env.step(np.zeros(1, np.float32))
        done = terminated or truncated
    env.close()
    (video,) = tmp_path.glob("*.mp4")
    assert video.stat().st_size > 1000
    reader = imageio.get_reader(video)
    assert reader.get_meta_data()["fps"] == pytest.approx(100)
    # the reset frame and one per step, at 100 Hz (ffmpeg may repeat the last frame)
    assert reader.count_frames() in (51, 52)
    assert reader.get_meta_data()["duration"] == pytest.approx(0.51, abs=0.011)
    frame = reader.get_data(10)
    assert frame.shape == (320, 480, 3) and frame.std() > 10  # a drawing, not a blank
    reader.close()


@pytest.mark.slow  # 36 s on 2 cores: a training run with the TensorBoard writer
def test_training_logs_to_tensorboard(tmp_path) -> None:
    pytest.importorskip("tensorboard", reason="extra 'agents' without tensorboard")
    out = tmp_path / "run"
    res = subprocess.run(
        [sys.executable, "-m", "hps_gym.cli", "train", "--config", "configs/ppo.yml",
         "--total-timesteps", "128", "--out", str(out), "--no-progress",
         "--set", "n_envs=2", "--set", "benchmark_env=false", "--set", "eval.freq=0",
         "--set", "eval.scenarios=validation_small", "--set", "hyperparameters.n_steps=64",
         "--set", "hyperparameters.batch_size=64", "--set", "hyperparameters.n_epochs=1"],
        capture_output=True, text=True, cwd=ROOT, timeout=300)
    assert res.returncode == 0, res.stderr[-3000:]
    (events,) = (out / "sb3").glob("events.out.tfevents.*")
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    acc = EventAccumulator(str(events))
    acc.Reload()
    assert "time/fps" in acc.Tags()["scalars"] and acc.Scalars("time/fps")[0].value > 0
