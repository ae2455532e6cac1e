# TD3 with an observation history (the last 8 observations, 80 ms) for the benchmark
# objective on randomised plants (rl-baselines3-zoo style; docs/agents-v2.md).
# One policy for both plants, both struts and any payload: 32 plants drawn per run
# (randomize: plant, axle, payload, tire stiffness, gas volume, valve lag), 2 cars each.
# Observes the truck's sensors plus the strut gas pressure (the payload monitor's
# transducer), no road preview. Validated on the benchmark's validation split (suite).
#   hps-gym train --config v2/td3_history --seed 0 --out runs/v2h-td3-s0
HPSQuarterCar-v0:
  algo: td3
  n_timesteps: 1000000
  n_envs: 64
  vec_env: batched
  normalize: {norm_obs: true, norm_reward: false, clip_obs: 10.0}
  env_kwargs:
    observation: sensors
    strut_pressure: true
    road:
      type: mixture
      weights: [0.35, 0.3, 0.35]
      roads:
        - {type: sine, frequency: {loguniform: [0.5, 5.0]}, amplitude: {uniform: [0.01, 0.05]},
           phase: {uniform: [0.0, 6.2832]}}
        - {type: half_sine, height: {uniform: [0.04, 0.08]}, length: {uniform: [0.5, 0.8]},
           speed: {uniform: [2.0, 14.0]}, start_time: {uniform: [0.5, 2.0]}, period: {uniform: [2.0, 4.0]}}
        - {type: iso8608, class: [C, D, E], speed: {uniform: [6.0, 14.0]}}
  randomize: {n_plants: 32}
  frame_stack: 8
  policy: MlpPolicy
  policy_kwargs: {net_arch: [256, 256], activation_fn: relu}
  hyperparameters:
    learning_rate: 1.0e-3
    buffer_size: 1000000
    learning_starts: 10000
    batch_size: 256
    tau: 0.005
    gamma: 0.98
    train_freq: 1
    gradient_steps: 4
    policy_delay: 2
    target_policy_noise: 0.1
    target_noise_clip: 0.3
    action_noise: {type: normal, sigma: 0.2}
  eval: {freq: 50000, n_episodes_per_scenario: 1, deterministic: true, scenarios: suite}
  checkpoint_freq: 100000
  seed: 0
  torch_threads: 1
