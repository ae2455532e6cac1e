# sb3-contrib's CrossQ from scratch on the paper plant (batch-renormalised actor and
# critics, no target networks: Bhatt et al. 2024), at configs/v3/sbx_scratch_paper's
# setting (plant, roads, observation, 64-64 networks, update-to-data ratio 1, 3-step
# returns; it explores through its own entropy-tuned Gaussian policy) and CrossQ's
# policy delay 3. The update-rate benchmark times it beside SB3's and SBX's TD3
# (scripts/update_rate.py; docs/agents-v3.md).
#   hps-gym train --config v3/crossq_paper --seed 0 --out runs/v3-crossq-paper-s0
HPSQuarterCar-v0:
  algo: crossq
  n_timesteps: 1000000
  n_envs: 8
  vec_env: batched
  normalize: {norm_obs: true, norm_reward: false, clip_obs: 10.0}
  benchmark_env: paper
  env_kwargs:
    observation: sensors
    strut_pressure: true
  policy: MlpPolicy
  policy_kwargs: {net_arch: {pi: [64, 64], qf: [64, 64]}, activation_fn: relu}
  hyperparameters:
    learning_rate: 1.0e-3
    buffer_size: 1000000
    learning_starts: 2000
    batch_size: 256
    gamma: 0.98
    train_freq: 1
    gradient_steps: 8
    policy_delay: 3
    n_steps: 3
  eval: {freq: 50000, n_episodes_per_scenario: 1, deterministic: true, scenarios: suite_paper}
  checkpoint_freq: 100000
  seed: 0
  torch_threads: 1
