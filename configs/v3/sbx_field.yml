# Residual TD3 over the tuned hybrid skyhook-groundhook law on the field plant, with SBX
# (JAX): configs/v3/sbx_paper.yml (plant paper, law Mixed SH-ADD) moved to the field plant
# and its best law, everything else the same (observation, scale, network, noise, 3-step
# returns, actor loss, 1M gradient updates at update-to-data ratio 1: 8 cars,
# train_freq 1, gradient_steps 8, critic warm-up 50k).
# The hybrid reads each car's exact body mass, gas stiffness and orifice law (its axle and
# payload), as it does when it runs alone: the law is built per training variant, and the
# exported agent is bound to each car it drives
# (hps_gym.controllers.residual.ResidualLaw.for_env). The network sees the sensors and
# the strut pressure. Validated on the field half of the validation split (suite_field).
#   hps-gym train --config v3/sbx_field --seed 0 --out runs/v3-sbx-field-s0
HPSQuarterCar-v0:
  algo: sbx_td3
  n_timesteps: 1000000
  n_envs: 8
  vec_env: batched
  normalize: {norm_obs: true, norm_reward: false, clip_obs: 10.0}
  benchmark_env: field
  env_kwargs:
    observation: sensors
    strut_pressure: true
  residual: {law: hybrid, scale: 0.5, critic_warmup: 50000, actor_l2: 0.2,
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
  eval: {freq: 50000, n_episodes_per_scenario: 1, deterministic: true, scenarios: suite_field}
  checkpoint_freq: 100000
  seed: 0
  torch_threads: 1
