"""The evaluation layer: suites, rollouts, metrics, statistics, the frontier, the report.

:func:`evaluate` scores any controller on the benchmark from Python
(:mod:`~hps_gym.analysis.scoring`); ``hps-gym evaluate`` is :mod:`~hps_gym.analysis.main_job`.

Imports point one way: ``suite`` and ``metrics`` need nothing of this package;
``rollout`` runs policies over a suite; ``candidates`` turns every way a controller comes
in (an object, a callable, ``module:callable``, an agent spec for the registered loaders)
into one policy; ``statistics`` and ``frontier`` are pure numbers; ``summary`` turns
rollout rows into the report's numbers; ``ceiling`` reads the committed offline optimum
(package data) and its yardsticks; ``phrases``, ``findings`` and ``ceiling_section``
turn numbers into words; ``figures`` draws them (it never imports ``report`` or
``rollout``); ``report`` writes the Markdown and CSV; ``tuning`` tunes the classical
laws on the training roads; ``training_env`` declares the benchmark's training env;
``plant_sweep`` sweeps fixed openings on both plants and ``plant_sweep_report`` writes
that sweep as docs/field-plant.md. Agents are never imported: they are passed in, or
found through the ``hps_gym.agent_loaders`` entry points.
"""

from __future__ import annotations

from hps_gym._lazy import lazy_getattr

__all__ = ["benchmark_env_kwargs", "evaluate"]

__getattr__ = lazy_getattr(__name__, {"evaluate": "hps_gym.analysis.scoring",
                                      "benchmark_env_kwargs": "hps_gym.analysis.training_env"})
