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
  plant: field
name: sbx_td3
algo: sbx_td3
seed: 0
command: hps-gym train --config half_truck/residual_field --seed 0 --out /work/runs/ht-residual-field-s0
  --records /work/runs/rec/residual-field-s0 --no-progress
training:
  algo: sbx_td3
  seed: 0
  num_timesteps: 143992
  wall_time_s: 2299.4
  steps_per_s: 62.6
  process_cpu_time_s: 25.2
  gradient_updates: 141992
  updates_per_s: 61.8
  update_to_data: 0.9861
  final:
    val_reward: -1019.2133369338327
    val_wk_ratio: 0.7066245560847578
    val_tire_ratio: 0.9575192239749984
    val_stop_time_s: 0.008749999999999999
    val_objective: 34.65660224064202
  best:
    timesteps: 25000.0
    val_reward: -1019.5968132547829
    val_wk_ratio: 0.7100844108828598
    val_tire_ratio: 0.9588636416417046
    val_stop_time_s: 0.005
    val_objective: 35.05456427066145
config:
  algo: sbx_td3
  n_timesteps: 143992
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
    scenarios: suite_field
  checkpoint_freq: 50000
  seed: 0
  torch_threads: 1
  residual:
    law: mixed_sh_add
    scale: 0.5
    critic_warmup: 20000
    actor_l2: 0.02
    actor_lr_factor: 0.3
    gains:
      crossover_hz: 1.4399
      on_action: -1.0
      off_action: 1.0
  verbose: 0
  progress_bar: auto
env_id: HPSHalfTruck-v0
residual:
  law: mixed_sh_add
  scale: 0.5
  gains:
    crossover_hz: 1.4399
    on_action: -1.0
    off_action: 1.0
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
