# Optuna search space for SAC on HPSQuarterCar-v0 (hps-gym tune; see docs/tuning.md).
#
#   hps-gym tune --search configs/search/sac.yml --study sac --n-trials 20      # every worker
#   hps-gym tune export --study sac --out configs/sac-tuned.yml
#
# Same format as configs/search/ppo.yml.

base: ../sac.yml

budget:
  n_timesteps: 50000
  eval.freq: 12500
  eval.scenarios: suite           # the benchmark's validation split (never the evaluation roads)
  checkpoint_freq: 1000000
  progress_bar: false
  hyperparameters.buffer_size: 50000   # SB3 allocates the whole buffer up front

objective:
  metric: val_objective           # the benchmark objective on the validation split (maximised)

sampler: {type: tpe, n_startup_trials: 6, multivariate: true}
pruner: {type: median, n_startup_trials: 4, n_warmup_steps: 25000}

groups: [algo]

space:
  algo:
    hyperparameters.learning_rate: {type: float, low: 1.0e-4, high: 3.0e-3, log: true}
    hyperparameters.batch_size: {type: categorical, choices: [128, 256, 512]}
    hyperparameters.tau: {type: categorical, choices: [0.005, 0.01, 0.02, 0.05]}
    hyperparameters.gamma: {type: categorical, choices: [0.95, 0.98, 0.99]}
    hyperparameters.learning_starts: {type: categorical, choices: [1000, 2000, 5000]}
    hyperparameters.gradient_steps: {type: categorical, choices: [1, 2, 4]}
    hyperparameters.ent_coef: {type: categorical, choices: [auto, auto_0.1, auto_0.5]}
    policy_kwargs.net_arch: {type: categorical, choices: [[64, 64], [128, 128], [256, 256]]}
  reward:
    env_kwargs.reward.tire_load: {type: float, low: 0.0, high: 1.0}
    env_kwargs.reward.travel: {type: float, low: 1.0, high: 10.0, log: true}
    env_kwargs.reward.travel_onset: {type: float, low: 0.5, high: 0.8}
    env_kwargs.reward.chatter: {type: float, low: 1.0e-3, high: 1.0, log: true}
  valve:
    env_kwargs.valve_min_diameter: {type: float, low: 3.5e-3, high: 6.0e-3}
    env_kwargs.valve_max_diameter: {type: float, low: 10.0e-3, high: 20.0e-3}
    env_kwargs.valve_tau: {type: float, low: 0.005, high: 0.03}
    env_kwargs.valve_rate: {type: float, low: 5.0, high: 40.0, log: true}
