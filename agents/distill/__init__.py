"""DAgger distillation of the fast MPC into an exported student policy.

* :mod:`~agents.distill.config` - the recipe (teacher, student inputs, rounds, roads, fit);
* :mod:`~agents.distill.labels` - one labelled episode (numpy and CasADi, no torch);
* :mod:`~agents.distill.fit` - behaviour cloning of the aggregated labels (torch);
* :mod:`~agents.distill.run` - the rounds, validation, selection, records (``hps-gym distill``).
"""
