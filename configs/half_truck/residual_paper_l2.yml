# configs/half_truck/residual_paper.yml with a tenth of its pull toward the law: actor_l2
# 0.02 instead of 0.2, everything else the same. The actor's loss is
# -Q / mean|Q| + actor_l2 mean(pi^2), so a correction of pi = 1 pays only where it raises Q
# by more than actor_l2 of mean|Q|. The wheelbase-preview law of the tuning this base comes
# from (run.json at ce3681a, as residual_paper.yml says) moves the rear valve by 0.49
# action units (pi = 0.99 at scale 0.5) and gains 4.6 points on validation (41.07 against
# 36.49), 7 % of the law's cost: less than 0.2's pull, more than 0.02's.
#   hps-gym train --config half_truck/residual_paper_l2 --seed 0 --out runs/ht-residual-paper-l2-s0
HPSHalfTruck-v0:
  algo: sbx_td3
  n_timesteps: 200000
  n_envs: 8
  vec_env: dummy
  normalize: {norm_obs: true, norm_reward: false, clip_obs: 10.0}
  benchmark_env: paper
  env_kwargs:
    wheelbase_preview: [0.03, 0.1, 0.2]
    strut_pressure: true
  residual: {law: skyhook_continuous, scale: 0.5, critic_warmup: 20000, actor_l2: 0.02,
             actor_lr_factor: 0.3, gains: {zeta: 0.9317}}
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
