"""HPSHalfTruck-v0: the 773-class truck in the pitch plane, a semi-active valve per axle.

Modules, each importing only those before it:

* :mod:`~hps_gym.half_truck.params` - wheelbase, axle loads from the published splits,
  pitch inertia, seat point (:class:`~hps_gym.half_truck.params.HalfTruckParams`);
* :mod:`~hps_gym.half_truck.physics` - bounce, pitch and both axles on the quarter car's
  strut, tire, valve and road laws, fixed-step RK4, batched;
* :mod:`~hps_gym.half_truck.reference` - the solve_ivp reference;
* :mod:`~hps_gym.half_truck.kernels` - the compiled control step and reward terms;
* :mod:`~hps_gym.half_truck.config` - the env's validated keywords;
* :mod:`~hps_gym.half_truck.core` - the batch's buffers and observation;
* :mod:`~hps_gym.half_truck.env`, :mod:`~hps_gym.half_truck.vector` - the single and the
  native vector env;
* :mod:`~hps_gym.half_truck.controllers` - the quarter car's laws per strut, the
  wheelbase-preview feed-forward;
* :mod:`~hps_gym.half_truck.rollout`, :mod:`~hps_gym.half_truck.figures` - episodes' costs,
  the bump figure.

``docs/environment.md`` documents the env, ``docs/parameters.md`` its parameters.
"""
