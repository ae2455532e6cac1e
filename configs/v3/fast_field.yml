# The quick recipe on the field plant: configs/v3/sbx_field.yml (residual SBX TD3 over the
# tuned hybrid law, the network seeing the sensors and the strut pressure) cut to 200k
# gradient updates at update-to-data ratio 1 (8 cars, train_freq 1, gradient_steps 8),
# a 20k critic warm-up and a validation every 25k steps. Its wall time, warm-up
# included, is each run's summary.yml; its paired comparison with the law on validation
# is scripts/residual_compare.py (docs/agents-v3.md).
#   hps-gym train --config v3/fast_field --seed 0 --out runs/v3-fast-field-s0
HPSQuarterCar-v0:
  algo: sbx_td3
  n_timesteps: 200000
  n_envs: 8
  vec_env: batched
  normalize: {norm_obs: true, norm_reward: false, clip_obs: 10.0}
  benchmark_env: field
  env_kwargs:
    observation: sensors
    strut_pressure: true
  residual: {law: hybrid, scale: 0.5, critic_warmup: 20000, actor_l2: 0.2,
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
  eval: {freq: 25000, n_episodes_per_scenario: 1, deterministic: true, scenarios: suite_field}
  checkpoint_freq: 50000
  seed: 0
  torch_threads: 1
