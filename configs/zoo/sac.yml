# SAC on the benchmark's training env in rl-baselines3-zoo's hyperparameter format:
# env_kwargs are hps_gym.analysis.benchmark_env_kwargs() (tests/test_zoo.py checks it), the
# other settings those of configs/sac.yml. Train with the zoo:
#   python -m rl_zoo3.train --algo sac --env HPSQuarterCar-v0 --gym-packages hps_gym \
#     -conf configs/zoo/sac.yml --seed 0 --num-threads 1
# The zoo's envs are single envs (each draws a plant, strut and payload per episode from
# `variants`); its evaluation is the zoo's (--eval-freq), not the benchmark's validation split.
HPSQuarterCar-v0:
  n_timesteps: 100000
  policy: MlpPolicy
  n_envs: 16
  normalize: {norm_obs: true, norm_reward: false, clip_obs: 10.0}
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
  learning_rate: !!float 1e-3
  buffer_size: 300000
  learning_starts: 2000
  batch_size: 256
  tau: 0.01
  gamma: 0.98
  train_freq: 1
  gradient_steps: 1
  ent_coef: auto
  policy_kwargs: "dict(net_arch=[128, 128], activation_fn=nn.ReLU)"
