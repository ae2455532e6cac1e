# TD3 on the benchmark's training env (benchmark_env: both plants, both struts, full and
# empty; the training roads; the benchmark's default reward), validated on its validation
# split (eval.scenarios: suite; docs/agents.md). Off-policy: one gradient step per 16 env
# steps (train_freq 1 x 16 cars, gradient_steps 1), a budget of a few minutes on 2 cores.
#   hps-gym train --config td3 --seed 0 --out runs/td3-s0
HPSQuarterCar-v0:
  algo: td3
  n_timesteps: 100000
  n_envs: 16
  vec_env: batched
  normalize: {norm_obs: true, norm_reward: false, clip_obs: 10.0}
  env_kwargs: {observation: sensors}
  benchmark_env: true
  policy: MlpPolicy
  policy_kwargs: {net_arch: [128, 128], activation_fn: relu}
  hyperparameters:
    learning_rate: 1.0e-3
    buffer_size: 300000
    learning_starts: 2000
    batch_size: 256
    tau: 0.01
    gamma: 0.98
    train_freq: 1
    gradient_steps: 1
    policy_delay: 2
    target_policy_noise: 0.1
    target_noise_clip: 0.3
    action_noise: {type: normal, sigma: 0.2}
  eval: {freq: 25000, n_episodes_per_scenario: 1, deterministic: true, scenarios: suite}
  checkpoint_freq: 25000
  seed: 0
  torch_threads: 1
