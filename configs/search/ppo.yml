# Optuna search space for PPO on HPSQuarterCar-v0 (hps-gym tune; see docs/tuning.md).
#
#   hps-gym tune --search configs/search/ppo.yml --study ppo --n-trials 20      # every worker
#   hps-gym tune --search configs/search/ppo.yml --groups algo,reward,valve      # + env options
#   hps-gym tune leaderboard --study ppo
#   hps-gym tune export --study ppo --out configs/ppo-tuned.yml                 # full budget
#
# Keys are the dotted paths of `hps-gym train --set`; values are plain YAML (nothing is
# evaluated). Distributions: {type: float|int, low, high, log, step} or
# {type: categorical, choices: [...]} (choices may be lists or mappings).

base: ../ppo.yml                  # the training config every trial starts from

budget:                           # set on every trial (dropped again by `tune export`)
  n_timesteps: 200000
  eval.freq: 40000                # each validation is an intermediate value for the pruner
  eval.scenarios: suite           # the benchmark's validation split (never the evaluation roads)
  checkpoint_freq: 1000000
  progress_bar: false
  # a linear decay to zero; the search sets its initial value
  hyperparameters.learning_rate: {schedule: linear, initial: 3.0e-4, final: 0.0}

objective:
  metric: val_objective           # the benchmark objective on the validation split (maximised)

sampler: {type: tpe, n_startup_trials: 6, multivariate: true}
pruner: {type: median, n_startup_trials: 4, n_warmup_steps: 80000}

groups: [algo]                    # searched unless --groups says otherwise

space:
  algo:
    hyperparameters.learning_rate.initial: {type: float, low: 3.0e-5, high: 3.0e-3, log: true}
    hyperparameters.n_steps: {type: categorical, choices: [64, 128, 256, 512]}
    hyperparameters.batch_size: {type: categorical, choices: [256, 512, 1024, 2048]}
    hyperparameters.n_epochs: {type: int, low: 3, high: 15}
    hyperparameters.gamma: {type: categorical, choices: [0.95, 0.98, 0.99, 0.995]}
    hyperparameters.gae_lambda: {type: float, low: 0.8, high: 1.0}
    hyperparameters.clip_range: {type: float, low: 0.1, high: 0.4}
    hyperparameters.ent_coef: {type: float, low: 1.0e-8, high: 1.0e-2, log: true}
    hyperparameters.max_grad_norm: {type: float, low: 0.3, high: 2.0, log: true}
    policy_kwargs.log_std_init: {type: float, low: -2.0, high: 0.0}
    policy_kwargs.net_arch:
      type: categorical
      choices:
        - {pi: [64, 64], vf: [64, 64]}
        - {pi: [128, 128], vf: [128, 128]}
        - {pi: [32, 32], vf: [64, 64]}
  reward:                         # the env's reward weights (comfort stays 1)
    env_kwargs.reward.tire_load: {type: float, low: 0.0, high: 1.0}
    env_kwargs.reward.travel: {type: float, low: 0.1, high: 3.0, log: true}
    env_kwargs.reward.chatter: {type: float, low: 1.0e-3, high: 1.0, log: true}
  valve:                          # valve hardware: range (moves action 0) and dynamics
    env_kwargs.valve_min_diameter: {type: float, low: 3.5e-3, high: 6.0e-3}
    env_kwargs.valve_max_diameter: {type: float, low: 10.0e-3, high: 20.0e-3}
    env_kwargs.valve_tau: {type: float, low: 0.005, high: 0.03}
    env_kwargs.valve_rate: {type: float, low: 5.0, high: 40.0, log: true}
