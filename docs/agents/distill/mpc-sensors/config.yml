teacher:
  horizon: 20
  preview: false
  solver: sqp
  iterations: 3
  compiled: true
env_kwargs:
  observation: sensors
  strut_pressure: true
frame_stack: 8
plants:
- paper
- field
rounds: 4
beta:
- 1.0
- 0.5
- 0.25
- 0.0
n_default: 1
n_iso: 1
n_sine: 4
road_seed: 20240
payload_fraction: 0.33
duration: 5.0
net_arch:
- 128
- 128
fit:
  epochs: 30
  batch_size: 512
  learning_rate: 0.001
  weight_decay: 0.0
  validation_fraction: 0.1
seed: 0
workers: 1
validation_seeds: 2
