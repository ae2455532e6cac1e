# Residual SBX TD3 on HPSHalfTruck-v0, field plant: configs/half_truck/residual_paper.yml on
# the field plant, over the half-truck's best law there, Mixed SH-ADD per strut with the
# half-truck's tuned gains (crossover 1.4399 Hz, on -1, off +1: the valve's two end
# openings; docs/evaluation/half_truck/run.json, tuning.field.laws.mixed_sh_add, chosen on
# the training roads; checked by tests/test_half_truck_residual.py). With the law at the
# valve's end openings, a correction of scale 0.5 can move it inward only: the residual
# learns where to soften the switching. The actor's pull toward the law is
# configs/half_truck/residual_paper_l2.yml's (actor_l2 0.02; the paper plant runs both).
# Everything else is residual_paper's.
#   hps-gym train --config half_truck/residual_field --seed 0 --out runs/ht-residual-field-s0
HPSHalfTruck-v0:
  algo: sbx_td3
  n_timesteps: 200000
  n_envs: 8
  vec_env: dummy
  normalize: {norm_obs: true, norm_reward: false, clip_obs: 10.0}
  benchmark_env: field
  env_kwargs:
    wheelbase_preview: [0.03, 0.1, 0.2]
    strut_pressure: true
  residual: {law: mixed_sh_add, scale: 0.5, critic_warmup: 20000, actor_l2: 0.02,
             actor_lr_factor: 0.3,
             gains: {crossover_hz: 1.4399, on_action: -1.0, off_action: 1.0}}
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
