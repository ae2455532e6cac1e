# Residual TD3 over the tuned Mixed SH-ADD law on the paper plant, with SBX (JAX): the
# quick recipe's setting (configs/v3/fast_paper.yml: the same plant, roads, observation,
# law, scale, network, noise, 3-step returns and actor loss) at 1M gradient updates
# instead of 68k. SBX's jitted update makes about 9x SB3's updates per second on this
# machine for these 64-64 networks (docs/agents-v3.md), which is what puts 1M updates in
# a run of tens of minutes. Update-to-data ratio 1: 8 cars, train_freq 1, gradient_steps 8.
# The critic warm-up is 50k updates (20k in fast_paper: the updates are cheap here).
# Validated on the paper half of the benchmark's validation split (suite_paper).
#   hps-gym train --config v3/sbx_paper --seed 0 --out runs/v3-sbx-paper-s0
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
  residual: {law: mixed_sh_add, scale: 0.5, critic_warmup: 50000, actor_l2: 0.2,
             actor_lr_factor: 0.3}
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
