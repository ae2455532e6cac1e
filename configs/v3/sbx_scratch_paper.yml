# SBX (JAX) TD3 from scratch on the paper plant: configs/v3/sbx_paper without the law
# underneath (the same plant, roads, observation, network, noise, 3-step returns and
# 1M gradient updates at update-to-data ratio 1), so that the two runs measure what the
# residual structure buys at an equal budget of updates. The actor's output is the valve
# command itself; SBX's TD3 loss (no regulariser: there is no law to stay near).
# Validated on the paper half of the benchmark's validation split (suite_paper).
#   hps-gym train --config v3/sbx_scratch_paper --seed 0 --out runs/v3-sbx-scratch-paper-s0
HPSQuarterCar-v0:
  algo: sbx_td3
  n_timesteps: 1000000
  n_envs: 8
  vec_env: batched
  normalize: {norm_obs: true, norm_reward: false, clip_obs: 10.0}
  benchmark_env: paper
  env_kwargs:
    observation: sensors
    strut_pressure: true
  policy: MlpPolicy
  policy_kwargs: {net_arch: [64, 64], activation_fn: relu}
  hyperparameters:
    learning_rate: 1.0e-3
    buffer_size: 1000000
    learning_starts: 2000
    batch_size: 256
    tau: 0.005
    gamma: 0.98
    train_freq: 1
    gradient_steps: 8
    policy_delay: 2
    target_policy_noise: 0.1
    target_noise_clip: 0.3
    action_noise: {type: normal, sigma: 0.3}
    n_steps: 3
  eval: {freq: 50000, n_episodes_per_scenario: 1, deterministic: true, scenarios: suite_paper}
  checkpoint_freq: 100000
  seed: 0
  torch_threads: 1
