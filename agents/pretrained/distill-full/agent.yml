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
  observation: full
  strut_pressure: true
  preview:
  - 0.0
  - 0.05
  - 0.1
  - 0.15
  - 0.2
name: distill-full
algo: dagger
seed: 0
round: 3
command: hps-gym distill --config distill/mpc_full --out /work/runs/distill-full --records
  docs/agents/distill/mpc-full --ship distill-full
teacher:
  horizon: 20
  preview: true
  solver: sqp
  iterations: 3
  compiled: true
labels: 352000
trained_on:
  text: the paper and field plants (front, rear; full, empty, 33% of the episodes
    with a payload uniform in [0, 1]), the training roads and 6 stratified sines,
    by DAgger from the MPC
  payloads: true
  plants:
  - paper
  - field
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
training:
  selection: the round with the highest mean validation objective (both plants, the
    benchmark's validation split)
  best_round: 3
  labels: 352000
  wall_time_s: 2416.1
  step_us:
    p50: 59.97
    p99: 145.14
    max: 731.1
    n: 3000
  best:
    val_objective: 48.2263
    val_objective_paper: 51.1146
    val_objective_field: 45.3379
