# configs/half_truck/residual_paper_l2.yml over the committed report's best law of the
# paper plant (chosen on the validation roads, the rule of the field plant's and the quarter
# car's residual agents) instead of Skyhook per strut: Skyhook on-off per strut with its
# tuned openings (docs/evaluation/half_truck/run.json: on 0.2284, off 0.7149).
#   hps-gym train --config half_truck/residual_paper_on_off --seed 0 --out runs/ht-residual-paper-on-off-s0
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
  residual: {law: skyhook_on_off, scale: 0.5, critic_warmup: 20000, actor_l2: 0.02,
             actor_lr_factor: 0.3, gains: {on_action: 0.2284, off_action: 0.7149}}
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
