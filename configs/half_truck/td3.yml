# TD3 on HPSHalfTruck-v0 (issue 22), from scratch, one action per strut (front, rear).
# Training env (benchmark_env: true): the half-truck's training roads
# (hps_gym.analysis.half_truck.scenarios.training_roads: the quarter car's training
# distribution, its sines driven at 10 m/s) on both plants, full and empty (4 variants,
# 2 trucks each), the default reward (seat Wk comfort, per-axle travel and tire load).
# Validated on the half-truck's validation roads (eval.scenarios: suite = scenarios.validation,
# 24 episodes x 2 plants, the roads the best law is chosen on; never the evaluation or
# held-out roads).
# Observation (what a truck measures): each strut's six sensors and the frame's pitch
# rate (always on), the wheelbase preview at the evaluation's look-aheads 0.03, 0.1 and
# 0.2 s (what the front strut measured where the rear axle will be: its deflection rate
# and axle acceleration; a memory of the truck's own sensors, no road scanner), and both
# strut gas pressures (the payload). No road preview: a mining truck has no road scanner.
# Update-to-data ratio 0.5: 8 trucks, train_freq 1 (one step of every truck), gradient_steps
# 4, i.e. one gradient update per 2 env steps. Small 64-64 nets (actor and critics).
#   hps-gym train --config half_truck/td3 --seed 0 --out runs/half-truck-td3-s0
HPSHalfTruck-v0:
  algo: td3
  n_timesteps: 400000
  n_envs: 8
  vec_env: dummy
  normalize: {norm_obs: true, norm_reward: false, clip_obs: 10.0}
  benchmark_env: true
  env_kwargs:
    wheelbase_preview: [0.03, 0.1, 0.2]
    strut_pressure: true
  policy: MlpPolicy
  policy_kwargs: {net_arch: [64, 64], activation_fn: relu}
  hyperparameters:
    learning_rate: 1.0e-3
    buffer_size: 1000000
    learning_starts: 4000
    batch_size: 256
    tau: 0.005
    gamma: 0.98
    train_freq: 1
    gradient_steps: 4
    policy_delay: 2
    target_policy_noise: 0.1
    target_noise_clip: 0.3
    action_noise: {type: normal, sigma: 0.2}
  eval: {freq: 20000, n_episodes_per_scenario: 1, deterministic: true, scenarios: suite}
  checkpoint_freq: 50000
  seed: 0
  torch_threads: 1
