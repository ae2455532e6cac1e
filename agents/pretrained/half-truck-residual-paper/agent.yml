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
  plant: paper
name: sbx_td3
algo: sbx_td3
seed: 1
command: hps-gym train --config half_truck/residual_paper_on_off --seed 1 --out /work/runs/ht-residual-paper-on-off-s1
  --records /work/runs/rec/residual-paper-on-off-s1 --no-progress
training:
  algo: sbx_td3
  seed: 1
  num_timesteps: 200000
  wall_time_s: 955.9
  steps_per_s: 209.2
  process_cpu_time_s: 646.5
  gradient_updates: 198000
  updates_per_s: 207.1
  update_to_data: 0.99
  final:
    val_reward: -943.9477634374122
    val_wk_ratio: 0.5684498527761038
    val_tire_ratio: 0.9762808719494025
    val_stop_time_s: 0.07500000000000005
    val_objective: 43.21784963262883
  best:
    timesteps: 125000.0
    val_reward: -920.6465450685761
    val_wk_ratio: 0.5642013284771212
    val_tire_ratio: 0.9575617353097297
    val_stop_time_s: 0.0654166666666667
    val_objective: 44.529207460529705
config:
  algo: sbx_td3
  n_timesteps: 200000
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
    learning_starts: 2000
    batch_size: 256
    tau: 0.005
    gamma: 0.98
    train_freq: 1
    gradient_steps: 8
    policy_delay: 2
    target_policy_noise: 0.1
    target_noise_clip: 0.3
    action_noise:
      type: normal
      sigma: 0.3
    n_steps: 3
  eval:
    freq: 25000
    n_episodes_per_scenario: 1
    deterministic: true
    scenarios: suite_paper
  checkpoint_freq: 50000
  seed: 1
  torch_threads: 1
  residual:
    law: skyhook_on_off
    scale: 0.5
    critic_warmup: 20000
    actor_l2: 0.02
    actor_lr_factor: 0.3
    gains:
      on_action: 0.2284
      off_action: 0.7149
  verbose: 0
  progress_bar: auto
env_id: HPSHalfTruck-v0
residual:
  law: skyhook_on_off
  scale: 0.5
  gains:
    on_action: 0.2284
    off_action: 0.7149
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
