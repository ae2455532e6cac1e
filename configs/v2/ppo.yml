# PPO for the benchmark objective on randomised plants (docs/agents-v2.md); the same
# env, observation, plants and validation as v2/td3.
#   hps-gym train --config v2/ppo --seed 0 --out runs/v2-ppo-s0
HPSQuarterCar-v0:
  algo: ppo
  n_timesteps: 2000000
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
  policy: MlpPolicy
  policy_kwargs: {net_arch: [128, 128], activation_fn: tanh, log_std_init: -1.0}
  hyperparameters:
    learning_rate: 3.0e-4
    n_steps: 128
    batch_size: 512
    n_epochs: 5
    gamma: 0.98
    gae_lambda: 0.95
    clip_range: 0.2
    ent_coef: 0.0
    max_grad_norm: 0.5
  eval: {freq: 100000, n_episodes_per_scenario: 1, deterministic: true, scenarios: suite}
  checkpoint_freq: 200000
  seed: 0
  torch_threads: 1
