# Residual TD3 over the tuned Mixed SH-ADD law on the paper plant: the quick recipe
# (docs/agents-v3.md). A specialist: the paper plant only (benchmark_env: paper, the
# benchmark's training roads, both struts, full and empty), the truck's sensors plus the
# strut gas pressure (the load), no preview. The action is
# clip(mixed_sh_add(obs) + 0.5 pi(obs), -1, 1); pi's last layer starts at zero (the
# untrained agent is the law), and the first 20k gradient updates train the critics only,
# on the law's own transitions (plus the exploration noise), before the actor moves.
# The actor's loss is -Q / mean|Q| + 0.2 mean(pi^2) (TD3+BC's normalisation), its learning
# rate 0.3 x the critic's; exploration noise 0.3 (0.15 in opening) so that the critics see
# the actions' effect, and 3-step returns. Without the regulariser the first run
# (docs/agents/v3/records/noreg-s0) fell from the law's +44.6 % to +39.2 % as soon as the
# actor moved. Result (3 seeds): it does not beat the law (docs/agents-v3.md).
# Update-to-data ratio 1: 8 cars, train_freq 1, gradient_steps 8 (one update per env step).
# Validated on the paper half of the benchmark's validation split (suite_paper).
#   hps-gym train --config v3/fast_paper --seed 0 --out runs/v3-fast-paper-s0
HPSQuarterCar-v0:
  algo: td3
  n_timesteps: 70000
  n_envs: 8
  vec_env: batched
  normalize: {norm_obs: true, norm_reward: false, clip_obs: 10.0}
  benchmark_env: paper
  env_kwargs:
    observation: sensors
    strut_pressure: true
  residual: {law: mixed_sh_add, scale: 0.5, critic_warmup: 20000, actor_l2: 0.2,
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
  eval: {freq: 7000, n_episodes_per_scenario: 1, deterministic: true, scenarios: suite_paper}
  checkpoint_freq: 50000
  seed: 0
  torch_threads: 1
