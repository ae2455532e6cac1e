# PPO on the benchmark's training env (benchmark_env: both plants, both struts, full and
# empty; the training roads; the benchmark's default reward), validated on its validation
# split (eval.scenarios: suite; docs/agents.md).
#   hps-gym train --config ppo --seed 0 --out runs/ppo-s0
HPSQuarterCar-v0:
  algo: ppo
  n_timesteps: 500000
  n_envs: 64
  vec_env: batched
  normalize: {norm_obs: true, norm_reward: true, clip_obs: 10.0}
  env_kwargs: {observation: sensors}
  benchmark_env: true
  policy: MlpPolicy
  policy_kwargs: {net_arch: {pi: [64, 64], vf: [64, 64]}, activation_fn: tanh, log_std_init: -1.0}
  hyperparameters:
    learning_rate: {schedule: linear, initial: 3.0e-4, final: 3.0e-5}
    n_steps: 128
    batch_size: 2048
    n_epochs: 5
    gamma: 0.98
    gae_lambda: 0.95
    clip_range: 0.2
    ent_coef: 0.0
    max_grad_norm: 0.5
  eval: {freq: 100000, n_episodes_per_scenario: 1, deterministic: true, scenarios: suite}
  checkpoint_freq: 100000
  seed: 0
  torch_threads: 1
