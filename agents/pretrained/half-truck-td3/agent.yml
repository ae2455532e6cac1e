format: 1
activations:
- relu
- relu
- identity
output: tanh
normalize_obs: true
clip_obs: 10.0
epsilon: 1.0e-08
frame_stack: 1
env_kwargs:
  wheelbase_preview:
  - 0.03
  - 0.1
  - 0.2
  strut_pressure: true
name: td3
algo: td3
seed: 0
command: hps-gym train --config half_truck/td3 --seed 0 --out runs/half-truck-td3-s0
  --records docs/agents/half_truck/records/td3-s0 --export agents/pretrained/half-truck-td3
  --no-progress
training:
  algo: td3
  seed: 0
  num_timesteps: 300000
  wall_time_s: 2985.4
  steps_per_s: 100.5
  process_cpu_time_s: 528.6
  gradient_updates: 148000
  updates_per_s: 49.6
  update_to_data: 0.4933
  final:
    val_reward: -1684.4083920695439
    val_wk_ratio: 0.699414972952274
    val_tire_ratio: 1.2993508542822891
    val_stop_time_s: 0.1245833333333334
    val_objective: -6.4730430653447355
  best:
    timesteps: 230000.0
    val_reward: -1344.5042787490615
    val_wk_ratio: 0.6736470698159307
    val_tire_ratio: 1.2092336134341006
    val_stop_time_s: 0.07000000000000003
    val_objective: 15.622994840446259
config:
  algo: td3
  n_timesteps: 300000
  n_envs: 8
  vec_env: dummy
  normalize:
    norm_obs: true
    norm_reward: false
    clip_obs: 10.0
  env_kwargs:
    wheelbase_preview:
    - 0.03
    - 0.1
    - 0.2
    strut_pressure: true
    road:
      type: mixture
      weights:
      - 76
      - 15
      - 91
      - 91
      roads:
      - type: sine
        frequency:
        - 0.5
        - 0.75
        - 1.0
        - 1.25
        - 1.5
        - 1.75
        - 2.0
        - 2.25
        - 2.5
        - 2.75
        - 3.0
        - 3.25
        - 3.5
        - 3.75
        - 4.0
        - 4.25
        - 4.5
        - 4.75
        - 5.0
        amplitude:
        - 0.01
        - 0.02
        - 0.03
        - 0.04
        speed: 10.0
      - type: sine
        frequency:
        - 0.5
        - 0.75
        - 1.25
        - 1.5
        - 1.75
        - 2.25
        - 2.5
        - 2.75
        - 3.25
        - 3.5
        - 3.75
        - 4.25
        - 4.5
        - 4.75
        - 5.0
        amplitude: 0.05
        speed: 10.0
      - type: half_sine
        height: 0.065
        length: 0.64
        speed:
        - 3.0
        - 4.0
        - 6.0
        - 7.0
        - 8.0
        - 9.0
        - 11.0
        - 12.0
        start_time: 1.0
        period: 3.0
      - type: iso8608
        class:
        - C
        - D
        - E
        speed:
          uniform:
          - 6.0
          - 14.0
  env_variants:
  - plant: paper
    load: full
  - plant: paper
    load: empty
  - plant: field
    load: full
  - plant: field
    load: empty
  benchmark_env: false
  frame_stack: 1
  randomize: {}
  policy: MlpPolicy
  policy_kwargs:
    net_arch:
    - 64
    - 64
    activation_fn: relu
  hyperparameters:
    learning_rate: 0.001
    buffer_size: 1000000
    learning_starts: 4000
    batch_size: 256
    tau: 0.005
    gamma: 0.98
    train_freq: 1
    gradient_steps: 4
    policy_delay: 2
    target_policy_noise: 0.1
    target_noise_clip: 0.3
    action_noise:
      type: normal
      sigma: 0.2
  eval:
    freq: 20000
    n_episodes_per_scenario: 1
    deterministic: true
    scenarios: suite
  checkpoint_freq: 50000
  seed: 0
  torch_threads: 1
  residual: {}
  verbose: 0
  progress_bar: auto
env_id: HPSHalfTruck-v0
trained_reward:
  comfort: 1.0
  travel: 10.0
  tire_load: 0.5
  chatter: 0.1
  termination: 2.0
  normalization: passive
  a_ref: 1.0
  tire_ref: 0.25
  a_ref_floor: 0.05
  tire_ref_floor: 0.01
  travel_onset: 0.7
  comfort_rate_hz: 1000.0
