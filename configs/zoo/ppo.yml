# PPO on the benchmark's training env in rl-baselines3-zoo's hyperparameter format:
# env_kwargs are hps_gym.analysis.benchmark_env_kwargs() (tests/test_zoo.py checks it), the
# other settings those of configs/ppo.yml. Train with the zoo:
#   python -m rl_zoo3.train --algo ppo --env HPSQuarterCar-v0 --gym-packages hps_gym \
#     -conf configs/zoo/ppo.yml --seed 0 --num-threads 1
# The zoo's envs are single envs (each draws a plant, strut and payload per episode from
# `variants`); its evaluation is the zoo's (--eval-freq), not the benchmark's validation split.
HPSQuarterCar-v0:
  n_timesteps: 500000
  policy: MlpPolicy
  n_envs: 64
  normalize: {norm_obs: true, norm_reward: true, clip_obs: 10.0}
  env_kwargs:
    observation: sensors
    road:
      type: mixture
      weights: [76, 15, 91, 91]
      roads:
      - type: sine
        frequency: [0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0, 2.25, 2.5, 2.75, 3.0, 3.25, 3.5, 3.75, 4.0,
          4.25, 4.5, 4.75, 5.0]
        amplitude: [0.01, 0.02, 0.03, 0.04]
      - type: sine
        frequency: [0.5, 0.75, 1.25, 1.5, 1.75, 2.25, 2.5, 2.75, 3.25, 3.5, 3.75, 4.25, 4.5, 4.75, 5.0]
        amplitude: 0.05
      - type: half_sine
        height: 0.065
        length: 0.64
        speed: [3.0, 4.0, 6.0, 7.0, 8.0, 9.0, 11.0, 12.0]
        start_time: 1.0
        period: 3.0
      - type: iso8608
        class: [C, D, E]
        speed:
          uniform: [6.0, 14.0]
    variants:
    - {plant: paper, axle: front, load: full}
    - {plant: paper, axle: front, load: empty}
    - {plant: paper, axle: rear, load: full}
    - {plant: paper, axle: rear, load: empty}
    - {plant: field, axle: front, load: full}
    - {plant: field, axle: front, load: empty}
    - {plant: field, axle: rear, load: full}
    - {plant: field, axle: rear, load: empty}
  learning_rate: lin_3e-4
  n_steps: 128
  batch_size: 2048
  n_epochs: 5
  gamma: 0.98
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  max_grad_norm: 0.5
  policy_kwargs: "dict(net_arch=dict(pi=[64, 64], vf=[64, 64]), activation_fn=nn.Tanh, log_std_init=-1.0)"
