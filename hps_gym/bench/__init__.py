"""Speed measurements of the environment and the documents they fill.

Measuring and writing are kept apart: the measuring modules return numbers and
print nothing; :mod:`~hps_gym.bench.report` turns those numbers into the text of
``docs/benchmarks.md`` and ``docs/benchmarks-plants.md``; :mod:`~hps_gym.bench.cli`
is the ``hps-gym bench`` command that runs them, prints progress and writes files.

* :mod:`~hps_gym.bench.machine` - the machine and package versions a figure is measured on;
* :mod:`~hps_gym.bench.timing` - the timed step loop of one env;
* :mod:`~hps_gym.bench.single` - one env through ``gym.make`` against CartPole-v1
  and the API floor (the same API without physics);
* :mod:`~hps_gym.bench.vector` - car-steps per second of the native vector env;
* :mod:`~hps_gym.bench.kernel` - the physics kernel alone, one car per plant;
* :mod:`~hps_gym.bench.plants` - the step cost of the field plant against the paper plant;
* :mod:`~hps_gym.bench.startup` - first import plus first step in a fresh interpreter;
* :mod:`~hps_gym.bench.markdown` - the Markdown table writer and the marked
  training section of ``docs/benchmarks.md``;
* :mod:`~hps_gym.bench.report` - the Markdown of the benchmark documents;
* :mod:`~hps_gym.bench.training_report` - the Markdown of the training section;
* :mod:`~hps_gym.bench.integrator` - accuracy and cost of the RK4 kernel
  (``docs/integrator.md``);
* :mod:`~hps_gym.bench.kernel_timing` - one line of JSON comparing two checkouts.

The training throughput (SB3's learn loop, ``hps-gym bench --training``) needs the
agents extra and is measured by ``hps_gym_agents.throughput``, which ``cli`` imports
by name only for ``--training``; this package only renders its rows.
"""

from __future__ import annotations

__all__ = ["cli", "integrator", "kernel", "kernel_timing", "machine", "markdown", "plants",
           "report", "single", "startup", "timing", "training_report", "vector"]
