# The field plant's quick recipe (configs/v3/fast_field.yml) on the paper plant: a residual
# over the smooth, car-bound hybrid skyhook-groundhook law instead of the paper plant's
# validation-best law, the switching Mixed SH-ADD (configs/v3/fast_paper.yml). The
# hypothesis it tests: the residual learned over the hybrid on the field plant and not over
# Mixed SH-ADD on the paper plant because a correction to a smooth law is easier to learn.
# It is compared with Mixed SH-ADD, the paper plant's best law (scripts/residual_compare.py
# --law mixed_sh_add --plant paper).
#   hps-gym train --config v3/fast_paper_hybrid --seed 0 --out runs/v3-fast-paper-hybrid-s0
HPSQuarterCar-v0:
  algo: sbx_td3
  n_timesteps: 200000
  n_envs: 8
  vec_env: batched
  normalize: {norm_obs: true, norm_reward: false, clip_obs: 10.0}
  benchmark_env: paper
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
  eval: {freq: 25000, n_episodes_per_scenario: 1, deterministic: true, scenarios: suite_paper}
  checkpoint_freq: 50000
  seed: 0
  torch_threads: 1
