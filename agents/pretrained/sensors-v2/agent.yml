format: 1
activations:
- relu
- relu
- identity
output: tanh
normalize_obs: true
clip_obs: 10.0
epsilon: 1.0e-08
frame_stack: 8
env_kwargs:
  observation: sensors
  strut_pressure: true
name: td3
algo: td3
seed: 2
command: hps-gym train --config v2/td3_history --seed 2 --out /work/runs/v2h-td3-s2
  --no-progress
training:
  algo: td3
  seed: 2
  num_timesteps: 1000000
  wall_time_s: 1709.0
  steps_per_s: 585.1
  process_cpu_time_s: 1033.4
  final:
    val_reward: -1027.3635804828962
    val_wk_ratio: 0.6187022605564497
    val_tire_ratio: 0.9269387267088867
    val_stop_time_s: 0.03968750000000002
    val_objective: 38.02876214199176
  best:
    timesteps: 900864.0
    val_reward: -1009.2225572765389
    val_wk_ratio: 0.6200494347820288
    val_tire_ratio: 0.9194032925632235
    val_stop_time_s: 0.03802083333333336
    val_objective: 39.297341330096764
config:
  algo: td3
  n_timesteps: 1000000
  n_envs: 64
  vec_env: batched
  normalize:
    norm_obs: true
    norm_reward: false
    clip_obs: 10.0
  env_kwargs:
    observation: sensors
    strut_pressure: true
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
          - 6.0
          - 14.0
  env_variants: []
  frame_stack: 8
  randomize:
    n_plants: 32
    seed: null
    plant:
    - paper
    - field
    axle:
    - front
    - rear
    load:
      uniform:
      - 0.0
      - 1.0
    tire_stiffness:
      uniform:
      - 0.7
      - 1.3
    gas_volume:
      uniform:
      - 0.85
      - 1.15
    valve_tau:
      uniform:
      - 0.005
      - 0.03
  policy: MlpPolicy
  policy_kwargs:
    net_arch:
    - 256
    - 256
    activation_fn: relu
  hyperparameters:
    learning_rate: 0.001
    buffer_size: 1000000
    learning_starts: 10000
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
    freq: 50000
    n_episodes_per_scenario: 1
    deterministic: true
    scenarios: suite
  checkpoint_freq: 100000
  seed: 2
  torch_threads: 1
  verbose: 0
  progress_bar: auto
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
  comfort_rate_hz: 100.0
# trained_reward: the reward this agent was trained for, in hps-gym of commit 9a57525 (the one that added it;
# its comfort filter ran at the control rate, 100 Hz).
