format: 1
activations:
- relu
- relu
- identity
output: tanh
normalize_obs: true
clip_obs: 10.0
epsilon: 1.0e-08
env_kwargs:
  observation: sensors
  plant: paper
  reward:
    travel: 10.0
    travel_onset: 0.6
name: td3
algo: td3
seed: 3
command: hps-gym train --config configs/td3.yml --seed 3 --total-timesteps 500000
  --out /tmp/improve/td3-500k-s3-export --export agents/pretrained/td3-long --no-progress
training:
  algo: td3
  seed: 3
  num_timesteps: 500000
  wall_time_s: 187.5
  steps_per_s: 2667.3
  process_cpu_time_s: 189.5
  final:
    val_reward: -818.257660640982
    val_wk_ratio: 0.6090148332700005
    val_tire_ratio: 0.9760395412699252
    val_stop_time_s: 0.009000000000000001
  best:
    timesteps: 450144.0
    val_reward: -780.008168719679
    val_wk_ratio: 0.5988267632990525
    val_tire_ratio: 0.9739371528521289
    val_stop_time_s: 0.010750000000000003
config:
  algo: td3
  n_timesteps: 500000
  n_envs: 16
  vec_env: batched
  normalize:
    norm_obs: true
    norm_reward: false
    clip_obs: 10.0
  env_kwargs:
    observation: sensors
    reward:
      travel: 10.0
      travel_onset: 0.6
    road:
      type: mixture
      weights:
      - 0.35
      - 0.3
      - 0.35
      roads:
      - type: sine
        frequency:
          loguniform:
          - 0.5
          - 5.0
        amplitude:
          uniform:
          - 0.01
          - 0.05
        phase:
          uniform:
          - 0.0
          - 6.2832
      - type: half_sine
        height:
          uniform:
          - 0.04
          - 0.08
        length:
          uniform:
          - 0.5
          - 0.8
        speed:
          uniform:
          - 2.0
          - 14.0
        start_time:
          uniform:
          - 0.5
          - 2.0
        period:
          uniform:
          - 2.0
          - 4.0
      - type: iso8608
        class:
        - C
        - D
        - E
        speed:
          uniform:
          - 4.0
          - 14.0
  env_variants:
  - axle: front
    load: full
  - axle: front
    load: empty
  - axle: rear
    load: full
  - axle: rear
    load: empty
  policy: MlpPolicy
  policy_kwargs:
    net_arch:
    - 128
    - 128
    activation_fn: relu
  hyperparameters:
    learning_rate: 0.001
    buffer_size: 300000
    learning_starts: 2000
    batch_size: 256
    tau: 0.01
    gamma: 0.98
    train_freq: 1
    gradient_steps: 1
    policy_delay: 2
    target_policy_noise: 0.1
    target_noise_clip: 0.3
    action_noise:
      type: normal
      sigma: 0.2
  eval:
    freq: 25000
    n_episodes_per_scenario: 1
    deterministic: true
    scenarios: validation
  checkpoint_freq: 25000
  seed: 3
  torch_threads: 1
  verbose: 0
  progress_bar: auto
trained_reward:
  comfort: 1.0
  travel: 10.0
  tire_load: 0.25
  chatter: 0.1
  termination: 2.0
  normalization: passive
  a_ref: 1.0
  tire_ref: 0.25
  a_ref_floor: 0.05
  tire_ref_floor: 0.01
  travel_onset: 0.6
  comfort_rate_hz: 100.0
# trained_reward: the reward this agent was trained for, in hps-gym of commit ccd90cf (the one that added it;
# its comfort filter ran at the control rate, 100 Hz).
