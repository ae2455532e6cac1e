"""The half-truck section of the benchmark: ``hps-gym evaluate --model half_truck``.

The quarter car's machinery applied to HPSHalfTruck-v0, one module per idea:

* :mod:`~hps_gym.analysis.half_truck.scenarios` - the quarter car's road splits
  (training, validation, evaluation, held-out) as half-truck episodes;
* :mod:`~hps_gym.analysis.half_truck.policies` - the controllers (passive, best fixed
  openings, each law per strut, the wheelbase-preview law) from their gains;
* :mod:`~hps_gym.analysis.half_truck.rollout` - batched episodes and their 1 kHz metrics
  (seat, pitch, each axle);
* :mod:`~hps_gym.analysis.half_truck.tuning` - gains, openings and the preview's gain
  chosen on the training roads, the best law on the validation roads;
* :mod:`~hps_gym.analysis.half_truck.tables` - ``summary.csv`` and ``comparisons.csv``
  rows (the quarter car's paired statistics);
* :mod:`~hps_gym.analysis.half_truck.report` - the Markdown, generated from the CSV rows;
* :mod:`~hps_gym.analysis.half_truck.job` - the command.
"""
