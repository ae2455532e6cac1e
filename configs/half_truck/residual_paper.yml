# Residual SBX TD3 on HPSHalfTruck-v0, paper plant: a correction per valve to the
# half-truck's best law on that plant when it was written, Skyhook per strut with the
# half-truck's tuned gain (zeta 0.9317: docs/evaluation/half_truck/run.json as committed at
# ce3681a, tuning.paper.laws.skyhook_continuous, chosen on the training roads; its validation
# objective +36.49 is every run's step 0). The job's later run, which evaluates these agents,
# tuned the paper plant anew and picked Skyhook on-off per strut as the best law: the
# evaluation compares the agents with that (docs/agents/half_truck/README.md). The action is
# clip(skyhook(strut obs) + 0.5 pi(obs), -1, 1) per strut; the actor's last layer starts at
# zero, so the untrained agent is the law, and the critics learn the law's values (20k
# updates) before the actor moves (agents.residual_sbx, as configs/v3/fast_field.yml).
# The network sees what configs/half_truck/td3.yml's does: each strut's six sensors, the
# pitch rate, the wheelbase preview at 0.03, 0.1 and 0.2 s (what the front strut measured
# where the rear axle will be) and both strut gas pressures. The law sees its strut's
# sensors only, so what the preview is worth to the rear valve is the network's to learn;
# the yardsticks are the law and the wheelbase-preview law (its rear feed-forward tuned on
# the training roads).
# Training roads: the half-truck's (benchmark_env: paper, full and empty, 4 trucks each).
# Update-to-data ratio 1: 8 trucks, train_freq 1, gradient_steps 8. Validated on the paper
# half of the half-truck's validation roads (24 episodes).
#   hps-gym train --config half_truck/residual_paper --seed 0 --out runs/ht-residual-paper-s0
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
  residual: {law: skyhook_continuous, scale: 0.5, critic_warmup: 20000, actor_l2: 0.2,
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
